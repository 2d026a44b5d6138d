"""The controllers: computed torque, its allocation to the drives, and feedforward through the lines.

Both controllers use the computed-torque law on the measured arm state (joint
encoders): the arm needs τ = M(θ) u + h(θ, θ̇) with u = θ̈_d + K_d ė + K_p e,
and τ is allocated to line (mesh) torques f_d with Aξ = τ.  Each motor then
gets its line torque plus what its own inertia and the line's deflection need
(feedforward through the motor and line dynamics):

    ξ_j = f_d,j + J_j (Aᵀu + f̈_p/K)_j − c_j (δ̇_j − ḟ_p,j/K_j),

where f_p(t) is the allocation along the reference alone (the plan), so that
f̈_p/K is the acceleration of the planned deflection, and the last term is the
active line damping below.  (:func:`drive_law`.)

* conventional: one bidirectional drive per joint, A = I, ξ = τ;
* redundant: k ≥ n + 1 unidirectional drives.  ξ is the least-bias solution
  of Aξ = τ with every ξ_j ≥ ξ_min,j: ξ = A⁺τ + Ny (Eq. 11) with the
  homogeneous part Ny as short as it can be.  As A⁺τ ⟂ Ny (Eq. 12) that is
  the least-norm ξ, the quadratic programme min ½‖ξ‖², Aξ = τ, ξ ≥ ξ_min.
  For k = n + 1 it is the least λ of DESIGN.md §4 (λ > 0 whenever
  ξ_min > 0, as μ·ξ = λ‖μ‖²); for k > n + 1 it is solved on its active set S
  (the drives held at the preload) in closed form, ν = (A_F A_Fᵀ)⁻¹(τ −
  A_S ξ_min,S), ξ_F = A_Fᵀν, and the active set of the previous step is tried
  first (warm start).

The motor senses are redefined first so that a positive null vector exists
(Eq. 16 → 17; for k > n + 1 from a null vector free of zeros).

Why the feedforward: the motor inertia on the line stiffness is a lightly
damped mode (√(K/J) ≈ 447 rad/s, damping ratio ≈ 0.22 with the defaults),
excited where the allocation kinks (the drive at the preload changes) and at
the jerk steps that end each quintic move.  Allocating τ with the reflected
motor inertia inside it (the first round) let the mesh torque f = ξ − Jφ̈
undershoot ξ_min: the README's fast move (0.5 rad in 0.15 s) lost contact
4 times at ξ_min = 0.5 N·m (least line torque −0.24 N·m, tracking error
0.36 mrad).  Measured on that move (benchmarks/bench_simulate.py): active
damping alone (−c_j δ̇_j) keeps contact (0.41 N·m) but resists every load
change, and the tracking error grows to 4.9 mrad; feedforward through the
motor and line dynamics alone keeps contact (0.29 N·m, 0.30 mrad); with the
redundant controller's active damping on top (c_j = 2ζ√(K_j J_j) − C_j,
ζ = ``line_damping``, acting only on the deflection rate the plan does not
ask for) the least line torque is 0.48 N·m at 0.41 mrad.  Both are used.
The conventional controller has the same feedforward and no line damping.

A lost drive (``lost``) delivers no torque; the others take its share.  With
k − 1 ≥ n + 1 drives left and a positive null vector among them the preload
is kept (the fail-safe designs, :func:`synthesis.failsafe.failsafe`); with
k − 1 = n the remaining square A' gives ξ = A'⁻¹τ, in both senses, and the
meshes unload when a torque reverses.

References
----------
Chang & Tsai 1993, Eq. 11–12 (ξ = A⁺τ + λμ), Eq. 16–17 (motor senses),
Sec. 7 (computed-torque control, fail-safe operation).

See Also
--------
synthesis.statics : the exact A⁺, μ and least bias.
synthesis.failsafe : which lost drive keeps backlash control.
synthesis.simulate.plant : the lines the drives act through.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import sympy
from scipy.optimize import linprog

from ..analysis import sense_matrix
from ..io import InputError
from ..statics import normalize_signs, null_space, pseudo_inverse
from .plant import Model, Parameters, line_ratios
from .trajectory import Trajectory

__all__ = ["motor_senses", "least_norm_allocation", "Controller", "redundant_controller",
           "conventional_controller", "drive_law"]


def motor_senses(A) -> tuple[sympy.ImmutableMatrix, tuple[int, ...]]:
    """A with motor senses redefined so that some null vector is positive, and the flipped drives.

    For k = n + 1 this is Eq. 17 (:func:`synthesis.statics.normalize_signs`);
    for k > n + 1 a combination of the exact null-space basis with no zero
    entry sets the senses.

    Examples
    --------
    >>> motor_senses([[1, 1, 0, 0], [0, 1, 1, 1]])
    (Matrix([
    [1, -1, 0, 0],
    [0, -1, 1, 1]]), (2,))
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if k == n + 1:
        norm = normalize_signs(A)
        return norm.structure_matrix, norm.flipped_drives
    basis = null_space(A)
    for weights in itertools.product(range(1, 4), repeat=basis.cols):
        v = basis * sympy.Matrix(weights)
        if all(x != 0 for x in v):
            flipped = tuple(j + 1 for j in range(k) if v[j] < 0)
            signs = sense_matrix(flipped, k)
            return sympy.ImmutableMatrix(A * signs), flipped
    raise InputError("no null vector of the structure matrix is free of zeros: the drives cannot all be preloaded")


