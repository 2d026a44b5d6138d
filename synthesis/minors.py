"""The minors of a structure matrix by name: the compact form of Eq. 22–25.

Every boundary hyperplane of the available joint-torque domain D̂ is spanned
by a set S of n − 1 columns of A.  Its normal's coefficients are the
(n−1)×(n−1) minors of A_S (the cofactors of Eq. 22), and c·A_j is, up to
sign, the n × n minor of the columns S ∪ {j} (Eq. 23–24).  For k = n + 1 the
hyperplane that leaves out drives i and j has

    c_r = (−1)^(r+1) |A^r_ij|,   c·A_i = ±|A_j|,   c·A_j = ±|A_i|,

with |A_j| the maximal minor without column j, and μ_j ∝ (−1)^(j+1) |A_j|
(Cramer's rule) gives the drive's sign σ_j (DESIGN.md §9).

Naming rules (the choices where DESIGN.md is silent):

* a minor that is a number or a signed monomial of degree at most
  :data:`MONOMIAL_DEGREE` (a product of at most two ratios) is written out:
  sparse patterns keep their short form, and a numeric A (the experimental
  arm, Eq. 19) gets no names at all;
* any other minor (a sum, or a longer product of ratios, which recurs along
  a serial gear train) gets a name when first met: ``D<j>`` for |A_j| and
  ``M<r>_<ij>`` for |A^r_ij| when k = n + 1; ``D_<T>`` and ``M<r>_<S>`` by
  the kept columns T, S when k > n + 1 (indices joined, by ``_`` when k ≥ 10);
* equal minors share the first name, a minor equal to minus a named one is
  written ``-name``, and zero minors vanish;
* a definition is the expanded minor with its monomial content pulled out
  (:func:`sympy.factor_terms`; a full factorisation is too slow at the
  scale of the 4-DOF catalog);
* for k = n + 1, :func:`maximal_by_cofactors` writes each named |A_j| as
  its cofactor expansion (Eq. 22) in the named (n−1)×(n−1) minors, along
  the row or column that gives the shortest form (the catalogs use it).

References
----------
Chang & Tsai (1993), Eq. 11 (μ), Eq. 19 (n = 2), Eq. 22–25 (the facets of D̂
by the minors of A).

See Also
--------
synthesis.kinematics : A in stage ratios (:func:`~synthesis.kinematics.structure_matrix_ratios`).
synthesis.domain : the same hyperplanes, numerically and in full.
synthesis.catalog : the minor form of every catalog entry.
"""

from __future__ import annotations

import functools
import itertools
from dataclasses import dataclass, field

import sympy
from sympy.polys.matrices import DomainMatrix
from sympy.polys.rings import PolyElement, PolyRing

from .io import NaturalLatexPrinter, latex, lex_order
from .minor_text import broken_lines, minor_str, plain_polynomial, visible_length

__all__ = ["MONOMIAL_DEGREE", "NamedPlane", "MinorForm", "minor_form", "expand_names", "name_latex",
           "maximal_by_cofactors", "cofactor_forms", "where_lines", "LINE_WIDTH"]

#: The longest product of symbols a minor is written out as (longer ones get a name).
MONOMIAL_DEGREE = 2


def _degree(monomial: sympy.Expr) -> int:
    """The number of symbol factors of a signed monomial, with multiplicity.

    >>> a, b = sympy.symbols("a b")
    >>> _degree(-3 * a**2 * b)
    3
    """
    return sum(abs(int(e)) for b, e in (f.as_base_exp() for f in sympy.Mul.make_args(monomial)) if not b.is_number)


def _index(columns, k: int) -> str:
    return ("_" if k >= 10 else "").join(str(c + 1) for c in columns)


