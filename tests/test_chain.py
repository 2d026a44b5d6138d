"""General serial chains (synthesis.chain): the TOML kinds as chains, Pinocchio, finite differences."""

import random

import numpy as np
import pytest
import sympy

from synthesis.chain import exact_terms
from synthesis.dynamics import Arm, Link, equations_of_motion, numeric_model, terms_at_pose
from synthesis.urdf import urdf_from_text

ARM_2R = Arm("planar", (Link("3/10", 2, "3/20", ("3/200",)), Link("1/4", 1, "1/8", ("1/200",))), (0, "-981/100"))
ARM_3R = Arm(
    "planar",
    (Link("3/10", 2, "3/20", ("3/200",)), Link("1/4", 1, "1/8", ("1/200",)), Link("1/10", "1/2", "1/20", ("1/1000",))),
    ("1/2", "-981/100"),
)
ARM_SPATIAL = Arm(
    "spatial",
    (
        Link("1/2", 3, "1/4", ("1/50", "3/100", "1/40")),
        Link("3/10", 2, "3/20", ("1/1000", "3/200", "1/75"), ("1/5", "3/2")),
        Link("1/4", 1, "1/8", ("1/2000", "1/200", "1/250"), ("1/5", "5/2")),
    ),
    ("1/5", 0, "-981/100"),
)
KINDS = [ARM_2R, ARM_3R, ARM_SPATIAL]


def _at(expr, subs):
    """The matrix at the rational point ``subs``, evaluated to 30 digits.

    ``evalf(30, subs=...)`` substitutes numerically: the same 30-digit values (to the float) as
    ``subs(...).evalf(30)``, without first building the exact substituted expression (4x faster here).
    """
    return np.array(sympy.Matrix(expr).evalf(30, subs=subs).tolist(), dtype=float)


@pytest.mark.parametrize("arm", KINDS, ids=["2R", "3R", "spatial"])
@pytest.mark.slow
def test_toml_kinds_are_chains_with_the_same_symbolic_equations(arm):
    # two derivations: the closed form of synthesis.dynamics and the Jacobians of synthesis.chain
    closed, general = equations_of_motion(arm), equations_of_motion(arm.chain())
    rng = random.Random(3)
    for _ in range(3):
        subs = {x: sympy.Rational(rng.randint(-300, 300), 100) for x in closed.q + closed.qd}
        for name in ("mass_matrix", "velocity_terms", "gravity", "jacobian", "jacobian_rate"):
            a, b = _at(getattr(closed, name), subs), _at(getattr(general, name), subs)
            assert np.allclose(a, b, rtol=0, atol=1e-13), name
        for H1, H2 in zip(closed.hessians, general.hessians):
            assert np.allclose(_at(H1, subs), _at(H2, subs), rtol=0, atol=1e-13)
        for C1, C2 in zip(closed.christoffel, general.christoffel):
            assert np.allclose(_at(C1, subs), _at(C2, subs), rtol=0, atol=1e-13)
    assert np.allclose(_at(closed.position[:2, :], subs), _at(general.position[:2, :], subs), atol=1e-13)


@pytest.mark.parametrize("arm", KINDS, ids=["2R", "3R", "spatial"])
def test_toml_kinds_as_chains_have_the_same_numeric_model(arm):
    closed, general = numeric_model(arm), numeric_model(arm.chain())
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd = rng.uniform(-2, 2, arm.dof), rng.uniform(-2, 2, arm.dof)
        for name in ("mass_matrix", "gravity", "christoffel", "jacobian", "hessians"):
            assert np.allclose(getattr(closed, name)(q), getattr(general, name)(q), rtol=0, atol=1e-12), name
        assert np.allclose(closed.bias(q, qd), general.bias(q, qd), rtol=0, atol=1e-12)
        G1, P1, f1 = closed.effector_terms(q)
        G2, P2, f2 = general.effector_terms(q)
        assert np.allclose(G1, G2, atol=1e-10) and np.allclose(P1, P2, atol=1e-10) and np.allclose(f1, f2, atol=1e-12)


@pytest.mark.parametrize("arm,pose", [(ARM_2R, (sympy.pi / 6, sympy.pi / 2)),
                                      (ARM_3R, (0, sympy.pi / 2, -sympy.pi / 3))], ids=["2R", "3R"])
def test_exact_route_of_a_chain_equals_the_closed_form(arm, pose):
    closed, general = terms_at_pose(arm, pose), terms_at_pose(arm.chain(), pose)
    assert general.exact
    zero = lambda A, B: (A - B).applyfunc(sympy.simplify) == sympy.zeros(*A.shape)  # noqa: E731
    assert zero(closed.f, general.f) and zero(closed.jacobian, general.jacobian)
    assert all(zero(a, b) for a, b in zip(closed.G, general.G))
    assert all(zero(a, b) for a, b in zip(closed.P, general.P))


