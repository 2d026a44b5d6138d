"""Catalogs of basic mechanisms, one entry per admissible pattern (Sec. 3).

For every admissible pattern of an n-DOF arm with k drives, in catalog
order, an entry holds: the pattern (the paper's ``#`` table), its basic
mechanism's graph (DOT, and SVG rendered by Graphviz's ``dot``) and a
functional sketch (SVG, :mod:`synthesis.sketch`), the structure matrix in
tooth numbers (the form of Eq. 15), the signs of its null vector, the
symbolic boundary of the available joint-torque domain (Eq. 23, or all
facets for k > n+1) and the fail-safe note (Sec. 7).

A catalog folder holds::

    catalog.json      every entry; validated against catalog.schema.json
    catalog.tex       a standalone LaTeX document (catalog.pdf beside it
                      when pdflatex is on the machine)
    index.md          the same for a code host, with the pictures
    graphs/NAME.dot   the graph; graphs/NAME.svg and graphs/NAME.pdf rendered
    sketches/NAME.svg the functional sketch

The folder is built under a temporary name and renamed into place, so an
interrupted run leaves the previous catalog as it was; the same input gives
the same bytes whatever the number of worker processes.
"""

from __future__ import annotations

import json
import multiprocessing
import os
import re
import shutil
import subprocess
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Callable

import sympy

from .construction import basic_mechanism
from .diagrams import to_dot
from .domain import closed_form, limit_symbols, torque_domain
from .io import InputError, atomic_directory, exact_rows, exact_str
from .kinematics import structure_matrix
from .patterns import Pattern, admissible_patterns, family_latex
from .sketch import sketch_svg
from .failsafe import failsafe
from .statics import null_space, null_vector
from .templating import render

__all__ = ["catalog_entry", "build_catalog", "catalog_schema", "compile_latex", "render_dot"]

#: Fixed dates, so that the PDFs of pdflatex and of Graphviz's cairo are the
#: same bytes on every run.
_REPRODUCIBLE = {"SOURCE_DATE_EPOCH": "0", "FORCE_SOURCE_DATE": "1"}


def _sign(x: sympy.Expr) -> str:
    if x.is_positive:
        return "+"
    if x.is_negative:
        return "-"
    if x.is_zero:
        return "0"
    return "?"


def _inequality(normal, lower, upper, **extra) -> dict:
    """One boundary inequality, as sympy strings and as LaTeX."""
    tau = sympy.symbols(f"tau_1:{len(normal) + 1}")
    expression = sum(c * t for c, t in zip(normal, tau))
    plain = {t: sympy.Symbol(str(t).replace("_", "")) for t in tau}
    names = {x: rf"\hat{{\xi}}_{{{str(x)[2:]}}}" for x in (lower.free_symbols | upper.free_symbols) if str(x).startswith("xi")}
    names.update({x: rf"\sigma_{{{str(x)[5:]}}}" for x in (lower.free_symbols | upper.free_symbols) if str(x).startswith("sigma")})
    return {
        **extra,
        "normal": [exact_str(c) for c in normal],
        "expression": exact_str(expression.subs(plain)),
        "lower": exact_str(lower),
        "upper": exact_str(upper),
        "expression_latex": sympy.latex(expression),
        "lower_latex": sympy.latex(lower, symbol_names=names),
        "upper_latex": sympy.latex(upper, symbol_names=names),
    }


def _senses(mu: list) -> list[sympy.Expr]:
    """The motor senses that make μ > 0 (Eq. 17): −1 where μ_j < 0, +1 where
    μ_j > 0, and the symbol σ_j = sign(μ_j) where the sign depends on the
    tooth numbers."""
    return [
        sympy.Integer(-1) if m.is_negative else sympy.Integer(1) if m.is_positive else sympy.Symbol(f"sigma{j}")
        for j, m in enumerate(mu, start=1)
    ]


def _ordered(a: sympy.Expr, b: sympy.Expr) -> tuple[sympy.Expr, sympy.Expr]:
    """The lower and the upper of two bounds of opposite signs; Min and Max
    (unevaluated: evaluating them is slow) where the signs are not known."""
    if "-" in (_sign(a), _sign(b)) or "+" in (_sign(a), _sign(b)):
        return (a, b) if _sign(a) == "-" or _sign(b) == "+" else (b, a)
    return sympy.Min(a, b, evaluate=False), sympy.Max(a, b, evaluate=False)