class _Namer:
    """The names given so far: polynomial → name (and its negative → −name), in the order they were met."""

    def __init__(self, ring):
        self.ring = ring
        self.names: dict = {}
        self.minors: dict = {}
        self.signs: dict[sympy.Symbol, int | None] = {}
        self.positive = all(getattr(s, "is_positive", False) for s in getattr(ring, "symbols", ()))

    def name(self, value, label: str) -> sympy.Expr:
        """The minor as written: a number, a monomial, ``name`` or ``-name``."""
        if not value:
            return sympy.Integer(0)
        if value in self.names:  # a name is never a short monomial, so look it up first
            return self.names[value]
        if self.written_out(value):
            return _to_sympy(self.ring, value)
        symbol = sympy.Symbol(label)
        self.names[value], self.names[_negated(value)] = symbol, -symbol
        self.minors[symbol] = value
        self.signs[symbol] = self.sign(value)
        return symbol

    def written_out(self, value) -> bool:
        """Whether a minor is a number or a signed monomial of degree ≤ :data:`MONOMIAL_DEGREE`
        (read off the polynomial's terms when its coefficients are rationals and its generators symbols)."""
        if _plain_ring(getattr(value, "ring", None)):
            return len(value) == 1 and sum(next(iter(value))) <= MONOMIAL_DEGREE
        expr = _to_sympy(self.ring, value)
        return not isinstance(expr, sympy.Add) and _degree(expr) <= MONOMIAL_DEGREE

    def sign(self, value) -> int | None:
        """+1 or −1 when every coefficient of a polynomial in positive symbols has that sign, else None."""
        if not self.positive or not hasattr(value, "coeffs"):
            return None
        return _coefficient_sign(value)


@functools.lru_cache(maxsize=1 << 16)
def _negated(value):
    """−value (memoised with its hash: the entries of a catalog name the same minors)."""
    return -value


@functools.lru_cache(maxsize=1 << 16)
def _coefficient_sign(value) -> int | None:
    """+1 or −1 when every coefficient of a polynomial has that sign, else None (memoised)."""
    signs = {1 if c > 0 else -1 for c in value.coeffs()}
    return signs.pop() if len(signs) == 1 else None


@functools.lru_cache(maxsize=256)
def _plain_ring(ring) -> bool:
    """Whether a polynomial ring has rational coefficients and symbols for generators."""
    return ring is not None and (ring.domain.is_ZZ or ring.domain.is_QQ) and all(g.is_Symbol for g in ring.symbols)


def _to_sympy(ring, value) -> sympy.Expr:
    """A ring element as a sympy expression (a polynomial's memoised: a catalog's entries share their minors)."""
    return _polynomial_expr(value) if isinstance(value, PolyElement) else ring.to_sympy(value)


@functools.lru_cache(maxsize=1 << 16)
def _polynomial_expr(value: PolyElement) -> sympy.Expr:
    return value.as_expr()


def _factored(ring, value) -> sympy.Expr:
    """A minor with its monomial and numeric content pulled out (a polynomial's memoised, as :func:`_to_sympy`)."""
    if not isinstance(value, PolyElement):
        return sympy.factor_terms(ring.to_sympy(value))
    return _factored_polynomial(value)


@functools.lru_cache(maxsize=1 << 16)
def _factored_polynomial(value: PolyElement) -> sympy.Expr:
    terms = value.terms()
    if len(terms) == 1:
        return _polynomial_expr(value)
    monomial = tuple(min(m[i] for m, _ in terms) for i in range(value.ring.ngens))
    rest = value.ring.from_dict({tuple(e - g for e, g in zip(m, monomial)): c for m, c in terms})
    content, rest = rest.primitive()
    outside = [value.ring.domain.to_sympy(content)] if content != 1 else []
    outside += [g ** e for g, e in zip(value.ring.symbols, monomial) if e]
    return sympy.Mul(*outside, rest.as_expr(), evaluate=False) if outside else _polynomial_expr(value)


@dataclass(frozen=True)
class NamedPlane:
    """One boundary hyperplane of D̂ with its minors by name.

    Attributes
    ----------
    spanning : tuple of int
        The 1-based drives S whose columns span it (c·A_j = 0).
    omitted : tuple of int
        The other drives, those that bound it.
    normal : tuple of sympy.Expr
        c, entries numbers, monomials or names.
    coefficients : tuple of sympy.Expr
        c·A_j for the omitted drives, in their order.
    """

    spanning: tuple[int, ...]
    omitted: tuple[int, ...]
    normal: tuple[sympy.Expr, ...]
    coefficients: tuple[sympy.Expr, ...]


