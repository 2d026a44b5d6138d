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

__all__ = ["render_dot", "render_dot_formats"]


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
    (out,) = render_dot_formats(dot, (fmt,))
    return out


def render_dot_formats(dot: str, formats: tuple[str, ...]) -> tuple[bytes, ...]:
    """Render DOT text in several formats with one ``dot`` process (one layout), as :func:`render_dot` does.

    Graphviz writes one output a ``-T<fmt> -o<file>`` pair from the same layout; the bytes are those of
    separate :func:`render_dot` calls (a catalog build renders each graph to SVG and PDF: this halves
    its ``dot`` processes, whose start-up is most of their cost).

    Parameters
    ----------
    dot : str
        A graph in the DOT language.
    formats : tuple of str
        Graphviz output formats, at least one.

    Returns
    -------
    tuple of bytes
        One output a format, in the order of ``formats``.

    Raises
    ------
    RuntimeError
        When ``dot`` fails (its message is quoted).

    Examples
    --------
    >>> svg, pdf = render_dot_formats("graph { a -- b }", ("svg", "pdf"))
    >>> svg == render_dot("graph { a -- b }", "svg"), pdf.startswith(b"%PDF")
    (True, True)
    """
    with tempfile.TemporaryDirectory() as tmp:
        files = [Path(tmp) / f"graph{i}.{fmt}" for i, fmt in enumerate(formats)]
        done = subprocess.run(
            ["dot", *(arg for fmt, file in zip(formats, files) for arg in (f"-T{fmt}", f"-o{file}"))],
            input=dot.encode(), capture_output=True, env={**os.environ, **REPRODUCIBLE_ENV},
        )
        if done.returncode != 0:
            raise RuntimeError(f"dot -T{'/'.join(formats)} failed: {done.stderr.decode(errors='replace').strip()}")
        return tuple(re.sub(rb"/CreationDate \(D:\d{14}Z\)", b"/CreationDate (D:19700101000000Z)", file.read_bytes())
                     for file in files)
