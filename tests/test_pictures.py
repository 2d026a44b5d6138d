"""What the pictures show a reader (issue 31): labels clear of lines, frames and legends; units on axes.

Boxes come from matplotlib's renderer and Graphviz's own layout, not from estimates.
"""

from __future__ import annotations

import bisect
import itertools
import json
import random
from pathlib import Path

import pytest
import matplotlib.pyplot as plt
import sympy
from matplotlib.path import Path as MplPath

from synthesis.render.figures import plot_actuator_box, plot_domain

ROOT = Path(__file__).resolve().parents[1]
EQ17 = [[sympy.Rational(1024, 25), -sympy.Rational(1024, 25), 0], [sympy.Rational(128, 25), 0, -24]]


def _clashes(fig) -> list[str]:
    """Every facet label whose box meets a boundary edge, leaves the frame or meets the legend; closes the figure."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    frame = ax.get_window_extent(renderer)
    legend = ax.get_legend().get_window_extent(renderer)
    (domain,) = [p for p in ax.patches if p.get_label() == "available domain"]
    corners = ax.transData.transform(domain.get_xy())
    edges = [MplPath([a, b]) for a, b in zip(corners[:-1], corners[1:])]
    out = []
    for t in ax.texts:
        box = t.get_window_extent(renderer)
        if any(e.intersects_bbox(box, filled=False) for e in edges):
            out.append(f"{t.get_text()} on a boundary line")
        if not (frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1):
            out.append(f"{t.get_text()} out of the frame")
        if box.overlaps(legend):
            out.append(f"{t.get_text()} under the legend")
    plt.close(fig)
    return out


def _catalog_matrices(dof: int, seed: int):
    """The catalog's A(N) with random teeth (12..96), one a pattern."""
    rng = random.Random(seed)
    for entry in json.loads((ROOT / f"catalogs/{dof}dof/catalog.json").read_text())["entries"]:
        A = sympy.Matrix([[sympy.sympify(x) for x in row] for row in entry["structure_matrix"]])
        yield entry["name"], A.subs({s: rng.randint(12, 96) for s in sorted(A.free_symbols, key=str)})


@pytest.mark.slow
def test_eq17_domain_labels_clear_lines_frame_and_legend():
    fig = plot_domain(EQ17, [sympy.Rational(625, 64), sympy.Rational(3125, 256), sympy.Rational(125, 48)], box=[100, 50])
    labels = sorted(t.get_text() for t in fig.axes[0].texts)  # Eq. 19's facets, with their values
    assert len(labels) == 6
    assert _clashes(fig) == []
    assert r"$\tau_{1} - 8 \tau_{2} \leq 192 \hat{\xi}_{3} = 500$" in labels
    assert r"$\tau_{1} \leq 1024 \hat{\xi}_{1} / 25 = 400$" in labels


@pytest.mark.parametrize("seed", range(3))
@pytest.mark.slow
def test_catalog_domain_labels_clear(seed):
    """Every 2-DOF catalog pattern at random teeth (k = 3), and random 2 x 4 matrices."""
    for name, A in _catalog_matrices(2, seed):
        fig = plot_domain(A, [1, 2, 3], box=[0.2, 0.1])
        assert _clashes(fig) == [], name
    rng = random.Random(seed)
    for _ in range(3):
        A = sympy.Matrix(2, 4, lambda i, j: rng.choice([-3, -2, -1, 1, 2, 3, sympy.Rational(1, 2)]))
        if A.rank() < 2:
            continue
        fig = plot_domain(A, [rng.randint(1, 9) for _ in range(4)])
        assert _clashes(fig) == [], A


