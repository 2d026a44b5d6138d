"""Admissible structure-matrix patterns: rules R1–R4 (Sec. 3, DESIGN.md §2).

A *pattern* is the zero/non-zero structure of an n × k structure matrix A.
Rows are the joints 1..n counted from the ground, columns the drives 1..k.
By R3 the non-zeros of a column are consecutive rows, so a column is an
interval ``(s, e)`` (1-based, ``s <= e``); its actuator sits on axis ``s``.

The rules, in the order they are checked (cheap first):

R1
    every row has at least two non-zeros;
R3
    the non-zeros of each column are consecutive;
R2
    deleting any one column leaves structural rank n (for k = n+1: a
    generically non-singular n × n pattern), i.e. the bipartite row–column
    graph keeps a matching that covers every row;
R4
    patterns that differ by a column permutation are the same mechanism.

Canonical form, families and names
----------------------------------
Columns are sorted by ``(s ascending, e descending)``: ground-mounted and
longest first.  The *family* is the number of actuators on each axis.  For
``n <= 3`` it is written with the paper's letters ``g``, ``s``, ``e`` for
axes 1, 2, 3, the count as a power (``g2se``: two on axis 1, one on axis 2,
one on axis 3).  For ``n > 3`` the letters run out, and the family is the
count vector itself joined by dots (``3.1.0.1``), which is unambiguous for any
``n``.  Families are listed by count vector in descending lexicographic
order, and the patterns of a family by the lexicographic order of their
canonical column sequences under the key ``(s, -e)``; the name is
``<family>-<index>`` with a 1-based index.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Sec. 3 (rules
   R1-R4), Table 1 (the 2-DOF patterns, Eq. 15's among them) and Table 2
   (the 3-DOF families g4, g3s, g3e, g2s2, g2se).

See Also
--------
synthesis.counting : the counts per family, without listing; they prune the search.
synthesis.enumeration : the listing written as text or JSON, streamed.
synthesis.construction : the next stage, a pattern's transmission lines.
"""

from __future__ import annotations

import functools
import itertools
import re
from dataclasses import dataclass
from typing import Iterator, Sequence

from typing import TYPE_CHECKING

from .counting import count_by_family, count_family, family_vectors, walk
from .inputs import InputError
from .messages import did_you_mean

if TYPE_CHECKING:
    import sympy

__all__ = [
    "Pattern",
    "CheckResult",
    "admissible_patterns",
    "check_pattern",
    "pattern_from_name",
    "canonical_columns",
    "columns_from_matrix",
    "family_name",
    "family_latex",
    "parse_family",
    "count_patterns",
    "validate_size",
    "wanted_family",
]

Column = tuple[int, int]
_LETTERS = "gse"


# --------------------------------------------------------------------------
# Values


