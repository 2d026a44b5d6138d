"""The gear table of a train (issue 27): sizing per step, masses, reflected inertia, the paper's train."""

from pathlib import Path

import pytest
import sympy
from sympy import Rational as R

import synthesis
from synthesis.gears import LineTrain, train_spec
from synthesis.gears.strength import MATERIALS, wheel_inertia
from synthesis.gears.table import gear_table
from synthesis.patterns import pattern_from_name
from synthesis.spec import load_spec

ARM = Path(synthesis.__file__).parents[1] / "examples" / "experimental-arm.toml"
EQ25 = [R(625, 64), R(3125, 256), R(125, 48)]


def test_the_papers_train_gets_a_table_at_its_module():
    t = gear_table(load_spec(ARM), EQ25)
    assert len(t.rows) == 9 and t.wheels == 18 and all(r.rating.mesh.module == 1 for r in t.rows)
    assert "S_F" in t.to_text() and "m mm" in t.to_text() and "| line |" in t.to_markdown()
    # at module 1 mm nothing carries these torques: every mesh says so
    assert not t.safe and any("carries 400 N m" in p for p in t.problems)



def test_the_latex_footer_sets_the_safety_factors_as_math():
    """The LaTeX table's footer and problems set S_F,min and S_F 1.35 as $S_{F,\\min}$ and $S_F$, not as text
    with escaped underscores (report.pdf printed "S_F,min" and "S_F 1.35" literally); the problem lines keep
    their numbers."""
    t = gear_table(load_spec(ARM), EQ25)
    tex = t.to_latex()
    assert "S\\_" not in tex
    assert "$S_{F,\\min}$ = 1.4, $S_{H,\\min}$ = 1.0" in tex
    assert tex.count("($S_F$ ") == len(t.problems) == 8  # 8 of the 9 meshes carry too much at 1 mm

def test_auto_modules_are_safe_where_the_offset_allows():
    t = gear_table(load_spec(ARM), EQ25, module="auto")
    for row in t.rows:
        if row.segment == 0:  # the reductions are free of the offset
            assert min(row.rating.s_f) >= 1.4 and row.rating.s_h >= 1.0
    step = [r.rating.mesh for r in t.rows if r.line == 1 and r.segment == 1]
    sides = [g.a_w for g in step] + [50.0]
    assert 2 * max(sides) <= sum(sides) + 1e-9  # the idler on link 1 still spans the 50 mm offset


def test_masses_and_reflected_inertia_by_hand():
    """g2s-2, drive 3 with reductions 10 → 20 and 10 → 30 (wheels N3..N6 in walk order) at module 1, b = 12 mm steel
    (6..12 b/m fixed to 12 by width = (12, 12)).  Bodies: motor shaft {N3 (10 teeth)}, compound {N4 (20), N5 (10)},
    joint gear N6 (30).  Reflected to joint 2: J(N3)·(2·3)² + (J(N4) + J(N5))·3²."""
    spec = train_spec(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),), ((10, 80), (10, 20), (10, 30)), module=1)
    t = gear_table(spec, [1, 1, R(1, 10)], width=(12, 12))
    rho = MATERIALS["42CrMo4"].density
    J = {w: wheel_inertia(d, 12, rho)[1] for w, d in (("N3", 10), ("N4", 20), ("N5", 10))}
    assert t.reflected_inertia[2] == pytest.approx(J["N3"] * 36 + (J["N4"] + J["N5"]) * 9, rel=1e-12)
    assert t.gearbox_mass == pytest.approx(sum(wheel_inertia(v, 12, rho)[0] for v in spec.teeth.values()), rel=1e-12)


def test_the_gears_command_prints_the_table(capsys):
    import json
    from test_cli_patterns import run_exit as run
    status, out, _ = run(capsys, "gears", "--spec", str(ARM), "--table", "--format", "json")
    data = json.loads(out)
    assert status == 1 and data["actuator_limits"] == ["625/64", "3125/256", "125/48"] and len(data["meshes"]) == 9
    status, _, err = run(capsys, "gears", "--spec", str(ARM), "--table", "--material", "wood")
    assert status == 2 and "unknown gear material" in err


@pytest.mark.slow
def test_the_papers_report_has_its_gear_table_and_drawing(tmp_path):
    from synthesis.report import build_report
    out = build_report(ARM, tmp_path / "r", pdf=False)
    md = (out / "report.md").read_text()
    assert "## Gear table" in md and "N17→N18" in md and "drawing.svg" in md
    assert (out / "drawing.svg").read_text().count('class="pitch"') == 18


def test_the_reflected_inertias_feed_the_dynamics_and_the_simulation():
    """By hand from Eq. 16: line 1's joint gear G1.1 turns at θ̇1 + (128/25)/(1024/25) θ̇2 = θ̇1 + θ̇2/8 (its
    reductions are (96/15)² = 1024/25), line 2's N12 at θ̇1, line 3's N18 at θ̇2 (24 = 20/10 · 48/20 · 120/24);
    so J = (J_1 + J_2, J_1/64 + J_3) for the lines' reflected inertias J_j, and the spec's plant (the
    simulation's arm, whose M is the dynamics') gains diag(J)."""
    from synthesis.gears.table import joint_inertia
    from synthesis.simulate import spec_arm

    spec = load_spec(ARM)
    t = gear_table(spec, EQ25)
    j1, j2, j3 = t.reflected_inertia
    J = joint_inertia(spec, t)
    assert J == pytest.approx((j1 + j2, j1 / 64 + j3), rel=1e-12) and j3 > 0
    q = [0.4, 1.1]
    added = spec_arm(spec, joint_inertia=J).mass_matrix(q) - spec_arm(spec).mass_matrix(q)
    assert added.ravel().tolist() == pytest.approx([J[0], 0, 0, J[1]], abs=1e-12)
