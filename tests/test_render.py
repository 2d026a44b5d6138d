"""synthesis.render: figures checked against the exact domains, DOT and LaTeX rendering, templates."""

import itertools
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
import sympy

from synthesis.domain import torque_domain
from synthesis.render.dot import render_dot
from synthesis.render.figures import facet_polygons, figure_bytes, plot_actuator_box, plot_domain, projected_domain
from synthesis.render.latex import compile_latex, overfull_boxes
from synthesis.render.templates import render, tex_escape
from synthesis.statics import null_vector

ROOT = Path(__file__).resolve().parents[1]
A17 = [["1024/25", "-1024/25", 0], ["128/25", 0, -24]]  # Eq. 17
A3 = [[1, 1, 1, 0], [0, 1, -1, 1], [0, 0, 1, -1]]


def test_matplotlib_backend_is_chosen_in_one_place():
    sites = [p.relative_to(ROOT).as_posix() for p in (ROOT / "synthesis").rglob("*.py")
             if "matplotlib.use(" in p.read_text()]
    assert "synthesis/render/figures.py" in sites
    # the others belong to other stages (effector, simulate, gears) and go at integration
    assert set(sites) <= {"synthesis/render/figures.py", "synthesis/effector.py", "synthesis/simulate.py",
                          "synthesis/gears.py"}


def test_projected_domain_is_the_hexagon_of_fig_8():
    limits = [10, 12, 6]
    mu = [float(x) for x in null_vector(sympy.Matrix(A17))]
    corners = list(itertools.product(*[(0, x) for x in limits]))
    hexagon = np.array(projected_domain(corners, mu))
    assert len(hexagon) == 6
    assert np.allclose(hexagon @ mu, 0)  # on the particular-solution plane mu . xi = 0
    # independent check: A xi is unchanged by moving along mu, so A maps D_p onto the joint-torque
    # domain of Eq. 19, whose vertices torque_domain computes exactly
    A = np.array(sympy.Matrix(A17).evalf(), dtype=float)
    image = {tuple(np.round(A @ p, 9)) for p in hexagon}
    exact = {tuple(np.round([float(x) for x in v], 9)) for v in torque_domain(sympy.Matrix(A17), limits).vertices}
    assert image == exact


def test_facet_polygons_have_no_triangulation_diagonals():
    domain = torque_domain(sympy.Matrix(A3), [1, 1, 1, 1])
    points = [[float(x) for x in v] for v in domain.vertices]
    faces = facet_polygons(points)
    # each face lies on one bound of one of the exact inequalities, and every bound is a face
    bounds = [(np.array([float(c) for c in q.normal]), float(b)) for q in domain.inequalities for b in (q.lower, q.upper)]
    on = [[i for i, (c, b) in enumerate(bounds) if np.allclose(np.array(f) @ c, b)] for f in faces]
    assert all(len(i) == 1 for i in on) and sorted(i[0] for i in on) == list(range(len(bounds)))
    # a1 = a3 + a4, so the plane of a1, a3, a4 gives two hexagons; the other three planes parallelograms
    assert len(faces) == 8 and sorted(len(f) for f in faces) == [4, 4, 4, 4, 4, 4, 6, 6]
    for face in faces:  # cyclic order: consecutive edges turn the same way (convex), no diagonal
        f, m = np.array(face), len(face)
        normal = np.cross(f[1] - f[0], f[2] - f[1])
        turns = [np.dot(np.cross(f[(i + 1) % m] - f[i], f[(i + 2) % m] - f[(i + 1) % m]), normal) for i in range(m)]
        assert all(t > 0 for t in turns)


def test_three_d_domain_is_drawn_with_polygon_facets():
    fig = plot_domain(A3, [1, 1, 1, 1])
    fig.canvas.draw()
    (collection,) = [c for c in fig.axes[0].collections if type(c).__name__ == "Poly3DCollection"]
    assert len(collection.get_paths()) == 8  # one polygon a facet; scipy's triangulation has 20 triangles
    assert figure_bytes(fig, "png").startswith(b"\x89PNG\r\n\x1a\n")


