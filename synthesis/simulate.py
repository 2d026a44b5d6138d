"""Time-domain simulation of backlash, and redundant-drive control that keeps the meshes loaded.

The seed paper ends with the controller it plans (computed position and
computed torque, Sec. 7); the follow-up experiment reports that redundant
drives improved the 2-DOF arm's repeatability by an order of magnitude.  This
module shows the principle in simulation.  A time-domain simulation is float
work by nature: the exact structure matrix A, its pseudo-inverse A⁺ and its
null vector μ are computed once in sympy (:mod:`synthesis.statics`) and then
evaluated in numpy floats inside scipy's ``solve_ivp``.

The model
---------
Every transmission line j (a column of A) joins its motor, of angle φ_j, to
the arm, of joint angles θ, through one dead zone of width b_j:

* the line's deflection is δ_j = φ_j − (Bθ)_j with B = Aᵀ (Eq. 4), the motor
  angle minus the angle it should have;
* its torque is f_j = K_j(δ_j − b_j/2) + C_j δ̇_j for δ_j > b_j/2,
  K_j(δ_j + b_j/2) + C_j δ̇_j for δ_j < −b_j/2, and 0 inside the dead zone
  (a linear spring–damper contact, Kelvin–Voigt);
* the motor obeys J_j φ̈_j = ξ_j − f_j, the arm M(θ)θ̈ + h(θ, θ̇) = A f (the
  joint torques of the line torques, Eq. 5).

For the 1-DOF train of Fig. 1 this is exact: drive gears D1 and D2 each mesh
the follower F through its own dead zone, two meshes (A = [−N_F/N_1,
−N_F/N_2], Eq. 2).  For the 2-DOF arm of Eq. 16/17 the meshes of a line are
lumped into one equivalent dead zone reflected to the motor side.

The parameters (:class:`Parameters`) are stated at the arm side of a line and
reflected through its ratio r_j = max_i |A_ij|: b_j = r_j b, K_j = K/r_j²,
C_j = C/r_j², J_j = J/r_j², ξ_min,j = ξ_min/r_j.  So a conventional joint
(A = I, r = 1) and a redundant line of ratio 40.96 have the same play,
stiffness and reflected motor inertia as seen from the arm, and the two
controllers are compared on equal hardware.

Controllers
-----------
Both use the computed-torque law on the measured arm state (joint encoders),
τ = M̄(θ)(θ̈_d + K_d ė + K_p e) + h(θ, θ̇), with M̄ = M + A diag(J) Aᵀ the
rigid-model inertia including the reflected motors.

* conventional: one bidirectional drive per joint, A = I, ξ = τ;
* redundant: k = n + 1 unidirectional drives, ξ = A⁺τ + λμ (Eq. 11) with the
  least λ that keeps every ξ_j ≥ ξ_min,j (DESIGN.md §4), μ > 0 after the sign
  normalisation of Eq. 17.

The mesh torque is f_j = ξ_j − J_j φ̈_j, not ξ_j: the allocation keeps the
motor torques at ξ_min or more, and the meshes stay loaded while the line
torques do not undershoot by more than ξ_min.  They can: the motor inertia
on the line stiffness is a lightly damped mode (√(K/J) ≈ 447 rad/s, damping
ratio ≈ 0.22 with the defaults), excited where the least-λ allocation kinks
(the drive at the preload changes) and at the jerk steps that end each
quintic move.  A fast move (0.5 rad in 0.15 s) then unloads the meshes at
ξ_min = 0.5 N·m, not at 2 N·m; stiffer or better damped lines shrink the
undershoot.  Allocating the line torques instead and feeding the motor
inertia forward was tried and barely helps (the undershoot falls from 0.24 to
0.13 N·m), so it is not used; active damping of that mode is not modelled.

Outputs (:class:`Simulation`): the tracking error over time, the contact
losses per line (δ_j leaves the contact side for the dead zone), the impact
velocities (|δ̇_j|/r_j, arm side, when contact is regained), the range of each
line's torque, and repeatability: the spread of the end positions over
point-to-point moves that reach the goal alternately from either side
(bidirectional repeatability), each taken at the end of its dwell.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
import sympy
from scipy.integrate import solve_ivp

from .io import InputError
from .statics import normalize_signs, pseudo_inverse

__all__ = [
    "Parameters",
    "ConstantInertia",
    "TwoLinkArm",
    "Model",
    "line_model",
    "Controller",
    "redundant_controller",
    "conventional_controller",
    "Trajectory",
    "bidirectional_moves",
    "Response",
    "integrate",
    "energy",
    "Simulation",
    "simulate",
    "plot_simulations",
]


@dataclass(frozen=True)
class Parameters:
    """Line, motor and controller numbers, stated at the arm side of each line.

    The defaults are plausible for a small arm (links of 0.3 m and 0.25 m).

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

    def __post_init__(self):
        for name, value in asdict(self).items():
            if not isinstance(value, (int, float)) or not np.isfinite(value) or value < 0:
                raise InputError(f"parameter {name} must be a finite number >= 0, got {value!r}")
        if self.stiffness == 0 or self.motor_inertia == 0:
            raise InputError("parameters stiffness and motor_inertia must be positive")


