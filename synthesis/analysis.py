"""One analysis of a structure matrix, made once and handed to every stage.

:func:`analyze` takes the n × k structure matrix A of τ = A ξ (Eq. 5) and
works out, once: the exact A, its null space (μ for k = n + 1, Eq. 16), the
drives that no null vector loads (rule R2's unidirectional controllability),
the sign normalisation of Eq. 17 (which motor senses to redefine so that a
null vector is positive) and, lazily, the pseudo-inverse A⁺ of Eq. 11.
Statics, the torque domain, sizing and the fail-safe table accept the
:class:`Analysis` in place of a matrix, so nothing downstream re-derives it.

Sign normalisation, the rule written down
-----------------------------------------
* k = n + 1: μ is the primitive integer null vector whose first entry is
  positive; drive j is flipped when μ_j < 0 (DESIGN.md §4).  There is no
  normalisation (``why_not`` says why) when an entry of μ is zero, or when
  its sign is not determined (a symbolic A).
* k ≥ n + 2: the null space has k − n dimensions.  When a null vector with
  every entry positive exists in the senses as given, no drive is flipped;
  the normalised null vector is the least-sum one with every entry ≥ 1
  (an exact linear programme), made primitive.  Otherwise the senses are
  redefined from the first null vector N·(1, t, t², …), t = 1, 2, …, that is
  free of zeros (one exists whenever no drive is dead): the drives where it
  is negative are flipped, and it becomes positive.  A symbolic A with
  k ≥ n + 2 is not normalised (its signs are unknown).

Symbols assumed positive
------------------------
Tooth numbers ``N1, N2, …`` and stage ratios ``rho<j>_<s>`` are positive
wherever a matrix comes from (:func:`assume_positive`), as the mechanism's own
A(N) has them, so that the sign of μ (and of the bounds of the domain) is
decided for a symbolic A whenever the tooth numbers alone decide it.  Other
symbols are left as they are; :attr:`Analysis.positive_symbols` names the
ones assumed positive.

The senses every command uses
-----------------------------
:meth:`Analysis.in_stated_senses` is the one rule: Eq. 17's senses when they
exist (the flipped drives are *redefined*), else the senses as given.
:attr:`Analysis.senses` states them in one line, in the same words for every
command, numeric or symbolic, from a matrix or a spec.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Eq. 5 (τ = Aξ),
   Eq. 11 (A⁺), Eq. 16 (μ), Eq. 17 (the sign-normalised A); Sec. 3, R2.

See Also
--------
synthesis.exact : the exact kernel this is built on.
synthesis.kinematics : A(N) from the mechanism (the stage before).
synthesis.statics, synthesis.domain, synthesis.sizing, synthesis.failsafe : the stages that take an Analysis.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import sympy

from .exact import (MatrixLike, as_matrix, domain_matrix, exact_linprog, has_positive_null_vector, is_zero,
                    primitive_vector, signed_minors)
from .io import InputError, exact_rows, exact_str, latex, natural_key

__all__ = ["Controllability", "Analysis", "analyze", "assume_positive", "null_basis", "sign_flips", "sense_matrix"]

#: The names of the symbols that are positive wherever they appear: tooth numbers and stage ratios.
POSITIVE_NAMES = re.compile(r"N\d+|rho\d+_\d+")


def assume_positive(A: sympy.ImmutableMatrix) -> sympy.ImmutableMatrix:
    """A with its tooth symbols ``N1, N2, …`` and stage ratios ``rho<j>_<s>`` made positive symbols.

    Other symbols are left as they are.

    >>> A = assume_positive(sympy.ImmutableMatrix([[1, 1, 0], [sympy.Symbol("N2") / sympy.Symbol("N1"), 0, 1]]))
    >>> [s.is_positive for s in sorted(A.free_symbols, key=str)]
    [True, True]
    """
    swap = {s: sympy.Symbol(s.name, positive=True) for s in A.free_symbols
            if POSITIVE_NAMES.fullmatch(s.name) and not s.is_positive}
    return sympy.ImmutableMatrix(A.xreplace(swap)) if swap else A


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


def null_basis(A: sympy.ImmutableMatrix) -> sympy.ImmutableMatrix:
    """A basis of the null space of a checked A, the columns of a k × (k − n) matrix.

    For k = n + 1 the single column μ of signed maximal minors (Cramer's
    rule), primitive integer when rational, first non-zero entry positive;
    for k > n + 1 the exact basis of :meth:`sympy.Matrix.nullspace`, each
    column scaled to a primitive integer vector when rational.

    Raises
    ------
    InputError
        When the rank of A is below n (a symbolic A can get here).

    Examples
    --------
    >>> null_basis(sympy.ImmutableMatrix([[1, 1, 0], [0, 1, 1]])).T
    Matrix([[1, -1, 1]])
    """
    n, k = A.shape
    if k == n + 1:
        mu = signed_minors(A)
        if all(is_zero(m) for m in mu):
            raise InputError(f"the structure matrix has rank below {n}: its null space is more than a line")
        return sympy.ImmutableMatrix(primitive_vector(mu))
    basis = A.nullspace(simplify=True)
    if len(basis) != k - n:
        raise InputError(f"the structure matrix has rank below {n}: some joint torques cannot be produced")
    # the columns made as the rows of one matrix, then transposed: not entry by entry through Matrix
    # indexing, nor one matrix a column joined one by one (a 300-drive A: 1 s, not 5)
    return sympy.ImmutableMatrix([primitive_vector([x for x, in v.tolist()], orient=False) for v in basis]).T


def sign_flips(mu: MatrixLike) -> tuple[tuple[int, ...], str | None]:
    """The drives to flip so that the null vector μ is positive, or why there are none.

    >>> sign_flips([75, -75, 16])
    ((2,), None)
    >>> sign_flips([1, 0, 1])
    ((), 'null vector entry 2 is zero: drive 2 cannot be kept unidirectional')
    """
    flipped = []
    for j, m in enumerate(mu, start=1):
        m = sympy.sympify(m)
        if m.is_zero:
            return (), f"null vector entry {j} is zero: drive {j} cannot be kept unidirectional"
        if m.is_negative:
            flipped.append(j)
        elif not m.is_positive:
            return (), f"the sign of null vector entry {j} ({m}) is not determined; give tooth numbers"
    return tuple(flipped), None


def sense_matrix(flipped: Sequence[int], k: int) -> sympy.ImmutableMatrix:
    """S = diag(±1) with −1 for each flipped (1-based) drive: A S is A in the senses of Eq. 17.

    >>> sense_matrix((2,), 3)
    Matrix([
    [1,  0, 0],
    [0, -1, 0],
    [0,  0, 1]])
    """
    return sympy.ImmutableMatrix(sympy.diag(*[-1 if j in flipped else 1 for j in range(1, k + 1)]))


def _in_senses(A: sympy.ImmutableMatrix, flipped: Sequence[int]) -> sympy.ImmutableMatrix:
    """A S (Eq. 17): A with the flipped (1-based) drives' columns negated, S = :func:`sense_matrix`.

    The entries are negated in place of the product with S (a 300-drive A in
    milliseconds, not seconds); the matrix is the same.

    >>> A = sympy.ImmutableMatrix([[1, 1, 0], [0, 1, 1]])
    >>> _in_senses(A, (2,)) == A * sense_matrix((2,), 3)
    True
    """
    return sympy.ImmutableMatrix([[-x if j in flipped else x for j, x in enumerate(row, start=1)] for row in A.tolist()])


def _drives(drives: Sequence[int]) -> str:
    """``drive 2`` or ``drives 1, 3``."""
    return ("drive " if len(drives) == 1 else "drives ") + ", ".join(map(str, drives))


def _dead(N: sympy.ImmutableMatrix) -> tuple[int, ...]:
    return tuple(j for j, row in enumerate(N.tolist(), start=1) if all(is_zero(x) for x in row))


def _positive_null_vector(A: sympy.ImmutableMatrix, N: sympy.ImmutableMatrix) -> tuple[tuple[int, ...], sympy.ImmutableMatrix | None, str | None]:
    """k ≥ n + 2: the flipped drives and the positive null vector of the module's rule.

    When the senses as given admit a positive null vector (decided exactly,
    without scipy), the vector is left None here: it is the least-sum one of
    an exact linear programme, which :attr:`Analysis.normalized_null_vector`
    solves on first use.
    """
    n, k = A.shape
    dead = _dead(N)
    if dead:
        return (), None, f"not unidirectionally controllable: every null vector is zero on drive {', '.join(map(str, dead))}"
    if A.free_symbols:
        return (), None, f"the motor senses of a symbolic matrix with k = {k} > n + 1 are not determined; give tooth numbers"
    if has_positive_null_vector(A):
        return (), None, None
    for t in itertools.count(1):
        v = N * sympy.Matrix([t**i for i in range(N.cols)])
        if all(x != 0 for x in v):
            flipped = tuple(j + 1 for j in range(k) if v[j] < 0)
            return flipped, sympy.ImmutableMatrix(primitive_vector([abs(x) for x in v])), None
    raise AssertionError("unreachable")  # pragma: no cover


def _least_positive_null_vector(A: sympy.ImmutableMatrix) -> sympy.ImmutableMatrix:
    """The least-sum null vector of A with every entry ≥ 1 (an exact linear programme), made primitive."""
    n, k = A.shape
    x = exact_linprog([1] * k, eq=(A, sympy.zeros(n, 1)), bounds=[(1, None)] * k)
    return sympy.ImmutableMatrix(primitive_vector(x))


@dataclass(frozen=True)
class Analysis:
    """The analysis of one structure matrix A (τ = A ξ), made once by :func:`analyze`.

    Attributes
    ----------
    structure_matrix : sympy.ImmutableMatrix
        A as given, exact (Eq. 16), n × k, k ≥ n + 1, rank n.
    null_space : sympy.ImmutableMatrix
        A basis of the null space as the columns of a k × (k − n) matrix;
        for k = n + 1 the column μ (primitive integer, first entry positive).
    dead_drives : tuple of int
        The 1-based drives zero on every null vector (R2 fails for them).
    flipped_drives : tuple of int
        The 1-based drives whose sense Eq. 17 redefines (empty when the
        senses as given are already normalised, or when ``why_not``).
    normalized_matrix : sympy.ImmutableMatrix or None
        A with the flipped columns negated (Eq. 17); None when ``why_not``.
    why_not : str or None
        Why no sign normalisation exists (a zero or undetermined μ entry,
        a dead drive, a symbolic A with k > n + 1); None when it exists.
    positive : sympy.ImmutableMatrix or None
        ``normalized_null_vector`` when it was found with the senses (μ, or
        the first null vector free of zeros); None when it is still to be
        solved for (k > n + 1 with no drive flipped) or there is none.
    redefined : tuple of int
        The 1-based drives whose senses were redefined to reach this A from
        the one the user gave (set by :meth:`sign_normalized`; empty for an
        A as given).

    Examples
    --------
    Eq. 16 → Eq. 17:

    >>> a = analyze([[40.96, 40.96, 0], [5.12, 0, -24]])
    >>> a.null_vector.T, a.flipped_drives, a.normalized_null_vector.T
    (Matrix([[75, -75, 16]]), (2,), Matrix([[75, 75, 16]]))
    >>> a.sign_normalized().structure_matrix
    Matrix([
    [1024/25, -1024/25,   0],
    [ 128/25,        0, -24]])
    """

    structure_matrix: sympy.ImmutableMatrix
    null_space: sympy.ImmutableMatrix
    dead_drives: tuple[int, ...]
    flipped_drives: tuple[int, ...]
    normalized_matrix: sympy.ImmutableMatrix | None
    why_not: str | None = field(default=None)
    positive: sympy.ImmutableMatrix | None = field(default=None, compare=False, repr=False)
    redefined: tuple[int, ...] = field(default=())

    @property
    def shape(self) -> tuple[int, int]:
        """(n, k): joints and drives."""
        return self.structure_matrix.shape

    @property
    def null_vector(self) -> sympy.ImmutableMatrix | None:
        """μ (k = n + 1), as the given A has it (Eq. 16); None for k > n + 1."""
        n, k = self.shape
        return self.null_space if k == n + 1 else None

    @property
    def controllability(self) -> Controllability:
        """Unidirectional controllability (rule R2): no drive dead."""
        return Controllability(not self.dead_drives, self.dead_drives)

    @property
    def is_normalized(self) -> bool:
        """The senses as given are those of Eq. 17: a positive null vector exists and no drive is flipped."""
        return self.why_not is None and not self.flipped_drives

    @property
    def positive_symbols(self) -> tuple[str, ...]:
        """The names of A's symbols assumed positive (tooth numbers, stage ratios), in natural order."""
        return tuple(str(s) for s in sorted((s for s in self.structure_matrix.free_symbols if s.is_positive),
                                            key=natural_key))

    @property
    def senses(self) -> str:
        """One line stating the motor senses of this A against Eq. 17, the same words in every command.

        >>> analyze([[1, 1, 0], [0, 1, 1]]).senses
        'motor senses: given; redefining drive 2 makes the null vector positive (Eq. 17)'
        >>> analyze([[1, 1, 0], [0, 1, 1]]).in_stated_senses().senses
        'motor senses: redefined for drive 2, so that the null vector is positive (Eq. 17)'
        >>> analyze([[1, -1, 0], [0, 1, -1]]).senses
        'motor senses: given; the null vector is positive (Eq. 17)'
        """
        if self.redefined:
            return f"motor senses: redefined for {_drives(self.redefined)}, so that the null vector is positive (Eq. 17)"
        if self.why_not is not None:
            return f"motor senses: given; not redefined, since {self.why_not}"
        if not self.flipped_drives:
            return "motor senses: given; the null vector is positive (Eq. 17)"
        return f"motor senses: given; redefining {_drives(self.flipped_drives)} makes the null vector positive (Eq. 17)"

    def statement(self) -> list[str]:
        """The lines a command prints first: :attr:`senses`, and the symbols assumed positive.

        >>> analyze([[1, 1, 0], ["-N2/N1", 0, 1]]).in_stated_senses().statement()
        ['motor senses: redefined for drive 2, so that the null vector is positive (Eq. 17)', 'assumed positive: N1, N2']
        """
        names = self.positive_symbols
        return [self.senses] + ([f"assumed positive: {', '.join(names)}"] if names else [])

    def in_stated_senses(self) -> Analysis:
        """The analysis every command works in: Eq. 17's senses when they exist, else A as given.

        The one rule of the toolkit: the drives :attr:`flipped_drives` names are
        redefined (:meth:`sign_normalized`); when no normalisation exists
        (``why_not``), A stays as given and :attr:`senses` says why.

        >>> analyze([[1, 1, 0], [0, 1, 1]]).in_stated_senses().structure_matrix
        Matrix([
        [1, -1, 0],
        [0, -1, 1]])
        """
        return self if self.why_not is not None else self.sign_normalized()

    @cached_property
    def normalized_null_vector(self) -> sympy.ImmutableMatrix | None:
        """The null vector of ``normalized_matrix``, every entry positive; None when ``why_not``.

        For k > n + 1 with the senses as given it is the least-sum null vector
        with every entry ≥ 1 (an exact linear programme, solved on first use).
        """
        if self.why_not is not None:
            return None
        return self.positive if self.positive is not None else _least_positive_null_vector(self.structure_matrix)

    @cached_property
    def pseudo_inverse(self) -> sympy.ImmutableMatrix:
        """A⁺ = Aᵀ(AAᵀ)⁻¹ of A as given (Eq. 11), computed on first use."""
        A = self.structure_matrix
        if A.free_symbols:
            return sympy.ImmutableMatrix((A.T * (A * A.T).inv()).applyfunc(sympy.simplify))
        return sympy.ImmutableMatrix((domain_matrix(A.T) * domain_matrix(A * A.T).inv()).to_Matrix())

    def sign_normalized(self) -> Analysis:
        """The Analysis of the Eq. 17 matrix (no recomputation); InputError when ``why_not``.

        >>> analyze([[1, 1, 0], [0, 1, 1]]).sign_normalized().null_vector.T
        Matrix([[1, 1, 1]])
        """
        if self.why_not is not None:
            raise InputError(self.why_not)
        if not self.flipped_drives:
            return self
        flipped = self.flipped_drives
        N = sympy.ImmutableMatrix([[-x for x in row] if j in flipped else row
                                   for j, row in enumerate(self.null_space.tolist(), start=1)])  # S N
        return Analysis(self.normalized_matrix, N, self.dead_drives, (), self.normalized_matrix, None,
                        self.normalized_null_vector, redefined=self.flipped_drives)

    def to_dict(self) -> dict:
        """Plain JSON values: exact strings, the null space one vector a row."""
        norm = self.normalized_matrix
        return {
            "shape": list(self.shape),
            "structure_matrix": exact_rows(self.structure_matrix),
            "null_space": exact_rows(self.null_space.T),
            "controllable": not self.dead_drives,
            "dead_drives": list(self.dead_drives),
            "flipped_drives": list(self.flipped_drives),
            "normalized_matrix": None if norm is None else exact_rows(norm),
            "normalized_null_vector": None if norm is None else [exact_str(x) for x in self.normalized_null_vector],
            "why_not": self.why_not,
            "senses": self.senses,
            "redefined_drives": list(self.redefined),
            "assumed_positive": list(self.positive_symbols),
        }

    def to_text(self) -> str:
        """A few lines a designer reads."""
        mat = lambda M: ["  [" + ", ".join(exact_str(x) for x in M.row(i)) + "]" for i in range(M.rows)]  # noqa: E731
        n, k = self.shape
        lines = [f"structure matrix ({n} x {k}):", *mat(self.structure_matrix)]
        lines += ["null space (one vector a row):", *mat(self.null_space.T)]
        dead = ", ".join(map(str, self.dead_drives))
        lines.append("unidirectionally controllable: " + ("yes" if not dead else f"no; every null vector is zero on drive {dead}"))
        lines += self.statement()
        if self.normalized_matrix is not None and self.flipped_drives:
            lines += ["normalised matrix:", *mat(self.normalized_matrix)]
        return "\n".join(lines) + "\n"

    def to_latex(self) -> str:
        """A, μ (or the null space) and the Eq. 17 matrix as a LaTeX ``align*`` (needs amsmath)."""
        tex = lambda M: latex(sympy.Matrix(M), mat_str="bmatrix", mat_delim="")  # noqa: E731
        rows = [rf"  A &= {tex(self.structure_matrix)}, & \text{{null space}} &= {tex(self.null_space)}"]
        if self.normalized_matrix is not None and self.flipped_drives:
            rows.append(rf"  A' &= {tex(self.normalized_matrix)}, & \mu' &= {tex(self.normalized_null_vector)}")
        return "\\begin{align*}\n" + " \\\\\n".join(rows) + "\n\\end{align*}\n"


