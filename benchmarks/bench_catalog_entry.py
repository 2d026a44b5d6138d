"""Benchmark: ``catalog_entry`` on 5-DOF patterns, against a baseline revision in the same run (issue 16, item 7).

Run ``python benchmarks/bench_catalog_entry.py [--baseline REV] [--count N] [--seed S]``.
Two samples of N admissible 5-DOF patterns each: N drawn at random, and a run of N
consecutive ones in catalog order from a random start (what a worker of a catalog
build sees, where neighbouring entries share definitions and bounds).  Each sample is
timed in a fresh process (CPU seconds of ``catalog_entry`` alone, import excluded), with
the code at REV (default: where this branch left main) and with this tree, alternately; the ratio is the
speed-up.  The two must give the same entries: the script compares the SHA-256 of
their JSON (data, where lines, graph and sketch) and stops when they differ.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_catalog import ROOT, checkout

WORK = """
import hashlib, json, random, sys, time
from synthesis.catalog import catalog_entry
from synthesis.patterns import admissible_patterns
count, seed, mode = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
patterns = list(admissible_patterns(5))
rng = random.Random(seed)
if mode == "random":
    sample = rng.sample(patterns, count)
else:
    start = rng.randrange(len(patterns) - count)
    sample = patterns[start:start + count]
digest = hashlib.sha256()
cpu = time.process_time()
for p in sample:
    e = catalog_entry(p)
    digest.update(json.dumps([e["data"], e["where"], e["dot"], e["sketch"]], ensure_ascii=False).encode())
import synthesis
print(json.dumps({"cpu": time.process_time() - cpu, "sha256": digest.hexdigest(), "code": synthesis.__file__}))
"""


def timed(code: Path, count: int, seed: int, mode: str) -> dict:
    """CPU seconds and digest of one sample, in a fresh process importing the package from ``code``."""
    env = dict(os.environ, PYTHONPATH=str(code))
    # run in ``code``: ``python -c`` puts the current folder first on the path
    done = subprocess.run([sys.executable, "-c", WORK, str(count), str(seed), mode],
                          env=env, cwd=code, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REV", help="the revision to compare with (default: git merge-base main HEAD)")
    parser.add_argument("--count", type=int, default=60, help="patterns per sample (default 60)")
    parser.add_argument("--seed", type=int, default=7)
    args = parser.parse_args()
    if args.baseline is None:
        args.baseline = subprocess.run(["git", "-C", str(ROOT), "merge-base", "main", "HEAD"], capture_output=True,
                                       text=True, check=True).stdout.strip()[:7]
    with tempfile.TemporaryDirectory() as tmp:
        base = checkout(args.baseline, Path(tmp))
        for mode in ("random", "consecutive"):
            old = timed(base, args.count, args.seed, mode)
            new = timed(ROOT, args.count, args.seed, mode)
            assert Path(old["code"]).is_relative_to(base) and Path(new["code"]).is_relative_to(ROOT), (old, new)
            if old["sha256"] != new["sha256"]:
                sys.exit(f"{mode} sample: the entries differ from {args.baseline}'s")
            load = " ".join(f"{x:.1f}" for x in os.getloadavg())
            print(f"{args.count} {mode} 5-DOF entries (seed {args.seed}): {args.baseline} {old['cpu']:.1f} s CPU "
                  f"({old['cpu'] / args.count:.3f} s an entry), this tree {new['cpu']:.1f} s "
                  f"({new['cpu'] / args.count:.3f} s an entry): {old['cpu'] / new['cpu']:.2f}x; "
                  f"identical entries; load average {load}")


if __name__ == "__main__":
    main()