@dataclass(frozen=True)
class ConstantInertia:
    """A 1-DOF driven body of constant inertia: the follower F of Fig. 1.

    ``dynamics(θ, θ̇)`` returns (M, h) with M = [[inertia]], h = [0]; any arm
    model with this method and a ``dof`` can replace it.

    Examples
    --------
    >>> ConstantInertia(0.05).dynamics([0.0], [1.0])
    (array([[0.05]]), array([0.]))
    """

    inertia: float = 0.05
    dof = 1

    def dynamics(self, theta, omega):
        return np.array([[self.inertia]]), np.zeros(1)


@dataclass(frozen=True)
class TwoLinkArm:
    """A 2R arm in a horizontal plane (no gravity), uniform links.

    The textbook closed form: with a = I₁ + I₂ + m₁c₁² + m₂(l₁² + c₂²),
    β = m₂l₁c₂, d = I₂ + m₂c₂²,
    M = [[a + 2β cos θ₂, d + β cos θ₂], [d + β cos θ₂, d]] and
    h = β sin θ₂ [−(2θ̇₁θ̇₂ + θ̇₂²), θ̇₁²]; c_i = l_i/2, I_i = m_i l_i²/12.
    Defaults: l = (0.3, 0.25) m, m = (1.5, 1.0) kg.

    Examples
    --------
    >>> M, h = TwoLinkArm().dynamics([0.0, 0.0], [0.0, 0.0])
    >>> M.round(5).tolist()
    [[0.23083, 0.05833], [0.05833, 0.02083]]
    """

    lengths: tuple[float, float] = (0.3, 0.25)
    masses: tuple[float, float] = (1.5, 1.0)
    dof = 2

    def dynamics(self, theta, omega):
        (l1, l2), (m1, m2) = self.lengths, self.masses
        c1, c2 = l1 / 2, l2 / 2
        d = m2 * l2**2 / 12 + m2 * c2**2
        a = m1 * l1**2 / 12 + m1 * c1**2 + d + m2 * l1**2
        beta = m2 * l1 * c2
        cos, sin = np.cos(theta[1]), np.sin(theta[1])
        M = np.array([[a + 2 * beta * cos, d + beta * cos], [d + beta * cos, d]])
        h = beta * sin * np.array([-(2 * omega[0] * omega[1] + omega[1] ** 2), omega[0] ** 2])
        return M, h

    def tip(self, theta):
        """The end point (x, y) in metres.

        >>> TwoLinkArm().tip([0.0, 0.0]).tolist()
        [0.55, 0.0]
        """
        l1, l2 = self.lengths
        return np.array([l1 * np.cos(theta[0]) + l2 * np.cos(theta[0] + theta[1]),
                         l1 * np.sin(theta[0]) + l2 * np.sin(theta[0] + theta[1])])


@dataclass(frozen=True, eq=False)
class Model:
    """An arm and its transmission lines, in floats at each line's motor side.

    Attributes
    ----------
    arm : object with ``dof`` and ``dynamics(θ, θ̇) -> (M, h)``
    structure_matrix : sympy.ImmutableMatrix, the exact A (n × k)
    ratios : tuple of sympy numbers, r_j = max_i |A_ij|
    A : numpy array, A in floats
    backlash, stiffness, damping, inertia : numpy arrays of k line values
    """

    arm: object
    structure_matrix: sympy.ImmutableMatrix
    ratios: tuple
    A: np.ndarray
    backlash: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    inertia: np.ndarray

    def line_torques(self, y):
        """Line torques f (k, or k × samples) and deflections δ of states y, at the motors.

        >>> m = line_model([[-2, -3]], ConstantInertia(), Parameters(damping=0))
        >>> f, delta = m.line_torques(np.array([0.0, 0.0, 0.003, 0.0, 0.0, 0.0]))
        >>> f.round(6).tolist(), delta.tolist()
        ([1.0, 0.0], [0.003, 0.0])
        """
        n, k = self.A.shape
        delta = y[2 * n:2 * n + k] - self.A.T @ y[:n]
        rate = y[2 * n + k:] - self.A.T @ y[n:2 * n]
        half = (self.backlash / 2).reshape((k,) + (1,) * (y.ndim - 1))
        spring = np.where(delta > half, delta - half, np.where(delta < -half, delta + half, 0.0))
        contact = np.abs(delta) > half
        K, C = (v.reshape(half.shape) for v in (self.stiffness, self.damping))
        return K * spring + np.where(contact, C * rate, 0.0), delta


