"""The to-scale drawing (issue 27): its circles are the computed pitch diameters, and overlaps are flagged."""

import math
from pathlib import Path
from xml.etree import ElementTree

import pytest
import sympy
from sympy import Rational as R

import synthesis
from synthesis.gears.drawing import train_drawing
from synthesis.gears.table import gear_table
from synthesis.spec import load_spec

ARM = Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml"
NS = "{http://www.w3.org/2000/svg}"


def _drawing(module=None):
    spec = load_spec(ARM)
    table = gear_table(spec, [R(625, 64), R(3125, 256), R(125, 48)], module=module)
    return spec, table, train_drawing(spec, table, title="arm")


@pytest.mark.parametrize("module", [None, "auto"])
def test_the_svg_circles_are_the_pitch_diameters(module):
    spec, table, drawing = _drawing(module)
    root = ElementTree.fromstring(drawing.svg)
    pitch = {c.get("data-wheel"): 2 * float(c.get("r")) for c in root.iter(f"{NS}circle") if c.get("class") == "pitch"}
    want = {w: float(d) for row in table.rows for w, d in zip(row.wheels, row.rating.mesh.d)}
    assert set(pitch) == set(want) == set(spec.teeth)
    for wheel, d in want.items():
        assert pitch[wheel] == pytest.approx(d, abs=1e-3)
    # meshing wheels' centres are a_w apart in the drawing (to scale)
    for row in table.rows:
        (c1, _), (c2, _) = drawing.wheels[row.wheels[0]], drawing.wheels[row.wheels[1]]
        assert math.dist(c1, c2) == pytest.approx(row.rating.mesh.a_w, rel=1e-6)


def test_a_wheel_over_a_neighbours_axis_is_flagged():
    """N18 (120 teeth at module 1 mm: tip Ø122) sits on axis 2, 50 mm from axis 1: it covers axis 1."""
    _, _, drawing = _drawing()
    assert "line 3: N18 (tip Ø122 mm) covers axis 1" in drawing.findings
    assert not any("N8 " in f for f in drawing.findings)  # the 12-tooth wheel on axis 2 clears everything


def test_the_idler_spans_the_offset():
    _, table, drawing = _drawing()
    (g1, _), (i1, _), (l2, _) = drawing.wheels["N5"], drawing.wheels["N6"], drawing.wheels["N8"]
    assert math.dist(g1, l2) == pytest.approx(50) and math.dist(g1, i1) == pytest.approx(40, rel=1e-6)
    assert math.dist(i1, l2) == pytest.approx(18, rel=1e-6)


#: The text-box estimate the drawing places its labels with: 0.6 em per character, 0.8 em above the baseline, 0.2 below.
EM_WIDTH, ASCENT, DESCENT = 0.6, 0.8, 0.2


def _translation(node) -> tuple:
    transform = node.get("transform", "")
    if not transform.startswith("translate("):
        assert not transform, transform  # the drawing shifts its panels by a translate only
        return 0.0, 0.0
    parts = transform[len("translate("):-1].replace(",", " ").split()
    return float(parts[0]), float(parts[1]) if len(parts) > 1 else 0.0


def _text_boxes(svg: str) -> tuple:
    """Every <text>'s box (x0, y0, x1, y1) in viewBox units, estimated from its font size, and the viewBox."""
    root = ElementTree.fromstring(svg)
    font = float(root.get("font-size"))
    boxes = []

    def walk(node, dx, dy):
        tx, ty = _translation(node)
        dx, dy = dx + tx, dy + ty
        for child in node:
            if child.tag == f"{NS}text":
                size = float(child.get("font-size", font))
                width = EM_WIDTH * size * len("".join(child.itertext()))
                x, y = float(child.get("x")) + dx, float(child.get("y")) + dy
                x -= {"start": 0, "middle": width / 2, "end": width}[child.get("text-anchor", "start")]
                boxes.append(("".join(child.itertext()), (x, y - ASCENT * size, x + width, y + DESCENT * size)))
            else:
                walk(child, dx, dy)

    walk(root, 0.0, 0.0)
    return boxes, tuple(float(v) for v in root.get("viewBox").split())


def _assert_texts_clear(svg: str):
    boxes, (vx, vy, vw, vh) = _text_boxes(svg)
    for text, (x0, y0, x1, y1) in boxes:
        assert vx <= x0 and x1 <= vx + vw and vy <= y0 and y1 <= vy + vh, f"{text!r} leaves the viewBox"
    for i, (a, (ax0, ay0, ax1, ay1)) in enumerate(boxes):
        for b, (bx0, by0, bx1, by1) in boxes[i + 1:]:
            assert ax1 <= bx0 or bx1 <= ax0 or ay1 <= by0 or by1 <= ay0, f"{a!r} overlaps {b!r}"