@dataclass(frozen=True)
class MinorForm:
    """The boundary hyperplanes of D̂ of a symbolic A, by named minors.

    Attributes
    ----------
    planes : tuple of NamedPlane
        For k = n + 1 one per omitted pair (i, j), lexicographically; for
        k > n + 1 one per hyperplane, that is per spanning set (the drives
        whose columns lie in it), with the normal of least degree among the
        sets of n − 1 of those columns.
    maximal : tuple of sympy.Expr
        |A_j| for k = n + 1 (by name), else empty.
    minors : dict
        name → the minor, an element of ``ring``, in the order the names were met.
    signs : dict
        name → +1 or −1 when the minor has that sign for all positive
        symbols (every coefficient of its polynomial has it), else None.
    ring : sympy domain
        The ring of the minors.
    definitions : dict
        name → definition (a sympy expression: the minor with its content pulled out),
        in the order of ``minors``; built on first use (a catalog entry prints the
        minors from their polynomials, :mod:`synthesis.minor_text`).
    """

    planes: tuple[NamedPlane, ...]
    maximal: tuple[sympy.Expr, ...]
    minors: dict
    signs: dict
    ring: object = field(default=None, compare=False, repr=False)

    @functools.cached_property
    def definitions(self) -> dict:
        """name → definition (sympy), built on first use."""
        return {s: self.definition(s) for s in self.minors}

    def definition(self, name: sympy.Symbol) -> sympy.Expr:
        """The definition of one name (memoised on its polynomial)."""
        return _factored(self.ring, self.minors[name])

    def expand(self, expr: sympy.Expr) -> sympy.Expr:
        """``expr`` with every name replaced by its definition."""
        expr = sympy.sympify(expr)
        return expr.xreplace({s: self.definition(s) for s in expr.free_symbols if s in self.minors})

    def null_vector(self) -> tuple[sympy.Expr, ...]:
        """μ_j = (−1)^(j+1) |A_j| (Cramer's rule), by name; k = n + 1 only."""
        return tuple((-1) ** j * d for j, d in enumerate(self.maximal))


def expand_names(expr, definitions: dict) -> sympy.Expr:
    """Replace names by their definitions, repeatedly, until none is left.

    >>> a, b, D1 = sympy.symbols("a b D1")
    >>> expand_names(2 * D1, {D1: a - b})
    2*a - 2*b
    """
    expr = sympy.sympify(expr)
    names = set(definitions)
    for _ in range(len(definitions) + 1):
        if not expr.free_symbols & names:
            return expr
        expr = expr.xreplace(definitions)
    raise ValueError("the definitions refer to each other in a cycle")


def _braced(index: str) -> str:
    return index if len(index) == 1 else f"{{{index}}}"


@functools.lru_cache(maxsize=1 << 12)
def name_latex(name: sympy.Symbol) -> str:
    r"""The LaTeX of a name: ``\rho_{j,s}``, ``\Delta_j``, ``\Delta^{(r)}_{ij}``, ``\sigma_j``, ``\hat{\xi}_{j}``.

    >>> name_latex(sympy.Symbol("M2_13")), name_latex(sympy.Symbol("rho1_2")), name_latex(sympy.Symbol("D4"))
    ('\\Delta^{(2)}_{13}', '\\rho_{1,2}', '\\Delta_4')
    """
    text = str(name)
    if text.startswith("rho"):
        j, s = text[3:].split("_", 1)
        return rf"\rho_{{{j},{s}}}"
    if text.startswith("D"):
        return rf"\Delta_{_braced(text[1:].lstrip('_'))}"
    if text.startswith("M"):
        r, cols = text[1:].split("_", 1)
        return rf"\Delta^{{({r})}}_{_braced(cols)}"
    if text.startswith("sigma"):
        return rf"\sigma_{_braced(text[5:])}"
    if text.startswith("xi"):
        return rf"\hat{{\xi}}_{{{text[2:]}}}"
    return latex(name)


