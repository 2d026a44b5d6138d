"""synthesis.dynamics against hand derivations and second methods (issue 26, mutation runs).

The expectations come from Lagrange's equations worked by hand for arms small
enough to do so (Spong, Hutchinson & Vidyasagar, Robot Modeling and Control,
Sec. 7.4: the planar 2R arm; the waist–shoulder–elbow arm of point masses),
from the torque of a motion computed the long way (M q̈ + c + f with
q̇ = J⁻¹ v, q̈ = J⁻¹ (α − J̇ q̇), Eq. 13's definition) and from finite
differences of the kinetic energy.  The parameters are symbols or distinct
numbers, so that a swapped parameter or a dropped term shows.  Each docstring
names the wrong answers caught.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import sympy
from sympy import Rational as R
from sympy import cos, sin

from synthesis import InputError
from synthesis.dynamics import (Arm, Link, NumericModel, effector_terms, equations_of_motion, is_algebraic_pose, numeric_model,
                                terms_at_pose)

m1, m2, m3, l1, l2, l3, c1, c2, c3, I1, I2, I3 = sympy.symbols("m1 m2 m3 l1 l2 l3 c1 c2 c3 I1 I2 I3", positive=True)
gx, gy, gz = sympy.symbols("gx gy gz", real=True)
# unit point masses at the ends of unit links, gravity -10 along y: the doctests' arm, small enough for exact hand values
POINT_2R = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))


def _same(a, b, seed=0, tol=1e-10):
    """a == b as expressions (matrices), checked at three random values of every symbol in them."""
    a, b = (sympy.Matrix(m) if isinstance(m, (list, sympy.MatrixBase)) else sympy.Matrix([m]) for m in (a, b))
    free = sorted((a.free_symbols | b.free_symbols), key=str)
    rng = np.random.default_rng(seed)
    for values in rng.uniform(0.3, 1.7, (3, len(free))):
        at = dict(zip(free, values))
        diff = np.array((a - b).subs(at).evalf(), dtype=float)
        assert np.abs(diff).max() < tol, (a, b)


def test_planar_2r_in_a_slanted_gravity_field_by_hand():
    """2R with symbolic parameters and gravity (g_x, g_y): by hand V = −Σ m_i gᵀp_i with
    p_1 = c1 (cos q1, sin q1), p_2 = l1 (cos q1, sin q1) + c2 (cos q12, sin q12), so
    f_2 = −m2 c2 (−g_x sin q12 + g_y cos q12) and f_1 = f_2 − (m1 c1 + m2 l1)(−g_x sin q1 + g_y cos q1);
    the tip x = (l1 cos q1 + l2 cos q12, l1 sin q1 + l2 sin q12) and J = ∂x/∂q.
    Catches a gravity component dropped, swapped or mis-signed (the other tests have g_x = 0), the centre
    of mass used for the tip (or the length for the centre of mass), and a wrong Jacobian."""
    eom = equations_of_motion(Arm("planar", (Link(l1, m1, c1, (I1,)), Link(l2, m2, c2, (I2,))), (gx, gy)))
    q1, q2 = eom.q
    lift = lambda a: -gx * sin(a) + gy * cos(a)  # noqa: E731  ∂(gᵀ(cos a, sin a))/∂a
    f2 = m2 * c2 * lift(q1 + q2)
    f = sympy.Matrix([-(f2 + (m1 * c1 + m2 * l1) * lift(q1)), -f2])
    x = sympy.Matrix([l1 * cos(q1) + l2 * cos(q1 + q2), l1 * sin(q1) + l2 * sin(q1 + q2)])
    J = sympy.Matrix([[-l1 * sin(q1) - l2 * sin(q1 + q2), -l2 * sin(q1 + q2)],
                      [l1 * cos(q1) + l2 * cos(q1 + q2), l2 * cos(q1 + q2)]])
    _same(eom.gravity, f)
    _same(eom.position, x)
    _same(eom.jacobian, J)
    assert [str(s) for s in eom.q + eom.qd] == ["q1", "q2", "qd1", "qd2"]  # the names the doctests print


def test_planar_2r_christoffel_symbols_hessians_and_jacobian_rate_by_hand():
    """By hand for 2R (Spong Sec. 7.4.1) with h = −m2 l1 c2 sin q2: C_1 = [[0, h], [h, h]],
    C_2 = [[−h, 0], [0, 0]] (Γ_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i)); ∂²x/∂q² of
    x = l1 cos q1 + l2 cos q12 is −[[l1 cos q1 + l2 cos q12, l2 cos q12], [l2 cos q12, l2 cos q12]] (and the
    same with sin for y); J̇ = Σ_k ∂J/∂q_k q̇_k, so J̇ q̇ = (q̇ᵀ H_x q̇, q̇ᵀ H_y q̇).
    Catches a sign or the ½ of the Christoffel formula, an index swapped in it, a Hessian not symmetrised
    or mis-indexed, and J̇ summed over the wrong rates."""
    eom = equations_of_motion(Arm("planar", (Link(l1, m1, c1, (I1,)), Link(l2, m2, c2, (I2,))), (0, -gy)))
    q1, q2 = eom.q
    qd1, qd2 = eom.qd
    h = -m2 * l1 * c2 * sin(q2)
    _same(eom.christoffel[0], [[0, h], [h, h]])
    _same(eom.christoffel[1], [[-h, 0], [0, 0]])
    a, b = l1 * cos(q1) + l2 * cos(q1 + q2), l2 * cos(q1 + q2)
    s, t = l1 * sin(q1) + l2 * sin(q1 + q2), l2 * sin(q1 + q2)
    _same(eom.hessians[0], [[-a, -b], [-b, -b]])
    _same(eom.hessians[1], [[-s, -t], [-t, -t]])
    w = qd1 + qd2
    _same(eom.jacobian_rate, [[-a * qd1 - b * qd2, -b * w], [-s * qd1 - t * qd2, -t * w]])
    # joint rates are real numbers: the velocity terms equal their complex conjugates
    assert eom.velocity_terms.applyfunc(sympy.conjugate) == eom.velocity_terms


def test_planar_3r_orientation_row_and_gravity_by_hand():
    """3R: the effector vector's third entry is the last link's angle φ = q1 + q2 + q3, so J's third row
    is (1, 1, 1) and its Hessian 0; gravity (g_x, g_y) on link 3's centre of mass,
    p_3 = l1 e(q1) + l2 e(q12) + c3 e(q123), gives f_3 = −m3 c3 (−g_x sin q123 + g_y cos q123).
    Catches the orientation row left out or taken from the wrong angle, and the lever arms of the third
    link (l for a < i, c for a = i) wrong."""
    links = (Link(l1, m1, c1, (I1,)), Link(l2, m2, c2, (I2,)), Link(l3, m3, c3, (I3,)))
    eom = equations_of_motion(Arm("planar", links, (gx, gy)))
    q1, q2, q3 = eom.q
    assert eom.position[2] == q1 + q2 + q3
    assert eom.jacobian[2, :] == sympy.Matrix([[1, 1, 1]]) and eom.hessians[2] == sympy.zeros(3, 3)
    lift = lambda a: -gx * sin(a) + gy * cos(a)  # noqa: E731
    f3 = -m3 * c3 * lift(q1 + q2 + q3)
    f2 = f3 - (m2 * c2 + m3 * l2) * lift(q1 + q2)
    _same(eom.gravity[1:, :], [f2, f3])
    # M_33 = m3 c3² + I3 and M_23 = m3 (c3² + l2 c3 cos q3) + I3 (link 3 alone, seen from joints 2 and 3)
    _same(eom.mass_matrix[2, 2], m3 * c3**2 + I3)
    _same(eom.mass_matrix[1, 2], m3 * (c3**2 + l2 * c3 * cos(q3)) + I3)


SPATIAL = Arm(
    "spatial",
    (Link("1/2", 3, "1/5", ("1/7", "1/11", "1/13")),
     Link("3/10", 2, "3/20", ("1/100", "3/100", "7/100")),
     Link("1/4", 1, "1/8", ("1/300", "1/200", "1/50"))),
    (gx, gy, gz),
)


def test_spatial_arm_by_hand_with_distinct_moments_and_a_slanted_gravity():
    """The waist–shoulder–elbow arm with I_x ≠ I_y ≠ I_z on every link and gravity (g_x, g_y, g_z), by hand:
    a point of link i at radius ρ_i and height z_i in the turning plane sits at (ρ cos q1, ρ sin q1, z), with
    ρ_2 = c2 cos q2, ρ_3 = l2 cos q2 + c3 cos q23, z_i = h + (same with sin); the turret's centre at height c1.
    So V = −m1 g_z c1 − Σ m_i (ρ_i (g_x cos q1 + g_y sin q1) + g_z z_i), M_11 = I_x1 + Σ m_i ρ_i² + I_x sin² φ_i +
    I_y cos² φ_i, the lower block that of a planar 2R with the moments I_z, and the tip
    ((l2 cos q2 + l3 cos q23) cos q1, … sin q1, h + l2 sin q2 + l3 sin q23).
    Catches the horizontal gravity terms or the turret's weight dropped or mis-signed, I_x, I_y and I_z
    interchanged, and a wrong tip."""
    eom = equations_of_motion(SPATIAL)
    q1, q2, q3 = eom.q
    (h, M1, C1, (Ix1, _, _)), (L2, M2, C2, (Ix2, Iy2, Iz2)), (L3, M3, C3, (Ix3, Iy3, Iz3)) = (
        (l.length, l.mass, l.com, l.inertia) for l in SPATIAL.links)
    rho2, rho3 = C2 * cos(q2), L2 * cos(q2) + C3 * cos(q2 + q3)
    z2, z3 = h + C2 * sin(q2), h + L2 * sin(q2) + C3 * sin(q2 + q3)
    V = -M1 * gz * C1 - sum(m * (r * (gx * cos(q1) + gy * sin(q1)) + gz * z) for m, r, z in ((M2, rho2, z2), (M3, rho3, z3)))
    _same(eom.gravity, [V.diff(q) for q in eom.q])
    waist = (Ix1 + M2 * rho2**2 + Ix2 * sin(q2) ** 2 + Iy2 * cos(q2) ** 2
             + M3 * rho3**2 + Ix3 * sin(q2 + q3) ** 2 + Iy3 * cos(q2 + q3) ** 2)
    M23 = M3 * (C3**2 + L2 * C3 * cos(q3)) + Iz3
    lower = [[M2 * C2**2 + Iz2 + M3 * (L2**2 + C3**2 + 2 * L2 * C3 * cos(q3)) + Iz3, M23], [M23, M3 * C3**2 + Iz3]]
    _same(eom.mass_matrix, sympy.diag(waist, sympy.Matrix(lower)))
    reach = L2 * cos(q2) + L3 * cos(q2 + q3)
    _same(eom.position, [reach * cos(q1), reach * sin(q1), h + L2 * sin(q2) + L3 * sin(q2 + q3)])


PLANAR_3R = Arm("planar", (Link("1/2", 3, "1/5", ("1/7",)), Link("3/10", 2, "3/20", ("1/100",)),
                           Link("1/4", 1, "1/8", ("1/300",))), ("1/2", -10))


@pytest.mark.parametrize("arm", [Arm("spatial", SPATIAL.links, (1, -2, "-981/100")), PLANAR_3R], ids=["spatial", "3R"])
def test_velocity_terms_are_lagranges_by_finite_differences_of_the_kinetic_energy(arm):
    """Lagrange's equations with q̈ = 0 give c = Ṁ q̇ − ∂T/∂q, T = ½ q̇ᵀ M q̇ (a second method: central
    differences of the compiled M, no Christoffel symbols); the model's c = bias − gravity and its
    q̇ᵀ C_i q̇ must both equal it, with every C_i symmetric.
    Catches any wrong Christoffel symbol of the spatial arm or the 3R arm (a dropped or mis-signed term of
    Γ_ijk, a wrong index), and a bias that is not c + f."""
    model = numeric_model(arm)
    rng = np.random.default_rng(7)
    eps = 1e-6
    for q, qd in zip(rng.uniform(-1.2, 1.2, (2, 3)), rng.normal(size=(2, 3))):
        dM = [(model.mass_matrix(q + eps * e) - model.mass_matrix(q - eps * e)) / (2 * eps) for e in np.eye(3)]
        Mdot = sum(d * r for d, r in zip(dM, qd))
        lagrange = Mdot @ qd - np.array([qd @ d @ qd / 2 for d in dM])
        C = model.christoffel(q)
        assert np.allclose(C, C.transpose(0, 2, 1), atol=1e-14)
        np.testing.assert_allclose(np.einsum("j,ijk,k->i", qd, C, qd), lagrange, atol=1e-8)
        np.testing.assert_allclose(model.bias(q, qd) - model.gravity(q), lagrange, atol=1e-8)


def test_eq_13_at_a_right_angle_by_hand():
    """The unit point-mass 2R arm (g = −10 along y) at q = (0, π/2), by hand: M = [[3, 1], [1, 1]],
    J = [[−1, −1], [1, 0]], J⁻¹ = [[0, 1], [−1, −1]], so G = M J⁻¹ = [[−1, 2], [−1, 0]]; f = (10(2 cos q1 +
    cos q12), 10 cos q12) = (20, 0); with C_1 = [[0, −1], [−1, −1]], C_2 = [[1, 0], [0, 0]], H_x = [[−1, 0], [0, 0]],
    H_y = −[[1, 1], [1, 1]]: P_1 = J⁻ᵀ(C_1 + H_x − 2 H_y)J⁻¹ = [[1, 0], [0, 0]] and P_2 = J⁻ᵀ(C_2 + H_x)J⁻¹ = 0
    (a check: v = (1, 0) needs q̇ = (0, −1), q̈ = (1, −1), τ = (1, 0)).  Exactly on the exact route and to 1e-12
    on the numeric one.  Catches G as J⁻¹ M or M J, P with the wrong sign of the Hessian term or an M J⁻¹
    index swapped, f from the wrong joint, the numeric route's index contractions, and a pose not kept."""
    exact = terms_at_pose(POINT_2R, [0, "pi/2"])
    assert exact.exact and exact.pose == (0, sympy.pi / 2)
    assert [list(g) for g in exact.G] == [[-1, 2], [-1, 0]]
    assert exact.P[0] == sympy.Matrix([[1, 0], [0, 0]]) and exact.P[1] == sympy.zeros(2, 2)
    assert exact.f == sympy.Matrix([20, 0]) and exact.jacobian == sympy.Matrix([[-1, -1], [1, 0]])
    numeric = terms_at_pose(POINT_2R, [0, "pi/2"], exact=False)
    assert not numeric.exact and numeric.pose == (0, sympy.pi / 2)  # the pose as given, exactly, on both routes
    np.testing.assert_allclose(np.array(numeric.G), [[-1, 2], [-1, 0]], atol=1e-12)
    np.testing.assert_allclose(np.array(numeric.P), [[[1, 0], [0, 0]], [[0, 0], [0, 0]]], atol=1e-12)
    np.testing.assert_allclose(numeric.f, [20, 0], atol=1e-12)
    np.testing.assert_allclose(numeric.jacobian, [[-1, -1], [1, 0]], atol=1e-12)


