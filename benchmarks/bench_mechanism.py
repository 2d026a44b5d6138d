"""Benchmark: the structure matrix A(N) derived from the mechanism graph (issue 3).

Run ``python benchmarks/bench_mechanism.py [--max-dof 5]``.  For every
admissible pattern with n = 3 .. max-dof (k = n+1) it builds the basic
mechanism and derives A(N) from the circuit equations; then the same for a
derived mechanism of every pattern (a compound idler in every line step and
two input reductions on every motor).  It prints the number of patterns, the
total and the per-pattern time, and the peak Python heap (tracemalloc).
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

from synthesis.construction import add_idler, add_reduction, basic_mechanism
from synthesis.kinematics import structure_matrix
from synthesis.patterns import admissible_patterns


def derived(pattern):
    m = basic_mechanism(pattern)
    for j, (s, e) in enumerate(pattern.columns, start=1):
        for segment in range(s, e):
            m = add_idler(m, j, segment, "compound")
        m = add_reduction(add_reduction(m, j), j)
    return m


def bench(dof: int, build) -> tuple[int, float, float]:
    """Patterns, seconds (untraced), and peak MiB of a second, traced run."""
    start = time.perf_counter()
    count = sum(1 for p in admissible_patterns(dof) if structure_matrix(build(p)) is not None)
    elapsed = time.perf_counter() - start
    tracemalloc.start()
    for p in admissible_patterns(dof):
        structure_matrix(build(p))
    peak = tracemalloc.get_traced_memory()[1] / 2**20
    tracemalloc.stop()
    return count, elapsed, peak


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-dof", type=int, default=4)
    args = parser.parse_args()
    print(f"{'mechanisms':<10} {'n':>2} {'patterns':>9} {'total s':>9} {'ms/pattern':>11} {'peak MiB':>9}")
    for label, build in (("basic", basic_mechanism), ("derived", derived)):
        for dof in range(3, args.max_dof + 1):
            count, elapsed, peak = bench(dof, build)
            print(f"{label:<10} {dof:>2} {count:>9} {elapsed:>9.2f} {1000 * elapsed / count:>11.2f} {peak:>9.1f}")


if __name__ == "__main__":
    main()
