"""Time integration of the plant, with the contact losses and regains of every dead zone as events.

The state is y = (θ, θ̇, φ, φ̇): the joint angles and rates, then the motor
angles and rates.  scipy's ``solve_ivp`` (RK45, rtol 1e-7, atol 1e-10, steps
of 1 ms at most) integrates

    M(θ)θ̈ = A f − h(θ, θ̇),    J φ̈ = ξ − f,

with the line torques f of :meth:`synthesis.simulate.plant.Model.line_torques`.
An event fires where a deflection δ_j crosses a flank ±b_j/2: leaving the
contact side is a loss, arriving is a regain, whose impact velocity
|δ̇_j|/r_j (arm side) is recorded.

References
----------
Chang & Tsai 1993, Eq. 4–5 (the lines' kinematics and statics).

See Also
--------
synthesis.simulate.plant : the model integrated here.
synthesis.simulate.simulation : runs a controller through it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .plant import Model

__all__ = ["Response", "equilibrium", "integrate"]


@dataclass(frozen=True, eq=False)
class Response:
    """What :func:`integrate` returns (floats).

    Attributes
    ----------
    times : numpy array of sample times
    states : numpy array (2n + 2k × samples): θ, θ̇, φ, φ̇
    losses, regains : tuple (per line) of tuples of event times
    impact_velocities : tuple (per line) of |δ̇_j|/r_j at each regain, rad/s at the arm
    evaluations : int, right-hand-side evaluations
    """

    times: np.ndarray
    states: np.ndarray
    losses: tuple
    regains: tuple
    impact_velocities: tuple
    evaluations: int = 0


def equilibrium(model: Model, theta, xi) -> np.ndarray:
    """The state at rest at θ with motor torques ξ held: each line deflected to carry ξ_j.

    >>> from synthesis.simulate.plant import constant_inertia, line_model
    >>> equilibrium(line_model([[-2, -3]], constant_inertia()), [0.0], np.array([1.0, 1.0])).round(6).tolist()
    [0.0, 0.0, 0.003, 0.006, 0.0, 0.0]
    """
    half = model.backlash / 2
    xi = np.asarray(xi, dtype=float)
    delta = np.sign(xi) * half + xi / model.stiffness
    n, k = model.A.shape
    theta = np.asarray(theta, dtype=float)
    return np.concatenate([theta, np.zeros(n), model.A.T @ theta + delta, np.zeros(k)])


def _events(model: Model) -> list[Callable]:
    n, k = model.A.shape
    events = []
    for j in range(k):
        for side in (1, -1):
            def g(t, y, j=j, side=side):
                return y[2 * n + j] - model.A[:, j] @ y[:n] - side * model.backlash[j] / 2
            events.append(g)
    return events


def integrate(model: Model, y0, t_end: float, drive: Callable | None = None, *, samples: int = 1000,
              at=()) -> Response:
    """Integrate the model from y0 over [0, t_end] (module docstring).

    ``drive(t, y, M, h) -> ξ`` gives the motor torques from the time, the
    state and the arm's M(θ), h(θ, θ̇) there (None: undriven).  The samples are ``samples`` equally spaced
    times and the times ``at``.

    Examples
    --------
    An undriven train whose follower spins at 1 rad/s, both drive gears at
    rest in their dead zones: each mesh is struck, then left again.

    >>> from synthesis.simulate.plant import Parameters, constant_inertia, line_model
    >>> m = line_model([[-2, -3]], constant_inertia(), Parameters(damping=0))
    >>> r = integrate(m, [0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 0.05, samples=11)
    >>> [len(x) > 0 for x in r.regains], [len(x) > 0 for x in r.losses]
    ([True, True], [True, True])
    """
    n, k = model.A.shape
    drive = drive or (lambda t, y, M, h: np.zeros(k))
    arm = model.arm

    def rhs(t, y):
        theta, omega, motor_rate = y[:n], y[n:2 * n], y[2 * n + k:]
        f, _ = model.line_torques(y)
        M, h = arm.mass_matrix(theta), arm.bias(theta, omega)
        qdd = np.linalg.solve(M, model.A @ f - h)
        return np.concatenate([omega, qdd, motor_rate, (drive(t, y, M, h) - f) / model.inertia])

    events = _events(model) if np.any(model.backlash > 0) else None
    times = np.union1d(np.linspace(0.0, t_end, samples), np.asarray(at, dtype=float))
    sol = solve_ivp(rhs, (0.0, t_end), np.asarray(y0, dtype=float), method="RK45", t_eval=times,
                    events=events, rtol=1e-7, atol=1e-10, max_step=1e-3)
    if sol.status < 0:
        raise RuntimeError(f"the integration failed: {sol.message}")
    losses, regains, impacts = [], [], []
    r = model.ratio_floats()
    for j in range(k):
        lost, gained = [], []
        for side, i in ((1, 2 * j), (-1, 2 * j + 1)):
            for t, y in zip(sol.t_events[i] if events else [], sol.y_events[i] if events else []):
                rate = float(y[2 * n + k + j] - model.A[:, j] @ y[n:2 * n])
                if rate * side < 0:
                    lost.append(float(t))
                else:
                    gained.append((float(t), abs(rate) / r[j]))
        gained.sort()
        losses.append(tuple(sorted(lost)))
        regains.append(tuple(t for t, _ in gained))
        impacts.append(tuple(v for _, v in gained))
    return Response(sol.t, sol.y, tuple(losses), tuple(regains), tuple(impacts), int(sol.nfev))