def test_exact_terms_agree_with_the_symbolic_chain_at_a_pose():
    chain = ARM_SPATIAL.chain()
    pose = (sympy.pi / 3, sympy.pi / 4, -sympy.pi / 2)
    M, C, f, J, H = exact_terms(chain, pose)
    eom = equations_of_motion(chain)
    subs = dict(zip(eom.q, pose))
    assert (M - eom.mass_matrix.subs(subs)).applyfunc(sympy.simplify) == sympy.zeros(3, 3)
    assert (f - eom.gravity.subs(subs)).applyfunc(sympy.simplify) == sympy.zeros(3, 1)
    assert all((a - b.subs(subs)).applyfunc(sympy.simplify) == sympy.zeros(3, 3) for a, b in zip(C, eom.christoffel))
    assert all((a - b.subs(subs)).applyfunc(sympy.simplify) == sympy.zeros(3, 3) for a, b in zip(H, eom.hessians))


# -- random chains against Pinocchio -------------------------------------------------------------------


def _d(x: float) -> str:
    return f"{x:.6f}"


def _random_urdf(rng: np.random.Generator, n: int) -> str:
    """A serial chain of n revolute joints with random axes, offsets, rpy, masses and inertias (and a fixed link)."""
    links = ['<link name="base"/>']
    joints = []
    parent = "base"
    for i in range(1, n + 1):
        # principal moments meeting the triangle inequality, in a turned inertial frame
        a, b = rng.uniform(0.01, 0.2, 2)
        c = rng.uniform(abs(a - b) + 0.005, a + b - 0.005)
        links.append(
            f'<link name="l{i}"><inertial><origin xyz="{" ".join(map(_d, rng.uniform(-0.2, 0.2, 3)))}" '
            f'rpy="{" ".join(map(_d, rng.uniform(-3, 3, 3)))}"/><mass value="{_d(rng.uniform(0.3, 4))}"/>'
            f'<inertia ixx="{_d(a)}" iyy="{_d(b)}" izz="{_d(c)}" ixy="0" ixz="0" iyz="0"/></inertial></link>')
        joints.append(
            f'<joint name="j{i}" type="revolute"><parent link="{parent}"/><child link="l{i}"/>'
            f'<origin xyz="{" ".join(map(_d, rng.uniform(-0.4, 0.4, 3)))}" rpy="{" ".join(map(_d, rng.uniform(-3, 3, 3)))}"/>'
            f'<axis xyz="{" ".join(map(_d, rng.normal(size=3)))}"/>'
            f'<limit lower="-3" upper="3" effort="10" velocity="2"/></joint>')
        parent = f"l{i}"
        if i == 2:  # a massive link on a fixed joint: merged into link 2
            links.append(f'<link name="box"><inertial><origin xyz="0.1 0 0"/><mass value="0.7"/>'
                         f'<inertia ixx="0.01" iyy="0.02" izz="0.015" ixy="0.001" ixz="0" iyz="0"/></inertial></link>')
            joints.append(f'<joint name="fix" type="fixed"><parent link="l2"/><child link="box"/>'
                          f'<origin xyz="0.05 0.02 -0.1" rpy="0.3 0.2 0.1"/></joint>')
            parent = "box"
    links.append('<link name="tool0"/>')
    joints.append(f'<joint name="flange" type="fixed"><parent link="{parent}"/><child link="tool0"/>'
                  f'<origin xyz="0.1 0.05 0.2" rpy="0.4 0 0.2"/></joint>')
    return '<robot name="random">' + "".join(links + joints) + "</robot>"


