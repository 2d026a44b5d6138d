"""End-effector sizing, Eq. 26–44 (synthesis.effector)."""

import functools
import struct
from xml.etree import ElementTree

import numpy as np
import pytest
import scipy.optimize
import sympy
from sympy import Rational as R

from synthesis import InputError
from synthesis.dynamics import Arm, Link, effector_terms, equations_of_motion, terms_at_pose
from synthesis.effector import acceleration_term, end_effector_ratings, rate_drives, velocity_term, weight_matrix
from synthesis.workspace import plot_workspace, workspace_ratings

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


@functools.cache
def _exact_terms(arm, pose):
    """``terms_at_pose(arm, pose, exact=True)``, once per process for each (arm, pose).

    Three tests rate ARM_2R at the same exact poses (the sampled bound, the two routes, Eq. 44 by hand); the
    terms are frozen values (sympy ImmutableMatrix), so each test still makes its own checks on its own ratings.
    Only slow tests use it: the mutation harness runs the others, and it empties the package's caches
    between a mutant's tests but not the tests' own.
    """
    return terms_at_pose(arm, list(pose), exact=True)


def _terms(arm, pose, exact):
    return _exact_terms(arm, tuple(pose)) if exact else terms_at_pose(arm, pose, exact=False)


def _ellipsoid(rng, count, n, radius, W):
    """Random points on xᵀWx = radius², uniform directions through W's Cholesky factor."""
    u = rng.normal(size=(count, n))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    L = np.linalg.cholesky(np.asarray(W, dtype=float))
    return radius * np.linalg.solve(L.T, u.T).T


def _drive_torques(A, tau):
    """ξ = A⁺τ + λμ with the least λ that keeps every drive ≥ 0 (Eq. 11, DESIGN.md §4), by numpy alone.

    τ is N × n; the N × k result is the transpose of a k × N array, one contiguous row per drive, so that the
    largest λ and each drive's largest torque are reductions along rows (3x faster on 2.25 million torques than
    N × k rows, the same numbers: benchmarks/bench_test_effector_reference.py).
    """
    A = np.asarray(A, dtype=float)
    mu = np.linalg.svd(A)[2][-1]
    mu = mu if mu[0] > 0 else -mu
    particular = np.linalg.pinv(A) @ np.asarray(tau).T
    lam = np.max(-particular / mu[:, None], axis=0)
    return (particular + lam * mu[:, None]).T


@pytest.mark.parametrize("exact", [True, False])
@pytest.mark.parametrize(
    "pose, W_a, W_v",
    [(["pi/6", "pi/3"], None, None), (["-1/2", "6/5"], [[2, "1/2"], ["1/2", 1]], [3, "1/2"])],
)
@pytest.mark.slow
def test_ratings_bound_sampled_motions_and_are_tight(pose, W_a, W_v, exact):
    a_s, v_s = 4, "3/2"
    out = end_effector_ratings(EQ16, _terms(ARM_2R, pose, exact), a_s, v_s, W_a=W_a, W_v=W_v)
    assert out.exact == exact
    terms = out.terms
    G = np.array([np.array(g, dtype=float).reshape(-1) for g in terms.G])
    P = np.array([np.array(p, dtype=float) for p in terms.P])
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
        # a negative Eq. 27 sum means the drive is never loaded at the least bias: its limit is 0
        assert drive.limit.value == max(drive.rating.value, 0.0) and drive.loads == (drive.rating.value > 0)
        assert needed <= drive.limit.value * (1 + 1e-9) + 1e-12
        assert needed >= 0.99 * drive.limit.value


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
    # the exact forms against the direct maximisation, not against their own floats
    assert best(lambda t: Fn @ on_ellipsoid(t, 1.5)) == pytest.approx(float(acc.exact), rel=1e-7)
    vel_exact = complex(sympy.N(vel.exact, 30))
    assert vel_exact.imag == 0
    assert best(lambda t: on_ellipsoid(t, 1.25) @ Hn @ on_ellipsoid(t, 1.25)) == pytest.approx(vel_exact.real, rel=1e-7)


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
    # By hand at q = (0, π/2): J = [[-l2, -l2], [l1, 0]], M11 = 273/1600, M12 = m2 c2² + I2 = 33/1600, so
    # G_1 = row 1 of M J⁻¹ = (-33/400, 1/2).  Facet (2, 1) of Eq. 19 has w = (25/1024, 0): F = w1 G_1 and
    # Eq. 38 gives a_s |F| = 2 · 25/1024 · √41089/400; g = f₁·25/1024 with f₁ = (m1 c1 + m2 l1) g = 0.6·9.81.
    assert drive1.facets[0].acceleration.exact == sympy.sqrt(41089) / 8192
    assert drive1.facets[0].g == R(25, 1024) * R(3, 5) * R(981, 100)


