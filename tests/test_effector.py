"""End-effector sizing, Eq. 26–44 (synthesis.effector)."""

import numpy as np
import pytest
import scipy.optimize
import sympy
from sympy import Rational as R

from synthesis import InputError
from synthesis.dynamics import Arm, Link, effector_terms, equations_of_motion
from synthesis.effector import (
    acceleration_term,
    end_effector_ratings,
    plot_workspace,
    velocity_term,
    weight_matrix,
    workspace_ratings,
)

EQ16 = [[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]
EQ17 = sympy.Matrix([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]])
ARM_2R = Arm(
    "planar",
    (Link("3/10", 2, "3/20", ("3/200",), (-1, 2)), Link("1/4", 1, "1/8", ("1/200",), ("1/4", "5/2"))),
    (0, "-981/100"),
)


@pytest.fixture(scope="module")
def eom():
    return equations_of_motion(ARM_2R)


def _ellipsoid(rng, count, n, radius, W):
    """Random points on xᵀWx = radius², uniform directions through W's Cholesky factor."""
    u = rng.normal(size=(count, n))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    L = np.linalg.cholesky(np.asarray(W, dtype=float))
    return radius * np.linalg.solve(L.T, u.T).T


def _drive_torques(A, tau):
    """ξ = A⁺τ + λμ with the least λ that keeps every drive ≥ 0 (Eq. 11, DESIGN.md §4), by numpy alone."""
    A = np.asarray(A, dtype=float)
    mu = np.linalg.svd(A)[2][-1]
    mu = mu if mu[0] > 0 else -mu
    particular = tau @ np.linalg.pinv(A).T
    lam = np.max(-particular / mu, axis=1, keepdims=True)
    return particular + lam * mu


@pytest.mark.parametrize(
    "pose, W_a, W_v",
    [(["pi/6", "pi/3"], None, None), (["-1/2", "6/5"], [[2, "1/2"], ["1/2", 1]], [3, "1/2"])],
)
def test_ratings_bound_sampled_motions_and_are_tight(eom, pose, W_a, W_v):
    a_s, v_s = 4, "3/2"
    out = end_effector_ratings(EQ16, effector_terms(eom, pose), a_s, v_s, W_a, W_v)
    terms = out.terms
    G = np.array([list(g) for g in terms.G], dtype=float)
    P = np.array([p.tolist() for p in terms.P], dtype=float)
    f = np.array(terms.f, dtype=float).reshape(-1)
    rng = np.random.default_rng(7)
    alpha = _ellipsoid(rng, 1500, 2, 4.0, out.accel_weights)
    v = _ellipsoid(rng, 1500, 2, 1.5, out.vel_weights)
    np.testing.assert_allclose(np.einsum("ka,ab,kb->k", alpha, np.array(out.accel_weights, dtype=float), alpha), 16)
    # every pair (α_k, v_l): 2.25 million joint torques, Eq. 13
    acc_part, vel_part = alpha @ G.T, np.einsum("ka,iab,kb->ki", v, P, v)
    tau = (acc_part[:, None, :] + vel_part[None, :, :] + f).reshape(-1, 2)
    xi = _drive_torques(out.structure_matrix, tau)
    for drive in out.drives:
        needed = xi[:, drive.drive - 1].max()
        # a negative Eq. 27 sum means the drive is never loaded at the least bias
        rating = max(drive.rating.value, 0.0)
        assert needed <= rating * (1 + 1e-9) + 1e-12
        assert needed >= 0.99 * rating


@pytest.mark.parametrize("seed", range(4))
def test_eq_38_and_eq_44_against_direct_maximisation(seed):
    rng = np.random.default_rng(seed)
    n = 2 + seed % 2
    F = sympy.Matrix(rng.integers(-9, 10, n)) / 7
    H = sympy.Matrix(rng.integers(-9, 10, (n, n))) / 5
    B = sympy.Matrix(rng.integers(-3, 4, (n, n)))
    W = B * B.T + sympy.eye(n)
    a_s, v_s = R(3, 2), R(5, 4)
    L = np.linalg.cholesky(np.array(W, dtype=float))
    Fn, Hn = np.array(F, dtype=float).reshape(-1), np.array(H, dtype=float)

    def on_ellipsoid(angles, radius):
        u = np.array([np.cos(angles[0]), np.sin(angles[0])]) if n == 2 else np.array(
            [np.cos(angles[0]) * np.cos(angles[1]), np.sin(angles[0]) * np.cos(angles[1]), np.sin(angles[1])]
        )
        return radius * np.linalg.solve(L.T, u)

    def best(objective):
        starts = rng.uniform(-np.pi, np.pi, (20, n - 1))
        return max(-scipy.optimize.minimize(lambda t: -objective(t), s, method="Nelder-Mead",
                                            options={"xatol": 1e-10, "fatol": 1e-12}).fun for s in starts)

    acc = acceleration_term(F, a_s, W)
    vel = velocity_term(H, v_s, W)
    assert best(lambda t: Fn @ on_ellipsoid(t, 1.5)) == pytest.approx(acc.value, rel=1e-7)
    assert best(lambda t: on_ellipsoid(t, 1.25) @ Hn @ on_ellipsoid(t, 1.25)) == pytest.approx(vel.value, rel=1e-7)
    assert float(acc.exact) == pytest.approx(acc.value, rel=1e-14)
    assert float(sympy.re(sympy.N(vel.exact))) == pytest.approx(vel.value, rel=1e-12)


