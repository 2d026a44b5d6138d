"""The enumeration written out: counts first, then every pattern, streamed.

``synthesis enumerate`` writes the admissible patterns of an n × k structure
matrix (rules R1–R4) as text or JSON.  The counts per family come first,
worked out without listing (:mod:`synthesis.counting`), so the output
streams from its first line and nothing is held in memory.  Each pattern's
line is built from pieces shared along the search (the rows finished above
an axis do not change below it), which keeps the writer at the speed of the
output itself.

The JSON layout (the contract of ``enumerate --format json``): the head
``{"dof", "drives", "count", "families"`` on the first line, then
``"matrices": [`` with one pattern a line, each exactly
``json.dumps(pattern.to_dict())``, and ``]}`` on the last line.  With
``count_only`` the head alone is written, closed, on one line.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free
   Robotic Mechanisms", ASME J. Mech. Design 115(2), 1993: Sec. 3 (R1-R4),
   Table 1 (the ``#`` form of the 2-DOF patterns) and Table 2 (families).

See Also
--------
synthesis.patterns : the patterns as values, their names and checks.
synthesis.counting : the counts that lead the output and prune the search.
"""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from typing import Callable, Iterator, TextIO

from .counting import count_by_family, count_family, walk
from .patterns import family_name, validate_size, wanted_family

__all__ = ["write_enumeration", "enumeration_header"]


@dataclass(frozen=True)
class _Layout:
    """How one format writes a matrix entry, a row, and a column."""

    one: str
    zero: str
    sep: str  # between the entries of a row
    row_open: str
    row_close: str
    rows_sep: str
    column: str  # str.format of (s, e)
    col_sep: str


_JSON = _Layout("1", "0", ", ", "[", "]", ", ", "[{}, {}]", ", ")
_TEXT = _Layout("#", "0", " ", "  ", "", "\n", "[{},{}]", " ")


@functools.lru_cache(maxsize=None)
def _pieces(lay: _Layout, dof: int, axis: int, ends: tuple[int, ...]) -> tuple[str, tuple[str, ...], int]:
    """A block's columns, its entries in rows axis..n (each led by ``sep``), its non-zeros."""
    columns = "".join(lay.col_sep + lay.column.format(axis, e) for e in ends)
    rows = tuple("".join(lay.sep + (lay.one if e >= i else lay.zero) for e in ends) for i in range(axis, dof + 1))
    return columns, rows, sum(e - axis + 1 for e in ends)