def _boundary(A: sympy.Matrix, sigma: list | None) -> list[dict]:
    """The symbolic boundary of the available joint-torque domain.

    For k = n+1, Eq. 23 with the motor senses of Eq. 17 (μ > 0): on the
    hyperplane that omits drives i and j, c·τ lies between σ_i (c·A_i) ξ̂_i
    and σ_j (c·A_j) ξ̂_j, one bound negative and one positive (``sigma``,
    from :func:`_senses`); where their signs depend on the tooth numbers the
    bounds are written with Min and Max.  For k > n+1, every facet of D̂ in
    the senses of the basic mechanism.
    """
    k = A.cols
    if sigma is None:
        return [_inequality(q.normal, q.lower, q.upper, spanning=list(q.spanning))
                for q in torque_domain(A).inequalities]
    out = []
    for plane in closed_form(A):
        i, j = plane.omitted
        a, b = plane.bounds(limit_symbols(k))
        a, b = sigma[i - 1] * a, sigma[j - 1] * b
        out.append(_inequality(plane.normal, *_ordered(a, b), omitted=[i, j]))
    return out


def _failsafe(A: sympy.Matrix) -> dict:
    """Sec. 7 for a basic mechanism (:func:`synthesis.failsafe.failsafe`):
    what losing each drive leaves, as the catalog states it."""
    lost = failsafe(A, domains=False)
    survives = [x.backlash_control for x in lost]
    if not any(survives):
        note = ("losing any one drive leaves every joint torque reachable with the other drives "
                "used in both senses, but backlash control is lost")
    else:
        kept = ", ".join(str(j + 1) for j, s in enumerate(survives) if s)
        note = (f"losing any one drive leaves every joint torque reachable; backlash control "
                f"survives the loss of drive(s) {kept}")
    reachable = all(x.every_torque_reachable for x in lost)  # R2: the remaining n columns keep rank n
    return {"every_torque_reachable": reachable, "backlash_control_survives": survives, "note": note}


def catalog_entry(pattern: Pattern) -> dict:
    """The catalog entry of one pattern: JSON data plus its drawings.

    Returns
    -------
    dict
        ``data`` (the JSON entry: the enumeration fields plus
        ``structure_matrix``, ``structure_matrix_latex``, ``null_vector``,
        ``null_vector_signs``, ``boundary``, ``failsafe``, ``files``) and
        ``dot`` and ``sketch`` (the texts of the two drawings).

    Examples
    --------
    >>> from synthesis.patterns import pattern_from_name
    >>> e = catalog_entry(pattern_from_name("g2s-2"))["data"]
    >>> e["structure_matrix"], e["null_vector_signs"]
    ([['1', '1', '0'], ['-N2/N1', '0', '1']], ['+', '-', '+'])
    """
    mechanism = basic_mechanism(pattern)
    A = structure_matrix(mechanism)
    n, k = A.shape
    data = pattern.to_dict()
    data["index"] = pattern.index
    data["structure_matrix"] = exact_rows(A)
    data["structure_matrix_latex"] = sympy.latex(A, mat_str="bmatrix", mat_delim="")
    sigma = None
    if k == n + 1:
        mu = list(null_vector(A))
        sigma = _senses(mu)
        data.update(
            null_vector=[exact_str(m) for m in mu],
            null_vector_signs=[_sign(m) for m in mu],
            senses=[exact_str(sympy.sign(m)) if x.is_Symbol else exact_str(x) for m, x in zip(mu, sigma)],
            senses_latex=[sympy.latex(x) for x in sigma],
        )
    else:
        data.update(null_space_dimension=null_space(A).cols, null_vector=None, null_vector_signs=None,
                    senses=None, senses_latex=None)
    data["boundary"] = _boundary(A, sigma)
    data["failsafe"] = _failsafe(A)
    data["files"] = {
        "dot": f"graphs/{pattern.name}.dot",
        "graph": f"graphs/{pattern.name}.svg",
        "sketch": f"sketches/{pattern.name}.svg",
    }
    return {
        "data": data,
        "dot": to_dot(mechanism, name=pattern.name),
        "sketch": sketch_svg(mechanism, title=f"{pattern.name}  {_columns(pattern)}"),
    }


def _columns(pattern: Pattern) -> str:
    return " ".join(f"[{s},{e}]" for s, e in pattern.columns)


def catalog_schema() -> dict:
    """The JSON Schema of ``catalog.json`` (shipped with the package)."""
    return json.loads(resources.files("synthesis").joinpath("catalog.schema.json").read_text())


@dataclass(frozen=True)
class _Options:
    pdf: bool
    sketches: bool


def render_dot(dot: str, fmt: str) -> bytes:
    """Render DOT text with Graphviz's `dot -T<fmt>`, reproducibly (fixed PDF dates)."""
    done = subprocess.run(
        ["dot", f"-T{fmt}"], input=dot.encode(), capture_output=True, env={**os.environ, **_REPRODUCIBLE}
    )
    if done.returncode != 0:
        raise RuntimeError(f"dot -T{fmt} failed: {done.stderr.decode(errors='replace').strip()}")
    # Graphviz's cairo stamps the PDF with the time; fix it, keeping the length (and so the xref).
    return re.sub(rb"/CreationDate \(D:\d{14}Z\)", b"/CreationDate (D:19700101000000Z)", done.stdout)