@dataclass(frozen=True, slots=True)
class Pattern:
    """An admissible pattern in canonical form, with its catalog index.

    Parameters
    ----------
    dof : int
        The number of joints n (rows).
    columns : tuple of (int, int)
        The drives as 1-based row intervals ``(first row, last row)``, in
        canonical order.
    index : int
        The 1-based position of the pattern within its family.
    family : str, optional
        The family name (``'g2s'``); worked out from the columns when omitted.

    Examples
    --------
    >>> p = pattern_from_name("g2s-2")
    >>> p.columns
    ((1, 2), (1, 1), (2, 2))
    >>> p.rows
    ((1, 1, 0), (1, 0, 1))
    >>> print(p)
    g2s-2
    # # 0
    # 0 #
    """

    dof: int
    columns: tuple[Column, ...]
    index: int
    family: str = ""

    def __post_init__(self):
        if not self.family:
            object.__setattr__(self, "family", family_name(_counts(self.columns, self.dof)))

    @property
    def drives(self) -> int:
        """The number of drives k (columns)."""
        return len(self.columns)

    @property
    def counts(self) -> tuple[int, ...]:
        """The number of actuators on each axis 1..n."""
        return _counts(self.columns, self.dof)

    @property
    def family_latex(self) -> str:
        """The family in LaTeX, powers raised: ``g^{2}s``."""
        return family_latex(self.counts)

    @property
    def name(self) -> str:
        """The catalog name ``<family>-<index>``, e.g. ``'g2s-2'``."""
        return f"{self.family}-{self.index}"

    @property
    def rows(self) -> tuple[tuple[int, ...], ...]:
        """The 0/1 matrix, row by row."""
        return tuple(zip(*map(_column_vector, self.columns, itertools.repeat(self.dof))))

    @property
    def matrix(self) -> sympy.Matrix:
        """The 0/1 matrix as an immutable sympy matrix."""
        import sympy  # the listing and the checks need no sympy

        return sympy.ImmutableMatrix(self.rows)

    @property
    def nonzeros(self) -> int:
        """The number of non-zero entries, a first measure of coupling."""
        return sum(e - s + 1 for s, e in self.columns)

    def to_dict(self) -> dict:
        """The pattern as in the JSON contract of ``synthesis enumerate``."""
        return {
            "name": self.name,
            "family": self.family,
            "columns": [list(c) for c in self.columns],
            "pattern": [list(r) for r in self.rows],
            "nonzeros": self.nonzeros,
            "actuators_per_axis": list(self.counts),
        }

    def table(self, mark: str = "#") -> str:
        """The paper's Table 1 style: ``#`` for a non-zero, ``0`` for zero."""
        return "\n".join(
            " ".join(mark if x else "0" for x in row) for row in self.rows
        )

    def __str__(self) -> str:
        return f"{self.name}\n{self.table()}"

    def _repr_latex_(self) -> str:
        """The pattern in a notebook: its name and the ``#`` matrix."""
        rows = r" \\ ".join(" & ".join(r"\#" if x else "0" for x in row) for row in self.rows)
        return rf"$\text{{{self.name}}}:\ \begin{{bmatrix}}{rows}\end{{bmatrix}}$"


@dataclass(frozen=True)
class CheckResult:
    """The verdict of :func:`check_pattern`.

    ``rule`` is ``None`` for an admissible pattern, otherwise the first rule
    that fails (``'R1'``, ``'R2'`` or ``'R3'``), and ``reason`` says why.
    ``pattern`` is the canonical, named pattern when admissible.
    """

    admissible: bool
    rule: str | None
    reason: str
    pattern: Pattern | None = None

    def to_dict(self) -> dict:
        out = {"admissible": self.admissible, "rule": self.rule, "reason": self.reason}
        if self.pattern is not None:
            out.update(self.pattern.to_dict())
        return out


@functools.lru_cache(maxsize=None)
def _column_vector(column: Column, dof: int) -> tuple[int, ...]:
    s, e = column
    return tuple(int(s <= i <= e) for i in range(1, dof + 1))


# --------------------------------------------------------------------------
# Families and canonical form


def _key(column: Column) -> tuple[int, int]:
    s, e = column
    return (s, -e)


def canonical_columns(columns: Sequence[Column]) -> tuple[Column, ...]:
    """Sort columns into canonical order: ``s`` ascending, ``e`` descending.

    >>> canonical_columns([(2, 2), (1, 1), (1, 2)])
    ((1, 2), (1, 1), (2, 2))
    """
    return tuple(sorted((tuple(c) for c in columns), key=_key))


def _counts(columns: Sequence[Column], dof: int) -> tuple[int, ...]:
    counts = [0] * dof
    for s, _ in columns:
        counts[s - 1] += 1
    return tuple(counts)


def family_name(counts: Sequence[int]) -> str:
    """Write a family from its actuator counts per axis.

    >>> family_name((2, 1, 1))
    'g2se'
    >>> family_name((3, 0))
    'g3'
    >>> family_name((3, 1, 0, 1))
    '3.1.0.1'
    """
    if len(counts) > len(_LETTERS):
        return ".".join(str(c) for c in counts)
    parts = []
    for letter, c in zip(_LETTERS, counts):
        if c:
            parts.append(letter if c == 1 else f"{letter}{c}")
    return "".join(parts)


def family_latex(counts: Sequence[int]) -> str:
    """Write a family for LaTeX math mode, powers raised.

    >>> family_latex((2, 1, 1))
    'g^{2}se'
    >>> family_latex((3, 1, 0, 1))
    '(3,1,0,1)'
    """
    if len(counts) > len(_LETTERS):
        return "(" + ",".join(str(c) for c in counts) + ")"
    return "".join(
        letter if c == 1 else f"{letter}^{{{c}}}" for letter, c in zip(_LETTERS, counts) if c
    )