def _ratios(A) -> tuple:
    """r_j = max_i |A_ij|, the ratio through which line j's parameters are reflected."""
    return tuple(max(abs(x) for x in A.col(j)) for j in range(A.cols))


def line_model(A, arm, parameters: Parameters = Parameters()) -> Model:
    """The float model of an arm driven through the columns of A (module docstring).

    Examples
    --------
    Eq. 17's arm: the lines' ratios and motor-side dead zones.

    >>> from sympy import Rational as R
    >>> m = line_model([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]], TwoLinkArm())
    >>> m.ratios, m.backlash.round(5).tolist()
    ((1024/25, 1024/25, 24), [0.04096, 0.04096, 0.024])
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if n != arm.dof:
        raise InputError(f"the structure matrix has {n} joints but the arm has {arm.dof}")
    ratios = _ratios(A)
    if any(r == 0 for r in ratios):
        raise InputError("a column of the structure matrix is zero: that drive moves nothing")
    r = np.array([float(x) for x in ratios])
    p = parameters
    return Model(arm, A, ratios, np.array(A.tolist(), dtype=float), p.backlash * r,
                 p.stiffness / r**2, p.damping / r**2, p.motor_inertia / r**2)


@dataclass(frozen=True, eq=False)
class Controller:
    """Computed torque and its allocation to the drives.

    Attributes
    ----------
    name : str, ``"conventional"`` or ``"redundant"``
    pseudo_inverse : numpy array (k × n), A⁺ in floats
    null_vector : numpy array (k) or None; None for bidirectional drives (ξ = A⁺τ)
    preload : numpy array (k), ξ_min,j at each motor
    kp, kd : float, the gains
    """

    name: str
    pseudo_inverse: np.ndarray
    null_vector: np.ndarray | None
    preload: np.ndarray
    kp: float
    kd: float

    def allocate(self, torque):
        """ξ = A⁺τ + λμ with the least λ giving ξ ≥ ξ_min (Eq. 11), or A⁺τ.

        >>> c = redundant_controller([[1, -1, 0], [0, 1, -1]], Parameters(preload=1))
        >>> c.allocate([0.0, 0.0]).tolist()
        [1.0, 1.0, 1.0]
        """
        p = self.pseudo_inverse @ np.asarray(torque, dtype=float)
        if self.null_vector is None:
            return p
        return p + np.max((self.preload - p) / self.null_vector) * self.null_vector


def redundant_controller(A, parameters: Parameters = Parameters()) -> Controller:
    """The redundant unidirectional controller of an n × (n+1) A.

    The motor senses are normalised first (Eq. 16 → 17), so the returned
    controller's drives push the positive way; use its sign-normalised A
    (``normalize_signs(A).structure_matrix``) for the model.

    Examples
    --------
    >>> redundant_controller([[1, 1, 0], [1, 0, -2]]).null_vector.tolist()
    [2.0, 2.0, 1.0]
    """
    norm = normalize_signs(A)
    A = norm.structure_matrix
    return Controller("redundant", np.array(pseudo_inverse(A).tolist(), dtype=float),
                      np.array(norm.null_vector.tolist(), dtype=float).ravel(),
                      parameters.preload / np.array([float(r) for r in _ratios(A)]), parameters.kp, parameters.kd)


def conventional_controller(dof: int, parameters: Parameters = Parameters()) -> Controller:
    """One bidirectional drive per joint: A = I, ξ = τ.

    >>> conventional_controller(2).allocate([3.0, -1.0]).tolist()
    [3.0, -1.0]
    """
    return Controller("conventional", np.eye(dof), None, np.zeros(dof), parameters.kp, parameters.kd)


@dataclass(frozen=True)
class Trajectory:
    """Point-to-point moves through waypoints, each a quintic then a dwell.

    Each move takes ``move_time`` seconds with zero velocity and acceleration
    at both ends (s = 10u³ − 15u⁴ + 6u⁵), then holds for ``dwell`` seconds.

    Examples
    --------
    >>> t = Trajectory(((0.0,), (1.0,)), move_time=1.0, dwell=0.5)
    >>> t.duration, [x.tolist() for x in t.reference(0.5)]
    (1.5, [[0.5], [1.875], [0.0]])
    """

    waypoints: tuple[tuple[float, ...], ...]
    move_time: float = 0.4
    dwell: float = 0.3

    def __post_init__(self):
        if len(self.waypoints) < 2 or len({len(w) for w in self.waypoints}) != 1:
            raise InputError("a trajectory needs two or more waypoints of one length")
        if not self.move_time > 0 or not self.dwell >= 0:
            raise InputError("move_time must be positive and dwell not negative")

    @property
    def duration(self) -> float:
        return (len(self.waypoints) - 1) * (self.move_time + self.dwell)

    def reference(self, t):
        """θ_d, θ̇_d, θ̈_d at time t."""
        period = self.move_time + self.dwell
        s = min(int(t // period), len(self.waypoints) - 2)
        a, b = np.array(self.waypoints[s], dtype=float), np.array(self.waypoints[s + 1], dtype=float)
        u = min(max((t - s * period) / self.move_time, 0.0), 1.0)
        T = self.move_time
        return (a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5),
                (b - a) * (30 * u**2 - 60 * u**3 + 30 * u**4) / T,
                (b - a) * (60 * u - 180 * u**2 + 120 * u**3) / T**2)

    def arrivals(self, goal) -> list[float]:
        """The times at the end of each dwell at ``goal``.

        >>> bidirectional_moves([0.0], [1.0], cycles=1, move_time=1.0, dwell=1.0).arrivals((1.0,))
        [2.0, 6.0]
        """
        period = self.move_time + self.dwell
        return [i * period for i, w in enumerate(self.waypoints) if i and tuple(w) == tuple(goal)]


def bidirectional_moves(start, goal, cycles: int = 2, move_time: float = 0.4, dwell: float = 0.3) -> Trajectory:
    """Moves that reach ``goal`` alternately from ``start`` and from its mirror 2·goal − start.

    Each cycle is goal, mirror, goal, start: two arrivals from each side, and
    torque reversals at every move.

    Examples
    --------
    >>> bidirectional_moves([0.0], [1.0], cycles=1).waypoints
    ((0.0,), (1.0,), (2.0,), (1.0,), (0.0,))
    """
    start, goal = tuple(float(x) for x in start), tuple(float(x) for x in goal)
    if len(start) != len(goal) or cycles < 1:
        raise InputError("start and goal need the same length, and cycles must be at least 1")
    mirror = tuple(2 * g - s for s, g in zip(start, goal))
    return Trajectory((start,) + (goal, mirror, goal, start) * cycles, move_time, dwell)


@dataclass(frozen=True, eq=False)
class Response:
    """What :func:`integrate` returns (floats).

    Attributes
    ----------
    times : numpy array of sample times
    states : numpy array (2n + 2k × samples): θ, θ̇, φ, φ̇
    losses, regains : tuple (per line) of tuples of event times
    impact_velocities : tuple (per line) of |δ̇_j|/r_j at each regain, rad/s at the arm
    """

    times: np.ndarray
    states: np.ndarray
    losses: tuple
    regains: tuple
    impact_velocities: tuple


def _equilibrium(model, theta, xi):
    """The state at rest at θ with motor torques ξ held: each line deflected to carry ξ_j."""
    half = model.backlash / 2
    delta = np.sign(xi) * half + xi / model.stiffness
    n, k = model.A.shape
    return np.concatenate([theta, np.zeros(n), model.A.T @ theta + delta, np.zeros(k)])


def _events(model):
    n, k = model.A.shape
    events = []
    for j in range(k):
        for side in (1, -1):
            def g(t, y, j=j, side=side):
                return y[2 * n + j] - model.A[:, j] @ y[:n] - side * model.backlash[j] / 2
            events.append(g)
    return events


def integrate(model: Model, y0, t_end: float, drive=None, samples: int = 1000) -> Response:
    """Integrate the model from y0 over [0, t_end] with ``solve_ivp`` (RK45).

    ``drive(t, θ, θ̇) -> ξ`` gives the motor torques (None: undriven).  Events
    at δ_j = ±b_j/2 record each loss (δ_j enters the dead zone) and regain of
    contact, with its impact velocity.  rtol 1e-7, atol 1e-10, max step 1 ms.

    Examples
    --------
    An undriven train whose follower spins at 1 rad/s, both drive gears at
    rest in their dead zones: each mesh is struck, then left again.

    >>> m = line_model([[-2, -3]], ConstantInertia(), Parameters(damping=0))
    >>> r = integrate(m, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 0.05, samples=11)
    >>> [len(x) > 0 for x in r.regains], [len(x) > 0 for x in r.losses]
    ([True, True], [True, True])
    """
    n, k = model.A.shape
    drive = drive or (lambda t, theta, omega: np.zeros(k))

    def rhs(t, y):
        theta, omega, motor_rate = y[:n], y[n:2 * n], y[2 * n + k:]
        f, _ = model.line_torques(y)
        M, h = model.arm.dynamics(theta, omega)
        xi = drive(t, theta, omega)
        return np.concatenate([omega, np.linalg.solve(M, model.A @ f - h), motor_rate, (xi - f) / model.inertia])

    events = _events(model) if np.any(model.backlash > 0) else None
    times = np.linspace(0.0, t_end, samples)
    sol = solve_ivp(rhs, (0.0, t_end), np.asarray(y0, dtype=float), method="RK45", t_eval=times,
                    events=events, rtol=1e-7, atol=1e-10, max_step=1e-3)
    if sol.status < 0:
        raise RuntimeError(f"the integration failed: {sol.message}")
    losses, regains, impacts = [], [], []
    for j in range(k):
        lost, gained = [], []
        for side, i in ((1, 2 * j), (-1, 2 * j + 1)):
            for t, y in zip(sol.t_events[i] if events else [], sol.y_events[i] if events else []):
                rate = float(y[2 * n + k + j] - model.A[:, j] @ y[n:2 * n])
                if rate * side < 0:
                    lost.append(float(t))
                else:
                    gained.append((float(t), abs(rate) / float(model.ratios[j])))
        gained.sort()
        losses.append(tuple(sorted(lost)))
        regains.append(tuple(t for t, _ in gained))
        impacts.append(tuple(v for _, v in gained))
    return Response(sol.t, sol.y, tuple(losses), tuple(regains), tuple(impacts))


def energy(model: Model, states) -> np.ndarray:
    """Kinetic plus spring energy of states (columns): ½θ̇ᵀMθ̇ + ½ΣJφ̇² + ½ΣK·spring².

    Examples
    --------
    >>> m = line_model([[-2, -3]], ConstantInertia(0.05))
    >>> round(float(energy(m, np.array([0.0, 2.0, 0.0, 0.0, -4.0, -6.0]))[0]), 6)
    0.14
    """
    states = np.asarray(states, dtype=float).reshape(len(states), -1)
    n, k = model.A.shape
    half = (model.backlash / 2)[:, None]
    delta = states[2 * n:2 * n + k] - model.A.T @ states[:n]
    spring = np.maximum(np.abs(delta) - half, 0.0)
    kinetic = np.array([s[n:2 * n] @ model.arm.dynamics(s[:n], s[n:2 * n])[0] @ s[n:2 * n] for s in states.T])
    return 0.5 * kinetic + 0.5 * (model.inertia[:, None] * states[2 * n + k:] ** 2).sum(0) \
        + 0.5 * (model.stiffness[:, None] * spring**2).sum(0)


@dataclass(frozen=True, eq=False)
class Simulation:
    """One controller on one arm and trajectory (floats, arm-side units).

    Attributes
    ----------
    controller : str
    model : Model, the arm and the lines the drives act through
    response : Response
    tracking_error : numpy array (n × samples), θ_d − θ, rad
    line_torques : numpy array (k × samples), f_j r_j, N·m at the arm
    end_positions : numpy array (arrivals × n), θ at the end of each dwell at the goal
    """

    controller: str
    model: Model
    response: Response
    tracking_error: np.ndarray
    line_torques: np.ndarray
    end_positions: np.ndarray

    @property
    def structure_matrix(self) -> sympy.ImmutableMatrix:
        """The exact A the drives act through: I, or A with its senses normalised (Eq. 17)."""
        return self.model.structure_matrix

    @property
    def contact_losses(self) -> tuple[int, ...]:
        """The count of contact losses per line."""
        return tuple(len(x) for x in self.response.losses)

    @property
    def repeatability(self) -> np.ndarray:
        """The spread (max − min) of the end positions per joint, rad."""
        return self.end_positions.max(0) - self.end_positions.min(0)


def simulate(A, controller: str, trajectory: Trajectory, arm=None,
             parameters: Parameters = Parameters(), samples: int = 1000) -> Simulation:
    """Run one controller on the arm of A along a trajectory (module docstring).

    Parameters
    ----------
    A : matrix-like, n × (n+1), the redundant structure matrix (Eq. 16 or 17)
    controller : ``"redundant"`` (through A, signs normalised) or
        ``"conventional"`` (A = I, one bidirectional drive per joint)
    trajectory : Trajectory; its second waypoint is the goal of the repeatability
    arm : the arm model; ConstantInertia for n = 1, TwoLinkArm for n = 2 by default
    parameters : Parameters

    Examples
    --------
    The train of Fig. 1 (N_F/N_1 = 2, N_F/N_2 = 3) through one move and back:

    >>> t = bidirectional_moves([0.0], [0.2], cycles=1, move_time=0.2, dwell=0.1)
    >>> s = simulate([[-2, -3]], "redundant", t, samples=50)
    >>> s.contact_losses, bool(s.line_torques.min() > 0)
    ((0, 0), True)
    """
    A = sympy.ImmutableMatrix(A)
    n = A.rows
    if A.free_symbols:
        raise InputError("simulation needs a numeric structure matrix: give the tooth numbers")
    if A.cols != n + 1:
        raise InputError(f"simulation needs k = n + 1 drives; this structure matrix has n = {n}, k = {A.cols}")
    if arm is None:
        if n not in (1, 2):
            raise InputError(f"simulation has default arms for 1 and 2 joints, not {n}")
        arm = ConstantInertia() if n == 1 else TwoLinkArm()
    if controller == "redundant":
        control = redundant_controller(A, parameters)
        A = normalize_signs(A).structure_matrix
    elif controller == "conventional":
        control = conventional_controller(n, parameters)
        A = sympy.ImmutableMatrix(sympy.eye(n))
    else:
        raise InputError(f"controller must be conventional or redundant, not {controller!r}")
    if len(trajectory.waypoints[0]) != n:
        raise InputError(f"the trajectory has {len(trajectory.waypoints[0])} coordinates, the arm {n} joints")
    model = line_model(A, arm, parameters)
    inertia = model.A @ np.diag(model.inertia) @ model.A.T

    def drive(t, theta, omega):
        ref, rate, acc = trajectory.reference(t)
        M, h = arm.dynamics(theta, omega)
        return control.allocate((M + inertia) @ (acc + control.kd * (rate - omega) + control.kp * (ref - theta)) + h)

    start = np.array(trajectory.waypoints[0], dtype=float)
    y0 = _equilibrium(model, start, control.allocate(np.zeros(n)))
    response = integrate(model, y0, trajectory.duration, drive, samples)
    reference = np.array([trajectory.reference(t)[0] for t in response.times]).T
    f, _ = model.line_torques(response.states)
    r = np.array([float(x) for x in model.ratios])[:, None]
    arrivals = trajectory.arrivals(trajectory.waypoints[1])
    ends = np.array([[np.interp(t, response.times, response.states[i]) for i in range(n)] for t in arrivals])
    return Simulation(controller, model, response, reference - response.states[:n], f * r, ends)


def plot_simulations(simulations):
    """A matplotlib figure: tracking error and line torques of each simulation over time.

    Examples
    --------
    >>> t = bidirectional_moves([0.0], [0.2], cycles=1, move_time=0.2, dwell=0.1)
    >>> fig = plot_simulations([simulate([[-2, -3]], "redundant", t, samples=50)])
    >>> len(fig.axes)
    2
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for s in simulations:
        t = s.response.times
        top.plot(t, np.abs(s.tracking_error).max(0), label=s.controller)
        for j, f in enumerate(s.line_torques, start=1):
            bottom.plot(t, f, label=f"{s.controller}, line {j}")
    top.set_yscale("log")
    top.set_ylabel("max |θ_d − θ| (rad)")
    top.legend()
    bottom.axhline(0.0, color="k", linewidth=0.5)
    bottom.set_xlabel("t (s)")
    bottom.set_ylabel("line torque at the arm (N·m)")
    bottom.legend(fontsize="small")
    fig.tight_layout()
    return fig
