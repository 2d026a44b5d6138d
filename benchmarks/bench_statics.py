"""Benchmark: statics, torque domains and sizing (issue 4).

Run ``python benchmarks/bench_statics.py [--repeat 3]``.  It times

* the symbolic closed form of Eq. 22-24 for a generic 5 x 6 matrix (entries
  a11 .. a56), and the symbolic-limit domain of a rational 5 x 6 matrix;
* the numeric domain (facets and vertices) and the sizing (the exact linear
  programme) for a random rational 6 x 9 matrix with a positive null vector,
  required torques the 64 corners of a box;
* the decoupled sizing (Eq. 25) for a random 6 x 7 matrix and the same box,

and prints the best time of each.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

import sympy

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from random_matrices import biased_matrix  # noqa: E402
from synthesis.domain import closed_form, torque_domain  # noqa: E402
from synthesis.sizing import box_vertices, size_actuators  # noqa: E402


def measure(label, fn, repeat):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - start)
    print(f"{label:<58} {best:8.3f} s")
    return value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rng = random.Random(2026)

    a = sympy.Matrix(5, 6, lambda i, j: sympy.Symbol(f"a{i + 1}{j + 1}"))
    planes = measure("closed form, generic symbolic 5 x 6 (15 hyperplanes)", lambda: closed_form(a), args.repeat)
    assert len(planes) == 15
    A5 = biased_matrix(rng, 5, 6)
    measure("domain, rational 5 x 6, symbolic limits", lambda: torque_domain(A5), args.repeat)

    A = biased_matrix(rng, 6, 9)
    limits = [sympy.Integer(10)] * 9
    D = measure("domain, rational 6 x 9, numeric limits", lambda: torque_domain(A, limits), args.repeat)
    print(f"  {len(D.inequalities)} hyperplanes, {len(D.vertices)} vertices")
    box = box_vertices([10, 20, 30, 40, 50, 60])
    for objective in ("total", "max"):
        s = measure(f"size, 6 x 9, 64 box corners, objective {objective}", lambda: size_actuators(A, box, objective), args.repeat)
        print("  limits " + ", ".join(f"{float(x):.4g}" for x in s.actuator_limits))
    A7 = biased_matrix(rng, 6, 7)
    measure("size, 6 x 7 (decoupled, Eq. 25), 64 box corners", lambda: size_actuators(A7, box), args.repeat)


if __name__ == "__main__":
    main()