def minor_form(A, *, gens: tuple | None = None) -> MinorForm:
    """The hyperplanes of D̂ = {Aξ : 0 ≤ ξ ≤ ξ̂} by named minors (Eq. 22–25).

    Parameters
    ----------
    A : matrix-like, n × k, k ≥ n + 1, entries polynomials in their symbols
        (for example in stage ratios) or numbers.
    gens : tuple of sympy.Symbol, optional
        Compute the minors in ZZ[gens] when that ring holds every entry (default: the ring
        sympy picks for A).  The entries of a catalog pass the same generators, so that the
        minors they share are computed once (:func:`_det`); the result does not depend on it.

    Returns
    -------
    MinorForm

    Examples
    --------
    >>> a = sympy.Matrix(2, 3, sympy.symbols("a11 a12 a13 a21 a22 a23"))
    >>> f = minor_form(a)
    >>> f.planes[0].normal, f.planes[0].coefficients, f.maximal
    ((a23, -a13), (D2, D1), (D1, D2, D3))
    >>> f.definitions[sympy.Symbol("D1")]
    a12*a23 - a13*a22
    """
    A = sympy.Matrix(A)
    n, k = A.shape
    ring, entries = _columns(A, gens)
    columns = [_column(ring.ring if ring.is_PolynomialRing else ring, c) for c in entries]
    namer = _Namer(ring)
    rows = tuple(range(n))

    def det(rs: tuple, cs: tuple):
        return _det(rs, tuple(columns[c] for c in cs)) if rs else ring.one

    maximal = ()
    if k == n + 1:
        maximal = tuple(namer.name(det(rows, tuple(c for c in range(k) if c != j)), f"D{j + 1}") for j in range(k))
    planes, found = [], {}
    order = sorted(itertools.combinations(range(k), n - 1), key=lambda S: [j for j in range(k) if j not in S])
    for S in order:
        out = tuple(j for j in range(k) if j not in S)
        minors = [det(rows[:r] + rows[r + 1:], S) for r in range(n)]  # c_r = (−1)^r |A^r_S| (Eq. 22)
        if not any(minors):
            continue
        # c·A_j = ± |A_(S ∪ j)|: det[A_S | A_j] expanded along its last column (Eq. 23–24)
        spanned = {j: det(rows, tuple(sorted(S + (j,)))) for j in out}
        spanning = tuple(j + 1 for j in range(k) if j in S or not spanned[j])
        if k == n + 1:  # one plane per omitted pair (Eq. 22), even when two coincide
            found[S] = [(S, out, minors, spanned, spanning)]
        else:  # one plane per spanning set: the columns in a plane decide it, whichever n − 1 of them S are
            found.setdefault(spanning, []).append((S, out, minors, spanned, spanning))
    for S, out, minors, spanned, spanning in (min(same, key=_normal_degree) for same in found.values()):
        label = _index(out, k) if k == n + 1 else _index(S, k)
        normal = tuple(namer.name(m, f"M{r + 1}_{label}") * (-1) ** r for r, m in enumerate(minors))
        coefficients = tuple(_coefficient(namer, spanned[j], S, j, n, k) for j in out)
        planes.append(NamedPlane(spanning, tuple(j + 1 for j in out), normal, coefficients))
    return MinorForm(tuple(planes), maximal, dict(namer.minors), dict(namer.signs), ring)


def _columns(A: sympy.Matrix, gens: tuple | None) -> tuple:
    """(ring, columns): the entries of A as elements of one ring, column by column.

    The ring is ZZ[gens] when ``gens`` are given and hold every entry (a catalog passes the
    same generators for all its entries, so that their minors are shared by :func:`_det`),
    else the ring sympy's :class:`DomainMatrix` picks for A.
    """
    if gens is not None:
        ring = PolyRing(gens, sympy.ZZ)
        try:
            return ring.to_domain(), tuple(tuple(_element(ring, x) for x in column) for column in A.T.tolist())
        except (sympy.polys.polyerrors.CoercionFailed, ValueError):  # an entry outside ZZ[gens]
            pass
    dm = DomainMatrix.from_Matrix(A)
    return dm.domain, tuple(zip(*dm.to_list())) if A.rows else ((),) * A.cols


@functools.lru_cache(maxsize=1 << 14)
def _element(ring: PolyRing, x: sympy.Expr) -> PolyElement:
    """x as an element of ``ring`` (memoised: the entries of a catalog share their entries)."""
    return ring.from_expr(x)


def _sorted_sign(S: tuple, j: int) -> int:
    """The sign of the permutation that sorts S + (j,): (−1)^(number of s in S above j)."""
    return (-1) ** sum(1 for s in S if s > j)


@dataclass(frozen=True, eq=False)
class _Column:
    """One column of entries in a ring, compared and hashed by identity: :func:`_column` gives
    equal columns one object, so that :func:`_det`'s memo keys are quick to hash."""

    ring: object
    entries: tuple


@functools.lru_cache(maxsize=1 << 12)
def _column(ring, entries: tuple) -> _Column:
    return _Column(ring, entries)