_LETTER_FAMILY = re.compile(r"^(?:g(\d*))?(?:s(\d*))?(?:e(\d*))?$")


def parse_family(family: str, dof: int | None = None) -> tuple[int, ...]:
    """Read a family name back into its count vector.

    With letters the number of axes is ambiguous (``g3`` is a 1- or 2-DOF
    family); ``dof`` settles it, and by default n = k - 1, the paper's case.

    >>> parse_family("g2se")
    (2, 1, 1)
    >>> parse_family("g3")
    (3, 0)
    >>> parse_family("3.1.0.1")
    (3, 1, 0, 1)
    """
    if re.fullmatch(r"\d+(?:\.\d+)+", family):
        counts = tuple(int(c) for c in family.split("."))
        if dof is not None and dof != len(counts):
            raise InputError(f"family {family!r} has {len(counts)} axes, not {dof}")
        return counts
    m = _LETTER_FAMILY.match(family)
    if not family or m is None:
        raise InputError(
            f"unknown family {family!r}: {did_you_mean(family, _small_families())}use the letters g, s, e with powers "
            "(e.g. g2se) or, for any n, dotted counts (e.g. 3.1.0.1)"
        )
    given = [None if g is None else int(g or 1) for g in m.groups()]
    counts = [c or 0 for c in given]
    highest = max(i for i, c in enumerate(given) if c is not None) + 1
    n = sum(counts) - 1 if dof is None else dof
    if n < highest or n > len(_LETTERS):
        raise InputError(f"family {family!r} does not fit a {n}-DOF arm")
    return tuple((counts + [0] * n)[:n])


# --------------------------------------------------------------------------
# The rules, checked directly on a matrix


def columns_from_matrix(matrix: Sequence[Sequence[int]]) -> list[Column] | str:
    """Read 0/1 columns as row intervals; a string says why R3 fails.

    >>> columns_from_matrix([[1, 1, 0], [1, 0, 1]])
    [(1, 2), (1, 1), (2, 2)]
    >>> columns_from_matrix([[1, 1], [0, 1], [1, 1]])
    'column 1 has non-consecutive non-zeros (rows 1, 3)'
    """
    n, k = len(matrix), len(matrix[0])
    columns = []
    for j in range(k):
        rows = [i + 1 for i in range(n) if matrix[i][j]]
        if not rows:
            return f"column {j + 1} is empty: its drive moves no joint"
        if rows != list(range(rows[0], rows[-1] + 1)):
            listed = ", ".join(map(str, rows))
            return f"column {j + 1} has non-consecutive non-zeros (rows {listed})"
        columns.append((rows[0], rows[-1]))
    return columns


def _structural_rank(columns: Sequence[Column], dof: int) -> int:
    """The size of a largest row–column matching (generic rank)."""
    import networkx as nx  # only the check of R3 needs the matching

    graph = nx.Graph()
    rows = [("row", i) for i in range(1, dof + 1)]
    graph.add_nodes_from(rows)
    for j, (s, e) in enumerate(columns):
        graph.add_edges_from((("row", i), ("col", j)) for i in range(s, e + 1))
    matching = nx.bipartite.maximum_matching(graph, top_nodes=rows)
    return sum(1 for node in matching if node[0] == "row")


def _r2_failure(columns: Sequence[Column], dof: int) -> str | None:
    for j in range(len(columns)):
        rest = columns[:j] + columns[j + 1:]
        rank = _structural_rank(rest, dof)
        if rank < dof:
            return (
                f"deleting column {j + 1} leaves structural rank {rank} < {dof}: "
                f"drive {j + 1} cannot be lost, so the drives are not unidirectionally controllable"
            )
    return None