def test_eq_13_is_the_torque_of_any_motion_on_the_exact_route():
    """At q = (π/6, 2π/3), for random v and α: G_iᵀ α + vᵀ P_i v equals (M q̈ + c)_i computed the long way
    from the same arm's M, c, J and J̇ in floats (q̇ = J⁻¹ v, q̈ = J⁻¹(α − J̇ q̇), Eq. 13's definition), and
    P_i is symmetric (so the identity fixes it).  Catches a P not symmetrised, a wrong congruence (J⁻¹ on one
    side only), and G or P of the wrong joint."""
    arm = Arm("planar", (Link(1, 2, "1/2", ("1/3",)), Link("1/2", 1, "1/4", ("1/5",))), (0, -10))
    eom = equations_of_motion(arm)
    at = dict(zip(eom.q, (sympy.pi / 6, 2 * sympy.pi / 3)))
    num = lambda m, qd=(): np.array(m.subs(at).subs(dict(zip(eom.qd, qd))), dtype=float)  # noqa: E731
    M, J = num(eom.mass_matrix), num(eom.jacobian)
    terms = effector_terms(eom, ["pi/6", "2*pi/3"])
    G, P = np.array([num(g).ravel() for g in terms.G]), np.array([num(p) for p in terms.P])
    assert all(p == p.T for p in terms.P)
    rng = np.random.default_rng(5)
    for v, alpha in rng.normal(size=(3, 2, 2)):
        qd = np.linalg.solve(J, v)
        qdd = np.linalg.solve(J, alpha - num(eom.jacobian_rate, qd) @ qd)
        tau = M @ qdd + num(eom.velocity_terms, qd).ravel()
        np.testing.assert_allclose(G @ alpha + np.einsum("a,iab,b->i", v, P, v), tau, rtol=1e-12, atol=1e-12)


