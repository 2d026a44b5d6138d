"""Benchmark: dynamics and end-effector sizing (issues 5 and 14).

Run ``python benchmarks/bench_dynamics.py [--points 40] [--points-3 12] [--runs 3]``.  It prints

1. Lagrange's equations for the 2R, 3R and spatial arms: the closed form of
   :func:`synthesis.dynamics.equations_of_motion` against the baseline of
   issue 14 (the generic energy derivation with ``trigsimp``, kept here),
   as a ratio in the same run, and the time of a cache hit;
2. Eq. 13 and the Eq. 26-44 ratings at an algebraic pose (multiples of pi,
   the exact route) and at a pose in radians on the exact route (forced,
   the issue's baseline) and on the numeric route (the default there);
3. ``synthesis size --spec S --pose '[0.5, 1, 0.25]' --accel 2 --vel 0.5``
   end to end (a fresh process, best of ``--runs``) for the planar 3R and the
   spatial arm over pattern g2se-6, and the example 2R arm, beside the time
   of ``import synthesis.cli.statics`` alone in a fresh process;
4. the numeric workspace sweeps of the example 2R arm (points^2 poses) and
   of the spatial arm (points_3^3 poses).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

import sympy
from sympy import Rational as R

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from bench_enumerate import timed  # noqa: E402
from test_cli_dynamics import three_dof_spec  # noqa: E402
from test_dynamics import ARM_3R  # noqa: E402
from test_dynamics import ARM_SPATIAL as SPATIAL  # noqa: E402

from synthesis.dynamics import arm_from_table, equations_of_motion, numeric_model, terms_at_pose  # noqa: E402
from synthesis.effector import end_effector_ratings  # noqa: E402
from synthesis.workspace import workspace_ratings  # noqa: E402

EQ16 = [[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]
G2SE = [[2, 1, 0, 0], [1, 0, -1, 0], [1, 0, 0, 3]]  # a 3-DOF structure matrix of pattern g2se (columns [1,3], [1,1], [2,2], [3,3])
SIZE = ["--pose", "[0.5, 1, 0.25]", "--accel", "2", "--vel", "0.5"]


def baseline_mass_matrix(arm):
    """Issue 14's baseline: M and V from the generic energy form, simplified by trigsimp (the old derivation)."""
    n = arm.dof
    q = sympy.symbols(f"q1:{n + 1}", real=True)
    bodies = []
    if arm.kind == "planar":
        joint, angle = sympy.zeros(3, 1), 0
        for i, link in enumerate(arm.links):
            angle += q[i]
            along = sympy.Matrix([sympy.cos(angle), sympy.sin(angle), 0])
            omega = sympy.Matrix([[0] * n, [0] * n, [1] * (i + 1) + [0] * (n - i - 1)])
            bodies.append((link.mass, joint + link.com * along, omega, sympy.diag(0, 0, link.inertia[0])))
            joint = joint + link.length * along
    else:
        turret, upper, fore = arm.links
        radial, up = sympy.Matrix([sympy.cos(q[0]), sympy.sin(q[0]), 0]), sympy.Matrix([0, 0, 1])
        bodies.append((turret.mass, turret.com * up, sympy.Matrix([[1, 0, 0], [0, 0, 0], [0, 0, 0]]), sympy.diag(*turret.inertia)))
        joint, angle, rates = turret.length * up, 0, [0, 0, 0]
        for i, link in ((1, upper), (2, fore)):
            angle += q[i]
            rates[i] = 1
            along = sympy.cos(angle) * radial + sympy.sin(angle) * up
            omega = sympy.Matrix([[sympy.sin(angle), 0, 0], [sympy.cos(angle), 0, 0], [0] + rates[1:]])
            bodies.append((link.mass, joint + link.com * along, omega, sympy.diag(*link.inertia)))
            joint = joint + link.length * along
    g = sympy.Matrix(list(arm.gravity) + [0] * (3 - len(arm.gravity)))
    M, V = sympy.zeros(n, n), 0
    for mass, p, omega, inertia in bodies:
        Jc = p.jacobian(q)
        M += mass * Jc.T * Jc + omega.T * inertia * omega
        V -= mass * (g.T * p)[0]
    M = M.applyfunc(lambda e: sympy.trigsimp(sympy.expand(e)))
    return M, [sympy.trigsimp(sympy.expand(V.diff(qi))) for qi in q]


