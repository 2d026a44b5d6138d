"""Arm dynamics seen from the end-effector (Sec. 4, Eq. 6–14).

The joint torques τ are the generalised active forces of the equivalent
open-loop chain (Eq. 6–10), so the arm's dynamics are those of a serial chain
driven by τ.  This module holds two arm models, derives Lagrange's equations
with sympy (Eq. 6–7) and rewrites them in end-effector terms (Eq. 13):

    τ_i = G_iᵀ α + vᵀ P_i v + f_i,   θ̇ = J⁻¹ v,   θ̈ = J⁻¹ (α − J̇ θ̇).

Models (the end-effector vector ``x`` whose rates are v and α):

``planar``
    a serial nR arm moving in a plane, n = 2 or 3, all axes normal to the
    plane.  For n = 2, x is the tip position (x, y); for n = 3, x is the tip
    position and the orientation φ = θ₁ + θ₂ + θ₃ of the last link, so v
    mixes a linear and an angular rate (weigh them with W_v, W_a).
``spatial``
    the waist–shoulder–elbow 3-DOF arm of Fig. 5: axis 1 vertical, axes 2
    and 3 horizontal and parallel; x is the 3-D tip position.  Link 1 is the
    turret, its ``length`` the height of the shoulder above the base.

Link parameters: ``length`` (joint to next joint, or to the tip), ``mass``,
``com`` (distance of the centre of mass from the link's joint, along the
link) and ``inertia`` about the centre of mass.  Planar: one moment about the
axis normal to the plane.  Spatial: the principal moments
(I_x, I_y, I_z) in the link frame, x along the link, z along the joint axis
(for the turret, x is the vertical waist axis, so only I_x acts).
Angles are measured from the horizontal (planar: from the base x axis; the
shoulder angle θ₂ from the horizontal, the elbow angle θ₃ relative to link 2).
Gravity is a base-frame vector: planar (g_x, g_y), spatial (g_x, g_y, g_z);
``[0, -9.81]`` for a vertical planar arm, ``[0, 0]`` for a horizontal one.

Poses come in radians, exactly: ``[0.5, "pi/3"]`` is (1/2, π/3).
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass

import numpy as np
import sympy

from .io import InputError, parse_number

__all__ = [
    "Link",
    "Arm",
    "arm_from_table",
    "Dynamics",
    "equations_of_motion",
    "EffectorTerms",
    "effector_terms",
    "numeric_effector_terms",
]

_KINDS = {"planar": (2, 3), "spatial": (3,)}


@dataclass(frozen=True)
class Link:
    """One rigid link of a serial arm.

    Attributes
    ----------
    length, mass, com : sympy.Expr
        Joint-to-joint length, mass, distance of the centre of mass from the
        link's joint along the link.
    inertia : tuple of sympy.Expr
        About the centre of mass: one moment (planar) or the principal
        moments (I_x, I_y, I_z) in the link frame (spatial).
    limits : tuple of sympy.Expr
        The joint's range (lower, upper) in radians, for workspace sweeps.
    """

    length: sympy.Expr
    mass: sympy.Expr
    com: sympy.Expr
    inertia: tuple
    limits: tuple = (-sympy.pi, sympy.pi)


@dataclass(frozen=True)
class Arm:
    """A serial arm: its kind (``planar`` or ``spatial``), links and gravity.

    Examples
    --------
    >>> arm = Arm("planar", (Link(1, 2, "1/2", (0,)), Link(1, 1, "1/2", (0,))), (0, -10))
    >>> arm.dof, arm.links[0].com
    (2, 1/2)
    """

    kind: str
    links: tuple
    gravity: tuple

    def __post_init__(self):
        fix = lambda xs: tuple(sympy.sympify(x, rational=True) for x in xs)  # noqa: E731
        links = tuple(
            Link(*fix((l.length, l.mass, l.com)), fix(l.inertia), fix(l.limits)) for l in self.links
        )
        object.__setattr__(self, "links", links)
        object.__setattr__(self, "gravity", fix(self.gravity))
        if self.kind not in _KINDS:
            raise InputError(f"arm type must be one of {', '.join(_KINDS)}, got {self.kind!r}")
        if self.dof not in _KINDS[self.kind]:
            sizes = " or ".join(map(str, _KINDS[self.kind]))
            raise InputError(f"a {self.kind} arm has {sizes} links, got {self.dof}")

    @property
    def dof(self) -> int:
        """The number of joints n."""
        return len(self.links)


_ARM_KEYS = {"type", "gravity", "links"}
_LINK_KEYS = {"length", "mass", "com", "inertia", "limits"}


def _real(value, what: str, *, positive=False, nonnegative=False) -> sympy.Expr:
    x = parse_number(value, what)
    if x.free_symbols or not x.is_real:
        raise InputError(f"{what} must be a real number, got {value!r}")
    if positive and not x.is_positive:
        raise InputError(f"{what} must be positive, got {x}")
    if nonnegative and x.is_negative:
        raise InputError(f"{what} must not be negative, got {x}")
    return x


def _vector(value, size: int, what: str, **sign) -> tuple:
    if not isinstance(value, list) or len(value) != size:
        raise InputError(f"{what} must be a list of {size} numbers")
    return tuple(_real(x, f"{what}[{i}]", **sign) for i, x in enumerate(value))


def _link_from_table(table, kind: str, where: str) -> Link:
    if not isinstance(table, dict):
        raise InputError(f"{where} must be a table")
    unknown = sorted(set(table) - _LINK_KEYS)
    if unknown:
        raise InputError(f"{where}: unknown key {unknown[0]!r} (allowed: {', '.join(sorted(_LINK_KEYS))})")
    missing = sorted(_LINK_KEYS - {"limits"} - set(table))
    if missing:
        raise InputError(f"{where}: missing key {missing[0]!r}")
    length = _real(table["length"], f"{where}.length", positive=True)
    mass = _real(table["mass"], f"{where}.mass", nonnegative=True)
    com = _real(table["com"], f"{where}.com")
    if kind == "planar":
        inertia = (_real(table["inertia"], f"{where}.inertia", nonnegative=True),)
    else:
        inertia = _vector(table["inertia"], 3, f"{where}.inertia", nonnegative=True)
    limits = _vector(table.get("limits", ["-pi", "pi"]), 2, f"{where}.limits")
    if not limits[0] < limits[1]:
        raise InputError(f"{where}.limits must be [lower, upper] with lower < upper")
    return Link(length, mass, com, inertia, limits)


def arm_from_table(table: dict, source: str) -> Arm:
    """An :class:`Arm` from the ``[arm]`` table of a mechanism spec, strictly.

    Keys: ``type`` (``"planar"`` or ``"spatial"``), ``gravity`` (a base-frame
    vector of 2 or 3 numbers), ``links`` (an array of tables with
    ``length``, ``mass``, ``com``, ``inertia`` and optional ``limits``, the
    joint range in radians, default [-pi, pi]).  Numbers may be decimals,
    ``"p/q"`` strings or expressions such as ``"pi/2"``; all are kept exact.

    Parameters
    ----------
    table : dict
        The parsed ``[arm]`` table.
    source : str
        Where it came from, for messages (a file name).

    Raises
    ------
    InputError
        Naming the key: an unknown or missing key, a value of the wrong type
        or sign.

    Examples
    --------
    >>> link = {"length": 0.3, "mass": 1, "com": 0.15, "inertia": 0.0075}
    >>> arm = arm_from_table({"type": "planar", "gravity": [0, -9.81], "links": [link, link]}, "spec.toml")
    >>> arm.links[0].length, arm.gravity
    (3/10, (0, -981/100))
    >>> arm_from_table({"type": "planar", "mass": 1}, "spec.toml")
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: spec.toml: [arm]: unknown key 'mass' (allowed: gravity, links, type)
    """
    try:
        if not isinstance(table, dict):
            raise InputError("[arm] must be a table")
        unknown = sorted(set(table) - _ARM_KEYS)
        if unknown:
            raise InputError(f"[arm]: unknown key {unknown[0]!r} (allowed: {', '.join(sorted(_ARM_KEYS))})")
        missing = sorted(_ARM_KEYS - set(table))
        if missing:
            raise InputError(f"[arm]: missing key {missing[0]!r}")
        kind = table["type"]
        if kind not in _KINDS:
            raise InputError(f"[arm].type must be one of {', '.join(map(repr, _KINDS))}, got {kind!r}")
        links = table["links"]
        if not isinstance(links, list) or not links:
            raise InputError("[arm].links must be a non-empty array of tables")
        links = tuple(_link_from_table(t, kind, f"[arm].links[{i}]") for i, t in enumerate(links))
        gravity = _vector(table["gravity"], 2 if kind == "planar" else 3, "[arm].gravity")
        return Arm(kind, links, gravity)
    except InputError as err:
        raise InputError(f"{source}: {err}") from None


@dataclass(frozen=True)
class Dynamics:
    """Lagrange's equations of an arm and its end-effector kinematics, in q.

    τ = M(q) q̈ + c(q, q̇) + f(q) with c_i = q̇ᵀ C_i q̇ (Eq. 6–7), and the
    end-effector vector x(q) with J = ∂x/∂q and J̇ = Σ_k (∂J/∂q_k) q̇_k.

    Attributes
    ----------
    q, qd : tuple of sympy.Symbol
        Joint angles and rates.
    mass_matrix : sympy.ImmutableMatrix
        M(q), n × n.
    christoffel : tuple of sympy.ImmutableMatrix
        C_i, symmetric n × n: the Christoffel symbols of the first kind.
    velocity_terms : sympy.ImmutableMatrix
        c(q, q̇), n × 1.
    gravity : sympy.ImmutableMatrix
        f(q) = ∂V/∂q, n × 1.
    position : sympy.ImmutableMatrix
        x(q), n × 1.
    jacobian, jacobian_rate : sympy.ImmutableMatrix
        J(q) and J̇(q, q̇).
    hessians : tuple of sympy.ImmutableMatrix
        ∂²x_r/∂q², so that (J̇ q̇)_r = q̇ᵀ (∂²x_r/∂q²) q̇.
    """

    q: tuple
    qd: tuple
    mass_matrix: sympy.ImmutableMatrix
    christoffel: tuple
    velocity_terms: sympy.ImmutableMatrix
    gravity: sympy.ImmutableMatrix
    position: sympy.ImmutableMatrix
    jacobian: sympy.ImmutableMatrix
    jacobian_rate: sympy.ImmutableMatrix
    hessians: tuple


def _levers(links: tuple, q: tuple) -> tuple[list, list]:
    """A chain of links in one plane: absolute angles φ_a = q_1 + … + q_a and lever arms.

    Link i's centre of mass lies at Σ_{a ≤ i} r_ia (cos φ_a, sin φ_a) from
    the chain's base, with r_ia = l_a for a < i and r_ii = c_i.
    """
    phi = list(itertools.accumulate(q))
    levers = [[links[a].length if a < i else links[i].com for a in range(i + 1)] for i in range(len(links))]
    return phi, levers


def _chain_mass_matrix(links: tuple, q: tuple, normal_inertia) -> sympy.Matrix:
    """M of a planar chain in closed form: ∂p_i/∂q_k = Σ_{a ≥ k} r_ia (−sin φ_a, cos φ_a), so

    M_kl = Σ_{i ≥ k, l} (m_i Σ_{a=k..i} Σ_{b=l..i} r_ia r_ib cos(φ_a − φ_b) + I_i).
    """
    phi, levers = _levers(links, q)
    m = len(links)
    M = sympy.zeros(m, m)
    for i, link in enumerate(links):
        r = levers[i]
        for k in range(i + 1):
            for l in range(i + 1):
                dots = sum(r[a] * r[b] * sympy.cos(phi[a] - phi[b]) for a in range(k, i + 1) for b in range(l, i + 1))
                M[k, l] += link.mass * dots + normal_inertia(link)
    return M


def _planar_model(arm: Arm, q: tuple):
    """M, the potential V and x for the planar nR arm (all axes normal to the plane)."""
    phi, levers = _levers(arm.links, q)
    gx, gy = arm.gravity
    M = _chain_mass_matrix(arm.links, q, lambda link: link.inertia[0])
    V = -sum(
        link.mass * sum(ri * (gx * sympy.cos(pa) + gy * sympy.sin(pa)) for ri, pa in zip(r, phi))
        for link, r in zip(arm.links, levers)
    )
    tip = [sum(l.length * sympy.cos(pa) for l, pa in zip(arm.links, phi)), sum(l.length * sympy.sin(pa) for l, pa in zip(arm.links, phi))]
    return M, V, sympy.Matrix(tip + ([phi[-1]] if arm.dof == 3 else []))


def _spatial_model(arm: Arm, q: tuple):
    """M, V and x for the waist–shoulder–elbow arm of Fig. 5.

    Links 2 and 3 form a planar chain in the vertical plane that turns with
    the waist; a point at radius ρ and height z in it moves at
    ρ̇² + ż² + ρ² q̇₁², and a link's rate in its own frame (x along the link,
    z the joint axis) is (q̇₁ sin φ, q̇₁ cos φ, φ̇).  So M splits: the
    chain's planar M (moments I_z) for q₂, q₃, no coupling to the waist, and

        M_11 = I_x,1 + Σ_i (m_i ρ_i² + I_x,i sin² φ_i + I_y,i cos² φ_i).
    """
    turret, chain = arm.links[0], arm.links[1:]
    phi, levers = _levers(chain, q[1:])
    h = turret.length
    rho = [sum(ri * sympy.cos(pa) for ri, pa in zip(r, phi)) for r in levers]
    z = [h + sum(ri * sympy.sin(pa) for ri, pa in zip(r, phi)) for r in levers]
    M = sympy.diag(0, _chain_mass_matrix(chain, q[1:], lambda link: link.inertia[2]))
    M[0, 0] = turret.inertia[0] + sum(
        link.mass * ri**2 + link.inertia[0] * sympy.sin(pa) ** 2 + link.inertia[1] * sympy.cos(pa) ** 2
        for link, ri, pa in zip(chain, rho, phi)
    )
    gx, gy, gz = arm.gravity
    V = -turret.mass * gz * turret.com - sum(
        link.mass * (ri * (gx * sympy.cos(q[0]) + gy * sympy.sin(q[0])) + gz * zi) for link, ri, zi in zip(chain, rho, z)
    )
    reach = sum(l.length * sympy.cos(pa) for l, pa in zip(chain, phi))
    height = h + sum(l.length * sympy.sin(pa) for l, pa in zip(chain, phi))
    return M, V, sympy.Matrix([reach * sympy.cos(q[0]), reach * sympy.sin(q[0]), height])


@functools.cache
def equations_of_motion(arm: Arm) -> Dynamics:
    """Lagrange's equations (Eq. 6–7) and the end-effector kinematics of an arm.

    M from the kinetic energy in closed form (the dot products of the
    centre-of-mass Jacobians are cos(φ_a − φ_b) by construction, so no
    trigonometric simplification is needed); the velocity terms
    c_i = Σ_jk Γ_ijk q̇_j q̇_k with Γ_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j −
    ∂M_jk/∂q_i); gravity f = ∂V/∂q with V = −Σ m gᵀ p_c.  Derived once per
    arm in a process (the result is cached; :class:`Arm` is a frozen value).

    Parameters
    ----------
    arm : Arm
        Its parameters may be numbers or sympy symbols.

    Returns
    -------
    Dynamics

    Examples
    --------
    A 2R arm of point masses at the link ends, in a horizontal plane:

    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, 0))
    >>> eom = equations_of_motion(arm)
    >>> eom.mass_matrix
    Matrix([
    [2*cos(q2) + 3, cos(q2) + 1],
    [  cos(q2) + 1,           1]])
    >>> eom.velocity_terms.T
    Matrix([[-2*qd1*qd2*sin(q2) - qd2**2*sin(q2), qd1**2*sin(q2)]])
    """
    n = arm.dof
    q = sympy.symbols(f"q1:{n + 1}", real=True)
    qd = sympy.symbols(f"qd1:{n + 1}", real=True)
    M, V, x = (_planar_model if arm.kind == "planar" else _spatial_model)(arm, q)
    M = M.applyfunc(sympy.expand)
    christoffel = tuple(
        sympy.ImmutableMatrix(
            n, n, lambda j, k: sympy.expand((M[i, j].diff(q[k]) + M[i, k].diff(q[j]) - M[j, k].diff(q[i])) / 2)
        )
        for i in range(n)
    )
    qdv = sympy.Matrix(qd)
    c = sympy.Matrix([sympy.expand((qdv.T * C * qdv)[0]) for C in christoffel])
    f = sympy.Matrix([sympy.expand(V.diff(qi)) for qi in q])
    J = x.jacobian(q)
    hessians = tuple(sympy.ImmutableMatrix(sympy.hessian(xr, q)) for xr in x)
    Jd = sum((J.diff(qk) * qdk for qk, qdk in zip(q, qd)), sympy.zeros(n, n))
    return Dynamics(
        q, qd, sympy.ImmutableMatrix(M), christoffel, sympy.ImmutableMatrix(c), sympy.ImmutableMatrix(f),
        sympy.ImmutableMatrix(x), sympy.ImmutableMatrix(J), sympy.ImmutableMatrix(Jd), hessians,
    )


@dataclass(frozen=True)
class EffectorTerms:
    """Eq. 13 at one pose: τ_i = G_iᵀ α + vᵀ P_i v + f_i.

    Attributes
    ----------
    pose : tuple of sympy.Expr
        The joint angles.
    G : tuple of sympy.ImmutableMatrix
        G_i, n × 1 each: row i of M J⁻¹.
    P : tuple of sympy.ImmutableMatrix
        P_i, n × n each, symmetric (only vᵀ P_i v is defined by Eq. 13, so
        the symmetric one is chosen): J⁻ᵀ (C_i − Σ_r (M J⁻¹)_ir ∂²x_r/∂q²) J⁻¹.
    f : sympy.ImmutableMatrix
        f_i, n × 1: the gravity torques.
    jacobian : sympy.ImmutableMatrix
        J at the pose.
    """

    pose: tuple
    G: tuple
    P: tuple
    f: sympy.ImmutableMatrix
    jacobian: sympy.ImmutableMatrix


def _pose(dyn: Dynamics, pose) -> tuple:
    if isinstance(pose, str) or not hasattr(pose, "__len__") or len(pose) != len(dyn.q):
        raise InputError(f"the pose must be a list of {len(dyn.q)} joint angles")
    return tuple(parse_number(x, f"pose entry {i}") for i, x in enumerate(pose, 1))


def _tidy(e):
    """Tidy an exact value: a rational function in stand-ins, or a number with rationalised radicals."""
    if e.free_symbols:
        return sympy.factor(sympy.cancel(e))
    return sympy.radsimp(sympy.expand(e))


def _trig_values(q: tuple):
    """Values for sin q_i, cos q_i at the pose; opaque symbols where they are transcendental."""
    values, back = {}, {}
    for i, qi in enumerate(q, 1):
        for fn, name in ((sympy.sin, "s"), (sympy.cos, "c")):
            value = fn(qi)
            if value.has(sympy.sin, sympy.cos) or value.free_symbols:
                stand_in = sympy.Dummy(f"{name}{i}")
                back[stand_in] = value
                value = stand_in
            values[fn] = values.get(fn, ()) + (value,)
    return values, back


def effector_terms(dyn: Dynamics, pose) -> EffectorTerms:
    """G_i, P_i and f_i of Eq. 13 at a pose, exactly (symbolic parameters stay).

    From θ̇ = J⁻¹ v and θ̈ = J⁻¹ (α − J̇ θ̇) in τ = M θ̈ + c + f.

    Parameters
    ----------
    dyn : Dynamics
    pose : sequence
        The n joint angles in radians (numbers, ``"pi/3"``, or symbols).

    Raises
    ------
    InputError
        At a singular pose (det J = 0), or a pose of the wrong length.

    Examples
    --------
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> terms = effector_terms(equations_of_motion(arm), [0, "pi/2"])
    >>> terms.G[0].T, terms.f.T
    (Matrix([[-1, 2]]), Matrix([[20, 0]]))
    >>> effector_terms(equations_of_motion(arm), [0, 0])
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: singular pose q = (0, 0): the end-effector Jacobian has det J = 0
    """
    q = _pose(dyn, pose)
    values, back = _trig_values(q)
    to = {fn(qi): v for fn in (sympy.sin, sympy.cos) for qi, v in zip(dyn.q, values[fn])}
    to.update(zip(dyn.q, q))

    def at(m):
        return m.applyfunc(sympy.expand_trig).subs(to)

    J = at(dyn.jacobian).applyfunc(_tidy)
    if _tidy(J.det()) == 0:
        raise InputError(f"singular pose q = {q}: the end-effector Jacobian has det J = 0")
    Jinv = J.inv().applyfunc(_tidy)
    MJ = (at(dyn.mass_matrix) * Jinv).applyfunc(_tidy)
    n = len(q)
    G, P = [], []
    for i in range(n):
        G.append(sympy.ImmutableMatrix(MJ[i, :].T))
        K = at(dyn.christoffel[i]) - sum((MJ[i, r] * at(dyn.hessians[r]) for r in range(n)), sympy.zeros(n, n))
        P.append(sympy.ImmutableMatrix((Jinv.T * K * Jinv).applyfunc(_tidy)))
    f = at(dyn.gravity).applyfunc(_tidy)
    G, P, f, J = ([sympy.ImmutableMatrix(m.subs(back)) for m in ms] for ms in (G, P, [f], [J]))
    return EffectorTerms(q, tuple(G), tuple(P), f[0], J[0])


def numeric_effector_terms(dyn: Dynamics):
    """A fast numeric form of :func:`effector_terms` for sweeps: q ↦ (G, P, f).

    Returns a function of a pose (a float sequence) giving numpy arrays: G
    (n × n, row i is G_iᵀ), P (n × n × n, P[i] = P_i) and f (n,).  It raises
    :class:`InputError` where the Jacobian is singular to working precision.

    Raises
    ------
    InputError
        When the arm has symbolic parameters.

    Examples
    --------
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> G, P, f = numeric_effector_terms(equations_of_motion(arm))([0.0, np.pi / 2])
    >>> G.round(12).tolist(), f.round(12).tolist()
    ([[-1.0, 2.0], [-1.0, 0.0]], [20.0, 0.0])
    """
    free = set().union(*(e.free_symbols for e in (dyn.mass_matrix, dyn.gravity, dyn.position))) - set(dyn.q)
    if free:
        raise InputError(f"numeric dynamics need numeric arm parameters; free symbols: {sorted(map(str, free))}")
    q = dyn.q
    parts = sympy.lambdify(
        [q], [dyn.mass_matrix, sympy.Array([C.tolist() for C in dyn.christoffel]), dyn.gravity, dyn.jacobian, sympy.Array([H.tolist() for H in dyn.hessians])], "numpy"
    )

    def terms(pose):
        M, C, f, J, H = (np.asarray(a, dtype=float) for a in parts(np.asarray(pose, dtype=float)))
        if np.linalg.cond(J) > 1e10:
            raise InputError(f"singular pose q = {tuple(pose)}: the end-effector Jacobian is singular")
        Jinv = np.linalg.inv(J)
        MJ = M @ Jinv
        K = C - np.einsum("ir,rkl->ikl", MJ, H)
        return MJ, np.einsum("ka,ikl,lb->iab", Jinv, K, Jinv), f.reshape(-1)

    return terms