@pytest.mark.slow
def test_every_plot_axis_has_a_unit():
    figs = [plot_domain(EQ17, [1, 1, 1], box=[10, 5]), plot_actuator_box(EQ17, [1, 1, 1]),
            plot_domain([[1, -1, 0, 0], [0, 1, -1, 0], [0, 0, 1, -1]], [1, 2, 3, 4])]
    for fig in figs:
        ax = fig.axes[0]
        labels = [ax.get_xlabel(), ax.get_ylabel()] + ([ax.get_zlabel()] if hasattr(ax, "get_zlabel") else [])
        assert labels and all(label.endswith("(N m)") for label in labels), labels
        plt.close(fig)


def _svg_boxes(svg: str):
    """The bars (rects, less the background) and the texts' boxes of a sketch (text by the sketch's own width rule)."""
    import xml.etree.ElementTree as ET

    ns = "{http://www.w3.org/2000/svg}"
    root = ET.fromstring(svg)
    rects = [tuple(float(r.get(a)) for a in ("x", "y", "width", "height")) for r in root.iter(f"{ns}rect")][1:]
    texts = []
    for t in root.iter(f"{ns}text"):
        size, x, y = float(t.get("font-size")), float(t.get("x")), float(t.get("y"))
        w = 0.62 * size * len(t.text)
        x0 = {"start": x, "middle": x - w / 2, "end": x - w}[t.get("text-anchor")]
        texts.append((t.text, (x0, y - size, w, 1.3 * size)))
    return rects, texts


def _meet(a, b) -> bool:
    return a[0] < b[0] + b[2] and b[0] < a[0] + a[2] and a[1] < b[1] + b[3] and b[1] < a[1] + a[3]


def test_sketch_wheels_to_scale_and_labels_off_the_bars():
    """Fig. 3's arm: N1 = 15 drives N2 = 96, so N2's bar is the longer (clamped at 80 % of the centre
    distance); no label meets a bar, and the line names stand right of every bar."""
    from synthesis.sketch import sketch_svg
    from synthesis.spec import load_spec

    spec = load_spec(ROOT / "examples/experimental-arm.toml")
    rects, texts = _svg_boxes(sketch_svg(spec.mechanism, "Fig. 3", spec.teeth))
    bars = [r for r in rects if r[3] == 8]
    assert len(bars) == 2 * 9  # nine meshes, two wheels each
    first, second = bars[0], bars[1]  # N1 on the motor pinion, N2 on the first gear body
    assert second[2] / first[2] == pytest.approx(0.8 / 0.2)
    for text, box in texts:
        assert not any(_meet(box, r) for r in bars), text
    names = [box for text, box in texts if text.startswith("line ")]
    assert len(names) == 3 and min(b[0] for b in names) > max(r[0] + r[2] for r in bars)


@pytest.mark.parametrize("name", ["g2s-2", "g2s1e-1", "g2s2-3"])
def test_catalog_sketch_labels_off_the_bars(name):
    from synthesis.construction import basic_mechanism
    from synthesis.patterns import pattern_from_name
    from synthesis.sketch import sketch_svg

    rects, texts = _svg_boxes(sketch_svg(basic_mechanism(pattern_from_name(name)), name))
    bars = [r for r in rects if r[3] == 8]
    assert bars and all(not any(_meet(box, r) for r in bars) for _, box in texts)


def _edge_label_boxes(dot_text: str) -> list[tuple[str, tuple]]:
    """Each edge label's box (points), from Graphviz's own layout (``dot -Tjson``, its text drawing ops)."""
    import subprocess

    layout = json.loads(subprocess.run(["dot", "-Tjson"], input=dot_text.encode(), capture_output=True,
                                       check=True).stdout)
    out = []
    for edge in layout.get("edges", []):
        box, text, size = None, [], 14.0
        for op in edge.get("_ldraw_", []):
            if op["op"] == "F":
                size = op["size"]
            elif op["op"] == "T":
                (x, y), w = op["pt"], op["width"]
                x0 = {"c": x - w / 2, "l": x, "r": x - w}[op["align"]]
                line = (x0, y - 0.25 * size, x0 + w, y + 0.8 * size)
                box = line if box is None else (min(box[0], line[0]), min(box[1], line[1]),
                                                max(box[2], line[2]), max(box[3], line[3]))
                text.append(op["text"])
        if box:
            out.append((" ".join(text), box))
    return out