def _work(args: tuple[Pattern, _Options]) -> dict:
    """One entry with its rendered files (runs in a worker process)."""
    pattern, options = args
    entry = catalog_entry(pattern)
    entry["graph_svg"] = render_dot(entry["dot"], "svg")
    entry["graph_pdf"] = render_dot(entry["dot"], "pdf") if options.pdf else None
    if not options.sketches:
        entry["sketch"] = None
        entry["data"]["files"].pop("sketch")
    return entry


def _entries(patterns: list[Pattern], options: _Options, jobs: int):
    work = [(p, options) for p in patterns]
    if jobs <= 1:
        yield from map(_work, work)
        return
    with multiprocessing.get_context("fork").Pool(jobs) as pool:
        yield from pool.imap(_work, work, chunksize=1)


def build_catalog(
    dof: int,
    out,
    drives: int | None = None,
    jobs: int = 1,
    templates=None,
    pdf: bool = True,
    sketches: bool = True,
    on_entry: Callable[[dict], None] | None = None,
) -> Path:
    """Build the catalog folder of every admissible n-DOF pattern.

    Parameters
    ----------
    dof : int
        n.
    out : path
        The catalog folder; replaced atomically when the build succeeds.
    drives : int, optional
        k (default n + 1).
    jobs : int
        Worker processes for the entries (the output does not depend on it).
    templates : path, optional
        A folder of templates overriding ``catalog.tex`` and ``catalog.md``.
    pdf : bool
        Render the graphs to PDF and compile ``catalog.tex`` with pdflatex
        (when it is installed).
    sketches : bool
        Draw the functional sketches.
    on_entry : callable, optional
        Called with each finished entry's data (for progress).

    Returns
    -------
    pathlib.Path
        The catalog folder.
    """
    if not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"--jobs must be a positive integer, got {jobs!r}")
    patterns = list(admissible_patterns(dof, drives))
    n, k = dof, patterns[0].drives if patterns else (drives or dof + 1)
    options = _Options(pdf=pdf and shutil.which("pdflatex") is not None, sketches=sketches)
    out = Path(out)
    with atomic_directory(out) as tmp:
        (tmp / "graphs").mkdir()
        if sketches:
            (tmp / "sketches").mkdir()
        entries = []
        for entry in _entries(patterns, options, jobs):
            name = entry["data"]["name"]
            (tmp / "graphs" / f"{name}.dot").write_text(entry["dot"])
            (tmp / "graphs" / f"{name}.svg").write_bytes(entry["graph_svg"])
            if entry["graph_pdf"] is not None:
                (tmp / "graphs" / f"{name}.pdf").write_bytes(entry["graph_pdf"])
            if entry["sketch"] is not None:
                (tmp / "sketches" / f"{name}.svg").write_text(entry["sketch"])
            entries.append(entry["data"])
            if on_entry is not None:
                on_entry(entry["data"])
        families: dict[str, int] = {}
        for e in entries:
            families[e["family"]] = families.get(e["family"], 0) + 1
        catalog = {"dof": n, "drives": k, "count": len(entries), "families": families, "entries": entries}
        (tmp / "catalog.json").write_text(json.dumps(catalog, indent=1, ensure_ascii=False) + "\n")
        context = {"dof": n, "drives": k, "entries": entries, "families": families,
                   "family_latex": {e["family"]: family_latex(e["actuators_per_axis"]) for e in entries},
                   "pdf_graphs": options.pdf}
        (tmp / "index.md").write_text(render("catalog.md", templates, **context))
        (tmp / "catalog.tex").write_text(render("catalog.tex", templates, **context))
        if options.pdf:
            compile_latex(tmp / "catalog.tex")
    return out


def compile_latex(tex: Path) -> Path:
    """Compile a standalone LaTeX file with pdflatex, reproducibly.

    Runs twice (for references), in the file's folder, with fixed dates;
    removes the auxiliary files; raises RuntimeError with the log's first
    error when the compilation fails.
    """
    tex = Path(tex)
    env = {**os.environ, **_REPRODUCIBLE}
    for _ in range(2):
        done = subprocess.run(
            ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name],
            cwd=tex.parent, capture_output=True, text=True, env=env,
        )
        if done.returncode != 0:
            error = next((line for line in done.stdout.splitlines() if line.startswith("!")), "unknown error")
            raise RuntimeError(f"pdflatex failed on {tex.name}: {error}")
    for suffix in (".aux", ".log", ".out", ".toc"):
        tex.with_suffix(suffix).unlink(missing_ok=True)
    return tex.with_suffix(".pdf")