def least_norm_allocation(A: np.ndarray, tau: np.ndarray, low: np.ndarray, start=None) -> tuple[np.ndarray, tuple]:
    """min ½‖ξ‖² subject to Aξ = τ, ξ ≥ low, on its active set; returns (ξ, active set).

    The KKT conditions ξ = Aᵀν + η, η ≥ 0, η_j(ξ_j − low_j) = 0 are checked
    on the active set ``start`` first, then on every set by size: the
    programme is strictly convex, so the first set that passes is the answer.

    Examples
    --------
    >>> xi, active = least_norm_allocation(np.array([[1.0, -1, 0, 0], [0, -1, 1, 1]]), np.array([0.0, 0.0]),
    ...                                    np.ones(4))
    >>> xi.round(12).tolist(), active
    ([2.0, 2.0, 1.0, 1.0], (2, 3))
    """
    n, k = A.shape
    candidates = itertools.chain([start] if start is not None else [],
                                 (s for size in range(k - n + 1) for s in itertools.combinations(range(k), size)))
    for active in candidates:
        free = [j for j in range(k) if j not in active]
        AF, AS = A[:, free], A[:, list(active)]
        gram = AF @ AF.T
        if np.linalg.cond(gram) > 1e12:
            continue
        nu = np.linalg.solve(gram, tau - AS @ low[list(active)])
        xi = low.copy()
        xi[free] = AF.T @ nu
        tol = 1e-9 * (1 + np.abs(xi).max())
        if (xi[free] >= low[free] - tol).all() and (low[list(active)] - AS.T @ nu >= -tol).all():
            return xi, tuple(active)
    raise InputError("no drive torques at or above the preload produce this joint torque")