def _graphs():
    from synthesis.construction import basic_mechanism
    from synthesis.diagrams import to_dot
    from synthesis.patterns import admissible_patterns
    from synthesis.spec import load_spec

    for name in ("experimental-arm", "spatial-arm", "one-dof"):
        spec = load_spec(ROOT / f"examples/{name}.toml")
        yield name, to_dot(spec.mechanism, spec.teeth)
    for dof in (2, 3):
        for p in admissible_patterns(dof):
            yield p.name, to_dot(basic_mechanism(p), name=p.name)


@pytest.mark.slow
def test_graph_edge_labels_keep_apart():
    """No two edge labels of the example graphs or of the 2- and 3-DOF catalog graphs come within 6 pt."""
    gap = 6
    for name, dot_text in _graphs():
        boxes = _edge_label_boxes(dot_text)
        assert len(boxes) > 3, name
        for (s, a), (t, b) in itertools.combinations(boxes, 2):
            apart = a[2] + gap <= b[0] or b[2] + gap <= a[0] or a[3] + gap <= b[1] or b[3] + gap <= a[1]
            assert apart, (name, s, t)


def _pages(pdf: Path) -> list[str]:
    """The text of each page of a PDF (pdftotext ends each page with a form feed)."""
    import subprocess

    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    return text.split("\f")[:-1]


def _pages_holding(pages: list[str]):
    """The numbers (from 1) of the pages whose text holds a string (no form feed in it): one search of
    the whole text, each hit's page by bisection."""
    text = "\f".join(pages)
    starts = list(itertools.accumulate((len(p) + 1 for p in pages[:-1]), initial=0))

    def holding(s: str) -> list[int]:
        found, i = set(), text.find(s)
        while i >= 0:
            found.add(bisect.bisect_right(starts, i))
            i = text.find(s, i + 1)
        return sorted(found)

    return holding


def _graphs_on_heading_pages(folder: Path) -> None:
    entries = json.loads((folder / "catalog.json").read_text())["entries"]
    pages = _pages(folder / "catalog.pdf")
    holding = _pages_holding(pages)
    for e in entries:
        heading = "columns " + ", ".join(f"[{s},{t}]" for s, t in e["columns"]) + ";"
        caption = f"Graph of {e['name']}:"
        on = holding(heading)
        assert "\f" not in heading
        assert len(on) == 1, e["name"]
        assert caption in pages[on[0] - 1], (e["name"], on)
    # no lone graph at the end: a caption on the last page stands with its entry's heading
    assert "Graph of" not in pages[-1] or "columns [" in pages[-1]


def test_catalog_pdf_keeps_each_graph_on_its_heading_page(tmp_path):
    """A fresh 2-DOF build: each graph, with its caption, on the page of its entry's heading."""
    from synthesis.catalog import build_catalog

    build_catalog(2, tmp_path / "c2")
    _graphs_on_heading_pages(tmp_path / "c2")


@pytest.mark.parametrize("dof", [3, 4])
@pytest.mark.slow
def test_committed_catalog_pdfs_keep_graphs_with_headings(dof):
    _graphs_on_heading_pages(ROOT / f"catalogs/{dof}dof")


def test_workspace_colourbars_have_a_label_with_a_unit(tmp_path):
    import numpy as np

    from synthesis.workspace import WorkspaceRatings, plot_workspace

    ws = WorkspaceRatings((np.arange(3.0), np.arange(2.0)), np.arange(12.0).reshape(2, 3, 2), 0)
    plot_workspace(ws, tmp_path / "w.svg")
    svg = (tmp_path / "w.svg").read_text()
    for j in (1, 2):  # one colourbar a drive, in the unit of the rating
        assert f"{{{j}}}$ (N m)" in svg
