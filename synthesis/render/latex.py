"""Compilation of the LaTeX documents (reports and catalogs) with pdflatex.

References
----------
Chang & Tsai (1993): the documents typeset Eq. 15-17, 19, 23, 25 and 26-44.

See Also
--------
synthesis.render.templates : writes the ``.tex`` text compiled here.
synthesis.render.dot : the graph PDFs the documents include.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from . import REPRODUCIBLE_ENV

__all__ = ["compile_latex", "overfull_boxes"]

_AUXILIARY = (".aux", ".log", ".out", ".toc")


def compile_latex(tex: str | os.PathLike, *, runs: int = 2, keep_log: bool = False) -> Path:
    """Compile a standalone LaTeX file with pdflatex, reproducibly.

    Runs ``runs`` times (twice for references), in the file's folder, with
    fixed dates; says on stderr how many lines are too wide for the page
    (overfull boxes: nothing is scaled down to fit); removes the auxiliary
    files (the ``.log`` too unless ``keep_log``).

    Parameters
    ----------
    tex : path
        The ``.tex`` file.
    runs : int, optional (default 2)
        How many pdflatex passes (one is enough without cross-references).
    keep_log : bool, optional (default False)
        Keep pdflatex's ``.log`` beside the PDF (for :func:`overfull_boxes`).

    Returns
    -------
    pathlib.Path
        The PDF.

    Raises
    ------
    RuntimeError
        With the log's first error, when the compilation fails.
    """
    tex = Path(tex)
    env = {**os.environ, **REPRODUCIBLE_ENV}
    for _ in range(runs):
        done = subprocess.run(
            ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name],
            cwd=tex.parent, capture_output=True, text=True, env=env,
        )
        if done.returncode != 0:
            error = next((line for line in done.stdout.splitlines() if line.startswith("!")), "unknown error")
            raise RuntimeError(f"pdflatex failed on {tex.name}: {error}")
    overfull = re.findall(r"^Overfull \\hbox \((.*?)pt too wide\)", done.stdout, flags=re.M)
    if overfull:
        print(f"{tex.name}: {len(overfull)} line(s) wider than the page, up to {max(map(float, overfull)):g} pt: "
              "they are not scaled down", file=sys.stderr)
    for suffix in _AUXILIARY:
        if not (keep_log and suffix == ".log"):
            tex.with_suffix(suffix).unlink(missing_ok=True)
    return tex.with_suffix(".pdf")


def overfull_boxes(log: str) -> list[str]:
    r"""The overfull-box warnings of a pdflatex log, one line each.

    >>> overfull_boxes("x\nOverfull \\hbox (148.2pt too wide) in paragraph at lines 68--69\ny")
    ['Overfull \\hbox (148.2pt too wide) in paragraph at lines 68--69']
    """
    return [line for line in log.splitlines() if re.match(r"Overfull \\[hv]box", line)]
