"""Arm models, Lagrange's equations and Eq. 13 (synthesis.dynamics)."""

import numpy as np
import pytest
import sympy

from synthesis import InputError
from synthesis.dynamics import Arm, Link, arm_from_table, effector_terms, equations_of_motion, numeric_effector_terms

m1, m2, l1, l2, c1, c2, I1, I2, g = sympy.symbols("m1 m2 l1 l2 c1 c2 I1 I2 g", positive=True)
SYMBOLIC_2R = Arm("planar", (Link(l1, m1, c1, (I1,)), Link(l2, m2, c2, (I2,))), (0, -g))

ARM_2R = Arm("planar", (Link("3/10", 2, "3/20", ("3/200",)), Link("1/4", 1, "1/8", ("1/200",))), (0, "-981/100"))
ARM_3R = Arm(
    "planar",
    (Link("3/10", 2, "3/20", ("3/200",)), Link("1/4", 1, "1/8", ("1/200",)), Link("1/10", "1/2", "1/20", ("1/1000",))),
    (0, "-981/100"),
)
ARM_SPATIAL = Arm(
    "spatial",
    (
        Link("1/2", 3, "1/4", ("1/50", "1/50", "1/50")),
        Link("3/10", 2, "3/20", ("1/1000", "3/200", "3/200"), ("1/5", "3/2")),
        Link("1/4", 1, "1/8", ("1/2000", "1/200", "1/200"), ("1/5", "5/2")),
    ),
    (0, 0, "-981/100"),
)


def test_2r_equals_the_textbook_closed_form():
    # Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, Sec. 7.4.1 (two-link planar arm).
    eom = equations_of_motion(SYMBOLIC_2R)
    q1, q2 = eom.q
    qd1, qd2 = eom.qd
    M = sympy.Matrix(
        [
            [m1 * c1**2 + m2 * (l1**2 + c2**2 + 2 * l1 * c2 * sympy.cos(q2)) + I1 + I2, m2 * (c2**2 + l1 * c2 * sympy.cos(q2)) + I2],
            [m2 * (c2**2 + l1 * c2 * sympy.cos(q2)) + I2, m2 * c2**2 + I2],
        ]
    )
    h = -m2 * l1 * c2 * sympy.sin(q2)
    c = sympy.Matrix([h * qd2**2 + 2 * h * qd1 * qd2, -h * qd1**2])
    f = sympy.Matrix(
        [(m1 * c1 + m2 * l1) * g * sympy.cos(q1) + m2 * c2 * g * sympy.cos(q1 + q2), m2 * c2 * g * sympy.cos(q1 + q2)]
    )
    assert (eom.mass_matrix - M).applyfunc(sympy.simplify) == sympy.zeros(2, 2)
    assert (eom.velocity_terms - c).applyfunc(sympy.simplify) == sympy.zeros(2, 1)
    assert (eom.gravity - f).applyfunc(sympy.simplify) == sympy.zeros(2, 1)


def test_spatial_arm_with_the_waist_locked_is_a_vertical_2r(eoms):
    spatial, planar = eoms["spatial"], eoms["2R"]
    to_planar = {spatial.q[1]: planar.q[0], spatial.q[2]: planar.q[1]}
    assert (spatial.mass_matrix[1:, 1:].subs(to_planar) - planar.mass_matrix).applyfunc(sympy.simplify) == sympy.zeros(2, 2)
    assert (spatial.gravity[1:, :].subs(to_planar) - planar.gravity).applyfunc(sympy.simplify) == sympy.zeros(2, 1)
    # the waist's inertia: turret I_x, plus each link's m r_c^2 and its moments about the vertical
    q2, q3 = spatial.q[1:]
    r2, r3 = sympy.Rational(3, 20) * sympy.cos(q2), sympy.Rational(3, 10) * sympy.cos(q2) + sympy.Rational(1, 8) * sympy.cos(q2 + q3)
    waist = (
        sympy.Rational(1, 50)
        + 2 * r2**2 + sympy.Rational(1, 1000) * sympy.sin(q2) ** 2 + sympy.Rational(3, 200) * sympy.cos(q2) ** 2
        + r3**2 + sympy.Rational(1, 2000) * sympy.sin(q2 + q3) ** 2 + sympy.Rational(1, 200) * sympy.cos(q2 + q3) ** 2
    )
    assert sympy.simplify(spatial.mass_matrix[0, 0] - waist) == 0
    assert spatial.mass_matrix[0, 1:] == sympy.zeros(1, 2)


@pytest.fixture(scope="module")
def eoms():
    return {name: equations_of_motion(arm) for name, arm in (("2R", ARM_2R), ("3R", ARM_3R), ("spatial", ARM_SPATIAL))}