@dataclass(frozen=True, eq=False)
class Controller:
    """Computed torque and its allocation to the drives.

    Attributes
    ----------
    name : str, ``"conventional"`` or ``"redundant"``
    A : numpy array (n × k), the drives' structure matrix in floats (senses normalised)
    preload : numpy array (k), ξ_min,j at each motor (0 for bidirectional drives)
    bidirectional : bool, ξ = A⁺τ (True) or the least-norm allocation with the preload
    kp, kd : float, the gains
    line_gain : numpy array (k), c_j of the active line damping (motor side)
    pseudo_inverse : numpy array (k × n), A⁺ from the exact A
    null_vector : numpy array (k) or None, μ > 0 from the exact A when k = n + 1

    Three small caches live on each controller (never shared): the last active
    set of each set of lost drives (the warm start), their senses, and the
    remaining drives' signed columns (:meth:`remaining`).
    """

    name: str
    A: np.ndarray
    preload: np.ndarray
    bidirectional: bool
    kp: float
    kd: float
    line_gain: np.ndarray
    pseudo_inverse: np.ndarray
    null_vector: np.ndarray | None = None
    _warm: dict = field(default_factory=dict, repr=False)
    _senses: dict = field(default_factory=dict, repr=False)
    _remaining: dict = field(default_factory=dict, repr=False)

    def senses(self, lost: tuple[int, ...] = ()) -> np.ndarray:
        """σ_j = ±1: the sense each remaining drive pushes in with ``lost`` drives gone.

        Intact, every drive pushes the positive way (A is sign-normalised).
        With drives lost, the remaining ones need a positive null vector of
        their own; of the sense choices that give one, the one that redefines
        the fewest drives is taken.  Lost drives get σ = 0.

        >>> c = redundant_controller([[3, -2, -4, 0], [-3, 8, 0, -10]])
        >>> c.senses().tolist(), c.senses((1,)).tolist()
        ([1.0, 1.0, 1.0, 1.0], [1.0, 0.0, 1.0, -1.0])
        """
        if lost not in self._senses:
            keep = [j for j in range(self.A.shape[1]) if j not in lost]
            sigma = np.zeros(self.A.shape[1])
            sigma[keep] = 1.0
            if lost and not self.bidirectional and len(keep) > self.A.shape[0]:
                fewest = _fewest_redefined(self.A[:, keep])
                if fewest is None:
                    raise InputError(f"with drive(s) {[j + 1 for j in lost]} lost no bias loads every remaining drive")
                sigma[keep] = fewest
            self._senses[lost] = sigma
        return self._senses[lost]

    def allocate(self, torque, lost: tuple[int, ...] = ()) -> np.ndarray:
        """ξ producing τ = Aξ: least-norm with σ_j ξ_j ≥ ξ_min (module docstring), or A⁺τ.

        ``lost`` are 0-based drives that deliver nothing; the senses σ of the
        others are :meth:`senses`.

        >>> c = redundant_controller([[1, -1, 0], [0, 1, -1]], Parameters(preload=1))
        >>> c.allocate([0.0, 0.0]).tolist()
        [1.0, 1.0, 1.0]
        >>> c.allocate([0.0, 0.0], lost=(2,)).tolist()
        [0.0, 0.0, 0.0]
        """
        tau = np.asarray(torque, dtype=float)
        keep, sigma, A, low, mu, inverse = self.remaining(lost)
        if self.bidirectional or len(keep) == A.shape[0]:
            # A = I (one drive per joint, none lost) solves to ξ = τ: no least squares needed
            xi_s = tau if self.identity and not lost else np.linalg.lstsq(A, tau, rcond=None)[0]
        elif mu is not None:
            p = inverse @ tau
            xi_s = p + np.maximum.reduce((low - p) / mu) * mu
        else:
            xi_s, self._warm[lost] = least_norm_allocation(A, tau, low, self._warm.get(lost))
        if not lost:  # every drive kept: ξ is the remaining drives' torques
            return xi_s * sigma
        xi = np.zeros(self.A.shape[1])
        xi[keep] = xi_s * sigma
        return xi

    @cached_property
    def identity(self) -> bool:
        """Whether A is the identity (the conventional controller's one drive per joint).

        >>> conventional_controller(2).identity, redundant_controller([[1, -1]]).identity
        (True, False)
        """
        return self.A.shape[0] == self.A.shape[1] and bool((self.A == np.eye(len(self.A))).all())

    def remaining(self, lost: tuple[int, ...] = ()) -> tuple:
        """What :meth:`allocate` needs of the drives left with ``lost`` gone, worked out once per ``lost``.

        Returns the 0-based remaining drives, their senses σ, their columns
        times σ, their preloads and, for n + 1 of them, a positive null vector
        μ and the pseudo-inverse of those columns (else None, None).

        >>> c = redundant_controller([[1, -1, 0], [0, 1, -1]], Parameters(preload=1))
        >>> keep, sigma, A, low, mu, inverse = c.remaining()
        >>> keep, A.tolist(), mu.tolist()
        ([0, 1, 2], [[1.0, -1.0, 0.0], [0.0, 1.0, -1.0]], [1.0, 1.0, 1.0])
        >>> c.remaining((2,))[4:]
        (None, None)
        """
        if lost not in self._remaining:
            keep = [j for j in range(self.A.shape[1]) if j not in lost]
            sigma = self.senses(lost)[keep]
            A = self.A[:, keep] * sigma
            mu = inverse = None
            if not self.bidirectional and len(keep) == A.shape[0] + 1:
                mu = self.null_vector if not lost else np.abs(_null_vector(A))
                inverse = self.pseudo_inverse if not lost else np.linalg.pinv(A)
            self._remaining[lost] = (keep, sigma, A, self.preload[keep], mu, inverse)
        return self._remaining[lost]


