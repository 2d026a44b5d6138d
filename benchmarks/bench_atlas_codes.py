"""Benchmark: the atlas's canonical codes and the tests' brute force, old against new, in one run (issue 26).

Run ``python benchmarks/bench_atlas_codes.py [--old 4568cd1] [--pattern g2s-2 --wheels 16]
[--brute-force g4-1:2]``.  The old tree is ``git archive`` of the revision
given (default: main before the faster codes), unpacked in a temporary
folder; each tree runs in a subprocess of this Python with itself first on
the path, one after the other, so both see the same load.

It times :func:`synthesis.atlas.derived_mechanisms` (CPU of the process,
``time.process_time``) in each tree, prints the two times and their ratio,
and compares every ID in atlas order: the codes must give the same
certificates, so the same IDs (exit status 1 if any differs).  With
``--brute-force NAME:M`` it also times ``check_against_brute_force`` of
tests/test_atlas.py (the VF2 brute force of tests/atlas_brute_force.py and
the ID checks) for that pattern and budget in each tree.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tarfile
import tempfile
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

_ATLAS = """
import hashlib, json, sys, time
from synthesis.atlas import derived_mechanisms
t = time.process_time()
ids = [m.id for m in derived_mechanisms(sys.argv[1], wheels=int(sys.argv[2]))]
cpu = time.process_time() - t
print(json.dumps({"cpu": cpu, "count": len(ids), "ids": hashlib.sha256(" ".join(ids).encode()).hexdigest()}))
"""

_BRUTE = """
import json, sys, time
sys.path.insert(0, "tests")
from test_atlas import check_against_brute_force
from synthesis.patterns import pattern_from_name
t = time.process_time()
check_against_brute_force(pattern_from_name(sys.argv[1]), int(sys.argv[2]))
print(json.dumps({"cpu": time.process_time() - t}))
"""


def old_tree(revision: str, folder: Path) -> Path:
    """The files of ``revision`` (git archive), unpacked in ``folder``."""
    data = subprocess.run(["git", "archive", revision], cwd=ROOT, capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(data)) as tar:
        tar.extractall(folder, filter="data")
    return folder


def run(tree: Path, code: str, *args: str) -> dict:
    """Run ``code`` in a subprocess with ``tree`` first on the path; its JSON line."""
    env = {**os.environ, "PYTHONPATH": str(tree), "PYTHONDONTWRITEBYTECODE": "1"}
    out = subprocess.run([sys.executable, "-c", code, *args], cwd=tree, env=env, capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out.splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", default="4568cd1", help="the revision to compare with (default 4568cd1)")
    parser.add_argument("--pattern", default="g2s-2")
    parser.add_argument("--wheels", type=int, default=16)
    parser.add_argument("--brute-force", metavar="NAME:M", help="also time the tests' brute force, e.g. g4-1:2")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        old = old_tree(args.old, Path(folder))
        before, after = (run(tree, _ATLAS, args.pattern, str(args.wheels)) for tree in (old, ROOT))
        print(f"derived_mechanisms({args.pattern!r}, wheels={args.wheels}): {after['count']} mechanisms; "
              f"{args.old} {before['cpu']:.2f} s CPU, this tree {after['cpu']:.2f} s CPU, "
              f"ratio {before['cpu'] / after['cpu']:.2f}")
        same = before["ids"] == after["ids"] and before["count"] == after["count"]
        print(f"every ID in atlas order identical: {'yes' if same else 'NO'} (sha256 {after['ids'][:16]})")
        if args.brute_force:
            name, budget = args.brute_force.split(":")
            b, a = (run(tree, _BRUTE, name, budget) for tree in (old, ROOT))
            print(f"check_against_brute_force({name}, {budget}): {args.old} {b['cpu']:.2f} s CPU, "
                  f"this tree {a['cpu']:.2f} s CPU, ratio {b['cpu'] / a['cpu']:.2f}")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