def _trajectory_check(eom, seed):
    """Eq. 13 against M q̈ + c + f along a random motion, v and α by finite differences of x(q(t))."""
    n = len(eom.q)
    rng = np.random.default_rng(seed)
    q0, qd0, qdd0 = rng.uniform(0.3, 1.2, n), rng.normal(size=n), rng.normal(size=n)
    x = sympy.lambdify([eom.q], eom.position, "numpy")
    M = sympy.lambdify([eom.q], eom.mass_matrix, "numpy")
    c = sympy.lambdify([eom.q, eom.qd], eom.velocity_terms, "numpy")
    f = sympy.lambdify([eom.q], eom.gravity, "numpy")
    path = lambda t: q0 + qd0 * t + qdd0 * t**2 / 2  # noqa: E731
    h = 1e-4
    xs = [np.asarray(x(path(t)), dtype=float).reshape(-1) for t in (-h, 0, h)]
    v, alpha = (xs[2] - xs[0]) / (2 * h), (xs[2] - 2 * xs[1] + xs[0]) / h**2
    tau = M(q0) @ qdd0 + np.asarray(c(q0, qd0), dtype=float).reshape(-1) + np.asarray(f(q0), dtype=float).reshape(-1)
    G, P, fe = numeric_effector_terms(eom)(q0)
    eq13 = G @ alpha + np.einsum("a,iab,b->i", v, P, v) + fe
    np.testing.assert_allclose(eq13, tau, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("name", ["2R", "3R", "spatial"])
def test_eq_13_reproduces_the_joint_torques_of_a_motion(eoms, name):
    for seed in range(3):
        _trajectory_check(eoms[name], seed)


def test_exact_and_numeric_eq_13_agree(eoms):
    eom = eoms["2R"]
    exact = effector_terms(eom, ["pi/6", "pi/3"])
    G, P, f = numeric_effector_terms(eom)([np.pi / 6, np.pi / 3])
    np.testing.assert_allclose(np.array([list(Gi) for Gi in exact.G], dtype=float), G, rtol=1e-12)
    np.testing.assert_allclose(np.array([Pi.tolist() for Pi in exact.P], dtype=float), P, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.array(exact.f, dtype=float).reshape(-1), f, rtol=1e-12, atol=1e-12)
    assert exact.f == sympy.Matrix([2943 * sympy.sqrt(3) / 1000, 0])
    assert all(Pi == Pi.T for Pi in exact.P)


def test_transcendental_pose_stays_exact():
    exact = effector_terms(equations_of_motion(ARM_2R), ["1/2", "6/5"])
    assert exact.f[1].has(sympy.cos) and not exact.f.free_symbols
    G, _, f = numeric_effector_terms(equations_of_motion(ARM_2R))([0.5, 1.2])
    np.testing.assert_allclose(np.array(exact.f, dtype=float).reshape(-1), f, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(np.array(exact.G[0], dtype=float).reshape(-1), G[0], rtol=1e-12)


@pytest.mark.parametrize("name, pose", [("2R", [0, 0]), ("2R", [1, "pi"]), ("spatial", [0, "pi/2", 0]), ("spatial", [0, 1, 0])])
def test_singular_pose_is_an_input_error(eoms, name, pose):
    eom = eoms[name]
    with pytest.raises(InputError, match="singular pose"):
        effector_terms(eom, pose)
    with pytest.raises(InputError, match="singular pose"):
        numeric_effector_terms(eom)([float(sympy.sympify(x)) for x in pose])


def test_pose_of_the_wrong_length(eoms):
    with pytest.raises(InputError, match="2 joint angles"):
        effector_terms(eoms["2R"], [1, 2, 3])


LINK = {"length": 0.3, "mass": 1, "com": 0.15, "inertia": 0.0075}


def test_arm_from_table():
    arm = arm_from_table(
        {"type": "spatial", "gravity": [0, 0, -9.81],
         "links": [dict(LINK, inertia=[0.01, 0.01, 0.01], limits=[0, "pi/2"])] * 3},
        "arm.toml",
    )
    assert arm.dof == 3 and arm.links[2].limits == (0, sympy.pi / 2)
    assert arm.links[1].inertia == (sympy.Rational(1, 100),) * 3


@pytest.mark.parametrize(
    "table, message",
    [
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, dict(LINK, colour=1)]}, r"\[arm\].links\[1\]: unknown key 'colour'"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, dict(LINK, mass=-1)]}, r"\[arm\].links\[1\].mass must not be negative"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, dict(LINK, length=0)]}, r"length must be positive"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, {"length": 1}]}, r"missing key 'com'"),
        ({"type": "planar", "gravity": [0, 0, -9.81], "links": [LINK, LINK]}, r"\[arm\].gravity must be a list of 2"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK]}, r"a planar arm has 2 or 3 links, got 1"),
        ({"type": "scara", "gravity": [0, 0], "links": [LINK]}, r"\[arm\].type must be one of"),
        ({"type": "planar", "gravity": [0, "x"], "links": [LINK, LINK]}, r"gravity\[1\] must be a real number"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, dict(LINK, limits=[1, 0])]}, r"lower < upper"),
        ({"type": "spatial", "gravity": [0, 0, 0], "links": [LINK] * 3}, r"links\[0\].inertia must be a list of 3"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, LINK], "payload": 1}, r"unknown key 'payload'"),
        ({"type": "planar", "gravity": [0, 0], "links": [LINK, dict(LINK, mass=True)]}, r"mass must be a number"),
    ],
)
def test_arm_table_errors_name_the_key(table, message):
    with pytest.raises(InputError, match=r"^spec\.toml: .*" + message):
        arm_from_table(table, "spec.toml")
