"""Benchmark: counting and listing the admissible patterns (issue 18).

Run ``python benchmarks/bench_enumerate.py [--skip-brute] [--skip-n7] [--max-count 9]``.
It prints

- the counting times (no listing) for n = 1..max-count, k = n + 1, and for
  k = n + 2, n + 3 up to n = 7;
- ``synthesis enumerate --dof 6 --format json --out FILE`` end to end
  through the console script (interpreter start included), against the plain
  brute force of ``tests/brute_force.py`` for n = 6, k = 7 in the same run,
  and the ratio;
- ``synthesis enumerate --dof 7 --format json --out FILE`` end to end
  (4 250 943 patterns, about 1.7 GB).

Wall-clock and CPU seconds are both printed: on a shared machine the wall
clock includes the other users' load.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from synthesis.counting import count_by_family  # noqa: E402

SCRIPT = str(Path(sys.executable).parent / "synthesis")


def timed(fn):
    start, cpu = time.perf_counter(), time.process_time()
    value = fn()
    return value, time.perf_counter() - start, time.process_time() - cpu


def run_cli(*argv: str) -> tuple[float, float]:
    """Wall and CPU seconds of one console-script run (children's CPU time)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([SCRIPT, *argv], check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-count", type=int, default=9)
    parser.add_argument("--skip-brute", action="store_true")
    parser.add_argument("--skip-n7", action="store_true")
    args = parser.parse_args()

    print("counting without listing")
    print("n   k   families  patterns          wall s   cpu s")
    sizes = [(n, n + 1) for n in range(1, args.max_count + 1)]
    sizes += [(n, n + extra) for extra in (2, 3) for n in range(1, 8)]
    for n, k in sizes:
        families, wall, cpu = timed(lambda: count_by_family(n, k))
        print(f"{n:<3} {k:<3} {len(families):<9} {sum(families.values()):<17} {wall:<8.3f} {cpu:.3f}", flush=True)

    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "n6.json"
        wall6, cpu6 = run_cli("enumerate", "--dof", "6", "--format", "json", "--out", str(target))
        print(f"\nn=6 k=7 JSON to a file through the CLI: {wall6:.2f} s wall, {cpu6:.2f} s CPU, "
              f"{os.path.getsize(target) / 2**20:.1f} MiB", flush=True)
        if not args.skip_brute:
            from brute_force import brute_force

            found, brute_wall, brute_cpu = timed(lambda: brute_force(6, 7))
            assert len(found) == 165476
            print(f"brute force n=6 k=7 (in process): {brute_wall:.1f} s wall, {brute_cpu:.1f} s CPU; "
                  f"the CLI is {brute_wall / wall6:.1f}x faster (wall), {brute_cpu / cpu6:.1f}x (CPU)")
        target.unlink()
        if not args.skip_n7:
            target = Path(tmp) / "n7.json"
            wall7, cpu7 = run_cli("enumerate", "--dof", "7", "--format", "json", "--out", str(target))
            print(f"n=7 k=8 JSON to a file through the CLI: {wall7:.1f} s wall, {cpu7:.1f} s CPU, "
                  f"{os.path.getsize(target) / 2**30:.2f} GiB")


if __name__ == "__main__":
    main()