def test_no_two_texts_of_the_arm_drawing_overlap_and_all_lie_in_the_view():
    """Every <text> box (0.6 em a character, 0.8 em ascent, 0.2 em descent, from the SVG's own attributes, the
    panel translate applied) is disjoint from every other and inside the viewBox: the report's drawing of
    examples/experimental-arm.toml, whose line 1 (N5, N6, N7 on one centre) and line 3 (N14, N15) crowd."""
    spec = load_spec(ARM)
    from synthesis.report import _gear_context, report_data  # the table the report draws

    _assert_texts_clear(_gear_context(spec, report_data(spec)["limits"])["drawing"].svg)
    _assert_texts_clear(_drawing()[2].svg)


@pytest.mark.slow
def test_no_two_texts_of_the_design_drawings_overlap(readme_design):
    """The same text-box check for the drawing of every design of examples/requirement-2dof.toml (design --out)."""
    from synthesis.spec import spec_from_text

    designs = readme_design.designs
    assert designs
    for d in designs:
        _assert_texts_clear(train_drawing(spec_from_text(d.spec), d.gear_table, title=f"design {d.rank}: {d.pattern}").svg)


def _idler_train(offset):
    """g2s-1 at module 1 mm, no reductions: on line 1, N1 = 40 (axis 1) → simple idler N2 = 20 → N3 = 40 (axis 2);
    line 2's single mesh N4 = N5 = ``offset`` teeth spans the offset."""
    from synthesis.spec import spec_from_text

    text = (f'name = "idler"\npattern = "g2s-1"\nmodule = 1\noffsets = [{offset}]\n'
            '[[line]]\ndrive = 1\nidlers = [{ link = 1, kind = "simple" }]\n[[line]]\ndrive = 2\n[[line]]\ndrive = 3\n'
            f'[teeth]\nN1 = 40\nN2 = 20\nN3 = 40\nN4 = {offset}\nN5 = {offset}\n')
    spec = spec_from_text(text)
    return train_drawing(spec, gear_table(spec, [1, 1, 1]))


def test_two_wheels_of_one_plane_that_overlap_collide():
    """By hand: unshifted 40-tooth wheels at m = 1 have tip Ø42, so N1 (axis 1) and N3 (axis 2) 40 mm apart
    overlap (40 < 21 + 21); the simple idler N2 meshes both, so all three turn in one plane.  N1-N2 are 30 mm
    apart with tips 21 + 11 = 32 > 30, but they mesh: not a collision."""
    drawing = _idler_train(40)
    (c1, _), (c3, _) = drawing.wheels["N1"], drawing.wheels["N3"]
    assert math.dist(c1, c3) == pytest.approx(40)
    assert "line 1: N1 and N3 collide in one plane (tip Ø42 and Ø42 mm, centres 40 mm apart)" in drawing.findings
    assert [f for f in drawing.findings if "collide" in f] == [drawing.findings[-1]]  # that one only, not N1-N2
    root = ElementTree.fromstring(drawing.svg)
    assert any("N1 and N3 collide" in t.text and t.get("fill") == "#b00" for t in root.iter(f"{NS}text"))


def test_wheels_that_clear_each_other_or_lie_in_other_planes_do_not_collide():
    """At a 50 mm offset N1 and N3 clear (50 > 42).  On the experimental arm, N4 (tip Ø97.74, axis 1) and N8
    (axis 2, 50 mm away) overlap on the drawing, but N4 meshes the reduction pinion N3 and N8 the idler's N7:
    two planes, no collision."""
    assert not any("collide" in f for f in _idler_train(50).findings)
    _, table, drawing = _drawing()
    tip = {w: float(da) for row in table.rows for w, da in zip(row.wheels, row.rating.mesh.d_a)}
    assert tip["N4"] / 2 + tip["N8"] / 2 > 50  # the discs overlap, so the plane rule is what clears them
    assert not any("collide" in f for f in drawing.findings)


@pytest.mark.slow
def test_the_report_json_carries_the_drawing_findings(tmp_path):
    """report.json grows a key drawing_findings: the drawing's findings, here N18 over axis 1 (the hand case above)."""
    import json

    from synthesis.report import build_report

    build_report(ARM, tmp_path / "r", pdf=False)
    data = json.loads((tmp_path / "r" / "report.json").read_text())
    assert "line 3: N18 (tip Ø122 mm) covers axis 1" in data["drawing_findings"]
    assert {"senses", "domain", "sizing", "ratings"} <= set(data)  # the existing keys stay