def analyze(A: Analysis | MatrixLike) -> Analysis:
    """Analyse a structure matrix once (see the module notes for the rules).

    Parameters
    ----------
    A : matrix-like n × k (k ≥ n + 1), or an Analysis (returned as it is)

    Raises
    ------
    InputError
        Fewer than n + 1 columns, or a rank below n.

    Examples
    --------
    Issue 17's k = n + 2 matrix: no null vector is positive as given, so
    drives 1 and 3 are redefined:

    >>> a = analyze([[1, 1, 0, 0], [0, 0, 1, 1]])
    >>> a.flipped_drives, a.normalized_null_vector.T
    ((1, 3), Matrix([[1, 1, 1, 1]]))
    """
    if isinstance(A, Analysis):
        return A
    A = assume_positive(as_matrix(A))
    n, k = A.shape
    N = null_basis(A)
    if k == n + 1:
        flipped, why_not = sign_flips(N)
        positive = None if why_not else sympy.ImmutableMatrix([-m if j in flipped else m for j, m in enumerate(N, 1)])
    else:
        flipped, positive, why_not = _positive_null_vector(A, N)
    normalized = None
    if why_not is None:
        normalized = _in_senses(A, flipped)
    return Analysis(A, N, _dead(N), flipped, normalized, why_not, positive)
