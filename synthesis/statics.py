"""Statics of a redundantly driven arm: τ = A ξ (Eq. 5, Sec. 2 and 4).

This module holds the null space of the structure matrix, the sign
normalisation of DESIGN.md §4 (Eq. 16 → Eq. 17), the pseudo-inverse, the
general solution ξ = A⁺τ + λμ (Eq. 11) with its orthogonality (Eq. 12), the
unidirectional-controllability test and the bias that keeps every drive at
or above a preload.  Everything is exact when A is rational or symbolic;
a float entry is read as the decimal it prints as (40.96 → 1024/25).

For k > n + 1 drives the homogeneous part has k − n dimensions and the bias
is a linear programme (:func:`solve_torques`): the least total drive torque
with every drive at or above the preload and under its limit.  It is solved
by HiGHS in floats, and the optimal vertex is then recomputed exactly from
the constraints HiGHS reports as active; the exact point is checked against
every constraint, so what is returned is exact and feasible (optimal up to
HiGHS's tolerance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import sympy
from sympy.polys.matrices import DomainMatrix

from .io import InputError

__all__ = [
    "null_vector",
    "null_space",
    "Normalized",
    "normalize_signs",
    "pseudo_inverse",
    "Controllability",
    "unidirectional_controllability",
    "Bias",
    "least_bias",
    "TorqueSolution",
    "solve_torques",
    "exact_linprog",
]


def _dm(M) -> DomainMatrix:
    """M over the field of its entries (rationals, or fractions of the symbols)."""
    return DomainMatrix.from_Matrix(sympy.Matrix(M)).to_field()


def _rank(M) -> int:
    return _dm(M).rank()


def _det(M) -> sympy.Expr:
    """An exact determinant, computed over the field of the entries (fast)."""
    dm = _dm(M)
    return dm.domain.to_sympy(dm.det())


def _is_zero(x) -> bool:
    return x == 0 if not x.free_symbols else sympy.cancel(x) == 0


def _tidy(x: sympy.Expr) -> sympy.Expr:
    """A symbolic entry as one fraction with its common factors pulled out.

    Cheaper than :func:`sympy.factor`, which is far too slow for the minors
    of a 4 × 5 matrix of tooth ratios.
    """
    return sympy.factor_terms(sympy.cancel(x)) if x.free_symbols else x


def _exact(x):
    return sympy.Rational(str(x)) if isinstance(x, sympy.Float) else x


def _as_matrix(A, square: bool = False) -> sympy.ImmutableMatrix:
    """A as an exact matrix with k ≥ n + 1 (k ≥ n when ``square``) and full rank."""
    A = sympy.ImmutableMatrix(A).applyfunc(_exact)
    n, k = A.shape
    if k < n or (k == n and not square):
        raise InputError(f"a structure matrix with {n} joints needs at least {n + 1} drives (columns), got {k}")
    if not A.free_symbols and _rank(A) < n:
        raise InputError(f"the structure matrix has rank below {n}: some joint torques cannot be produced")
    return A


def _column(v, length: int, what: str) -> sympy.ImmutableMatrix:
    """A column of ``length`` exact entries, or InputError naming ``what``."""
    v = sympy.ImmutableMatrix(v).applyfunc(_exact)
    if v.shape not in ((length, 1), (1, length)):
        raise InputError(f"{what} needs {length} entries, got {len(v)}")
    return v.reshape(length, 1)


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
    mu = [(-1) ** j * _det(A[:, [c for c in range(k) if c != j]]) for j in range(k)]
    mu = [_tidy(m) for m in mu]
    if all(_is_zero(m) for m in mu):
        raise InputError(f"the structure matrix has rank below {n}: its null space is more than a line")
    if all(m.is_rational for m in mu):
        exact = [sympy.Rational(m) for m in mu]
        scale = sympy.Rational(math.lcm(*[q.q for q in exact]), math.gcd(*[q.p for q in exact]))
        mu = [m * scale for m in exact]
    first = next(m for m in mu if not _is_zero(m))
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


def null_space(A) -> sympy.ImmutableMatrix:
    """A basis of the null space of A as the columns of a k × (k − n) matrix.

    For k = n + 1 it is the single column :func:`null_vector`; for k > n + 1
    the exact basis of :meth:`sympy.Matrix.nullspace`, each column scaled to
    a primitive integer vector when A is rational.

    Examples
    --------
    >>> null_space([[1, 1, 0, 0], [0, 1, 1, 1]]).T
    Matrix([
    [1, -1, 1, 0],
    [1, -1, 0, 1]])
    """
    A = _as_matrix(A)
    n, k = A.shape
    if k == n + 1:
        return null_vector(A)
    basis = A.nullspace(simplify=True)
    if len(basis) != k - n:
        raise InputError(f"the structure matrix has rank below {n}: some joint torques cannot be produced")
    scaled = []
    for v in basis:
        if all(x.is_rational for x in v):
            v = v * math.lcm(*[sympy.Rational(x).q for x in v])
            v = v / math.gcd(*[int(x) for x in v])
        scaled.append(v)
    return sympy.ImmutableMatrix.hstack(*scaled)


def pseudo_inverse(A) -> sympy.ImmutableMatrix:
    """The Moore–Penrose pseudo-inverse A⁺ = Aᵀ(AAᵀ)⁻¹ of a full-rank A (Eq. 11).

    Examples
    --------
    >>> pseudo_inverse([[1, 1, 0], [0, 1, 1]])
    Matrix([
    [ 2/3, -1/3],
    [ 1/3,  1/3],
    [-1/3,  2/3]])
    """
    A = _as_matrix(A)
    if A.free_symbols:
        return sympy.ImmutableMatrix((A.T * (A * A.T).inv()).applyfunc(sympy.simplify))
    return sympy.ImmutableMatrix((_dm(A.T) * _dm(A * A.T).inv()).to_Matrix())


@dataclass(frozen=True)
class Controllability:
    """Whether the drives can all be kept unidirectional by a bias.

    Attributes
    ----------
    controllable : bool
        True when the null space holds a vector with no zero entry.
    dead_drives : tuple of int
        The 1-based drives that are zero on every null vector: no bias can
        load them, so their meshes can unload (empty when controllable).
    """

    controllable: bool
    dead_drives: tuple[int, ...]


def unidirectional_controllability(A) -> Controllability:
    """Test whether some null vector of A is free of zeros (rule R2, Sec. 3).

    Entry j of every null vector vanishes exactly when row j of a null-space
    basis is zero; otherwise a generic combination of the basis avoids every
    zero, and redefining motor senses makes it positive.

    Examples
    --------
    >>> unidirectional_controllability([[1, 1, 1], [1, 1, 2]])
    Controllability(controllable=False, dead_drives=(3,))
    >>> unidirectional_controllability([[1, -1, 0], [1, 0, -2]]).controllable
    True
    """
    A = _as_matrix(A)
    n, k = A.shape
    if k == n + 1:
        basis = sympy.ImmutableMatrix([(-1) ** j * _det(A[:, [c for c in range(k) if c != j]]) for j in range(k)])
        if all(_is_zero(x) for x in basis):
            raise InputError(f"the structure matrix has rank below {n}: its null space is more than a line")
    else:
        basis = null_space(A)
    dead = tuple(j + 1 for j in range(k) if all(_is_zero(x) for x in basis[j, :]))
    return Controllability(not dead, dead)


def _require_controllable(A) -> None:
    result = unidirectional_controllability(A)
    if not result.controllable:
        drives = ", ".join(map(str, result.dead_drives))
        raise InputError(
            f"not unidirectionally controllable: every null vector is zero on drive {drives}, "
            "so no bias keeps its mesh loaded"
        )


@dataclass(frozen=True)
class Bias:
    """The bias λ of Eq. 11 for k = n + 1 drives and a required τ.

    Attributes
    ----------
    least : sympy.Expr
        max_j (ξ_min − (A⁺τ)_j)/μ_j: the least λ keeping every ξ_j ≥ ξ_min.
    greatest : sympy.Expr or None
        min_j (ξ̂_j − (A⁺τ)_j)/μ_j: the greatest λ keeping every ξ_j ≤ ξ̂_j
        (None without limits).
    binding : int
        The 1-based drive that sits exactly at the preload at λ = least.
    feasible : bool
        least ≤ greatest (True without limits).
    """

    least: sympy.Expr
    greatest: sympy.Expr | None
    binding: int
    feasible: bool


def least_bias(A, torque, preload=0, limits=None, mu=None) -> Bias:
    """The least bias λ that keeps every drive at or above a preload (DESIGN.md §4).

    With ξ = A⁺τ + λμ and μ > 0, ξ_j ≥ ξ_min for all j exactly when
    λ ≥ max_j (ξ_min − (A⁺τ)_j)/μ_j, and ξ_j ≤ ξ̂_j when
    λ ≤ min_j (ξ̂_j − (A⁺τ)_j)/μ_j.

    Parameters
    ----------
    A : matrix-like, n × (n+1), sign-normalised (μ > 0, Eq. 17)
    torque : sequence of n numbers, the required τ
    preload : number or sequence of k numbers, ξ_min
    limits : sequence of k numbers, optional, ξ̂
    mu : the null vector, :func:`null_vector` by default

    Examples
    --------
    Eq. 17's arm holding τ = (100, 50) with every drive at 1 or more:

    >>> from sympy import Rational as R
    >>> A = [[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]]
    >>> b = least_bias(A, [100, 50], preload=1)
    >>> b.least, b.binding
    (512221/2945536, 3)
    >>> solve_torques(A, [100, 50], preload=1).drive_torques.T
    Matrix([[925/64, 3075/256, 1]])
    """
    A = _as_matrix(A)
    n, k = A.shape
    mu = null_vector(A) if mu is None else _column(mu, k, "the null vector")
    for j, m in enumerate(mu, start=1):
        if not m.is_positive:
            raise InputError(f"null vector entry {j} is {m}, not positive: normalise the motor senses first (Eq. 17)")
    return _bias(pseudo_inverse(A) * _column(torque, n, "the torque"), mu, preload, limits)


def _bias(p, mu, preload, limits) -> Bias:
    """The bias interval for the particular solution p and a positive μ."""
    k = len(mu)
    lows = _broadcast(preload, k, "the preload") - p
    candidates = [lows[j] / mu[j] for j in range(k)]
    least = max(candidates)
    binding = candidates.index(least) + 1
    greatest = None
    if limits is not None:
        highs = _broadcast(limits, k, "the limits") - p
        greatest = min(highs[j] / mu[j] for j in range(k))
    return Bias(least, greatest, binding, greatest is None or bool(least <= greatest))


def _broadcast(value, k: int, what: str) -> sympy.ImmutableMatrix:
    if isinstance(value, (list, tuple, sympy.MatrixBase)):
        return _column(value, k, what)
    return sympy.ImmutableMatrix([_exact(sympy.sympify(value))] * k)


@dataclass(frozen=True)
class TorqueSolution:
    """Drive torques for a required joint torque, ξ = A⁺τ + N y (Eq. 11).

    Attributes
    ----------
    drive_torques : sympy.ImmutableMatrix
        ξ (k × 1), every entry at or above the preload (and under the
        limits when given).
    particular : sympy.ImmutableMatrix
        A⁺τ, orthogonal to the null space (Eq. 12).
    homogeneous : sympy.ImmutableMatrix
        ξ − A⁺τ, in the null space: it changes no joint torque.
    bias : tuple of sympy.Expr
        The null-space coordinates y of the homogeneous part (λ for k = n+1).
    """

    drive_torques: sympy.ImmutableMatrix
    particular: sympy.ImmutableMatrix
    homogeneous: sympy.ImmutableMatrix
    bias: tuple


def solve_torques(A, torque, preload=0, limits=None) -> TorqueSolution | None:
    """Drive torques producing τ with every drive at or above the preload (Eq. 11).

    For k = n + 1 the bias is :func:`least_bias`; for k > n + 1 it is the
    linear programme "least total drive torque Σξ_j subject to Aξ = τ,
    ξ ≥ ξ_min, ξ ≤ ξ̂", solved by HiGHS and made exact (module docstring).
    A must be sign-normalised for k = n + 1 (μ > 0); for k > n + 1 the
    motor senses are taken as given.

    Returns
    -------
    TorqueSolution, or None when no ξ within the limits produces τ.

    Raises
    ------
    InputError
        When a drive is zero on every null vector (not unidirectionally
        controllable), or a length is wrong.

    Examples
    --------
    >>> s = solve_torques([[1, -1, 0, 0], [0, 1, -1, -1]], [1, 0], preload=1)
    >>> s.drive_torques.T, s.bias
    (Matrix([[3, 2, 1, 1]]), (6/5, 6/5))
    """
    A = _as_matrix(A)
    _require_controllable(A)
    return _solver(A)(torque, preload, limits)


def _solver(A):
    """solve_torques for one checked matrix, with A⁺ and the null space computed once."""
    n, k = A.shape
    P, N = pseudo_inverse(A), null_space(A)
    if k == n + 1:
        for j, m in enumerate(N, start=1):
            if not m.is_positive:
                raise InputError(f"null vector entry {j} is {m}, not positive: normalise the motor senses first (Eq. 17)")
    gram = (N.T * N).inv()

    def solve(torque, preload=0, limits=None):
        tau = _column(torque, n, "the torque")
        p = sympy.ImmutableMatrix(P * tau)
        if k == n + 1:
            bias = _bias(p, N, preload, limits)
            if not bias.feasible:
                return None
            return TorqueSolution(sympy.ImmutableMatrix(p + bias.least * N), p, bias.least * N, (bias.least,))
        low = _broadcast(preload, k, "the preload")
        high = None if limits is None else _broadcast(limits, k, "the limits")
        xi = _exact_lp(A, tau, low, high)
        if xi is None:
            return None
        return TorqueSolution(xi, p, sympy.ImmutableMatrix(xi - p), tuple(gram * N.T * (xi - p)))

    return solve


def _exact_lp(A, tau, low, high):
    """The exact vertex of min Σξ, Aξ = τ, low ≤ ξ ≤ high, or None if infeasible."""
    k = A.cols
    bounds = [(low[j], None if high is None else high[j]) for j in range(k)]
    return exact_linprog([1] * k, eq=(A, tau), bounds=bounds)


def exact_linprog(cost, ub=None, eq=None, bounds=None):
    """Minimise costᵀx subject to G x ≤ h, E x = f and bounds, exactly.

    HiGHS solves the programme in floats; the constraints active at its
    (basic) optimum are then solved exactly, and the exact point is checked
    against every constraint.  Should the active set not fix the point (a
    degenerate optimum), the float point is rationalised and checked instead.

    Parameters
    ----------
    cost : sequence of exact numbers, length m
    ub, eq : pair (matrix, column), optional
        G x ≤ h and E x = f.
    bounds : list of (lower, upper) pairs, optional
        None for an open side; x ≥ 0 by default.

    Returns
    -------
    sympy.ImmutableMatrix or None
        The exact optimum, or None when the programme is infeasible.

    Examples
    --------
    >>> exact_linprog([1, 1], ub=([[-1, -2], [-3, -1]], [-2, -3])).T
    Matrix([[4/5, 3/5]])
    """
    from scipy.optimize import linprog

    m = len(cost)
    bounds = bounds or [(0, None)] * m
    G, h = (sympy.Matrix(ub[0]), sympy.Matrix(ub[1])) if ub else (sympy.zeros(0, m), sympy.zeros(0, 1))
    E, f = (sympy.Matrix(eq[0]), sympy.Matrix(eq[1])) if eq else (sympy.zeros(0, m), sympy.zeros(0, 1))
    fl = lambda M: [[float(x) for x in M.row(i)] for i in range(M.rows)] or None  # noqa: E731
    res = linprog(
        [float(c) for c in cost],
        A_ub=fl(G), b_ub=[float(x) for x in h] or None,
        A_eq=fl(E), b_eq=[float(x) for x in f] or None,
        bounds=[(None if lo is None else float(lo), None if hi is None else float(hi)) for lo, hi in bounds],
        method="highs",
    )
    if res.status == 2:
        return None
    if res.status != 0:
        raise InputError(f"the linear programme failed: {res.message}")
    x = res.x
    close = lambda a, b: abs(a - float(b)) <= 1e-7 * max(1.0, abs(a), abs(float(b)))  # noqa: E731
    rows = [E.row(i) for i in range(E.rows)]
    rhs = list(f)
    for i in range(G.rows):
        if close(float(sum(float(G[i, j]) * x[j] for j in range(m))), h[i]):
            rows.append(G.row(i))
            rhs.append(h[i])
    for j, (lo, hi) in enumerate(bounds):
        for b in (lo, hi):
            if b is not None and close(x[j], b):
                rows.append(sympy.Matrix([[1 if c == j else 0 for c in range(m)]]))
                rhs.append(b)
    point = None
    if rows:
        rref, pivots = _dm(sympy.Matrix.vstack(*rows).row_join(sympy.Matrix(rhs))).rref()
        if pivots == tuple(range(m)):
            point = sympy.ImmutableMatrix(rref.to_Matrix()[:m, m])
    if point is None or not _satisfies(point, G, h, E, f, bounds):
        point = sympy.ImmutableMatrix([sympy.nsimplify(v, rational=True, tolerance=1e-9) for v in x])
        if not _satisfies(point, G, h, E, f, bounds):
            raise InputError("the linear programme's optimum could not be made exact")
    return point


def _satisfies(x, G, h, E, f, bounds) -> bool:
    product = lambda M: (_dm(M) * _dm(x)).to_Matrix() if M.rows else sympy.zeros(0, 1)  # noqa: E731
    return (
        all(v <= 0 for v in product(G) - h)
        and all(v == 0 for v in product(E) - f)
        and all((lo is None or x[j] >= lo) and (hi is None or x[j] <= hi) for j, (lo, hi) in enumerate(bounds))
    )
