"""tests/test_design.py's brute-force grid for the g2s-2 optimum: column 1's four sign pairs against two.

(g1, g2) and (−g1, −g2) differ by column 1's sense, so their sign-normalised matrices are A and −A, whose
box-corner programmes have the same optimum (the test's docstring).  Prints the CPU time of the grid over
all four pairs and over g1 = 1, their ratio, the two minima, and the largest relative difference between
the pairs' optima over the grid (0: HiGHS returns the same numbers).

    .venv/bin/python benchmarks/bench_test_design_grid.py
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from test_design import lp_ratings  # noqa: E402

BOX, W, V = np.array([100.0, 50.0]), [2.0, 1.0], 60.0
P = np.linspace(0.005, 0.995, 199)


def rating(p, g1, g2):
    return lp_ratings(np.array([[g1 * V * p / W[0], V / W[0], 0], [g2 * V * (1 - p) / W[1], 0, V / W[1]]]), BOX)


def main():
    t0 = time.process_time()
    four = {(p, g1, g2): rating(p, g1, g2) for p in P for g1 in (-1, 1) for g2 in (-1, 1)}
    t1 = time.process_time()
    two = min(rating(p, 1, g2) for p in P for g2 in (-1, 1))
    t2 = time.process_time()
    worst = max(abs(four[p, 1, g2] - four[p, -1, -g2]) / four[p, 1, g2] for p in P for g2 in (-1, 1)
                if np.isfinite(four[p, 1, g2]))
    print(f"four sign pairs {t1 - t0:.2f} s, two {t2 - t1:.2f} s: ratio {(t2 - t1) / (t1 - t0):.2f}; "
          f"minima {min(four.values())!r} and {two!r}; largest relative difference of paired optima {worst}")


if __name__ == "__main__":
    main()
