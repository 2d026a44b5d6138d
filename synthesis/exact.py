"""The exact kernel every stage uses: matrices, minors, primitive vectors, exact LP.

A structure matrix is read into an exact :class:`sympy.ImmutableMatrix`
(a float entry is read as the decimal it prints as, 40.96 → 1024/25, so the
paper's Eq. 16 is exact); determinants and ranks are taken over the field of
the entries with :class:`~sympy.polys.matrices.DomainMatrix` (rationals, or
fractions of the tooth symbols), which is far faster than ``Matrix.det``.

One simplification rule holds everywhere (:func:`tidy`): a symbolic entry is
written as one cancelled fraction with its common factors pulled out; a
number is left alone.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Eq. 11 (the
   pseudo-inverse), Eq. 16 (exact A), Eq. 22 (cofactor normals of a facet).

See Also
--------
synthesis.analysis : the one analysis of A built on this kernel.
synthesis.statics, synthesis.domain, synthesis.sizing : its users.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import sympy
from sympy.polys.matrices import DomainMatrix

from .io import InputError

__all__ = [
    "MatrixLike",
    "exact",
    "as_matrix",
    "column",
    "broadcast",
    "domain_matrix",
    "det",
    "rank",
    "is_zero",
    "tidy",
    "primitive_vector",
    "signed_minors",
    "cofactor_normal",
    "has_positive_null_vector",
    "exact_linprog",
    "clear_common_factors",
    "parallel",
    "known_sign",
    "facet_bounds",
]


#: What the stages accept as a matrix: a sympy matrix or nested rows of numbers.
MatrixLike = sympy.MatrixBase | Sequence[Sequence]
#: A number or an exact sympy expression.
Number = int | float | sympy.Expr


def exact(x: Number) -> Number:
    """A float read as the decimal it prints as; anything else unchanged.

    >>> exact(sympy.Float(40.96))
    1024/25
    """
    return sympy.Rational(str(x)) if isinstance(x, sympy.Float) else x


def domain_matrix(M: MatrixLike) -> DomainMatrix:
    """M over the field of its entries (rationals, or fractions of the symbols).

    >>> domain_matrix([[1, 2], [3, 4]]).domain
    QQ
    """
    return DomainMatrix.from_Matrix(sympy.Matrix(M)).to_field()


def rank(M: MatrixLike) -> int:
    """The exact rank of M, over the field of its entries.

    >>> rank([[1, 2, 3], [2, 4, 6]])
    1
    """
    return domain_matrix(M).rank()


def det(M: MatrixLike) -> sympy.Expr:
    """The exact determinant of a square M, over the field of its entries.

    >>> det([[sympy.Symbol("a"), 1], [1, 1]])
    a - 1
    """
    dm = domain_matrix(M)
    return dm.domain.to_sympy(dm.det())


def is_zero(x: Number) -> bool:
    """Whether an exact entry is zero (a symbolic one after cancelling).

    >>> a = sympy.Symbol("a")
    >>> is_zero(a / (a + 1) - 1 + 1 / (a + 1))
    True
    """
    x = sympy.sympify(x)
    return x == 0 if not x.free_symbols else sympy.cancel(x) == 0


def tidy(x: sympy.Expr) -> sympy.Expr:
    """The one simplification rule: one cancelled fraction, common factors out.

    Cheaper than :func:`sympy.factor`, which is far too slow for the minors
    of a 4 × 5 matrix of tooth ratios.  Numbers are returned unchanged.

    >>> N1, N2 = sympy.symbols("N1 N2")
    >>> tidy(N1 / N2 + N1)
    N1*(N2 + 1)/N2
    """
    return sympy.factor_terms(sympy.cancel(x)) if x.free_symbols else x


def as_matrix(A: MatrixLike, *, square: bool = False) -> sympy.ImmutableMatrix:
    """A as an exact n × k structure matrix with k ≥ n + 1 (k ≥ n when ``square``) and rank n.

    The rank is computed once here (numeric A only; a symbolic A is assumed
    generic).  Callers that hold an :class:`~synthesis.analysis.Analysis`
    skip this check altogether.

    Raises
    ------
    InputError
        Too few columns, or a rank below n.

    Examples
    --------
    >>> as_matrix([[40.96, 40.96, 0], [5.12, 0, -24]])
    Matrix([
    [1024/25, 1024/25,   0],
    [ 128/25,       0, -24]])
    """
    A = sympy.ImmutableMatrix(A).applyfunc(exact)
    n, k = A.shape
    if k < n or (k == n and not square):
        raise InputError(f"a structure matrix with {n} joints needs at least {n + 1} drives (columns), got {k}")
    if not A.free_symbols and rank(A) < n:
        raise InputError(f"the structure matrix has rank below {n}: some joint torques cannot be produced")
    return A


def column(v: MatrixLike | Sequence, length: int, what: str) -> sympy.ImmutableMatrix:
    """A column of ``length`` exact entries, or InputError naming ``what``.

    >>> column([1, 0.5], 2, "the torque").T
    Matrix([[1, 1/2]])
    """
    v = sympy.ImmutableMatrix(v).applyfunc(exact)
    if v.shape not in ((length, 1), (1, length)):
        raise InputError(f"{what} needs {length} entries, got {len(v)}")
    return v.reshape(length, 1)


def broadcast(value: Number | Sequence, k: int, what: str) -> sympy.ImmutableMatrix:
    """A k-column from a list (checked) or one number repeated.

    >>> broadcast(1, 3, "the preload").T
    Matrix([[1, 1, 1]])
    """
    if isinstance(value, (list, tuple, sympy.MatrixBase)):
        return column(value, k, what)
    return sympy.ImmutableMatrix([exact(sympy.sympify(value))] * k)


def primitive_vector(v: Sequence, *, orient: bool = True) -> list:
    """Scale v: a primitive integer vector when rational, else :func:`tidy` entries.

    With ``orient`` the first non-zero entry is made positive (DESIGN.md §4:
    μ's first entry is positive; a facet normal likewise).

    >>> primitive_vector([sympy.Rational(-3, 4), sympy.Rational(1, 2), 0])
    [3, -2, 0]
    """
    v = [sympy.sympify(x) for x in v]
    if all(x.is_rational for x in v) and any(x != 0 for x in v):
        q = [sympy.Rational(x) for x in v]
        m = math.lcm(*[y.q for y in q])  # once, not once an entry
        v = [x * m for x in q]
        g = math.gcd(*[int(x) for x in v])
        v = [sympy.Integer(x / g) for x in v]
    else:
        v = [tidy(x) for x in v]
    if orient:
        first = next((x for x in v if not is_zero(x)), None)
        if first is not None and (first.is_negative or (first.is_negative is None and first.could_extract_minus_sign())):
            v = [-x for x in v]
    return v


def signed_minors(A: MatrixLike) -> list:
    """μ_j = (−1)^(j+1) |A without column j| for an n × (n+1) A (Cramer's rule).

    A μ = 0; the entries are tidied (:func:`tidy`), not scaled.

    >>> signed_minors([[1, 1, 0], [0, 1, 1]])
    [1, -1, 1]
    """
    A = sympy.ImmutableMatrix(A)
    k = A.cols
    return [tidy((-1) ** j * det(A[:, [c for c in range(k) if c != j]])) for j in range(k)]


def cofactor_normal(A_S: MatrixLike) -> list:
    """Eq. 22's cofactors of an n × (n−1) A_S: c_r = (−1)^r |A_S without row r| (r from 0).

    Then c·a = (−1)^(n+1) det[A_S | a] for every column a, so c ⊥ A_S.

    >>> cofactor_normal(sympy.Matrix([[40], [5]]))
    [5, -40]
    """
    A_S = sympy.Matrix(A_S)
    n = A_S.rows
    if n == 1:
        return [sympy.Integer(1)]
    return [(-1) ** r * det(A_S[[q for q in range(n) if q != r], :]) for r in range(n)]


def has_positive_null_vector(A: MatrixLike) -> bool:
    """Whether a rational A has a null vector with every entry positive, decided exactly.

    Such a vector exists when A x = 0, x ≥ 1 is feasible (scale any positive
    one); with x = 1 + y that is A y = −A·1, y ≥ 0, which phase 1 of the
    simplex method decides in fractions (Bland's rule, so it ends).  No
    floats and no scipy: :func:`exact_linprog` is needed only for the
    least-sum such vector itself.

    >>> has_positive_null_vector([[1, -1, 0, 0], [0, 0, 1, -1]])
    True
    >>> has_positive_null_vector([[1, 1, 0, 0], [0, 0, 1, 1]])
    False
    """
    A = sympy.Matrix(A)
    n, k = A.shape
    rows = [[Fraction(int(x.p), int(x.q)) for x in (sympy.Rational(y) for y in A.row(i))] for i in range(n)]
    tableau = []  # [A_i | e_i | b_i] with b_i = -(A·1)_i made ≥ 0; the artificial variables k .. k+n-1 start basic
    for i, row in enumerate(rows):
        sign = -1 if sum(row) > 0 else 1
        tableau.append([sign * x for x in row] + [Fraction(int(r == i)) for r in range(n)] + [-sign * sum(row)])
    basis = list(range(k, k + n))
    while True:
        # phase 1 minimises the sum of the artificials: reduced cost of column j is c_j − Σ_{basic artificials} T_ij
        reduced = [int(j >= k) - sum(t[j] for t, b in zip(tableau, basis) if b >= k) for j in range(k + n)]
        enter = next((j for j, r in enumerate(reduced) if r < 0), None)
        if enter is None:
            return all(t[-1] == 0 for t, b in zip(tableau, basis) if b >= k)
        _, _, r = min((t[-1] / t[enter], basis[i], i) for i, t in enumerate(tableau) if t[enter] > 0)
        pivot = tableau[r][enter]
        tableau[r] = [x / pivot for x in tableau[r]]
        for i, t in enumerate(tableau):
            if i != r and t[enter]:
                f = t[enter]
                tableau[i] = [x - f * y for x, y in zip(t, tableau[r])]
        basis[r] = enter


def exact_linprog(cost: Sequence, *, ub: tuple | None = None, eq: tuple | None = None,
                  bounds: list | None = None) -> sympy.ImmutableMatrix | None:
    """Minimise costᵀx subject to G x ≤ h, E x = f and bounds, exactly.

    HiGHS solves the programme in floats; the constraints active at its
    (basic) optimum are then solved exactly, and the exact point is checked
    against every constraint.  Should the active set not fix the point (a
    degenerate optimum), the float point is rationalised and checked instead.
    The result is exact and feasible, optimal up to HiGHS's tolerance.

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
        rref, pivots = domain_matrix(sympy.Matrix.vstack(*rows).row_join(sympy.Matrix(rhs))).rref()
        if pivots == tuple(range(m)):
            point = sympy.ImmutableMatrix(rref.to_Matrix()[:m, m])
    if point is None or not _satisfies(point, G, h, E, f, bounds):
        point = sympy.ImmutableMatrix([sympy.nsimplify(v, rational=True, tolerance=1e-9) for v in x])
        if not _satisfies(point, G, h, E, f, bounds):
            raise InputError("the linear programme's optimum could not be made exact")
    return point


def _satisfies(x, G, h, E, f, bounds) -> bool:
    product = lambda M: (domain_matrix(M) * domain_matrix(x)).to_Matrix() if M.rows else sympy.zeros(0, 1)  # noqa: E731
    return (
        all(v <= 0 for v in product(G) - h)
        and all(v == 0 for v in product(E) - f)
        and all((lo is None or x[j] >= lo) and (hi is None or x[j] <= hi) for j, (lo, hi) in enumerate(bounds))
    )


def clear_common_factors(c: list, *, orient: bool = True) -> list:
    """A symbolic normal without its common factors: cleared of denominators, divided by the
    gcd of its entries, then its first non-zero entry oriented (:func:`primitive_vector`).

    >>> a, b = sympy.symbols("a b")
    >>> clear_common_factors([2 * b, -2 * a]), clear_common_factors([a / b, 1 / b])
    ([b, -a], [a, 1])
    """
    parts = [sympy.fraction(sympy.cancel(sympy.sympify(x))) for x in c]
    denominator = sympy.lcm_list([q for _, q in parts])
    numerators = [sympy.expand(p * sympy.cancel(denominator / q)) for p, q in parts]
    common = sympy.gcd_list([x for x in numerators if x != 0])
    return primitive_vector([sympy.cancel(x / common) for x in numerators], orient=orient)


def known_sign(x: sympy.Expr) -> int | None:
    """+1 or −1 when x has that sign for every value of its positive symbols, else None (0 for zero).

    A rational function is decided by its numerator and denominator, each a
    polynomial whose terms all have one sign (a polynomial is its own numerator).

    >>> N1, N2 = sympy.symbols("N1 N2", positive=True)
    >>> a = sympy.Symbol("a")
    >>> known_sign(-N2 / N1), known_sign(N1 - N2), known_sign(a), known_sign(sympy.Integer(0))
    (-1, None, None, 0)
    """
    x = sympy.sympify(x)
    if x.is_zero:
        return 0
    if x.is_positive or x.is_negative:
        return 1 if x.is_positive else -1
    full = sympy.expand(x)
    signs = []
    for part in (full, sympy.Integer(1)) if _exact_polynomial(full) else sympy.fraction(sympy.cancel(x)):
        if not all(s.is_positive for s in part.free_symbols):
            return None
        terms = {sympy.sign(t.as_coeff_Mul()[0]) for t in sympy.Add.make_args(sympy.expand(part))}
        if len(terms) != 1:
            return None
        signs.append(int(terms.pop()))
    return signs[0] * signs[1]


def facet_bounds(coefficients, limits, signs=None) -> tuple[sympy.Expr, sympy.Expr]:
    """Σ_j min(0, d_j) ξ̂_j and Σ_j max(0, d_j) ξ̂_j (Eq. 23), a term dropped or kept where d_j's
    sign is known (:func:`known_sign`, or ``signs`` given), an unevaluated ``Min``/``Max`` only
    where it is not.

    >>> N1, N2 = sympy.symbols("N1 N2", positive=True)
    >>> a, xi1, xi2 = sympy.symbols("a xi1 xi2")
    >>> facet_bounds([-N2 / N1, a], [xi1, xi2])
    (xi2*Min(0, a) - N2*xi1/N1, xi2*Max(0, a))
    """
    low, high = sympy.Integer(0), sympy.Integer(0)
    signs = [known_sign(d) for d in coefficients] if signs is None else signs
    for d, x, sign in zip(coefficients, limits, signs):
        if sign == -1:
            low += d * x
        elif sign == 1:
            high += d * x
        elif sign is None:
            low += sympy.Min(0, d, evaluate=False) * x
            high += sympy.Max(0, d, evaluate=False) * x
    return low, high


def parallel(a: Sequence, b: Sequence) -> bool:
    """Whether two normals are parallel (every 2 × 2 minor of [a b] vanishes): the same hyperplane.

    >>> a, b = sympy.symbols("a b")
    >>> parallel([b, -a], [2 * b, -2 * a]), parallel([b, -a], [a, -b])
    (True, False)
    """
    return all(_vanishes(a[r] * b[s] - a[s] * b[r]) for r in range(len(a)) for s in range(r + 1, len(a)))


def _vanishes(x) -> bool:
    """Whether x is identically zero: expanded, a polynomial with exact coefficients is zero only
    when it is the zero polynomial; anything else is first brought to one cancelled fraction."""
    x = sympy.expand(x)
    if x == 0:
        return True
    if _exact_polynomial(x):
        return False
    return sympy.expand(sympy.cancel(x)) == 0


def _exact_polynomial(x: sympy.Expr) -> bool:
    """Whether the expanded x is a polynomial in its symbols with exact (not Float) coefficients."""
    return x.is_polynomial() and not x.has(sympy.Float)