@pytest.mark.parametrize("n", [3, 4, 5, 6])
@pytest.mark.slow
def test_random_chains_equal_pinocchio(n):
    pin = pytest.importorskip("pinocchio")
    rng = np.random.default_rng(100 + n)
    effector = {3: (), 4: ["x", "y", "z", "rz"], 5: ["x", "y", "z", "rx", "rz"], 6: ()}[n]
    for trial in range(3):
        text = _random_urdf(rng, n)
        gravity = rng.normal(size=3) * 5
        chain = urdf_from_text(text, "random.urdf", gravity=[_d(g) for g in gravity], effector=effector)
        model = numeric_model(chain)
        pmodel = pin.buildModelFromXML(text)
        pmodel.gravity.linear = np.array([float(_d(g)) for g in gravity])
        data = pmodel.createData()
        tool = pmodel.getFrameId("tool0")
        assert pmodel.nq == n
        for _ in range(4):
            q, qd = rng.uniform(-3, 3, n), rng.uniform(-2, 2, n)
            M = pin.crba(pmodel, data, q)
            M = np.triu(M) + np.triu(M, 1).T
            assert np.allclose(model.mass_matrix(q), M, rtol=0, atol=1e-9)
            assert np.allclose(model.gravity(q), pin.computeGeneralizedGravity(pmodel, data, q), rtol=0, atol=1e-9)
            coriolis = pin.computeCoriolisMatrix(pmodel, data, q, qd) @ qd
            assert np.allclose(model.bias(q, qd) - model.gravity(q), coriolis, rtol=0, atol=1e-9)
            assert np.allclose(model.bias(q, qd), pin.rnea(pmodel, data, q, qd, np.zeros(n)), rtol=0, atol=1e-9)
            # the tip: its position, geometric Jacobian (world-aligned) and J̇q̇ (classical acceleration at q̈ = 0)
            pin.forwardKinematics(pmodel, data, q, qd, np.zeros(n))
            pin.updateFramePlacements(pmodel, data)
            assert np.allclose(model.tip(q), data.oMf[tool].translation, rtol=0, atol=1e-12)
            J6 = pin.computeFrameJacobian(pmodel, data, q, tool, pin.LOCAL_WORLD_ALIGNED)
            assert np.allclose(model.jacobian(q), J6[chain.rows], rtol=0, atol=1e-12)
            acc = pin.getFrameClassicalAcceleration(pmodel, data, tool, pin.LOCAL_WORLD_ALIGNED)
            Jdqd = np.concatenate([acc.linear, acc.angular])[chain.rows]
            assert np.allclose(np.einsum("j,rjk,k->r", qd, model.hessians(q), qd), Jdqd, rtol=0, atol=1e-9)


# -- Eq. 13 against finite differences ------------------------------------------------------------------


def test_eq13_terms_equal_finite_differences_of_m_and_j():
    # τ = M q̈ + c + f with q̇ = J⁻¹v, q̈ = J⁻¹(α − J̇q̇); c = Ṁq̇ − ½ ∂(q̇ᵀMq̇)/∂q and J̇ from central
    # differences of M(q) and J(q) alone, against Eq. 13's Gᵀα + vᵀPv + f.
    rng = np.random.default_rng(11)
    chain = urdf_from_text(_random_urdf(rng, 6), "random.urdf")
    model = numeric_model(chain)
    h = 1e-6
    for _ in range(3):
        q = rng.uniform(-2, 2, 6)
        G, P, f = model.effector_terms(q)
        alpha, v = rng.normal(size=6), rng.normal(size=6)
        J = model.jacobian(q)
        qd = np.linalg.solve(J, v)
        Jd = (model.jacobian(q + h * qd) - model.jacobian(q - h * qd)) / (2 * h)
        qdd = np.linalg.solve(J, alpha - Jd @ qd)
        Md = (model.mass_matrix(q + h * qd) - model.mass_matrix(q - h * qd)) / (2 * h)
        dT = np.array([qd @ (model.mass_matrix(q + h * e) - model.mass_matrix(q - h * e)) @ qd / (2 * h)
                       for e in np.eye(6)])
        tau = model.mass_matrix(q) @ qdd + Md @ qd - dT / 2 + f
        assert np.allclose(G @ alpha + np.einsum("a,iab,b->i", v, P, v) + f, tau, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize("name", ["three-dof-arm", "six-dof-arm", "spatial-arm"])
def test_the_example_urdfs_equal_pinocchio(name):
    # fixed pedestal, payload and tool frames, rpy-turned joints, a continuous joint (Pinocchio: cos, sin)
    pin = pytest.importorskip("pinocchio")
    from pathlib import Path

    from synthesis.urdf import read_urdf

    path = Path(__file__).parents[1] / "examples" / f"{name}.urdf"
    chain, pmodel = read_urdf(path), pin.buildModelFromUrdf(str(path))
    model, data = numeric_model(chain), pmodel.createData()
    rng = np.random.default_rng(7)
    for _ in range(5):
        q, qd = rng.uniform(-2, 2, chain.dof), rng.uniform(-1, 1, chain.dof)
        qp = q if pmodel.nq == chain.dof else np.concatenate([q[:-1], [np.cos(q[-1]), np.sin(q[-1])]])
        M = pin.crba(pmodel, data, qp)
        assert np.allclose(model.mass_matrix(q), np.triu(M) + np.triu(M, 1).T, rtol=0, atol=1e-9)
        assert np.allclose(model.bias(q, qd), pin.rnea(pmodel, data, qp, qd, np.zeros(chain.dof)), rtol=0, atol=1e-9)
