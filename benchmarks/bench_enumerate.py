"""Benchmark: the enumeration of admissible patterns (foundation issue).

Run ``python benchmarks/bench_enumerate.py [--skip-brute] [--max-dof 7]``.
It prints, for n = 1..max-dof (k = n+1), the counts and times; then the full
n = 6, k = 7 enumeration with its JSON written to a file (time and peak
memory of the Python heap), and the plain brute force of
``tests/brute_force.py`` on the same case for the speed-up.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from synthesis.patterns import admissible_patterns, dump_json  # noqa: E402


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return value, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-dof", type=int, default=7)
    parser.add_argument("--skip-brute", action="store_true")
    args = parser.parse_args()

    print("n   k   patterns     seconds")
    for n in range(1, args.max_dof + 1):
        count, seconds = timed(lambda: sum(1 for _ in admissible_patterns(n)))
        print(f"{n:<3} {n + 1:<3} {count:<12} {seconds:.3f}")

    with tempfile.TemporaryDirectory() as tmp:
        target = Path(tmp) / "n6.json"

        def write():
            with open(target, "w") as fh:
                return dump_json(fh, 6)

        _, seconds = timed(write)
        tracemalloc.start()
        write()
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        size = os.path.getsize(target)
    print(f"n=6 k=7 enumeration with JSON written: {seconds:.2f} s, "
          f"peak Python heap {peak / 2**20:.1f} MiB, file {size / 2**20:.1f} MiB")

    if not args.skip_brute:
        from brute_force import brute_force

        found, brute = timed(lambda: brute_force(6, 7))
        fast = sum(1 for _ in admissible_patterns(6))
        _, search = timed(lambda: sum(1 for _ in admissible_patterns(6)))
        assert len(found) == fast
        print(f"brute force n=6 k=7: {brute:.1f} s for {len(found)} patterns; "
              f"fast search {search:.2f} s: {brute / search:.0f}x faster "
              f"({brute / seconds:.0f}x with the JSON written)")


if __name__ == "__main__":
    main()