def best_of(runs: int, argv: list[str]) -> tuple[float, float]:
    """The best wall-clock time and the best CPU time (user + system) of a fresh process running argv."""
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        _, seconds = timed(lambda: subprocess.run(argv, check=True, capture_output=True))
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        walls.append(seconds)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return min(walls), min(cpus)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=40, help="grid points per joint for the 2R sweep")
    parser.add_argument("--points-3", type=int, default=12, help="grid points per joint for the spatial sweep")
    parser.add_argument("--runs", type=int, default=3, help="fresh processes per CLI timing (the best is shown)")
    parser.add_argument("--skip-exact-radians", action="store_true",
                        help="leave out the exact route at poses in radians (the issue's baseline, minutes long)")
    args = parser.parse_args()
    example = ROOT / "examples/experimental-arm.toml"
    arm_2r = arm_from_table(tomllib.loads(example.read_text())["arm"], "example")
    arms = (("2R", arm_2r, EQ16, (["pi/3", "3*pi/4"], ["1/2", "6/5"])),
            ("3R", ARM_3R, G2SE, (["pi/6", "pi/3", "pi/4"], ["1/2", "1", "1/4"])),
            ("spatial", SPATIAL, G2SE, (["pi/4", "pi/6", "pi/3"], ["1/4", "1/6", "1/3"])))

    print("1. Lagrange's equations (s)")
    print("arm       baseline   closed form   ratio   cache hit   compile (numeric_model)")
    for name, arm, _, _ in arms:
        _, t_base = timed(lambda: baseline_mass_matrix(arm))
        _, t_new = timed(lambda: equations_of_motion.__wrapped__(arm))
        equations_of_motion(arm)
        _, t_hit = timed(lambda: equations_of_motion(arm))
        _, t_compile = timed(lambda: numeric_model(arm))
        print(f"{name:<9} {t_base:<10.3f} {t_new:<13.3f} {t_base / t_new:<7.0f} {t_hit * 1e6:<6.1f} us   {t_compile:.3f}")

    print("\n2. Eq. 13 + Eq. 26-44 at one pose (s)")
    print("arm       pose                    route     Eq. 13    ratings   total    ratio to exact")
    for name, arm, A, (algebraic, radians) in arms:
        rows = [(algebraic, True)] + ([] if args.skip_exact_radians else [(radians, True)]) + [(radians, False)]
        exact_total = None
        for pose, exact in rows:
            terms, t_terms = timed(lambda: terms_at_pose(arm, pose, exact=exact))
            _, t_rate = timed(lambda: end_effector_ratings(A, terms, 2, 1))
            total = t_terms + t_rate
            if exact and pose is radians:
                exact_total = total
            ratio = f"{exact_total / total:.0f}x faster" if not exact and exact_total else ""
            print(f"{name:<9} {str(pose):<23} {'exact' if exact else 'numeric':<9} {t_terms:<9.3f} {t_rate:<9.3f} "
                  f"{total:<8.3f} {ratio}")

    print(f"\n3. synthesis size --spec S {' '.join(SIZE)} (a fresh process, best of {args.runs}; wall and CPU)")
    cli = [str(Path(sys.executable).parent / "synthesis"), "size"]
    t_import = best_of(args.runs, [sys.executable, "-c", "import synthesis.cli.statics"])
    with tempfile.TemporaryDirectory() as tmp:
        for label, spec, pose in (("planar 3R, g2se-6", three_dof_spec(Path(tmp), "planar"), SIZE),
                                  ("spatial, g2se-6", three_dof_spec(Path(tmp), "spatial"), SIZE),
                                  ("example 2R", str(example), ["--pose", "[0.5, 1]"] + SIZE[2:])):
            wall, cpu = best_of(args.runs, cli + ["--spec", spec] + pose)
            print(f"{label:<20} {wall:.2f} s wall, {cpu:.2f} s CPU end to end")
    print(f"{'(import alone)':<20} {t_import[0]:.2f} s wall, {t_import[1]:.2f} s CPU: python -c 'import synthesis.cli.statics'")

    print("\n4. Workspace sweeps (floats)")
    ws, seconds = timed(lambda: workspace_ratings(EQ16, arm_2r, accel=2, vel=1, points=args.points))
    print(f"2R sweep: {args.points}^2 = {args.points ** 2} poses in {seconds:.2f} s "
          f"({1e3 * seconds / args.points ** 2:.2f} ms a pose), {ws.skipped} skipped")
    ws, seconds = timed(lambda: workspace_ratings(G2SE, SPATIAL, accel=2, vel=1, points=args.points_3))
    print(f"spatial sweep: {args.points_3}^3 = {args.points_3 ** 3} poses in {seconds:.2f} s "
          f"({1e3 * seconds / args.points_3 ** 3:.2f} ms a pose), {ws.skipped} skipped")


if __name__ == "__main__":
    main()
