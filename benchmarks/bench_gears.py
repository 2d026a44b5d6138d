"""Benchmark: the gear-count explorer (issue 7).

Run ``python benchmarks/bench_gears.py``.  For each case it prints the
solutions found (or the reason), the best train's gears and largest tooth,
the wall time and the peak Python heap (tracemalloc, a second run).
Targets: every case under 5 s and 200 MiB on the 2-core reference machine;
a target that cannot be realised answers at once (under 2 s) when a prime or
the stage range rules it out, and within the budget otherwise (budget 2000:
under 2 s; these two limits were wall-clock asserts in tests/test_gears.py).
"""

from __future__ import annotations

import time
import tracemalloc

import sympy

from synthesis.gears import realise
from synthesis.patterns import pattern_from_name

EQ16 = [[40.96, 40.96, 0], [5.12, 0, -24]]
CASES = [
    ("Eq. 16, teeth 10..120", "g2s-2", EQ16, {}),
    ("Eq. 16, module 1, offset 50, external only", "g2s-2", EQ16, {"module": 1, "offsets": [50], "internal": False}),
    ("Eq. 16, 4 stages allowed", "g2s-2", EQ16, {"max_stages": 4}),
    ("3 stages, largest tooth 113 (-25538/1001)", "g2s-2", [[1, 1, 0], [1, 0, "-25538/1001"]], {}),
    ("impossible: prime 127", "g2s-2", [[1, 1, 0], ["127/64", 0, 1]], {}),
    ("impossible: -5000 beyond 12^3", "g2s-2", [[1, 1, 0], [1, 0, -5000]], {}),
    ("budget 2000 runs out (-25538/1001)", "g2s-2", [[1, 1, 0], [1, 0, "-25538/1001"]], {"budget": 2000}),
    ("tolerance 1e-4, sqrt(2) and sqrt(3)", "g2s-2", [[1, 1, 0], ["sqrt(2)", 0, "sqrt(3)"]], {"tolerance": "0.0001"}),
    ("3-DOF g2se-6, Eq. 16-like reductions", "g2se-6", None, {}),
    ("g3-2, two lines ending on link 2", "g3-2", [[2, 3, 5], ["3/2", "7/3", 0]], {}),
    ("3-DOF g2se-1, three lines ending on link 3", "g2se-1",
     [["1024/25", 6, 0, 0], ["128/25", "9/2", 3, 0], [8, "27/8", "7/2", -24]], {}),
]


def main() -> None:
    print(f"{'case':<46} {'found':>5} {'gears':>5} {'largest':>7} {'seconds':>8} {'MiB':>6}")
    for label, name, target, options in CASES:
        pattern = pattern_from_name(name)
        if target is None:
            target = [[sympy.Rational(1024, 25) if s <= i <= e else 0 for s, e in pattern.columns] for i in range(1, pattern.dof + 1)]
            target[-1][-1] = -24
        start = time.perf_counter()
        result = realise(pattern, target, range(10, 121), limit=10, **options)
        seconds = time.perf_counter() - start
        tracemalloc.start()  # a second run for the memory: tracemalloc slows the first
        realise(pattern, target, range(10, 121), limit=10, **options)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        best = result.solutions[0] if result.solutions else None
        print(f"{label:<46} {len(result.solutions):>5} {best.gears if best else '-':>5} {best.largest if best else '-':>7} "
              f"{seconds:>8.2f} {peak / 2**20:>6.1f}")
        if not best:
            print(f"    reason: {result.reason}")


if __name__ == "__main__":
    main()
