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

from . import REPRODUCIBLE_ENV

__all__ = ["render_dot"]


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
    done = subprocess.run(
        ["dot", f"-T{fmt}"], input=dot.encode(), capture_output=True, env={**os.environ, **REPRODUCIBLE_ENV}
    )
    if done.returncode != 0:
        raise RuntimeError(f"dot -T{fmt} failed: {done.stderr.decode(errors='replace').strip()}")
    return re.sub(rb"/CreationDate \(D:\d{14}Z\)", b"/CreationDate (D:19700101000000Z)", done.stdout)