def _agree(terms, numeric, at):
    """Exact terms, with ``at`` turning an entry into floats, equal the numeric route's."""
    np.testing.assert_allclose(at(terms.f).ravel(), numeric.f, rtol=1e-12)
    np.testing.assert_allclose(np.array([at(g).ravel() for g in terms.G]), np.array(numeric.G), rtol=1e-12)
    np.testing.assert_allclose(np.array([at(p) for p in terms.P]), np.array(numeric.P), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(at(terms.jacobian), numeric.jacobian, rtol=1e-12)


def test_a_symbolic_pose_stays_exact_and_agrees_with_floats():
    """A pose with a symbol t, (t, π/2), stays exact in t even when floats are asked for (sin t, cos t come
    back after the stand-ins), and at t = 1/2 it equals the numeric route's floats at (1/2, π/2), whose f is by
    hand (10 (2 cos q1 + cos q12), 10 cos q12).  Catches the stand-ins for sin q, cos q mixed up (sin for cos)
    or not substituted back, and a symbolic pose sent down the numeric route."""
    t = sympy.Symbol("t", real=True)
    symbolic = terms_at_pose(POINT_2R, [t, "pi/2"], exact=False)
    assert symbolic.exact and symbolic.f.free_symbols == {t}
    numeric = terms_at_pose(POINT_2R, ["1/2", "pi/2"])
    assert not numeric.exact
    np.testing.assert_allclose(numeric.f, [10 * (2 * np.cos(0.5) + np.cos(0.5 + np.pi / 2)), 10 * np.cos(0.5 + np.pi / 2)])
    _agree(symbolic, numeric, lambda m: np.array(sympy.Matrix(m).subs(t, R(1, 2)).evalf(), dtype=float))


def test_a_transcendental_pose_on_the_exact_route_agrees_with_floats():
    """At (π/2, 1/2), exact on request: sin(1/2), cos(1/2) stay as such (no symbols) and the values equal the
    numeric route's.  Catches the stand-ins of joint 2 given joint 1's values, or sin's given cos's."""
    forced = terms_at_pose(POINT_2R, ["pi/2", "1/2"], exact=True)
    assert forced.exact and not forced.f.free_symbols and forced.f[0].has(sympy.sin)
    numeric = terms_at_pose(POINT_2R, ["pi/2", "1/2"])
    assert not numeric.exact
    _agree(forced, numeric, lambda m: np.array(sympy.Matrix(m).evalf(), dtype=float))


def test_a_chain_takes_the_exact_route_at_an_algebraic_pose_and_floats_elsewhere():
    """The point-mass 2R as a general chain (arm.chain()) gives at (0, π/2) the hand values of
    test_eq_13_at_a_right_angle_by_hand exactly (its own Newton–Euler route), and at (0, 1/2) floats equal to
    the TOML arm's; numeric_model of a chain is the chain's model (same M).  Catches the chain's exact route
    skipped (floats at an algebraic pose) or taken at a transcendental one."""
    chain = POINT_2R.chain()
    exact = terms_at_pose(chain, [0, "pi/2"])
    assert exact.exact and [list(g) for g in exact.G] == [[-1, 2], [-1, 0]] and exact.f == sympy.Matrix([20, 0])
    assert exact.P[0] == sympy.Matrix([[1, 0], [0, 0]]) and exact.P[1] == sympy.zeros(2, 2)
    numeric = terms_at_pose(chain, [0, "1/2"])
    assert not numeric.exact
    np.testing.assert_allclose(np.array(numeric.G), np.array(terms_at_pose(POINT_2R, [0, "1/2"]).G), rtol=1e-12)
    np.testing.assert_allclose(numeric_model(chain).mass_matrix([0.2, 0.9]), numeric_model(POINT_2R).mass_matrix([0.2, 0.9]))


@pytest.mark.parametrize("pose, message", [
    ([0, float("inf")], r"^pose entry 2 must be a finite angle, got inf$"),
    ([float("nan"), 1], r"^pose entry 1 must be a finite angle, got nan$"),
    (["I", 1], r"^pose entry 1 must be a real angle, got 'I'$"),
    ([0, "x?"], r"^pose entry 2 is not a number or expression: 'x\?'$"),
    ("01", r"^the pose must be a list of 2 joint angles$"),
    (5, r"^the pose must be a list of 2 joint angles$"),
    ([1, 2, 3], r"^the pose must be a list of 2 joint angles$"),
])
def test_a_bad_pose_is_named(pose, message):
    """A pose must be n real finite angles (DESIGN.md: one line naming the bad entry, 1-based).
    Catches an entry numbered from 0, a string of length n taken as a pose, a complex or infinite angle let
    through, and a garbled message."""
    with pytest.raises(InputError, match=message):
        terms_at_pose(POINT_2R, pose)


def test_numeric_dynamics_need_numeric_parameters():
    """A symbolic mass or gravity has no float model: the error names the free symbols, sorted, and not the
    joint angles.  Catches the joint angles counted as free symbols and an unsorted or missing list."""
    g, m = sympy.symbols("g m", positive=True)
    arm = Arm("planar", (Link(1, m, 1, (0,)), Link(1, 1, 1, (0,))), (0, -g))
    with pytest.raises(InputError, match=r"^numeric dynamics need numeric arm parameters; free symbols: \['g', 'm'\]$"):
        numeric_model(arm)


def test_the_numeric_route_refuses_only_a_singular_jacobian():
    """det J = l1 l2 sin q2 for 2R, so J's condition number grows like 1/q2 near q2 = 0: at q2 = 1e-13 it is
    far above 1e10 (refused), at q2 = 1e-6 near 1e6 (accepted), and the exact route refuses q2 = 0 and
    q2 = π.  Catches the test on the condition number reversed or dropped."""
    model = numeric_model(POINT_2R)
    with pytest.raises(InputError, match=r"^singular pose q = \(0.3, 1e-13\): the end-effector Jacobian is singular$"):
        model.effector_terms([0.3, 1e-13])
    G, _, _ = model.effector_terms([0.3, 1e-6])
    assert np.isfinite(G).all()
    for q2 in (0, "pi"):
        with pytest.raises(InputError, match="det J = 0"):
            terms_at_pose(POINT_2R, [0, q2])


def test_a_joint_inertia_adds_to_a_spatial_arms_diagonal():
    """The constant joint-side inertia (1/2, 1/3, 1/4) adds exactly diag(1/2, 1/3, 1/4) to the spatial arm's M
    and leaves c and f (a constant has no Christoffel symbols).  Catches it left out for the spatial arm,
    added off the diagonal or in the wrong order."""
    arm = Arm("spatial", SPATIAL.links, (0, 0, -10))
    plain, loaded = equations_of_motion(arm), equations_of_motion(arm.with_joint_inertia(["1/2", "1/3", "1/4"]))
    assert sympy.expand(loaded.mass_matrix - plain.mass_matrix) == sympy.diag(R(1, 2), R(1, 3), R(1, 4))
    assert loaded.velocity_terms == plain.velocity_terms and loaded.gravity == plain.gravity


def test_a_chain_with_a_given_jacobian_keeps_it():
    """The point-mass 2R as a general chain: its effector rows (x, y) give the 2 × 2 J by hand
    [[−sin q1 − sin q12, −sin q12], [cos q1 + cos q12, cos q12]], although its position is the 3-vector of the
    tip point.  Catches the given J replaced by ∂x/∂q of the tip point (3 × 2)."""
    eom = equations_of_motion(POINT_2R.chain())
    q1, q2 = eom.q
    assert eom.jacobian.shape == (2, 2)
    _same(eom.jacobian, [[-sin(q1) - sin(q1 + q2), -sin(q1 + q2)], [cos(q1) + cos(q1 + q2), cos(q1 + q2)]])


def test_a_chain_with_transcendental_numbers_takes_floats_at_an_algebraic_pose():
    """Turn link 2's frame of the point-mass chain by 1/2 rad about z (cos(1/2) is transcendental): the chain is
    no longer exact, so at (0, π/2) terms_at_pose takes floats (the documented route), equal to the unturned
    chain's at (0, π/2 + 1/2) (the same arm, link 2 turned further).  Catches a chain's exactness ignored."""
    chain = POINT_2R.chain()
    half = R(1, 2)
    turn = sympy.Matrix([[cos(half), -sin(half), 0], [sin(half), cos(half), 0], [0, 0, 1]])
    turned = dataclasses.replace(chain, links=(chain.links[0], dataclasses.replace(chain.links[1], rotation=turn)))
    terms = terms_at_pose(turned, [0, "pi/2"])
    assert not terms.exact
    same = terms_at_pose(POINT_2R, [0, np.pi / 2 + 0.5])
    np.testing.assert_allclose(np.array(terms.G), np.array(same.G), atol=1e-12)
    np.testing.assert_allclose(terms.f, same.f, atol=1e-12)


def test_a_decimal_multiple_of_pi_is_algebraic():
    """Angles are read exactly, so "0.5*pi" is π/2 and 0.0 is 0, rational multiples of π; "0.5" rad is not.
    Catches a decimal kept as a float (0.5 π / π is then not known to be rational)."""
    assert is_algebraic_pose(["0.5*pi", 0.0]) and is_algebraic_pose(["-0.25*pi", "pi/3"])
    assert not is_algebraic_pose(["0.5", 0])


def test_the_exact_route_at_a_transcendental_pose_is_in_lowest_terms():
    """At (π/2, 1/2) every exact entry of G, P and f is one fraction of polynomials in sin(1/2), cos(1/2) with
    no common factor (the values are tidied as rational functions of stand-ins for sin and cos).  Catches the
    stand-ins left out for transcendental numbers (an unreduced sum of fractions, correct in value)."""
    terms = terms_at_pose(POINT_2R, ["pi/2", "1/2"], exact=True)
    s, c = sympy.symbols("s c")
    for entry in [*terms.f, *[x for g in terms.G for x in g], *[x for p in terms.P for x in p]]:
        num, den = sympy.fraction(entry.subs({sin(R(1, 2)): s, cos(R(1, 2)): c}))
        assert num.is_polynomial(s, c) and den.is_polynomial(s, c) and sympy.gcd(num, den) == 1, entry


def test_the_float_model_takes_exact_numbers_and_returns_floats():
    """NumericModel works in floats whatever numbers come in: a pose of sympy rationals gives the same G, P, f
    as its floats, and an arm without gravity has f = 0 as a float array.  Catches the pose not converted
    (numpy object arrays, a TypeError in cos) and an integer array of zeros."""
    model = numeric_model(POINT_2R)
    for got, want in zip(model.effector_terms([R(1, 2), R(3, 2)]), model.effector_terms([0.5, 1.5])):
        np.testing.assert_array_equal(got, want)
    flat = numeric_model(Arm("planar", POINT_2R.links, (0, 0)))
    f = flat.gravity([0.1, 0.2])
    assert f.dtype == np.float64 and f.tolist() == [0.0, 0.0]


def _diagonal_model(d2):
    """A hand-made float model of 2 joints: M = 1, no velocity terms or gravity, J = diag(1, d2)."""
    zeros = lambda *_: np.zeros((2, 2, 2))  # noqa: E731
    return NumericModel(2, lambda q: np.eye(2), lambda q, qd: np.zeros(2), lambda q: np.zeros(2), zeros,
                        lambda q: np.zeros(2), lambda q: np.diag([1.0, d2]), zeros)


def test_the_singularity_bound_is_a_condition_number_above_1e10():
    """The documented bound: J is singular to working precision when its condition number exceeds 1e10.
    J = diag(1, 1e−10) has condition number 1e10 exactly (accepted, G = M J⁻¹ = diag(1, 1e10) by hand);
    diag(1, 1/(1e10 + 0.5)) just above (refused).  Catches the bound moved or made inclusive."""
    assert np.linalg.cond(np.diag([1.0, 1e-10])) == 1e10
    G, P, f = _diagonal_model(1e-10).effector_terms([0.0, 0.0])
    np.testing.assert_allclose(G, np.diag([1.0, 1e10]), rtol=1e-15)
    assert 1e10 < np.linalg.cond(np.diag([1.0, 1 / (1e10 + 0.5)])) < 1e10 + 1
    with pytest.raises(InputError, match="the end-effector Jacobian is singular"):
        _diagonal_model(1 / (1e10 + 0.5)).effector_terms([0.0, 0.0])
