"""Benchmark: the backlash simulation (issue 8), with the figures it reports.

Run ``python benchmarks/bench_simulate.py``.  For the arm of Eq. 16 (and the
train of Fig. 1, A = [-2, -3]) with the documented default parameters and the
default bidirectional moves (2 cycles, 8 moves of 0.4 s with 0.3 s dwells,
5.6 s simulated), it prints per controller the wall time, the right-hand-side
evaluations, the contact losses per line, the largest impact velocity, the
largest tracking error and the repeatability (spread of the end positions),
and the conventional/redundant repeatability ratio.
"""

from __future__ import annotations

import time

import numpy as np
from sympy import Rational as R

from synthesis.simulate import bidirectional_moves, simulate

CASES = {
    "Eq. 16 arm": ([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]], [0.0, 0.0], [0.5, -0.5]),
    "Fig. 1 train": ([[-2, -3]], [0.0], [0.5]),
}


def main() -> None:
    for name, (A, start, goal) in CASES.items():
        moves = bidirectional_moves(start, goal)
        runs = {}
        for controller in ("conventional", "redundant"):
            begin, begin_cpu = time.perf_counter(), time.process_time()
            s = simulate(A, controller, moves)
            seconds, cpu = time.perf_counter() - begin, time.process_time() - begin_cpu
            runs[controller] = s
            impacts = max((max(v, default=0.0) for v in s.response.impact_velocities), default=0.0)
            print(f"{name}, {controller}: {seconds:.1f} s wall for {moves.duration:g} s simulated; "
                  f"contact losses {s.contact_losses}; max impact {impacts:.3g} rad/s; "
                  f"max tracking error {np.abs(s.tracking_error).max():.3g} rad; "
                  f"repeatability {' '.join(f'{x:.3g}' for x in s.repeatability)} rad; "
                  f"{cpu:.1f} s CPU")
        ratio = runs["conventional"].repeatability / runs["redundant"].repeatability
        print(f"{name}: repeatability conventional / redundant = {' '.join(f'{x:.3g}' for x in ratio)}")


if __name__ == "__main__":
    main()