def test_exact_terms_are_rational_at_a_rational_pose(eom):
    # At q = (0, π/2) the 2R arm's G, P and f are rational, so g and F are too;
    # the sums and roots stay exact sympy numbers.
    out = end_effector_ratings(EQ16, effector_terms(eom, [0, "pi/2"]), 2, 1)
    assert out.structure_matrix == EQ17 and out.flipped_drives == (2,)
    drive1 = out.drives[0]
    assert [f.other for f in drive1.facets] == [2, 3]
    for facet in drive1.facets:
        assert facet.g.is_rational and all(x.is_rational for x in facet.F)
        assert facet.total.exact == sympy.radsimp(facet.acceleration.exact + facet.velocity.exact + facet.gravity.exact)
        assert float(facet.total.exact) == pytest.approx(facet.total.value, rel=1e-14)
    # facet (2, 1) of Eq. 19: ξ̂₁ ≥ τ₁/40.96, so g = f₁·25/1024 with f₁ = (m1 c1 + m2 l1) g = 0.6·9.81
    assert drive1.facets[0].g == R(25, 1024) * R(3, 5) * R(981, 100)
    assert drive1.rating == max((f.total for f in drive1.facets), key=lambda t: t.value)


def test_weights_and_magnitudes_are_checked(eom):
    terms = effector_terms(eom, [0, "pi/2"])
    with pytest.raises(InputError, match="W_a must be symmetric"):
        end_effector_ratings(EQ16, terms, 1, 1, [[1, 2], [0, 1]])
    with pytest.raises(InputError, match="W_v must be 2 × 2"):
        end_effector_ratings(EQ16, terms, 1, 1, None, [1, 2, 3])
    with pytest.raises(InputError, match="a_s must be a number >= 0"):
        end_effector_ratings(EQ16, terms, -1, 1)
    with pytest.raises(InputError, match="3 joints but the arm has 2"):
        end_effector_ratings([[1, 1, 0, 0], [1, 0, 1, 0], [0, 0, 1, 1]], terms, 1, 1)
    assert weight_matrix(None, 2) == sympy.eye(2)


def test_workspace_matches_the_exact_ratings_and_plots(eom, tmp_path):
    ws = workspace_ratings(EQ16, ARM_2R, 2, 1, 5)
    assert ws.ratings.shape == (3, 5, 5) and ws.skipped == 0
    np.testing.assert_allclose(ws.axes[0], [-0.7, -0.1, 0.5, 1.1, 1.7])
    i, j = 1, 2
    pose = [ws.axes[0][i], ws.axes[1][j]]
    exact = end_effector_ratings(EQ16, effector_terms(eom, [sympy.nsimplify(x) for x in pose]), 2, 1)
    np.testing.assert_allclose(ws.ratings[:, i, j], [d.rating.value for d in exact.drives], rtol=1e-9)
    largest = ws.largest()
    assert [d for d, _, _ in largest] == [1, 2, 3]
    for d, value, _ in largest:
        assert value == np.nanmax(ws.ratings[d - 1]) and value >= ws.ratings[d - 1, i, j]
    for suffix in ("png", "svg"):
        path = tmp_path / f"ratings.{suffix}"
        plot_workspace(ws, path)
        first = path.read_bytes()
        plot_workspace(ws, path)
        assert path.read_bytes() == first and len(first) > 1000


def test_workspace_skips_singular_poses():
    link = Link(1, 1, "1/2", ("1/12",), (-1, 1))
    arm = Arm("planar", (link, link), (0, -10))
    ws = workspace_ratings(EQ16, arm, 1, 1, 3)  # the middle value of joint 2 is 0: stretched out
    assert ws.skipped == 3
    assert np.isnan(ws.ratings[:, :, 1]).all() and np.isfinite(ws.ratings[:, :, [0, 2]]).all()
