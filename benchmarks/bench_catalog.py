"""Benchmark: catalog builds (issues 16 and the catalog issue).

Run ``python benchmarks/bench_catalog.py [--baseline REV] [--five]``.  Each build runs
as its own process (``synthesis catalog``), so the figures include start-up; it prints
the wall time and the CPU time of the process and its workers (the machine is shared:
the CPU time is the steadier figure), the size of catalog.json (issue 16: under 3 MB),
the boundary lines (expression + lower + upper; under 160 characters) and the
lines pdflatex reports too wide (none).

* the 3-DOF catalog, no PDF, one process;
* the whole 4-DOF catalog with its PDF and ``--jobs 2`` (issue 16: under 60 s);
* with ``--baseline REV`` the same 4-DOF build of the code at git revision REV (for
  example the first round of issue 16, ``1864c4c``), in the same run, and the ratio;
* with ``--five`` the 5-DOF catalog, ``--jobs 2 --no-pdf --no-sketches`` (under 10 min);
  ``--only-five`` builds that one alone, ``--keep DIR`` keeps it in DIR.

Each line ends with the load average, since the machine is shared.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from io import BytesIO
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def build(dof: int, out: Path, *options: str, code: Path | None = None) -> tuple[float, float, str]:
    """Wall and CPU seconds of one ``synthesis catalog`` process, and its stderr."""
    env = dict(os.environ)
    if code is not None:
        env["PYTHONPATH"] = str(code)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "synthesis", "catalog", "--dof", str(dof), "--out", str(out), *options],
                          env=env, cwd=out.parent, capture_output=True, text=True, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, done.stderr


def describe(label: str, out: Path, wall: float, cpu: float, stderr: str) -> None:
    data = json.loads((out / "catalog.json").read_text())
    lines = sorted(len(b["expression"]) + len(b["lower"]) + len(b["upper"]) for e in data["entries"] for b in e["boundary"])
    size = (out / "catalog.json").stat().st_size / 1e6
    total = sum(p.stat().st_size for p in out.rglob("*") if p.is_file()) / 1e6
    wide = re.search(r"(\d+) line\(s\) wider than the page, up to ([\d.]+) pt", stderr)
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{label}: {wall:.1f} s wall, {cpu:.1f} s CPU (load average {load}); {data['count']} entries")
    print(f"  catalog.json {size:.2f} MB (folder {total:.1f} MB); {len(lines)} boundary lines, "
          f"median {lines[len(lines) // 2]}, longest {lines[-1]} characters; "
          + (f"{wide.group(1)} lines too wide (up to {wide.group(2)} pt)" if wide else "no line too wide"))


def checkout(rev: str, into: Path) -> Path:
    """The package at git revision ``rev``, importable from ``into`` (templates in place)."""
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "synthesis", "templates"],
                             capture_output=True, check=True).stdout
    with tarfile.open(fileobj=BytesIO(archive)) as tar:
        tar.extractall(into, filter="data")
    shutil.move(str(into / "templates"), str(into / "synthesis" / "templates"))
    return into


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REV", help="also build the 4-DOF catalog with the code at this revision")
    parser.add_argument("--five", action="store_true", help="also build the 5-DOF catalog (several minutes)")
    parser.add_argument("--only-five", action="store_true", help="build the 5-DOF catalog alone")
    parser.add_argument("--keep", metavar="DIR", type=Path, help="keep the 5-DOF catalog in DIR (replaced)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if args.only_five:
            five(args.keep.resolve() if args.keep else tmp / "c5")
            return
        describe("3-DOF catalog, no PDF, --jobs 1", tmp / "c3", *build(3, tmp / "c3", "--no-pdf"))
        wall, cpu, err = build(4, tmp / "c4", "--jobs", "2")
        describe("4-DOF catalog with PDF, --jobs 2", tmp / "c4", wall, cpu, err)
        if args.baseline:
            code = checkout(args.baseline, tmp / "baseline")
            bw, bc, berr = build(4, tmp / "b4", "--jobs", "2", code=code)
            describe(f"the same at {args.baseline}", tmp / "b4", bw, bc, berr)
            print(f"  speed-up: {bw / wall:.2f}x wall, {bc / cpu:.2f}x CPU")
        if args.five:
            five(args.keep.resolve() if args.keep else tmp / "c5")


def five(out: Path) -> None:
    """The 5-DOF catalog, ``--jobs 2 --no-pdf --no-sketches``, into ``out``."""
    out.parent.mkdir(parents=True, exist_ok=True)
    describe("5-DOF catalog, --jobs 2 --no-pdf --no-sketches", out,
             *build(5, out, "--jobs", "2", "--no-pdf", "--no-sketches"))


if __name__ == "__main__":
    main()
