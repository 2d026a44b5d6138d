"""Benchmark: dynamics and end-effector sizing (issue 5).

Run ``python benchmarks/bench_dynamics.py [--points 40]``.  It prints the
time to derive Lagrange's equations for the 2R, 3R and spatial arms, the exact
Eq. 13 terms and the Eq. 26-44 ratings at an algebraic pose (multiples of pi)
and at a transcendental one (radians such as 0.5), and the numeric workspace
sweep of the example 2R arm (points^2 poses) and of the spatial arm
(points_3^3 poses).
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path

from sympy import Rational as R

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from bench_enumerate import timed  # noqa: E402
from test_dynamics import ARM_3R  # noqa: E402
from test_dynamics import ARM_SPATIAL as SPATIAL  # noqa: E402

from synthesis.dynamics import arm_from_table, effector_terms, equations_of_motion  # noqa: E402
from synthesis.effector import end_effector_ratings, workspace_ratings  # noqa: E402

EQ16 = [[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]
G2SE = [[2, 1, 0, 0], [1, 0, -1, 0], [1, 0, 0, 3]]  # a 3-DOF structure matrix of pattern g2se (columns [1,3], [1,1], [2,2], [3,3])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=40, help="grid points per joint for the 2R sweep")
    parser.add_argument("--points-3", type=int, default=12, help="grid points per joint for the spatial sweep")
    args = parser.parse_args()
    arm_2r = arm_from_table(tomllib.loads((ROOT / "examples/experimental-arm.toml").read_text())["arm"], "example")

    print("arm       Lagrange (s)  pose                    Eq. 13 (s)  ratings (s)")
    for name, arm, A, poses in (
        ("2R", arm_2r, EQ16, (["pi/3", "3*pi/4"], ["1/2", "6/5"])),
        ("3R", ARM_3R, G2SE, (["pi/6", "pi/3", "pi/4"], ["1/2", "1", "1/4"])),
        ("spatial", SPATIAL, G2SE, (["pi/4", "pi/6", "pi/3"], ["1/4", "1/6", "1/3"])),
    ):
        eom, t_eom = timed(lambda: equations_of_motion(arm))
        for pose in poses:
            terms, t_terms = timed(lambda: effector_terms(eom, pose))
            _, t_rate = timed(lambda: end_effector_ratings(A, terms, 2, 1))
            print(f"{name:<9} {t_eom:<13.2f} {str(pose):<23} {t_terms:<11.2f} {t_rate:.2f}")

    ws, seconds = timed(lambda: workspace_ratings(EQ16, arm_2r, 2, 1, args.points))
    print(f"2R sweep: {args.points}^2 = {args.points ** 2} poses in {seconds:.2f} s "
          f"({1e3 * seconds / args.points ** 2:.2f} ms a pose), {ws.skipped} skipped")
    ws, seconds = timed(lambda: workspace_ratings(G2SE, SPATIAL, 2, 1, args.points_3))
    print(f"spatial sweep: {args.points_3}^3 = {args.points_3 ** 3} poses in {seconds:.2f} s "
          f"({1e3 * seconds / args.points_3 ** 3:.2f} ms a pose), {ws.skipped} skipped")


if __name__ == "__main__":
    main()
