"""The plant: an arm's equations of motion in floats, and its transmission lines with backlash.

An arm is anything with the shape of :class:`NumericArm`: float callables
``mass_matrix(q)`` and ``bias(q, qd)`` with M(q) q̈ + h(q, q̇) = τ, and, when
it has a tip, ``tip(q)`` and ``jacobian(q)``.  :func:`numeric_model` makes one
from the dynamics stage's compiled Lagrange equations
(:func:`synthesis.dynamics.numeric_model`, Eq. 6–7, lambdified once per arm);
:func:`constant_inertia` is the follower F of the Fig. 1 train.

The lumped line model
---------------------
Every transmission line j (a column of A) joins its motor, of angle φ_j, to
the arm through one dead zone of width b_j:

* the deflection is δ_j = φ_j − (Bθ)_j with B = Aᵀ (Eq. 4);
* its torque is f_j = K_j(δ_j ∓ b_j/2) + C_j δ̇_j outside the dead zone
  |δ_j| ≤ b_j/2 and 0 inside it (a Kelvin–Voigt contact);
* the motor obeys J_j φ̈_j = ξ_j − f_j, the arm M θ̈ + h = A f (Eq. 5).

The parameters (:class:`Parameters`) are stated at the arm side of a line and
reflected through its ratio r_j = max_i |A_ij|: b_j = r_j b, K_j = K/r_j²,
C_j = C/r_j², J_j = J/r_j², ξ_min,j = ξ_min/r_j, so a conventional joint
(A = I) and a redundant line compare on equal hardware.  For the Fig. 1 train
the model is exact (two meshes on the follower, Eq. 2); for a longer line it
lumps the line's meshes into one dead zone reflected to the motor.  With
massless intermediate gear bodies, meshes m in series with play b_m and
stiffness K_m (at wheel q_m, turned ρ_m times slower than the motor) lump
into b_j = Σ ρ_m b_m and 1/K_j = Σ ρ_m²/K_m at the motor.  The per-mesh
model (:mod:`synthesis.simulate.meshes`, each mesh of the mechanism graph its
own dead zone) states that relation at the arm side, b_j = Σ b_m and
1/K_j = Σ 1/K_m, and tends to this model when one mesh dominates.

Both models show the integrator the same face: the deflections of their
contact elements (the lines here, the meshes there) are linear in the state,
δ = P y and δ̇ = V y (:attr:`Model.deflection_matrix`, :attr:`Model.rate_matrix`),
with dead zones :attr:`Model.gaps`; :meth:`Model.derivative` is ẏ and
:meth:`Model.rest_state` the state held at rest.

References
----------
Chang & Tsai 1993, Eq. 1–3 (Fig. 1 train), Eq. 4–5 (φ = Bθ, τ = Aξ),
Eq. 6–7 (Lagrange's equations of the equivalent open chain).

See Also
--------
synthesis.dynamics : the arm's equations of motion (symbolic).
synthesis.simulate.meshes : the per-mesh model.
synthesis.simulate.control : the drive torques ξ.
synthesis.simulate.integrate : the time integration of this plant.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import asdict, dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np
import sympy

from .. import dynamics
from ..dynamics import Arm, Link
from ..io import InputError

__all__ = ["Parameters", "NumericArm", "numeric_model", "constant_inertia", "default_arm", "Model", "line_ratios",
           "line_model", "dead_zone_torque", "energy"]


@dataclass(frozen=True)
class Parameters:
    """Line, motor and controller numbers, stated at the arm side of each line.

    Attributes
    ----------
    backlash : float
        Dead-zone width b, rad at the arm (1e-3 rad ≈ 3.4 arcmin).
    stiffness : float
        Mesh stiffness K, N·m/rad (2000).
    damping : float
        Mesh damping C, N·m·s/rad (2).
    motor_inertia : float
        Reflected motor and gear inertia J, kg·m² (0.01; 6e-6 kg·m² through 41:1).
    preload : float
        ξ_min of the redundant drives, N·m (0.5).
    kp, kd : float
        Computed-torque gains, 1/s² and 1/s (400 and 40: 20 rad/s, critically damped).
    line_damping : float
        The damping ratio the redundant controller gives each line's
        compliance mode √(K/J) by feeding back the line's deflection rate
        (:mod:`synthesis.simulate.control`); 0 turns it off (0.7).

    Examples
    --------
    >>> Parameters(backlash=0).stiffness
    2000.0
    """

    backlash: float = 1e-3
    stiffness: float = 2000.0
    damping: float = 2.0
    motor_inertia: float = 0.01
    preload: float = 0.5
    kp: float = 400.0
    kd: float = 40.0
    line_damping: float = 0.7

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value < 0:
                raise InputError(f"parameter {name} must be a finite number >= 0, got {value!r}")
        if self.stiffness == 0 or self.motor_inertia == 0:
            raise InputError("parameters stiffness and motor_inertia must be positive")


@dataclass(frozen=True, eq=False)
class NumericArm:
    """An arm's equations of motion as float callables: M(q) q̈ + h(q, q̇) = τ.

    Attributes
    ----------
    dof : int
    mass_matrix : callable q -> (n × n) array
    bias : callable (q, q̇) -> (n,) array, the velocity and gravity terms h = c + f
    tip : callable q -> array, or None for an arm without an end point
    jacobian : callable q -> array, or None
    """

    dof: int
    mass_matrix: Callable
    bias: Callable
    tip: Callable | None = None
    jacobian: Callable | None = None


def numeric_model(arm: Arm) -> NumericArm:
    """Lagrange's equations of an arm (Eq. 6–7) as numpy callables: the dynamics stage's compiled model.

    The functions are :func:`synthesis.dynamics.numeric_model`'s (lambdified
    once per arm and cached there); this keeps the part the plant uses.

    Examples
    --------
    The textbook 2R arm of point masses at the link ends:

    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, 0))
    >>> model = numeric_model(arm)
    >>> model.mass_matrix([0.0, 0.0]).tolist(), (model.bias([0.0, np.pi / 2], [1.0, 0.0]) + 0.0).tolist()
    ([[5.0, 2.0], [2.0, 1.0]], [0.0, 1.0])
    >>> model.tip([0.0, 0.0]).tolist()
    [2.0, 0.0]
    """
    model = dynamics.numeric_model(arm)
    return NumericArm(arm.dof, model.mass_matrix, model.bias, model.tip, model.jacobian)


#: The inertia of the Fig. 1 follower, kg m² (:func:`constant_inertia`).
FOLLOWER_INERTIA = 0.05


def constant_inertia(inertia: float = FOLLOWER_INERTIA) -> NumericArm:
    """A 1-DOF body of constant inertia and no end point: the follower F of Fig. 1.

    >>> body = constant_inertia(0.05)
    >>> body.mass_matrix([0.0]).tolist(), body.bias([0.0], [1.0]).tolist(), body.tip
    ([[0.05]], [0.0], None)
    """
    return NumericArm(1, lambda q: np.array([[inertia]]), lambda q, qd: np.zeros(1))


def default_arm(dof: int) -> Arm:
    """The arm simulated when a spec has no ``[arm]`` table: 2R, horizontal, uniform links.

    Links of 0.3 m, 1.5 kg and 0.25 m, 1.0 kg, centres of mass at mid-length,
    I = m l²/12, no gravity.  Only n = 2 has a default (n = 1 is the train's
    follower, :func:`constant_inertia`).

    >>> default_arm(2).links[1].inertia
    (1/192,)
    """
    if dof != 2:
        raise InputError(f"simulation has default arms for 1 and 2 joints, not {dof}: give the spec an [arm] table")
    links = tuple(Link(length, mass, length / 2, (mass * length**2 / 12,))
                  for length, mass in ((sympy.Rational(3, 10), sympy.Rational(3, 2)), (sympy.Rational(1, 4), 1)))
    return Arm("planar", links, (0, 0))


@dataclass(frozen=True, eq=False)
class Model:
    """An arm and its transmission lines, in floats at each line's motor side.

    Attributes
    ----------
    arm : NumericArm
    structure_matrix : sympy.ImmutableMatrix, the exact A (n × k) the drives act through
    ratios : tuple of sympy numbers, r_j = max_i |A_ij|
    A : numpy array, A in floats
    backlash, stiffness, damping, inertia : numpy arrays of k line values (motor side)
    integrator : str, the ``solve_ivp`` method used on it (RK45)
    """

    arm: NumericArm
    structure_matrix: sympy.ImmutableMatrix
    ratios: tuple
    A: np.ndarray
    backlash: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    inertia: np.ndarray
    integrator: ClassVar[str] = "RK45"

    @cached_property
    def deflection_matrix(self) -> np.ndarray:
        """P with δ = P y: δ_j = φ_j − (Aᵀθ)_j, one row per contact element (here the k lines)."""
        n, k = self.A.shape
        return np.hstack([-self.A.T, np.zeros((k, n)), np.eye(k), np.zeros((k, k))])

    @cached_property
    def rate_matrix(self) -> np.ndarray:
        """V with δ̇ = V y."""
        n, k = self.A.shape
        return np.hstack([np.zeros((k, n)), -self.A.T, np.zeros((k, k)), np.eye(k)])

    @property
    def gaps(self) -> np.ndarray:
        """The dead-zone width of each contact element (motor side)."""
        return self.backlash

    @property
    def arm_scale(self) -> np.ndarray:
        """What turns an element's deflection rate into rad/s at the arm: 1/r_j."""
        return 1.0 / self.ratio_floats()

    @property
    def element_lines(self) -> tuple[int, ...]:
        """The 0-based line of each contact element: each line is one element."""
        return tuple(range(self.A.shape[1]))

    def line_torques(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Line torques f (k, or k × samples) and deflections δ of states y, at the motors.

        >>> m = line_model([[-2, -3]], constant_inertia(), Parameters(damping=0))
        >>> f, delta = m.line_torques(np.array([0.0, 0.0, 0.003, 0.0, 0.0, 0.0]))
        >>> f.round(6).tolist(), delta.tolist()
        ([1.0, 0.0], [0.003, 0.0])
        """
        delta, rate = self.deflection_matrix @ y, self.rate_matrix @ y
        return dead_zone_torque(delta, rate, self.backlash, self.stiffness, self.damping), delta

    contact_torques = line_torques

    def derivative(self, y: np.ndarray, xi: np.ndarray, M: np.ndarray, h: np.ndarray) -> np.ndarray:
        """ẏ of M θ̈ = A f − h, J φ̈ = ξ − f (module docstring), given M(θ) and h(θ, θ̇) at y."""
        n, k = self.A.shape
        f, _ = self.line_torques(y)
        qdd = np.linalg.solve(M, self.A @ f - h)
        return np.concatenate([y[n:2 * n], qdd, y[2 * n + k:], (xi - f) / self.inertia])

    def rest_state(self, theta, xi) -> np.ndarray:
        """The state at rest at θ with motor torques ξ held: each line deflected to carry ξ_j.

        >>> line_model([[-2, -3]], constant_inertia()).rest_state([0.0], np.array([1.0, 1.0])).round(6).tolist()
        [0.0, 0.0, 0.003, 0.006, 0.0, 0.0]
        """
        xi = np.asarray(xi, dtype=float)
        delta = np.sign(xi) * self.backlash / 2 + xi / self.stiffness
        n, k = self.A.shape
        theta = np.asarray(theta, dtype=float)
        return np.concatenate([theta, np.zeros(n), self.A.T @ theta + delta, np.zeros(k)])

    def ratio_floats(self) -> np.ndarray:
        """r_j in floats."""
        return np.array([float(r) for r in self.ratios])


def dead_zone_torque(delta: np.ndarray, rate: np.ndarray, backlash: np.ndarray, stiffness: np.ndarray,
                     damping: np.ndarray) -> np.ndarray:
    """The Kelvin–Voigt contact torque K(δ ∓ b/2) + C δ̇ outside the dead zone |δ| ≤ b/2, 0 inside.

    ``delta`` and ``rate`` are (elements,) or (elements × samples); the
    parameters one value per element.

    >>> dead_zone_torque(np.array([0.002, 0.0005, -0.002]), np.zeros(3), np.full(3, 0.002), np.full(3, 1000.0),
    ...                  np.zeros(3)).round(9).tolist()
    [1.0, 0.0, -1.0]
    """
    half, K, C = np.asarray(backlash) / 2, np.asarray(stiffness), np.asarray(damping)
    if np.ndim(delta) > 1:  # one value per element, along every sample
        shape = (len(half),) + (1,) * (np.ndim(delta) - 1)
        half, K, C = half.reshape(shape), K.reshape(shape), C.reshape(shape)
    # δ − clip(δ, −b/2, b/2): δ − b/2 above the dead zone, δ + b/2 below it, 0 inside
    spring = delta - np.minimum(np.maximum(delta, -half), half)
    return K * spring + np.where(np.abs(delta) > half, C * rate, 0.0)


def line_ratios(A: sympy.Matrix) -> tuple:
    """r_j = max_i |A_ij|, the ratio through which line j's parameters are reflected.

    >>> line_ratios(sympy.Matrix([[2, -3], [1, 0]]))
    (2, 3)
    """
    return tuple(max(abs(x) for x in A.col(j)) for j in range(A.cols))


def line_model(A, arm: NumericArm, parameters: Parameters = Parameters()) -> Model:
    """The float model of an arm driven through the columns of A (module docstring).

    Examples
    --------
    Eq. 17's arm: the lines' ratios and motor-side dead zones.

    >>> from sympy import Rational as R
    >>> m = line_model([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]], numeric_model(default_arm(2)))
    >>> m.ratios, m.backlash.round(5).tolist()
    ((1024/25, 1024/25, 24), [0.04096, 0.04096, 0.024])
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if n != arm.dof:
        raise InputError(f"the structure matrix has {n} joints but the arm has {arm.dof}")
    ratios = line_ratios(A)
    if any(r == 0 for r in ratios):
        raise InputError("a column of the structure matrix is zero: that drive moves nothing")
    r = np.array([float(x) for x in ratios])
    p = parameters
    return Model(arm, A, ratios, np.array(A.tolist(), dtype=float), p.backlash * r,
                 p.stiffness / r**2, p.damping / r**2, p.motor_inertia / r**2)


def energy(model: Model, states: np.ndarray) -> np.ndarray:
    """Kinetic plus spring energy of states (columns): ½θ̇ᵀMθ̇ + ½ΣJφ̇² + ½ΣK·spring².

    For an arm without gravity this is the whole energy, conserved when the
    lines are undamped and the drives idle.

    Examples
    --------
    >>> m = line_model([[-2, -3]], constant_inertia(0.05))
    >>> round(float(energy(m, np.array([0.0, 2.0, 0.0, 0.0, -4.0, -6.0]))[0]), 6)
    0.14
    """
    states = np.asarray(states, dtype=float).reshape(len(states), -1)
    n, k = model.A.shape
    half = (model.backlash / 2)[:, None]
    delta = states[2 * n:2 * n + k] - model.A.T @ states[:n]
    spring = np.maximum(np.abs(delta) - half, 0.0)
    kinetic = np.array([s[n:2 * n] @ model.arm.mass_matrix(s[:n]) @ s[n:2 * n] for s in states.T])
    return 0.5 * kinetic + 0.5 * (model.inertia[:, None] * states[2 * n + k:] ** 2).sum(0) \
        + 0.5 * (model.stiffness[:, None] * spring**2).sum(0)