def check_pattern(matrix: Sequence[Sequence[int]]) -> CheckResult:
    """Check one 0/1 pattern against R1–R3 and name it (R4).

    Parameters
    ----------
    matrix : sequence of sequences of 0/1
        The pattern, n rows by k columns, k >= n + 1.

    Returns
    -------
    CheckResult
        Admissible or not, the first rule broken and why, and the canonical
        named pattern when admissible.

    Raises
    ------
    InputError
        When the input is not an n × k 0/1 matrix with k >= n + 1.

    Examples
    --------
    >>> check_pattern([[1, 1, 0], [1, 0, 1]]).pattern.name
    'g2s-2'
    >>> r = check_pattern([[1, 0, 0], [1, 1, 1]])
    >>> r.admissible, r.rule
    (False, 'R1')
    """
    n, k = _validate_matrix(matrix)
    r1 = _row_count_failure(matrix)
    if r1:
        return CheckResult(False, "R1", r1)
    read = columns_from_matrix(matrix)
    if isinstance(read, str):
        return CheckResult(False, "R3", read)
    r2 = _r2_failure(read, n)
    if r2:
        return CheckResult(False, "R2", r2)
    canon = canonical_columns(read)
    pattern = _named(n, canon)
    return CheckResult(True, None, f"admissible: {pattern.name}", pattern)


def _row_count_failure(matrix: Sequence[Sequence[int]]) -> str | None:
    for i, row in enumerate(matrix, start=1):
        hits = sum(1 for x in row if x)
        if hits < 2:
            return f"row {i} has {hits} non-zero{'s' if hits != 1 else ''}, R1 needs at least two"
    return None


def _validate_matrix(matrix) -> tuple[int, int]:
    if not isinstance(matrix, (list, tuple)) or not matrix:
        raise InputError("a pattern must be a non-empty list of rows")
    if not all(isinstance(r, (list, tuple)) for r in matrix):
        raise InputError("a pattern must be a list of rows, each a list of 0/1")
    k = len(matrix[0])
    for i, row in enumerate(matrix, start=1):
        if len(row) != k:
            raise InputError(f"ragged rows: row 1 has {k} entries, row {i} has {len(row)}")
        for x in row:
            if isinstance(x, bool) or x not in (0, 1):
                raise InputError(f"pattern entries must be 0 or 1, row {i} has {x!r}")
    n = len(matrix)
    if k <= n:
        raise InputError(f"a {n}-row pattern needs at least {n + 1} columns, got {k}")
    return n, k


def _named(dof: int, canon: tuple[Column, ...]) -> Pattern:
    """Find the index of an admissible canonical pattern within its family."""
    counts = _counts(canon, dof)
    for index, columns in enumerate(_family_columns(dof, counts), start=1):
        if columns == canon:
            return Pattern(dof, canon, index)
    raise AssertionError(f"{canon} passed the check but is not enumerated")


# --------------------------------------------------------------------------
# Enumeration, pruned by the counts


def validate_size(dof: int, drives: int | None = None) -> tuple[int, int]:
    """Check a size ``(n, k)`` (k = n + 1 when ``drives`` is None) and return it.

    >>> validate_size(3)
    (3, 4)
    """
    if isinstance(dof, bool) or not isinstance(dof, int):
        raise InputError(f"the number of joints must be an integer, got {dof!r}")
    if dof < 1:
        raise InputError(f"the number of joints must be at least 1, got {dof}")
    k = dof + 1 if drives is None else drives
    if isinstance(k, bool) or not isinstance(k, int):
        raise InputError(f"the number of drives must be an integer, got {k!r}")
    if k <= dof:
        raise InputError(f"{dof} joints need at least {dof + 1} drives, got {k}")
    return dof, k


def wanted_family(family: str | None, dof: int, drives: int) -> tuple[int, ...] | None:
    """The count vector of a ``--family`` option, checked against n and k.

    >>> wanted_family("g2se", 3, 4)
    (2, 1, 1)
    """
    if family is None:
        return None
    counts = parse_family(family, dof)
    if sum(counts) != drives:
        raise InputError(f"family {family!r} has {sum(counts)} drives, not {drives}")
    return counts


def admissible_patterns(
    dof: int, drives: int | None = None, family: str | None = None
) -> Iterator[Pattern]:
    """Generate every admissible pattern, in catalog order.

    Parameters
    ----------
    dof : int
        The number of joints n >= 1.
    drives : int, optional
        The number of drives k >= n + 1 (default n + 1, the paper's case).
    family : str, optional
        Only this family (e.g. ``'g2s'`` or ``'3.1.0.1'``).

    Yields
    ------
    Pattern
        Canonical, named patterns: families in descending order of their
        count vectors, patterns within a family in name order.  Nothing is
        held in memory beyond the current pattern.

    Examples
    --------
    >>> [p.name for p in admissible_patterns(2)]
    ['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
    >>> sum(1 for _ in admissible_patterns(3))
    34
    """
    n, k = validate_size(dof, drives)
    wanted = wanted_family(family, n, k)
    for counts in family_vectors(n, k) if wanted is None else [wanted]:
        name = family_name(counts)
        for index, columns in enumerate(_family_columns(n, counts), start=1):
            yield Pattern(n, columns, index, name)


