"""Reference motions: point-to-point quintic moves with dwells, reached from either side.

Bidirectional repeatability (the spread of the positions reached at one goal
from both sides) is what backlash spoils and what the redundant drives of
Chang & Tsai restore; :func:`bidirectional_moves` builds the moves that
measure it.

References
----------
Chang & Tsai 1993, Sec. 7 (the planned computed-torque control); the 1994
experiment's repeatability measurements.

See Also
--------
synthesis.simulate.control : tracks these references.
synthesis.simulate.simulation : takes the end positions at each arrival.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from ..io import InputError

__all__ = ["Trajectory", "bidirectional_moves", "MAX_CYCLES", "MAX_DURATION"]

#: The most cycles :func:`bidirectional_moves` builds (4 moves each).
MAX_CYCLES = 1000
#: The longest reference motion, in seconds of simulated time: the integrator
#: takes steps of 1 ms at most, so 300 s are 300 000 steps or more.
MAX_DURATION = 300.0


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

    def __post_init__(self) -> None:
        if len(self.waypoints) < 2 or len({len(w) for w in self.waypoints}) != 1:
            raise InputError("a trajectory needs two or more waypoints of one length")
        if not np.isfinite(np.array(self.waypoints, dtype=float)).all():
            raise InputError("the trajectory's waypoints must be finite numbers")
        if not 0 < self.move_time < np.inf or not 0 <= self.dwell < np.inf:
            raise InputError("move_time must be positive and dwell not negative, both finite")
        if self.duration > MAX_DURATION:
            raise InputError(f"the trajectory lasts {self.duration:.6g} s; at most {MAX_DURATION:g} s are simulated "
                             "(fewer cycles, or shorter moves and dwells)")

    @functools.cached_property
    def points(self) -> np.ndarray:
        """The waypoints as a float array (one row each)."""
        return np.array(self.waypoints, dtype=float)

    @functools.cached_property
    def moves(self) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
        """Each move's start a and span b − a (the waypoints before and after it)."""
        points = self.points
        return tuple((a, b - a) for a, b in zip(points[:-1], points[1:]))

    @property
    def duration(self) -> float:
        return (len(self.waypoints) - 1) * (self.move_time + self.dwell)

    def reference(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """θ_d, θ̇_d, θ̈_d at time t."""
        t = float(t)  # the scalar work in Python floats (numpy's scalars are slower, their digits the same)
        period = self.move_time + self.dwell
        moves = self.moves
        s = min(max(int(t // period), 0), len(moves) - 1)
        a, span = moves[s]
        T = self.move_time
        u = min(max((t - s * period) / T, 0.0), 1.0)
        return (a + span * (10 * u**3 - 15 * u**4 + 6 * u**5),
                span * (30 * u**2 - 60 * u**3 + 30 * u**4) / T,
                span * (60 * u - 180 * u**2 + 120 * u**3) / T**2)

    def arrivals(self, goal) -> list[float]:
        """The times at the end of each dwell at ``goal``.

        >>> bidirectional_moves([0.0], [1.0], cycles=1, move_time=1.0, dwell=1.0).arrivals((1.0,))
        [2.0, 6.0]
        """
        period = self.move_time + self.dwell
        return [i * period for i, w in enumerate(self.waypoints) if i and tuple(w) == tuple(goal)]


def bidirectional_moves(start, goal, cycles: int = 2, *, move_time: float = 0.4, dwell: float = 0.3) -> Trajectory:
    """Moves that reach ``goal`` alternately from ``start`` and from its mirror 2·goal − start.

    Each cycle is goal, mirror, goal, start: two arrivals from each side, and
    torque reversals at every move.  At most :data:`MAX_CYCLES` cycles, and
    :data:`MAX_DURATION` seconds in all.

    Examples
    --------
    >>> bidirectional_moves([0.0], [1.0], cycles=1).waypoints
    ((0.0,), (1.0,), (2.0,), (1.0,), (0.0,))
    """
    start, goal = tuple(float(x) for x in start), tuple(float(x) for x in goal)
    if len(start) != len(goal) or cycles < 1:
        raise InputError("start and goal need the same length, and cycles must be at least 1")
    if cycles > MAX_CYCLES:  # before the waypoints are built
        raise InputError(f"at most {MAX_CYCLES} cycles are simulated, got {cycles}")
    mirror = tuple(2 * g - s for s, g in zip(start, goal))
    return Trajectory((start,) + (goal, mirror, goal, start) * cycles, move_time, dwell)