@functools.lru_cache(maxsize=1 << 18)
def _det(rows: tuple, columns: tuple[_Column, ...]):
    """The minor of the given rows (at least one) of as many columns, by Laplace along the first
    row (memoised on the columns: the minors of a catalog's entries recur across them)."""
    if len(rows) == 1:
        return columns[0].entries[rows[0]]
    total = columns[0].ring.zero
    for t, column in enumerate(columns):
        entry = column.entries[rows[0]]
        if entry:
            total += (-1) ** t * entry * _det(rows[1:], columns[:t] + columns[t + 1:])
    return total


def _normal_degree(candidate: tuple) -> int:
    """The total degree of a candidate plane's minors: of the parallel normals of one spanning set the
    least is kept (x·(x, −1) and (x, −1) are one plane; the second vanishes nowhere the plane exists)."""
    return sum(max(map(sum, m.monoms())) for m in candidate[2] if m and hasattr(m, "monoms"))


def _coefficient(namer: _Namer, minor, S: tuple, j: int, n: int, k: int) -> sympy.Expr:
    """c·A_j by name from the minor det A_T of the columns T = S ∪ {j} in order: a maximal minor
    (k = n + 1) or the minor of S ∪ {j}; c·A_j = (−1)^(n+1) det[A_S | A_j] = sign · det A_T."""
    T = tuple(sorted(S + (j,)))
    if k == n + 1:
        label = f"D{next(c for c in range(k) if c not in T) + 1}"
    else:
        label = f"D_{_index(T, k)}"
    return (-1) ** (n + 1) * _sorted_sign(S, j) * namer.name(minor, label)


@functools.lru_cache(maxsize=1 << 16)
def _printed(x: sympy.Expr) -> str:
    """str(x), memoised: the catalog's entries compare the same cofactor forms."""
    return str(x)


def _printed_length(x: sympy.Expr) -> int:
    return len(_printed(x))


def maximal_by_cofactors(form: MinorForm, A) -> dict:
    """The definitions, each named maximal minor |A_j| by its cofactor expansion (Eq. 22).

    For k = n + 1 the plane that omits drives i and j has c_r = (−1)^r |A^r_ij|
    (0-based r), so expanding |A_j| along column i (at place p among the
    columns without j) gives (−1)^p c·A_i, and along row r gives
    Σ_p (−1)^p a_r,i c_r over the columns i ≠ j.  Of these n + k − 1 forms the
    shortest is kept when it is shorter than the expanded one and names no
    other maximal minor (so that the definitions stay free of cycles).

    Parameters
    ----------
    form : MinorForm
        :func:`minor_form` of ``A``.
    A : matrix-like, n × (n + 1)
        The same matrix (entries in stage ratios).

    Returns
    -------
    dict
        name → definition, in the order of ``form.definitions``.

    Examples
    --------
    >>> a, b, c, d, e, f, g, h = sympy.symbols("a:h", positive=True)
    >>> A = sympy.Matrix([[1, 1, 1, 1], [-a, -b, -c, -d], [a * e, b * f, c * g, d * h]])
    >>> form = minor_form(A)
    >>> D1 = sympy.Symbol("D1")
    >>> form.definitions[D1], maximal_by_cofactors(form, A)[D1]
    (b*c*f - b*c*g - b*d*f + b*d*h + c*d*g - c*d*h, M1_12 - M1_13 + M1_14)
    """
    return dict(form.definitions) | cofactor_forms(form, A)


def cofactor_forms(form: MinorForm, A) -> dict:
    """The named maximal minors of :func:`maximal_by_cofactors` that a cofactor expansion
    writes shorter, by that expansion (the others keep their definitions)."""
    A = sympy.Matrix(A)
    n, k = A.shape
    if k != n + 1:
        return {}
    normals = {p.omitted: p.normal for p in form.planes}
    columns = [tuple(c) for c in A.T.tolist()]
    out = {}
    for j, d in enumerate(form.maximal, start=1):
        if d != _maximal_names(k)[j - 1] or d not in form.minors:
            continue
        cols = [c for c in range(1, k + 1) if c != j]
        c = tuple(normals.get((min(i, j), max(i, j)), (0,) * n) for i in cols)
        shortest = _shortest_expansion(c, tuple(columns[i - 1] for i in cols), _definition_length(form, d), k)
        if shortest is not None:
            out[d] = shortest
    return out


@functools.lru_cache(maxsize=64)
def _maximal_names(k: int) -> tuple[sympy.Symbol, ...]:
    """D1 ... Dk, the names of the maximal minors."""
    return tuple(sympy.Symbol(f"D{j}") for j in range(1, k + 1))


