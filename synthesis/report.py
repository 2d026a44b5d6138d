"""The paper's derivation for one design, as a report (Sec. 3–7).

From a mechanism spec: the graph and the functional sketch of its mechanism,
the structure matrix in tooth numbers (Eq. 15), its numeric value (Eq. 16),
the sign-normalised form with its null vector (Eq. 17), the available
joint-torque domain (Eq. 19, 23) with its plots (Fig. 8 and 9 style), the
actuator sizing for the spec's required torques (Eq. 25), the end-effector
sizing (Eq. 26–44) when the spec has an ``[arm]`` and a pose, and the
fail-safe table (Sec. 7).  A report folder holds::

    report.md, report.tex (report.pdf when pdflatex is on the machine)
    mechanism.dot, mechanism.svg, mechanism.pdf, sketch.svg
    domain.svg, domain.png, actuators.svg, actuators.png   (when sized, n ≤ 3, k = 3)

The LaTeX uses the PNG plots and the graph's PDF; the sketch (SVG only) is in
the Markdown.  The folder is replaced atomically, and the same spec gives the
same bytes.

References
----------
Chang & Tsai 1993: Eq. 15–17 (A(N), A, the sign-normalised A), Eq. 19 and 23
(the torque domain, Fig. 8 and 9), Eq. 25 (sizing), Eq. 26–44 (end-effector
sizing), Sec. 7 (fail-safe).

See Also
--------
synthesis.spec : the spec read, and its cached Analysis.
synthesis.domain, synthesis.sizing, synthesis.effector, synthesis.failsafe :
    the stages whose results the report shows.
synthesis.render : LaTeX, DOT, figures and templates the report is written with.
synthesis.catalog : the same for every basic mechanism of a DOF.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import sympy

from .render.dot import render_dot
from .render.latex import compile_latex
from .diagrams import to_dot
from .domain import torque_domain
from .dynamics import terms_at_pose
from .effector import derivation_latex, end_effector_ratings
from .failsafe import failsafe
from .io import InputError, atomic_directory, exact_rows, exact_str, latex
from .kinematics import singular_drives
from .render.figures import figure_bytes, plot_actuator_box, plot_domain
from .sizing import size_actuators
from .sketch import sketch_svg
from .spec import MechanismSpec, load_spec
from .render.templates import render

__all__ = ["report_data", "build_report"]


def _latex(M) -> str:
    return latex(sympy.Matrix(M), mat_str="bmatrix", mat_delim="")


def report_data(spec: MechanismSpec) -> dict:
    """Every result of the report, as plain values for the templates.

    Raises
    ------
    InputError
        When the spec lacks tooth numbers (the report needs Eq. 16) or is
        not k = n + 1.

    Examples
    --------
    >>> from synthesis.spec import spec_from_text
    >>> spec = spec_from_text('pattern = "g2s-2"\\n[teeth]\\nN1 = 20\\nN2 = 40\\n[requirements]\\nbox = [1, 1]\\n')
    >>> data = report_data(spec)
    >>> data["numeric"], data["null_vector"], data["flipped"]
    ([['1', '1', '0'], ['-2', '0', '1']], ['1', '-1', '2'], [2])
    >>> [exact_str(x) for x in data["sizing"].actuator_limits]
    ['1', '3/2', '3']
    """
    symbolic = spec.structure_matrix()
    given = spec.analysis  # the one analysis of the spec's A (Eq. 16), handed on below
    A = given.structure_matrix
    n, k = given.shape
    if k != n + 1:
        raise InputError(f"{spec.source}: the report covers k = n + 1 drives; this mechanism has n = {n}, k = {k}")
    if given.why_not is not None:
        raise InputError(f"{spec.source}: {given.why_not}")
    analysis = given.sign_normalized()
    An = analysis.structure_matrix
    requirements = spec.required
    sizing = size_actuators(analysis, list(requirements.torques), requirements.objective) if requirements.torques else None
    limits = list(sizing.actuator_limits) if sizing else None
    ratings = None
    if spec.arm_model is not None and requirements.pose is not None:
        if requirements.accel is None or requirements.vel is None:
            raise InputError(f"{spec.source}: [requirements] with a pose needs accel and vel too")
        terms = terms_at_pose(spec.arm_model, list(requirements.pose))
        ratings = end_effector_ratings(analysis, terms, requirements.accel, requirements.vel)
    box = None if requirements.box is None else list(requirements.box)
    return {
        "title": spec.name or spec.pattern.name,
        "pattern": spec.pattern,
        "symbolic": exact_rows(symbolic),
        "symbolic_latex": _latex(symbolic),
        "numeric": exact_rows(A),
        "numeric_latex": _latex(A),
        "null_vector": [exact_str(m) for m in given.null_vector],
        "flipped": list(given.flipped_drives),
        "normalized": exact_rows(An),
        "normalized_latex": _latex(An),
        "normalized_null_vector": [exact_str(m) for m in analysis.null_vector],
        "singular": list(singular_drives(A)),
        "analysis": analysis,
        "domain": torque_domain(analysis),
        "sizing": sizing,
        "limits": limits,
        "box": box,
        "ratings": ratings,
        "failsafe": failsafe(analysis, limits),
    }


def _failsafeexact_rows(data: dict) -> list[dict]:
    return [
        {"drive": x.drive, "remaining": ", ".join(map(str, x.drives)),
         "reachable": "yes" if x.every_torque_reachable else "no",
         "backlash": "yes" if x.backlash_control else "no"}
        for x in data["failsafe"]
    ]


def build_report(spec_path, out, *, templates=None, pdf: bool = True) -> Path:
    """Write the report folder of one mechanism spec.

    Parameters
    ----------
    spec_path : path
        The mechanism spec (TOML), with its tooth numbers and, for the
        sizing, a ``[requirements]`` table (``box``, ``vertices`` or
        ``samples``; ``pose``, ``accel`` and ``vel`` with an ``[arm]``).
    out : path
        The report folder, replaced atomically.
    templates : path, optional
        A folder of templates overriding ``report.md`` and ``report.tex``.
    pdf : bool
        Compile ``report.tex`` with pdflatex when it is installed.
    """
    spec = load_spec(spec_path)
    data = report_data(spec)
    mechanism, n, k = spec.mechanism, spec.mechanism.dof, spec.mechanism.drives
    dot = to_dot(mechanism, spec.teeth, name=data["title"])
    pictures = {}
    if data["limits"] is not None and n in (2, 3):
        pictures["domain"] = lambda: plot_domain(data["normalized"], data["limits"], data["box"])
    if data["limits"] is not None and k == 3:
        pictures["actuators"] = lambda: plot_actuator_box(data["normalized"], data["limits"])
    compile_pdf = pdf and shutil.which("pdflatex") is not None
    with atomic_directory(out) as tmp:
        (tmp / "mechanism.dot").write_text(dot)
        (tmp / "mechanism.svg").write_bytes(render_dot(dot, "svg"))
        (tmp / "mechanism.pdf").write_bytes(render_dot(dot, "pdf"))
        (tmp / "sketch.svg").write_text(sketch_svg(mechanism, data["title"], spec.teeth))
        for name, draw in pictures.items():
            for fmt in ("svg", "png"):
                (tmp / f"{name}.{fmt}").write_bytes(figure_bytes(draw(), fmt))
        context = {
            **data,
            "pictures": sorted(pictures),
            "failsafe_rows": _failsafeexact_rows(data),
            "domain_text": data["domain"].text(),
            "domain_latex": data["domain"].latex(),
            "sizing_text": data["sizing"].to_text() if data["sizing"] else None,
            "sizing_latex": data["sizing"].to_latex() if data["sizing"] else None,
            "derivation_latex": derivation_latex(data["ratings"]) if data["ratings"] else None,
            "spec_name": Path(spec.source).name,
        }
        (tmp / "report.md").write_text(render("report.md", templates, **context))
        (tmp / "report.tex").write_text(render("report.tex", templates, **context))
        if compile_pdf:
            compile_latex(tmp / "report.tex")
    return Path(out)