def test_a_drive_that_never_loads_is_rated_0():
    # The unit 2R arm of docs/guides/effector.md at q = (0, π/2): drive 2's largest Eq. 27 sum is negative.
    arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    out = end_effector_ratings(EQ16, effector_terms(equations_of_motion(arm), [0, "pi/2"]), 1, 1)
    drive2 = out.drives[1]
    assert drive2.rating.exact == -R(125, 256) + 25 * sympy.sqrt(53) / 1024 and drive2.rating.value < 0
    assert not drive2.loads and drive2.limit.exact == 0 and drive2.limit.value == 0.0
    # independent evidence: at the least bias, drive 2's torque stays <= 0 over the sampled motions
    t = out.terms
    G = np.array([np.array(g, dtype=float).reshape(-1) for g in t.G])
    P = np.array([np.array(p, dtype=float) for p in t.P])
    rng = np.random.default_rng(1)
    alpha, v = _ellipsoid(rng, 400, 2, 1.0, np.eye(2)), _ellipsoid(rng, 400, 2, 1.0, np.eye(2))
    tau = (alpha @ G.T)[:, None, :] + np.einsum("ka,iab,kb->ki", v, P, v)[None, :, :] + np.array(t.f, dtype=float).reshape(-1)
    assert _drive_torques(out.structure_matrix, tau.reshape(-1, 2))[:, 1].max() <= 1e-12
    data = out.to_dict()["drives"][1]
    assert data["limit"] == {"exact": "0", "float": 0.0} and data["loads"] is False
    assert data["total"]["float"] == pytest.approx(-125 / 256 + 25 * 53**0.5 / 1024, rel=1e-12)
    assert "xi_hat_2 = 0: the drive never loads" in out.to_text()


ARM_3R = Arm(
    "planar",
    (Link("3/10", 2, "3/20", ("3/200",)), Link("1/4", 1, "1/8", ("1/200",)), Link("1/10", "1/2", "1/20", ("1/1000",))),
    (0, "-981/100"),
)
ARM_SPATIAL = Arm(
    "spatial",
    (
        Link("1/2", 3, "1/4", ("1/50", "1/50", "1/50")),
        Link("3/10", 2, "3/20", ("1/1000", "3/200", "3/200")),
        Link("1/4", 1, "1/8", ("1/2000", "1/200", "1/200")),
    ),
    (0, 0, "-981/100"),
)
G2SE = [[2, 1, 0, 0], [1, 0, -1, 0], [1, 0, 0, 3]]


def _assert_routes_agree(exact, numeric):
    assert exact.exact and not numeric.exact
    for de, dn in zip(exact.drives, numeric.drives):
        for fe, fn in zip(de.facets, dn.facets):
            for name in ("acceleration", "velocity", "gravity", "total"):
                te, tn = getattr(fe, name), getattr(fn, name)
                assert tn.exact is None
                scale = max(abs(fe.total.value), abs(fe.acceleration.value), 1e-300)
                assert abs(te.value - tn.value) <= 1e-12 * scale, (de.drive, fe.other, name)
                if te.exact is not None:
                    # the exact value is real and equals the float route
                    value = complex(sympy.N(te.exact, 30))
                    assert abs(value.imag) <= 1e-25 and abs(value.real - tn.value) <= 1e-12 * scale