def test_actuator_figure_draws_d_p_and_keeps_mu_label_off_the_arrowhead():
    fig = plot_actuator_box(A17, [10, 12, 6])
    ax = fig.axes[0]
    fig.canvas.draw()
    (dp,) = [c for c in ax.collections if type(c).__name__ == "Poly3DCollection"]
    assert len(dp.get_paths()) == 1 and len(dp.get_paths()[0].vertices) >= 6
    labels = {t.get_text(): np.array(t.get_position_3d()) for t in ax.texts}
    assert set(labels) == {r"$\mu$", r"$D_p$"}
    mu = np.array([75, 75, 16.0])
    tip = mu * min(L / m for L, m in zip([10, 12, 6], mu))
    assert np.allclose(np.cross(labels[r"$\mu$"], mu), 0, atol=1e-9)  # on the line of mu ...
    assert np.linalg.norm(labels[r"$\mu$"]) > 1.1 * np.linalg.norm(tip)  # ... beyond the arrowhead
    svg = ET.fromstring(figure_bytes(fig, "svg"))
    assert svg.tag.endswith("svg")


@pytest.mark.slow
def test_domain_plot_labels_use_natural_order():
    N9, N11 = sympy.symbols("N9 N11")
    fig = plot_domain([[40, -40, 0], [5, 0, -24]], [10, 12, 6], box=[100, 50])
    assert len(fig.axes[0].texts) == 6
    assert ET.fromstring(figure_bytes(fig, "svg")).tag == "{http://www.w3.org/2000/svg}svg"
    from synthesis.io import latex

    assert latex(N11 * N9) == "N_{9} N_{11}"


def test_render_dot_svg_holds_the_nodes():
    svg = ET.fromstring(render_dot('graph { "L0" -- "L1" [label="axis 1"]; }', "svg"))
    texts = [t.text for t in svg.iter("{http://www.w3.org/2000/svg}text")]
    assert texts == ["L0", "axis 1", "L1"] or sorted(texts) == ["L0", "L1", "axis 1"]
    pdf = render_dot("graph { a -- b }", "pdf")
    assert pdf.startswith(b"%PDF") and b"/CreationDate (D:19700101000000Z)" in pdf


def test_render_dots_gives_the_bytes_of_one_run_a_graph():
    """One ``dot`` run over the 2-DOF catalog's graphs gives each graph's SVG and PDF byte for byte as
    ``render_dot`` in a run of its own (the reference, one process a graph and format); an anonymous
    graph in a batch is refused (its title would be the run's counter)."""
    from synthesis.construction import basic_mechanism
    from synthesis.diagrams import to_dot
    from synthesis.patterns import admissible_patterns
    from synthesis.render.dot import render_dots

    dots = [to_dot(basic_mechanism(p), name=p.name) for p in admissible_patterns(2)]
    assert render_dots(dots, ("svg", "pdf")) == [(render_dot(d, "svg"), render_dot(d, "pdf")) for d in dots]
    assert render_dots([], ("svg",)) == []
    with pytest.raises(ValueError, match="named graphs"):
        render_dots([dots[0], "graph { a -- b }"], ("svg",))


def test_render_dot_failure_is_a_runtime_error():
    with pytest.raises(RuntimeError, match="dot -Tsvg failed"):
        render_dot("graph { a -- ", "svg")


def test_compile_latex_reports_overfull_boxes(tmp_path):
    tex = tmp_path / "t.tex"
    tex.write_text("\\documentclass{article}\\begin{document}\n\\[" + "x+" * 200 + "x\\]\n\\end{document}\n")
    pdf = compile_latex(tex, keep_log=True)
    assert pdf.read_bytes().startswith(b"%PDF")
    boxes = overfull_boxes(tex.with_suffix(".log").read_text(errors="replace"))
    assert len(boxes) == 1 and re.match(r"Overfull \\hbox \(\d+\.\d+pt too wide\)", boxes[0])
    compile_latex(tex)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.pdf", "t.tex"]


def test_compile_latex_error_is_the_logs_first_error(tmp_path):
    tex = tmp_path / "bad.tex"
    tex.write_text("\\documentclass{article}\\begin{document}\\undefinedmacro\\end{document}\n")
    with pytest.raises(RuntimeError, match=r"pdflatex failed on bad.tex: ! Undefined control sequence"):
        compile_latex(tex)


def test_templates_escape_and_render(tmp_path):
    assert tex_escape("50% of A_1 & #2 {x} ~^\\") == r"50\% of A\_1 \& \#2 \{x\} \textasciitilde{}\textasciicircum{}\textbackslash{}"
    (tmp_path / "t.tex").write_text("<< title|tex >>: <% for x in xs %><< x >><% endfor %>\n")
    assert render("t.tex", tmp_path, title="a_b", xs=[1, 2]) == "a\\_b: 12"