def _lines(lay: _Layout, dof: int, counts: tuple[int, ...],
           template: Callable[[str, str, int], str]) -> Iterator[list[str]]:
    """The lines of one family in name order, a batch at a time.

    The search (:func:`walk`) hands over a prefix of axes and every
    completion of it.  The prefix becomes a ``str.format`` template (its
    columns and rows written once), ``template(columns, rows, slot)`` for
    the format; each completion's pieces are laid out once for each state
    of the sweep, and a pattern's line is one ``format`` call.
    """
    k = sum(counts)
    cut, rcut, lcut = len(lay.sep), len(lay.rows_sep), len(lay.col_sep)
    zeros_after = [(lay.sep + lay.zero) * (k - sum(counts[:s])) for s in range(dof + 1)]
    opening, closing = lay.rows_sep + lay.row_open, lay.row_close
    depth = max(0, min(dof - 4, dof // 3))  # measured best for n = 6, 7: two axes of prefix

    def extend(acc, axis: int, ends: tuple[int, ...]):
        columns, done, partial, nonzeros = acc
        more, rows, nz = _pieces(lay, dof, axis, ends)
        # Row `axis` is final: the later axes' columns do not reach it.
        done += opening + (partial[0] + rows[0] + zeros_after[axis])[cut:] + closing
        return columns + more, done, tuple(p + q for p, q in zip(partial[1:], rows[1:])), nonzeros + nz

    def lay_out(way: tuple[tuple[int, ...], ...]) -> tuple:
        first = dof + 1 - len(way)
        columns, rows, nonzeros = "", [""] * len(way), 0
        for axis, ends in enumerate(way, start=first):
            more, pieces, nz = _pieces(lay, dof, axis, ends)
            columns, nonzeros = columns + more, nonzeros + nz
            blank = (lay.sep + lay.zero) * len(ends)
            for i in range(len(way)):
                rows[i] += pieces[i + first - axis] if i + first >= axis else blank
        if depth == 0:  # no prefix: the completion leads its rows and columns
            return (columns[lcut:], *(r[cut:] for r in rows), nonzeros)
        return (columns, *rows, nonzeros)

    laid_out: dict = {}
    index = 0
    for (columns, done, partial, nonzeros), state, ways in walk(dof, counts, extend, ("", "", ("",) * dof, 0), depth=depth):
        tails = laid_out.get(state)
        if tails is None:
            tails = laid_out[state] = [lay_out(way) for way in ways]
        rows = _escape(done) + "".join(f"{opening}{_escape(p[cut:])}{{{i}}}{closing}" for i, p in enumerate(partial, 2))
        fmt = template(_escape(columns[lcut:]), rows[rcut:], len(partial) + 2).format
        batch = []
        for tail in tails:
            index += 1
            batch.append(fmt(index, *tail[:-1], nonzeros + tail[-1]))
        yield batch


def _escape(text: str) -> str:
    return text.replace("{", "{{").replace("}", "}}")


def _json_line(family: str, counts: tuple[int, ...]) -> Callable[[str, str, int], str]:
    """The JSON line's template: slot 0 the index, 1 the last columns, ``slot`` the non-zeros."""
    tail = f", \"actuators_per_axis\": {json.dumps(list(counts))}}}}}"
    return lambda columns, rows, slot: (f'{{{{"name": "{family}-{{0}}", "family": "{family}", "columns": [{columns}{{1}}], '
                                        f'"pattern": [{rows}], "nonzeros": {{{slot}}}{tail}')


def _text_line(family: str, counts: tuple[int, ...]) -> Callable[[str, str, int], str]:
    """The text block's template (slots as for :func:`_json_line`)."""
    return lambda columns, rows, slot: f"\n{family}-{{0}}  (family {family}, {{{slot}}} non-zeros, columns {columns}{{1}})\n{rows}\n"


def enumeration_header(dof: int, drives: int, families: dict[str, int], *, fmt: str = "text") -> str:
    """The lines that lead an enumeration: the total and the per-family counts.

    Examples
    --------
    >>> print(enumeration_header(2, 3, {"g3": 2, "g2s": 2}), end="")
    2-DOF, 3 drives: 4 admissible patterns in 2 families
      g3           2
      g2s          2
    >>> enumeration_header(2, 3, {"g3": 2, "g2s": 2}, fmt="json")
    '{"dof": 2, "drives": 3, "count": 4, "families": {"g3": 2, "g2s": 2}}'
    """
    total = sum(families.values())
    if fmt == "json":
        return json.dumps({"dof": dof, "drives": drives, "count": total, "families": families})
    plural = "s" if total != 1 else ""
    kinds = "families" if len(families) != 1 else "family"
    lines = [f"{dof}-DOF, {drives} drives: {total} admissible pattern{plural} in {len(families)} {kinds}"]
    lines += [f"  {name:<12} {count}" for name, count in families.items()]
    return "\n".join(lines) + "\n"


def write_enumeration(
    fp: TextIO,
    dof: int,
    drives: int | None = None,
    *,
    family: str | None = None,
    fmt: str = "text",
    count_only: bool = False,
    on_patterns: Callable[[int], object] | None = None,
) -> dict[str, int]:
    """Write the admissible patterns of an n-DOF arm with k drives, streaming.

    Parameters
    ----------
    fp : text file
        Where to write.
    dof : int
        The number of joints n >= 1.
    drives : int, optional (default n + 1)
        The number of drives k >= n + 1.
    family : str, optional (default every family)
        Only this family, e.g. ``'g2se'`` or ``'3.1.0.1'``.
    fmt : {'text', 'json'}, optional (default 'text')
        The text form (Table 1's ``#`` matrices) or the JSON contract (see the
        module docstring for its layout).
    count_only : bool, optional (default False)
        Write only the counts.
    on_patterns : callable, optional
        Called with the number of patterns just written, a batch at a time
        (for progress).

    Returns
    -------
    dict
        The number of patterns per family name, in catalog order.

    Examples
    --------
    >>> import io
    >>> out = io.StringIO()
    >>> write_enumeration(out, 2, fmt="json")
    {'g3': 2, 'g2s': 2}
    >>> print(out.getvalue().splitlines()[-2])
    {"name": "g2s-2", "family": "g2s", "columns": [[1, 2], [1, 1], [2, 2]], "pattern": [[1, 1, 0], [1, 0, 1]], "nonzeros": 4, "actuators_per_axis": [2, 1]}
    """
    n, k = validate_size(dof, drives)
    wanted = wanted_family(family, n, k)
    if wanted is None:
        by_counts = count_by_family(n, k)
    else:
        by_counts = {wanted: count_family(n, wanted)}
    families = {family_name(counts): found for counts, found in by_counts.items()}
    head = enumeration_header(n, k, families, fmt=fmt)
    if count_only:
        fp.write(head + ("\n" if fmt == "json" else ""))
        return families
    lay, make = (_JSON, _json_line) if fmt == "json" else (_TEXT, _text_line)
    fp.write(head[:-1] + ', "matrices": [' if fmt == "json" else head)
    glue = ",\n" if fmt == "json" else ""
    lead = "\n" if fmt == "json" else ""
    for counts in by_counts:
        for batch in _lines(lay, n, counts, make(family_name(counts), counts)):
            fp.write(lead + glue.join(batch))
            lead = glue
            if on_patterns is not None:
                on_patterns(len(batch))
    if fmt == "json":
        fp.write("\n]}\n")
    return families