def _family_columns(dof: int, counts: tuple[int, ...]) -> Iterator[tuple[Column, ...]]:
    """The admissible canonical column sequences of one family, in name order."""
    for prefix, _, ways in walk(dof, counts, _add_block, ()):
        for suffix in _suffix_columns(dof + 1 - len(ways[0]), ways):
            yield prefix + suffix


@functools.lru_cache(maxsize=None)
def _suffix_columns(first: int, ways: tuple) -> tuple[tuple[Column, ...], ...]:
    """The columns of each completion of :func:`synthesis.counting.walk` whose axes start at ``first``
    (once per completion set: equal states share theirs)."""
    return tuple(tuple((axis, e) for axis, ends in enumerate(way, start=first) for e in ends) for way in ways)


def _add_block(prefix: tuple[Column, ...], axis: int, ends: tuple[int, ...]) -> tuple[Column, ...]:
    return prefix + _block(axis, ends)


@functools.lru_cache(maxsize=None)
def _block(axis: int, ends: tuple[int, ...]) -> tuple[Column, ...]:
    """The columns ``(axis, e)`` for each end row ``e``."""
    return tuple((axis, e) for e in ends)


def count_patterns(dof: int, drives: int | None = None) -> dict[str, int]:
    """The number of admissible patterns per family, in catalog order.

    Counted without listing (:func:`synthesis.counting.count_by_family`),
    exactly, for any n whose families can be tabulated.

    >>> count_patterns(2)
    {'g3': 2, 'g2s': 2}
    """
    n, k = validate_size(dof, drives)
    return {family_name(counts): found for counts, found in count_by_family(n, k).items()}


def _small_families() -> list[str]:
    """The family names of 1- to 3-DOF arms with k = n + 1 (the letter names), for "did you mean"."""
    return [family for n in (1, 2, 3) for family in count_patterns(n)]


def _small_names() -> list[str]:
    """The pattern names of 1- to 3-DOF arms with k = n + 1, for "did you mean".

    >>> _small_names()[:3]
    ['g2-1', 'g3-1', 'g3-2']
    """
    return [f"{family}-{i}" for n in (1, 2, 3) for family, total in count_patterns(n).items() for i in range(1, total + 1)]


def pattern_from_name(name: str, dof: int | None = None, drives: int | None = None) -> Pattern:
    """Look a pattern up by its catalog name.

    Parameters
    ----------
    name : str
        ``<family>-<index>``, e.g. ``'g2s-2'`` or ``'g2se-6'``.
    dof : int, optional
        The number of joints; by default inferred as k - 1 from the family.
    drives : int, optional
        Checked against the family when given.

    Examples
    --------
    >>> pattern_from_name("g2se-6").columns
    ((1, 3), (1, 1), (2, 2), (3, 3))
    """
    m = re.fullmatch(r"(.+)-(\d+)", name.strip())
    if m is None:
        raise InputError(f"not a pattern name: {name!r}: {did_you_mean(name, _small_names())}"
                         "a name is FAMILY-INDEX, e.g. 'g2s-2' (synthesis enumerate --dof 2 lists them)")
    counts = parse_family(m.group(1), dof)
    n, k = validate_size(len(counts), sum(counts))
    if drives is not None and drives != k:
        raise InputError(f"family {m.group(1)!r} has {k} drives, not {drives}")
    index = int(m.group(2))
    found = next(itertools.islice(_family_columns(n, counts), index - 1, None), None) if index >= 1 else None
    if found is None:
        total = count_family(n, counts)
        raise InputError(f"unknown pattern {name!r}: family {m.group(1)} has {total} admissible patterns, "
                         f"{m.group(1)}-1..{m.group(1)}-{total}")
    return Pattern(n, found, index)