def _fewest_redefined(A: np.ndarray) -> np.ndarray | None:
    """σ = ±1 redefining the fewest columns of A so that Aσ has a positive null vector, or None.

    The choices are tried by the number of drives they redefine (at most
    half: the others are the same choices with every sense turned), each
    decided by a linear programme: Aσ μ = 0 with μ ≥ 1 feasible (scale any
    positive null vector).

    >>> [_fewest_redefined(np.array([row])).tolist() for row in ([-4.0, -2.0, 3.0], [4.0, 2.0, 3.0])]
    [[1.0, 1.0, 1.0], [-1.0, 1.0, 1.0]]
    >>> _fewest_redefined(np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]])) is None  # drive 1 alone on joint 1
    True
    """
    n, k = A.shape
    for count in range(k // 2 + 1):
        for redefined in itertools.combinations(range(k), count):
            sigma = np.ones(k)
            sigma[list(redefined)] = -1.0
            found = linprog(np.zeros(k), A_eq=A * sigma, b_eq=np.zeros(n), bounds=[(1, None)] * k, method="highs")
            if found.status == 0:
                return sigma
    return None


def _null_vector(A: np.ndarray) -> np.ndarray:
    """The null vector of an n × (n+1) float matrix, by signed minors."""
    k = A.shape[1]
    return np.array([(-1) ** j * np.linalg.det(np.delete(A, j, axis=1)) for j in range(k)])


def redundant_controller(A, parameters: Parameters | None = None) -> Controller:
    """The redundant unidirectional controller of an n × k A, k ≥ n + 1.

    The motor senses are redefined first (:func:`motor_senses`), so its
    drives push the positive way: model the lines with that A.

    Examples
    --------
    >>> redundant_controller([[1, 1, 0], [1, 0, -2]]).allocate([0.0, 0.0]).round(6).tolist()
    [0.5, 0.5, 0.25]
    """
    p = parameters or Parameters()
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if k >= n + 1:
        A, _ = motor_senses(A)
    if k < n + 1:
        raise InputError(f"redundant drives need k >= n + 1; this structure matrix has n = {n}, k = {k}")
    r = np.array([float(x) for x in line_ratios(A)])
    mu = None
    if k == n + 1:
        mu = np.array(normalize_signs(A).null_vector.tolist(), dtype=float).ravel()
    return Controller("redundant", np.array(A.tolist(), dtype=float), p.preload / r, False, p.kp, p.kd,
                      _line_gain(p, r), np.array(pseudo_inverse(A).tolist(), dtype=float), mu)


def _line_gain(p, r: np.ndarray) -> np.ndarray:
    """c_j = 2ζ√(K_j J_j) − C_j at the motor side, not below 0."""
    return np.maximum(2 * p.line_damping * np.sqrt(p.stiffness * p.motor_inertia) - p.damping, 0.0) / r**2


def conventional_controller(dof: int, parameters: Parameters | None = None) -> Controller:
    """One bidirectional drive per joint: A = I, ξ = τ, no line damping.

    >>> conventional_controller(2).allocate([3.0, -1.0]).tolist()
    [3.0, -1.0]
    """
    p = parameters or Parameters()
    return Controller("conventional", np.eye(dof), np.zeros(dof), True, p.kp, p.kd, np.zeros(dof), np.eye(dof))


def drive_law(model: Model, control: Controller, trajectory: Trajectory, *,
              lose_drive: tuple[int, float] | None = None, step: float = 2e-4):
    """The motor torques ξ(t, y, M, h) of a controller on a model along a trajectory (module docstring).

    M and h are the arm's terms at the state y (the integrator has them).
    The plan f_p(t) is tabulated once every ``step`` seconds over the
    trajectory and differentiated there (central differences), then
    interpolated linearly.  With ``lose_drive = (J, T)`` drive J delivers
    nothing from time T on.

    Examples
    --------
    At rest on the goal, in a dwell, every line carries the preload (N·m at the arm):

    >>> from synthesis.simulate.integrate import equilibrium
    >>> from synthesis.simulate.plant import constant_inertia, line_model
    >>> from synthesis.simulate.trajectory import bidirectional_moves
    >>> model = line_model([[-2, 3]], constant_inertia())
    >>> control = redundant_controller([[-2, 3]])
    >>> drive = drive_law(model, control, bidirectional_moves([0.0], [0.2], cycles=1))
    >>> y = equilibrium(model, [0.2], control.allocate([0.0]))
    >>> (drive(0.5, y, model.arm.mass_matrix([0.2]), np.zeros(1)) * [2, 3]).round(9).tolist()
    [0.5, 0.5]
    """
    n, k = model.A.shape
    arm = model.arm
    lost_from = np.inf if lose_drive is None else lose_drive[1]
    lost = () if lose_drive is None else (lose_drive[0] - 1,)
    start = -2 * step
    carried = {(): np.zeros((n, n))}
    carried[lost] = sum((model.inertia[j] * np.outer(model.A[:, j], model.A[:, j]) for j in lost), np.zeros((n, n)))
    # each row: ḟ_p then f̈_p at one step
    plans = {(): np.hstack(_plan(arm, control, trajectory, step, (), carried[()]))}
    if lose_drive is not None:  # the plan after the loss, differentiated on its own (no step at T)
        plans[lost] = np.hstack(_plan(arm, control, trajectory, step, lost, carried[lost]))
    B, last = model.A.T, len(plans[()]) - 1.000001
    # what every call reads, looked up once
    reference, allocate, kp, kd = trajectory.reference, control.allocate, control.kp, control.kd
    inertia, stiffness, line_gain = model.inertia, model.stiffness, control.line_gain
    motor_rates = slice(2 * n + k, 2 * n + 2 * k)

    def drive(t, y, M, h):
        t = float(t)
        ref, rate, acc = reference(t)
        omega = y[n:2 * n]
        u = acc + kd * (rate - omega) + kp * (ref - y[:n])
        gone = lost if t >= lost_from else ()
        plan = plans[gone]
        x = min(max((t - start) / step, 0.0), last)
        i = int(x)
        w = x - i
        planned = (1 - w) * plan[i] + w * plan[i + 1]
        # a lost drive's motor still rides on the arm: its reflected inertia joins M
        xi = allocate((M + carried[gone]) @ u + h, gone)
        xi += inertia * (B @ u + planned[k:] / stiffness)
        xi -= line_gain * (y[motor_rates] - B @ omega - planned[:k] / stiffness)
        if gone:
            xi[list(gone)] = 0.0
        return xi

    return drive


def _plan(arm, control: Controller, trajectory: Trajectory, step: float, lost: tuple, carried: np.ndarray):
    """The rates ḟ_p, f̈_p of the planned line torques along the reference, every ``step`` s from −2·step."""
    plan = []
    for t in np.arange(-2 * step, trajectory.duration + 3 * step, step):
        ref, rate, acc = trajectory.reference(max(t, 0.0))
        plan.append(control.allocate((arm.mass_matrix(ref) + carried) @ acc + arm.bias(ref, rate), lost))
    rate = np.gradient(np.array(plan), step, axis=0)
    return rate, np.gradient(rate, step, axis=0)
