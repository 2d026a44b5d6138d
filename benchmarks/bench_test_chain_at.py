"""tests/test_chain.py's numeric check of two symbolic derivations: subs(...).evalf(30) against evalf(30, subs=...).

Both evaluate every matrix the test compares (M, the velocity terms, gravity, J, J', the Hessians, the
Christoffel symbols, the tip) of the closed form and of the chain at the test's first rational point, to 30
digits.  Prints each route's CPU seconds, their ratio, and the largest difference of the float values (0.0:
the assertions see the same numbers).

    .venv/bin/python benchmarks/bench_test_chain_at.py
"""

import random
import sys
import time
from pathlib import Path

import numpy as np
import sympy

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from test_chain import KINDS  # noqa: E402

from synthesis.dynamics import equations_of_motion  # noqa: E402


def substituted(expr, subs):
    return np.array(sympy.Matrix(expr).subs(subs).evalf(30).tolist(), dtype=float)


def evaluated(expr, subs):
    return np.array(sympy.Matrix(expr).evalf(30, subs=subs).tolist(), dtype=float)


def main():
    old = new = worst = 0.0
    for arm in KINDS:
        for eom in (equations_of_motion(arm), equations_of_motion(arm.chain())):
            rng = random.Random(3)
            subs = {x: sympy.Rational(rng.randint(-300, 300), 100) for x in eom.q + eom.qd}
            items = [getattr(eom, name) for name in ("mass_matrix", "velocity_terms", "gravity", "jacobian",
                                                      "jacobian_rate")]
            items += list(eom.hessians) + list(eom.christoffel) + [eom.position[:2, :]]
            t0 = time.process_time()
            a = [substituted(x, subs) for x in items]
            t1 = time.process_time()
            b = [evaluated(x, subs) for x in items]
            t2 = time.process_time()
            old, new = old + t1 - t0, new + t2 - t1
            worst = max(worst, max(float(np.abs(x - y).max()) for x, y in zip(a, b)))
    print(f"subs().evalf(30) {old:.3f} s, evalf(30, subs=) {new:.3f} s: ratio {new / old:.2f}; "
          f"largest difference {worst}")


if __name__ == "__main__":
    main()
