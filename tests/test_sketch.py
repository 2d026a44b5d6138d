"""Functional sketches: everything drawn lies inside the viewBox (SVG parsed, extents computed)."""

import re
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from synthesis.construction import basic_mechanism
from synthesis.patterns import admissible_patterns
from synthesis.sketch import sketch_svg
from synthesis.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
NS = "{http://www.w3.org/2000/svg}"


def _path_points(d: str):
    """The points an SVG path of M/m, L/l, H/h, V/v commands visits."""
    x = y = 0.0
    points = []
    for cmd, args in re.findall(r"([MmLlHhVv])([^MmLlHhVv]*)", d):
        nums = [float(v) for v in re.findall(r"-?[\d.]+", args)]
        if cmd in "Hh":
            x = nums[0] + (x if cmd == "h" else 0)
        elif cmd in "Vv":
            y = nums[0] + (y if cmd == "v" else 0)
        else:
            x, y = (x + nums[0], y + nums[1]) if cmd.islower() and points else (nums[0], nums[1])
        points.append((x, y))
    return points


def extents(svg: str):
    """(tag, x0, y0, x1, y1) of every element below the root; text at 0.5 em per character."""
    root = ET.fromstring(svg)
    for el in root.iter():
        a = {k: el.get(k) for k in el.keys()}
        f = lambda k: float(a[k])  # noqa: E731
        if el.tag == NS + "rect":
            yield "rect", f("x"), f("y"), f("x") + f("width"), f("y") + f("height")
        elif el.tag == NS + "line":
            yield "line", min(f("x1"), f("x2")), min(f("y1"), f("y2")), max(f("x1"), f("x2")), max(f("y1"), f("y2"))
        elif el.tag == NS + "circle":
            yield "circle", f("cx") - f("r"), f("cy") - f("r"), f("cx") + f("r"), f("cy") + f("r")
        elif el.tag == NS + "path":
            xs, ys = zip(*_path_points(a["d"]))
            yield "path", min(xs), min(ys), max(xs), max(ys)
        elif el.tag == NS + "text":
            size, width = f("font-size"), 0.5 * f("font-size") * len(el.text or "")
            x0 = f("x") - {"start": 0, "middle": width / 2, "end": width}[a.get("text-anchor", "start")]
            yield f"text {el.text!r}", x0, f("y") - 0.7 * size, x0 + width, f("y")


def assert_inside(svg: str):
    root = ET.fromstring(svg)
    vx, vy, vw, vh = (float(v) for v in root.get("viewBox").split())
    found = list(extents(svg))
    assert len(found) > 10
    for tag, x0, y0, x1, y1 in found:
        assert vx <= x0 and x1 <= vx + vw and vy <= y0 and y1 <= vy + vh, (tag, (x0, y0, x1, y1), (vx, vy, vw, vh))
    return found


def test_path_points():
    assert _path_points("M10,20 h48 M5,6 l-6,8") == [(10, 20), (58, 20), (5, 6), (-1, 14)]


SPECS = sorted(p for p in (ROOT / "examples").glob("*.toml") if not p.name.startswith("requirement"))


@pytest.mark.parametrize("spec", SPECS, ids=lambda p: p.stem)
def test_example_sketches_hold_everything_drawn(spec):
    s = load_spec(spec)
    svg = sketch_svg(s.mechanism, s.name, s.teeth)
    found = assert_inside(svg)
    motors = [t for t in found if t[0].startswith("text 'A")]
    assert len(motors) == s.mechanism.drives  # every actuator is labelled (A1, A2 were off the page)


@pytest.mark.parametrize("dof", [2, 3])
def test_catalog_sketches_hold_everything_drawn(dof):
    patterns = list(admissible_patterns(dof))
    assert len(patterns) == {2: 4, 3: 34}[dof]
    for pattern in patterns:
        assert_inside(sketch_svg(basic_mechanism(pattern), pattern.name))


def test_experimental_arm_has_motors_left_of_axis_1():
    s = load_spec(ROOT / "examples" / "experimental-arm.toml")
    svg = sketch_svg(s.mechanism, s.name, s.teeth)
    vx = float(ET.fromstring(svg).get("viewBox").split()[0])
    boxes = [t for t in extents(svg) if t[0] == "rect" and t[3] - t[1] == 32 and t[4] - t[2] == 14]
    assert len(boxes) == 3 and min(b[1] for b in boxes) < 0 <= min(b[1] for b in boxes) - vx  # drawn at x < 0, shown
