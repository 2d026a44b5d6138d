"""Statics of a redundantly driven arm: τ = A ξ (Eq. 5, Sec. 2 and 4).

This module holds the null space of the structure matrix and the sign
normalisation of DESIGN.md §4 (Eq. 16 → Eq. 17).  Everything is exact when
A is rational or symbolic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy

from .io import InputError

__all__ = ["null_vector", "Normalized", "normalize_signs"]


def _as_matrix(A) -> sympy.ImmutableMatrix:
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if k <= n:
        raise InputError(f"a structure matrix with {n} joints needs at least {n + 1} drives (columns), got {k}")
    return A


def null_vector(A) -> sympy.ImmutableMatrix:
    """The null vector μ of an n × (n+1) structure matrix, A μ = 0.

    Its entries are the signed maximal minors, μ_j = (−1)^(j+1) |A without
    column j| (Cramer's rule), so the form is exact for a symbolic A too.
    For a rational A it is scaled to a primitive integer vector; in every
    case the first non-zero entry is made positive.

    Parameters
    ----------
    A : matrix-like, n × (n+1)

    Raises
    ------
    InputError
        When A is not n × (n+1) or its rank is below n.

    Examples
    --------
    Eq. 16 of the paper:

    >>> from sympy import Rational as R
    >>> null_vector([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]).T
    Matrix([[75, -75, 16]])
    """
    A = _as_matrix(A)
    n, k = A.shape
    if k != n + 1:
        raise InputError(f"a single null vector needs k = n + 1 drives; this matrix has n = {n}, k = {k}")
    mu = [sympy.factor((-1) ** j * A[:, [c for c in range(k) if c != j]].det()) for j in range(k)]
    if all(sympy.simplify(m) == 0 for m in mu):
        raise InputError(f"the structure matrix has rank below {n}: its null space is more than a line")
    if all(m.is_rational for m in mu):
        exact = [sympy.Rational(m) for m in mu]
        scale = sympy.Rational(math.lcm(*[q.q for q in exact]), math.gcd(*[q.p for q in exact]))
        mu = [m * scale for m in exact]
    first = next(m for m in mu if sympy.simplify(m) != 0)
    if first.is_negative or (first.is_negative is None and first.could_extract_minus_sign()):
        mu = [-m for m in mu]
    return sympy.ImmutableMatrix(mu)


@dataclass(frozen=True)
class Normalized:
    """A structure matrix with motor senses redefined so that μ > 0 (Eq. 17).

    Attributes
    ----------
    structure_matrix : sympy.ImmutableMatrix
        A with the flipped columns negated.
    null_vector : sympy.ImmutableMatrix
        μ with the same entries negated: every entry positive.
    flipped_drives : tuple of int
        The 1-based drives whose positive sense was redefined.
    """

    structure_matrix: sympy.ImmutableMatrix
    null_vector: sympy.ImmutableMatrix
    flipped_drives: tuple[int, ...]


def normalize_signs(A, mu=None) -> Normalized:
    """Redefine each motor's positive sense so that the null vector is positive.

    Flipping motor j's sense negates column j of A and entry j of μ; every
    column whose μ_j < 0 is flipped (DESIGN.md §4).

    Parameters
    ----------
    A : matrix-like, n × (n+1)
    mu : matrix-like, optional
        The null vector; :func:`null_vector` by default.

    Raises
    ------
    InputError
        When an entry of μ is zero (the drives cannot all be unidirectional)
        or its sign is unknown (a symbolic entry of undetermined sign).

    Examples
    --------
    Eq. 16 → Eq. 17:

    >>> from sympy import Rational as R
    >>> out = normalize_signs([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])
    >>> out.structure_matrix
    Matrix([
    [1024/25, -1024/25,   0],
    [ 128/25,        0, -24]])
    >>> out.null_vector.T, out.flipped_drives
    (Matrix([[75, 75, 16]]), (2,))
    """
    A = _as_matrix(A)
    mu = null_vector(A) if mu is None else sympy.ImmutableMatrix(mu)
    flipped = []
    for j, m in enumerate(mu, start=1):
        if m.is_zero:
            raise InputError(f"null vector entry {j} is zero: drive {j} cannot be kept unidirectional")
        if m.is_negative:
            flipped.append(j)
        elif not m.is_positive:
            raise InputError(f"the sign of null vector entry {j} ({m}) is not determined; give tooth numbers")
    signs = sympy.diag(*[-1 if j in flipped else 1 for j in range(1, len(mu) + 1)])
    return Normalized(
        sympy.ImmutableMatrix(A * signs), sympy.ImmutableMatrix(signs * mu), tuple(flipped)
    )