def _definition_length(form: MinorForm, name: sympy.Symbol) -> int:
    """len(str(definition)): of its text from its terms for a polynomial (:mod:`synthesis.minor_text`;
    the natural order of the factors does not change the length)."""
    value = form.minors[name]
    return len(minor_str(value)) if plain_polynomial(value) else _printed_length(form.definition(name))


@functools.lru_cache(maxsize=1 << 14)
def _shortest_expansion(normals: tuple, columns: tuple, expanded: int, k: int) -> sympy.Expr | None:
    """The shortest of the cofactor expansions of a maximal minor (:func:`maximal_by_cofactors`),
    or None when none is shorter than ``expanded`` characters; ``normals`` and ``columns`` are c
    and A_i of its columns i (memoised: the entries of a catalog share many).  Only the shortest
    sum is built."""
    maximal = set(_maximal_names(k))
    # the terms (−1)^p a_ri c_r: along column i (at place p), or along row r
    forms = [[_signed_product(p, c_r, a_r) for c_r, a_r in zip(c, a)] for p, (c, a) in enumerate(zip(normals, columns))]
    forms += [[_signed_product(p, c[r], a[r]) for p, (c, a) in enumerate(zip(normals, columns))] for r in range(len(normals[0]))]
    best = None
    for terms in forms:
        terms = [t for t in terms if t != 0]
        length = _sum_length(terms)
        if length is None:  # the terms may combine: build the sum
            terms = sympy.Add(*terms)
            if terms == 0 or terms.free_symbols & maximal:
                continue
            length = _printed_length(terms)
        elif not terms or set().union(*(t.free_symbols for t in terms)) & maximal:
            continue
        if best is None or length < best[0]:
            best = length, terms
    if best is None or best[0] >= expanded:
        return None
    return best[1] if isinstance(best[1], sympy.Expr) else sympy.Add(*best[1])


@functools.lru_cache(maxsize=1 << 16)
def _signed_product(p: int, c: sympy.Expr, a: sympy.Expr) -> sympy.Expr:
    """(−1)^p · c · a (memoised: the cofactor expansions of a catalog's entries share their terms)."""
    return (-1) ** p * (c * a)


def _sum_length(terms: list) -> int | None:
    """len(str(sympy.Add(*terms))) without building the sum, from the lengths of the terms
    (sympy's printer joins them by `` + `` and `` - `` in :func:`lex_order`, a leading ``-``
    kept); None when that order does not apply (a number among the terms, or two terms alike).

    >>> a, b = sympy.symbols("a b")
    >>> _sum_length([b, -2 * a * b]), len(str(b - 2 * a * b))
    (10, 10)
    """
    ordered = lex_order(terms) if terms else None
    if ordered is None:
        return None
    texts = [_printed(t) for t in ordered]
    return sum(len(t) - t.startswith("-") for t in texts) + 3 * (len(texts) - 1) + texts[0].startswith("-")


#: Visible characters of a displayed line of catalog.tex and report.tex (10 pt, A4, 2 cm margins).
LINE_WIDTH = 56


def where_lines(expr: sympy.Expr, width: int = LINE_WIDTH) -> list[str]:
    """A definition's LaTeX in lines of at most ``width`` visible characters, broken before a + or −.

    >>> a, b, c = sympy.symbols("a b c")
    >>> where_lines(a * (b + c), width=3)
    ['a (b', '+ c)']
    """
    return list(_where_lines(expr, width))


@functools.lru_cache(maxsize=8192)
def _where_lines(expr: sympy.Expr, width: int) -> tuple[str, ...]:
    """:func:`where_lines`, memoised: the entries of a catalog share many definitions."""
    printer = NaturalLatexPrinter({"symbol_names": {s: name_latex(s) for s in expr.free_symbols}})
    inner = next((f for f in sympy.Mul.make_args(expr) if isinstance(f, sympy.Add)), None)
    whole = printer.doprint(expr)
    if inner is None or visible_length(whole) <= width:
        return (whole,)
    outside = sympy.Mul(*(f for f in sympy.Mul.make_args(expr) if f is not inner))
    head = "" if outside == 1 else ("-" if outside == -1 else printer.doprint(outside) + " ")
    pieces = []
    for t in printer._as_ordered_terms(inner):
        negative = t.could_extract_minus_sign()
        pieces.append(("- " if negative else "+ ") + printer.doprint(-t if negative else t))
    return broken_lines(head, pieces, width)
