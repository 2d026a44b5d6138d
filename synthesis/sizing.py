"""Actuator sizing from joint torques (Sec. 5, Eq. 20–25).

For k = n + 1 drives and a sign-normalised A (null vector μ > 0), the
available joint-torque domain has n(n+1) facets (Eq. 23).  The facet that
omits drives i and j has a normal c with c·A_s = 0 for every other drive s;
since A μ = 0 and μ > 0, c·A_i and c·A_j have opposite signs, so each bound
holds exactly one limit and sizing decouples (Eq. 25):

    ξ̂_j ≥ wᵀ τ,  w = c / (c·A_j),

for every required τ and each of the n facets that bound drive j.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy

from .io import InputError

__all__ = ["DriveBound", "facet_normal", "drive_bounds"]


@dataclass(frozen=True)
class DriveBound:
    """One of the n bounds on drive j of Eq. 25: ξ̂_j ≥ wᵀτ.

    Attributes
    ----------
    drive : int
        The 1-based drive j that the bound sizes.
    other : int
        The 1-based drive i omitted with j from the facet.
    weights : sympy.ImmutableMatrix
        w = c / (c·A_j), an n × 1 column.
    """

    drive: int
    other: int
    weights: sympy.ImmutableMatrix


def facet_normal(A, omitted) -> sympy.ImmutableMatrix:
    """The normal c of the hyperplane spanned by all columns but ``omitted``.

    With A_S the n × (n−1) matrix of the remaining columns, c_r =
    (−1)^(r+1) |A_S without row r| (the cofactors of Eq. 22), so that
    c·A_s = 0 for every remaining column s.

    Parameters
    ----------
    A : matrix-like, n × (n+1)
    omitted : pair of int
        The two 1-based drives left out.

    Examples
    --------
    >>> facet_normal([[40, -40, 0], [5, 0, -24]], (1, 2)).T
    Matrix([[-24, 0]])
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    keep = [s for s in range(k) if s + 1 not in omitted]
    A_S = A[:, keep]
    if n == 1:
        return sympy.ImmutableMatrix([1])
    c = [(-1) ** r * A_S[[q for q in range(n) if q != r], :].det() for r in range(n)]
    return sympy.ImmutableMatrix([sympy.factor(x) for x in c])


def drive_bounds(A) -> list[DriveBound]:
    """The n(n+1) bounds of Eq. 25, n for each drive, in drive order.

    Parameters
    ----------
    A : matrix-like, n × (n+1), sign-normalised (μ > 0)

    Raises
    ------
    InputError
        When A is not n × (n+1), or a facet is degenerate (some n − 1
        columns do not span a hyperplane, so R2 fails for these numbers).

    Examples
    --------
    Eq. 17's matrix gives the bounds of Eq. 19 on drive 1,
    τ₁ ≤ 40.96 ξ̂₁ and τ₂ ≤ 5.12 ξ̂₁:

    >>> from sympy import Rational as R
    >>> A = [[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]]
    >>> [b.weights.T for b in drive_bounds(A) if b.drive == 1]
    [Matrix([[25/1024, 0]]), Matrix([[0, 25/128]])]
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if k != n + 1:
        raise InputError(f"decoupled sizing (Eq. 25) needs k = n + 1 drives; this matrix has n = {n}, k = {k}")
    bounds = []
    for j in range(1, k + 1):
        for i in range(1, k + 1):
            if i == j:
                continue
            c = facet_normal(A, (i, j))
            along = sympy.simplify((c.T * A[:, j - 1])[0])
            if along == 0:
                raise InputError(
                    f"drives other than {i} and {j} do not span a hyperplane: the facet is degenerate"
                )
            bounds.append(DriveBound(j, i, sympy.ImmutableMatrix([sympy.simplify(x / along) for x in c])))
    return bounds
