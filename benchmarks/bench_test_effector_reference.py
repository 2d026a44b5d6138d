"""tests/test_effector.py's reference drive torques (Eq. 11 with the least λ, numpy alone): N × k rows against k × N.

On the 2.25 million joint torques of test_ratings_bound_sampled_motions_and_are_tight (1500 accelerations ×
1500 velocities on the test's ellipsoids at its first pose), the former form (``tau @ pinv(A).T``, λ the
largest along each short row) and the test's (``pinv(A) @ tau.T``, λ the largest across three long rows).
Prints both CPU times, their ratio and the largest difference of the torques and of each drive's largest
torque (what the test asserts on).

    .venv/bin/python benchmarks/bench_test_effector_reference.py
"""

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parents[1] / "tests"))
from test_effector import ARM_2R, EQ16, _drive_torques, _ellipsoid  # noqa: E402

from synthesis.dynamics import terms_at_pose  # noqa: E402


def rows(A, tau):
    """The former form: N × k, λ along each row."""
    A = np.asarray(A, dtype=float)
    mu = np.linalg.svd(A)[2][-1]
    mu = mu if mu[0] > 0 else -mu
    particular = tau @ np.linalg.pinv(A).T
    lam = np.max(-particular / mu, axis=1, keepdims=True)
    return particular + lam * mu


def main():
    terms = terms_at_pose(ARM_2R, ["pi/6", "pi/3"], exact=False)
    G, P, f = np.array(terms.G), np.array(terms.P), np.array(terms.f, dtype=float).reshape(-1)
    rng = np.random.default_rng(7)
    alpha, v = _ellipsoid(rng, 1500, 2, 4.0, np.eye(2)), _ellipsoid(rng, 1500, 2, 1.5, np.eye(2))
    tau = ((alpha @ G.T)[:, None, :] + np.einsum("ka,iab,kb->ki", v, P, v)[None, :, :] + f).reshape(-1, 2)
    A = np.array(EQ16, dtype=float)
    t0 = time.process_time()
    old = rows(A, tau)
    t1 = time.process_time()
    new = _drive_torques(A, tau)
    t2 = time.process_time()
    largest = max(abs(old[:, j].max() - new[:, j].max()) for j in range(3))
    print(f"N x k rows {t1 - t0:.3f} s, k x N rows {t2 - t1:.3f} s: ratio {(t2 - t1) / (t1 - t0):.2f}; "
          f"largest difference {np.abs(old - new).max()} (torques), {largest} (each drive's largest)")


if __name__ == "__main__":
    main()