@pytest.mark.parametrize(
    "arm, A, pose",
    [
        (ARM_2R, EQ16, ["pi/6", "pi/3"]),
        # transcendental angles, exact on request: Eq. 38 and Eq. 44 (2 × 2, the quadratic formula) stay exact
        (ARM_2R, EQ16, ["1/2", "6/5"]),
        (ARM_2R, EQ16, ["-1/2", "1/2"]),
        (ARM_3R, G2SE, ["pi/6", "pi/3", "pi/4"]),
        (ARM_SPATIAL, G2SE, ["pi/4", "pi/6", "pi/3"]),
    ],
)
@pytest.mark.slow
def test_exact_and_float_routes_agree_on_eq_38_and_eq_44(arm, A, pose):
    W_v = list(range(1, arm.dof + 1))
    exact = end_effector_ratings(A, _terms(arm, pose, True), 2, "1/2", W_v=W_v)
    numeric = end_effector_ratings(A, terms_at_pose(arm, pose, exact=False), 2, "1/2", W_v=W_v)
    _assert_routes_agree(exact, numeric)


@pytest.mark.slow
def test_eq_44_exact_at_half_a_radian_by_hand():
    # 2 × 2, W = I: λ_max of S = (H + Hᵀ)/2 is (tr S + √((S00 − S11)² + 4 S01²))/2, a form free of det S
    out = end_effector_ratings(EQ16, _terms(ARM_2R, ["1/2", "6/5"], True), 2, 1)
    for d in out.drives:
        for f in d.facets:
            S = np.array((f.H + f.H.T) / 2, dtype=float)
            lam = (np.trace(S) + np.hypot(S[0, 0] - S[1, 1], 2 * S[0, 1])) / 2
            value = complex(sympy.N(f.velocity.exact, 30))
            assert value.imag == 0 and value.real == pytest.approx(lam, rel=1e-12, abs=1e-15)


def test_weights_and_magnitudes_are_checked(eom):
    terms = effector_terms(eom, [0, "pi/2"])
    with pytest.raises(InputError, match="W_a must be symmetric"):
        end_effector_ratings(EQ16, terms, 1, 1, W_a=[[1, 2], [0, 1]])
    with pytest.raises(InputError, match="W_v must be 2 × 2"):
        end_effector_ratings(EQ16, terms, 1, 1, W_v=[1, 2, 3])
    with pytest.raises(InputError, match="a_s must be a number >= 0"):
        end_effector_ratings(EQ16, terms, -1, 1)
    with pytest.raises(InputError, match="3 joints but the arm has 2"):
        end_effector_ratings([[1, 1, 0, 0], [1, 0, 1, 0], [0, 0, 1, 1]], terms, 1, 1)
    assert weight_matrix(None, 2) == sympy.eye(2)


@pytest.mark.slow
def test_workspace_matches_the_exact_ratings_and_plots(eom, tmp_path):
    ws = workspace_ratings(EQ16, ARM_2R, accel=2, vel=1, points=5)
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
        assert path.read_bytes() == first
    # the PNG: 3 panels of 3.2 × 3 in at 100 dpi; the SVG: one titled panel per drive, axis labels θ_1, θ_2
    png = (tmp_path / "ratings.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (960, 300)
    svg = ElementTree.parse(tmp_path / "ratings.svg").getroot()
    assert svg.get("viewBox") == "0 0 691.2 216"
    texts = ["".join(t.itertext()) for t in svg.iter("{http://www.w3.org/2000/svg}text")]
    assert [t for t in texts if t.startswith("drive")] == ["drive 1", "drive 2", "drive 3"]


def test_workspace_skips_singular_poses():
    link = Link(1, 1, "1/2", ("1/12",), (-1, 1))
    arm = Arm("planar", (link, link), (0, -10))
    ws = workspace_ratings(EQ16, arm, accel=1, vel=1, points=3)  # the middle value of joint 2 is 0: stretched out
    assert ws.skipped == 3
    assert np.isnan(ws.ratings[:, :, 1]).all() and np.isfinite(ws.ratings[:, :, [0, 2]]).all()


def test_rate_drives_needs_one_of_pose_and_points():
    with pytest.raises(InputError, match="give a --pose or --over-workspace N"):
        rate_drives(EQ16, ARM_2R, accel=1, vel=1)
    with pytest.raises(InputError, match="exclude each other"):
        rate_drives(EQ16, ARM_2R, accel=1, vel=1, pose=[0, 1], points=3)
