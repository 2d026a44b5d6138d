"""Fail-safe analysis: the arm with one drive lost (Sec. 7).

With drive j lost, the remaining n × (k − 1) matrix still has rank n when
R2 holds for these numbers, so every joint torque is still reachable — but
only when the remaining drives may push in both senses, so the torque domain
becomes {A' ξ : −ξ̂ ≤ ξ ≤ ξ̂}.  Backlash control survives only when the
remaining matrix still has a null vector free of zeros, which needs
k − 1 ≥ n + 1, i.e. k ≥ n + 2.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Sec. 7 (the
   fail-safe argument), Sec. 3 (R2), Eq. 18–19 (the domain, here with the
   drives in both senses).

See Also
--------
synthesis.analysis : the analysis of A this starts from.
synthesis.domain : the torque domains of the remaining drives.
synthesis.statics : the ``synthesis statics`` report that tabulates this.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from .analysis import Analysis, analyze
from .domain import TorqueDomain, torque_domain
from .exact import MatrixLike, rank

__all__ = ["LostDrive", "failsafe"]


@dataclass(frozen=True)
class LostDrive:
    """What remains of the arm when one drive fails.

    Attributes
    ----------
    drive : int
        The 1-based drive lost.
    drives : tuple of int
        The remaining drives, in the original numbering.
    remaining_matrix : sympy.ImmutableMatrix
        A without column ``drive``.
    every_torque_reachable : bool
        The remaining matrix has rank n (with drives in both senses).
    domain : TorqueDomain or None
        The reachable joint torques with the remaining drives in both senses
        (symbolic in the limits of the remaining drives, renumbered 1..k−1,
        unless limits are given); None when the rank drops.
    backlash_control : bool
        A bias can still keep every remaining drive unidirectional.
    """

    drive: int
    drives: tuple[int, ...]
    remaining_matrix: sympy.ImmutableMatrix
    every_torque_reachable: bool
    domain: TorqueDomain | None
    backlash_control: bool

    def to_dict(self) -> dict:
        return {
            "drive": self.drive,
            "remaining_drives": list(self.drives),
            "every_torque_reachable": self.every_torque_reachable,
            "backlash_control": self.backlash_control,
            "domain": None if self.domain is None else self.domain.to_dict(),
        }


def failsafe(A: Analysis | MatrixLike, limits: list | None = None, *, domains: bool = True) -> tuple[LostDrive, ...]:
    """For each drive in turn, the arm with that drive lost (Sec. 7).

    Parameters
    ----------
    A : matrix-like n × k, or an Analysis
    limits : sequence of k numbers, optional
        ξ̂ of all k drives; the lost drive's entry is dropped.
    domains : bool
        Work out the both-senses domains (``domain`` is None without them;
        the symbolic ones of a catalog are costly and not needed there).

    Examples
    --------
    Eq. 17's arm keeps every torque but loses backlash control:

    >>> from sympy import Rational as R
    >>> out = failsafe([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]])
    >>> [(x.drive, x.every_torque_reachable, x.backlash_control) for x in out]
    [(1, True, False), (2, True, False), (3, True, False)]
    >>> [str(q.upper) for q in out[0].domain.inequalities]
    ['1024*xi1/25', '24*xi2']
    """
    A = analyze(A).structure_matrix
    n, k = A.shape
    out = []
    for j in range(1, k + 1):
        keep = [s for s in range(k) if s != j - 1]
        rest = sympy.ImmutableMatrix(A[:, keep])
        full = bool(rest.free_symbols) or rank(rest) == n
        domain = None
        if full and domains:
            sub = None if limits is None else [list(limits)[s] for s in keep]
            domain = torque_domain(rest, sub, both_senses=True)
        control = full and k - 1 > n and not analyze(rest).dead_drives
        out.append(LostDrive(j, tuple(s + 1 for s in keep), rest, full, domain, control))
    return tuple(out)
