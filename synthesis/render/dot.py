"""Graphviz rendering of DOT text (the mechanism graphs of Sec. 3).

References
----------
Chang & Tsai (1990), the graph representation of articulated gear mechanisms.

See Also
--------
synthesis.diagrams : writes the DOT text of a mechanism graph.
synthesis.render.latex : compiles the documents that include the PDFs.
"""

from __future__ import annotations

import os
import re
import subprocess
import tempfile
from pathlib import Path

from . import REPRODUCIBLE_ENV

__all__ = ["render_dot", "render_dots"]


def render_dot(dot: str, fmt: str) -> bytes:
    """Render DOT text with Graphviz's ``dot -T<fmt>``, reproducibly.

    Graphviz's cairo back end stamps a PDF with the time; the stamp is fixed
    to 1970, keeping its length (and so the cross-reference table).

    Parameters
    ----------
    dot : str
        A graph in the DOT language.
    fmt : str
        A Graphviz output format (``"svg"``, ``"pdf"``, ``"png"``).

    Returns
    -------
    bytes

    Raises
    ------
    RuntimeError
        When ``dot`` fails (its message is quoted).

    Examples
    --------
    >>> render_dot("graph { a -- b }", "svg").lstrip().startswith(b"<?xml")
    True
    """
    return _date_fixed(_dot([f"-T{fmt}"], f"-T{fmt}", dot.encode()))


def _dot(arguments: list[str], what: str, dot: bytes | None = None) -> bytes:
    """``dot`` run with ``arguments`` (and ``dot`` on its standard input) in the reproducible
    environment: its standard output, or a RuntimeError quoting its message (``dot <what> failed``)."""
    done = subprocess.run(["dot", *arguments], input=dot, capture_output=True, env={**os.environ, **REPRODUCIBLE_ENV})
    if done.returncode != 0:
        raise RuntimeError(f"dot {what} failed: {done.stderr.decode(errors='replace').strip()}")
    return done.stdout


_ANONYMOUS = re.compile(r"\s*(strict\s+)?(di)?graph\s*\{", re.IGNORECASE)


def render_dots(dots: list[str], formats: tuple[str, ...]) -> list[tuple[bytes, ...]]:
    """Render several graphs, each in several formats, with one ``dot`` process, as :func:`render_dot` does.

    One ``dot -T<fmt>... -O`` run over the graphs' files (one layout a graph, one output a format):
    a catalog build renders each shard's graphs to SVG and PDF so, with one process a shard instead
    of two an entry (their start-up was most of their cost).  The bytes are those of one
    :func:`render_dot` call a graph and format: Graphviz numbers the page of every graph after the
    first of a run (``<g id="page0,1_graph0"``, 2.43), and a graph of one page gets back the id that
    a run of its own writes (``graph0``).  Each graph must be named (``graph "g2s-2" {``, as
    :func:`synthesis.diagrams.to_dot` writes them): an anonymous graph's title is a counter of the run.

    Parameters
    ----------
    dots : list of str
        Graphs in the DOT language.
    formats : tuple of str
        Graphviz output formats, at least one.

    Returns
    -------
    list of tuple of bytes
        For each graph, one output a format, in the order of ``formats``.

    Raises
    ------
    RuntimeError
        When ``dot`` fails (its message is quoted).

    Examples
    --------
    >>> (svg_a, pdf_a), (svg_b, pdf_b) = render_dots(["graph a { a -- b }", "graph c { c }"], ("svg", "pdf"))
    >>> svg_b == render_dot("graph c { c }", "svg"), pdf_a.startswith(b"%PDF")
    (True, True)
    """
    if not dots:
        return []
    anonymous = [dot for dot in dots if _ANONYMOUS.match(dot)]
    if anonymous and len(dots) > 1:
        raise ValueError(f"render_dots needs named graphs, not {anonymous[0][:40]!r}")
    with tempfile.TemporaryDirectory() as tmp:
        files = [Path(tmp) / f"{i}.gv" for i in range(len(dots))]
        for file, dot in zip(files, dots):
            file.write_text(dot)
        _dot([*(f"-T{fmt}" for fmt in formats), "-O", *map(str, files)], f"-T{'/'.join(formats)}")
        return [tuple(_as_alone(Path(f"{file}.{fmt}").read_bytes(), fmt) for fmt in formats) for file in files]


def _as_alone(out: bytes, fmt: str) -> bytes:
    """An output of a run of several graphs as :func:`render_dot` writes it: a one-page SVG's page id
    unnumbered, the time stamp fixed."""
    if fmt == "svg" and out.count(b' class="graph"') == 1:
        out = re.sub(rb'<g id="page\d+,\d+_graph0" class="graph"', b'<g id="graph0" class="graph"', out, count=1)
    return _date_fixed(out)


def _date_fixed(out: bytes) -> bytes:
    """A PDF's time stamp fixed to 1970, keeping its length (and so the cross-reference table)."""
    return re.sub(rb"/CreationDate \(D:\d{14}Z\)", b"/CreationDate (D:19700101000000Z)", out)
