"""synthesis design with gear tables (issue 27): shifts, safety, the per-pattern front, the new [gears] keys."""

import json
from pathlib import Path

import pytest

from synthesis.design import design, requirement_from_text
from synthesis.gears.geometry import min_shift, undercut_limit
from synthesis.io import InputError
from test_cli_patterns import run_exit as run

EXAMPLE = Path(__file__).parents[1] / "examples" / "requirement-2dof.toml"
#: The best design of examples/requirement-2dof.toml on main 68a65f8 (before gear tables): g2s-1 with 22 wheels.
TODAYS_BEST_WHEELS = 22


@pytest.fixture(scope="module")
def readme_result(readme_design):
    """design(read_requirement(EXAMPLE)), the session's one search of it."""
    return readme_design


@pytest.mark.slow
def test_every_wheel_is_shifted_against_undercut_and_every_mesh_is_safe(readme_result):
    assert readme_result.designs
    for d in readme_result.designs:
        table = d.gear_table
        assert table.safe and table.wheels == d.gears
        for row in table.rows:
            g, r = row.rating.mesh, row.rating
            assert g.module > 0 and r.face_width > 0
            assert min(r.s_f) >= 1.4 and r.s_h >= 1.0
            for z, x in zip(g.z, g.x):
                if g.kind == "external" and z < undercut_limit():
                    assert float(x) >= min_shift(z) - 1e-12


def test_the_front_holds_a_design_with_fewer_wheels_than_todays_best(readme_result):
    assert min(d.gears for d in readme_result.designs if d.pattern_front) < TODAYS_BEST_WHEELS
    for pattern in {d.pattern for d in readme_result.designs}:
        mine = [(float(d.total), d.gears, d.gearbox_mass) for d in readme_result.designs if d.pattern == pattern]
        for a in mine:  # no design of a pattern's front beats another in all three
            assert not any(all(o <= s for o, s in zip(b, a)) and b != a for b in mine)


@pytest.mark.slow
def test_shift_false_refuses_small_wheels_with_a_reason():
    text = EXAMPLE.read_text() + 'shift = false\n'
    result = design(requirement_from_text(text))
    assert not result.designs
    assert all("undercut limit z_min = 17.1" in r.reason for r in result.rejected)


@pytest.mark.slow
def test_wheels_objective_and_json_keys(capsys, tmp_path):
    status, out, _ = run(capsys, "design", str(EXAMPLE), "--objective", "wheels", "--format", "json")
    data = json.loads(out)
    assert status == 0
    wheels = [d["wheels"] for d in data["designs"]]
    assert wheels == sorted(wheels) and data["requirement"]["gears"]["material"] == "42CrMo4"
    mesh = data["designs"][0]["gear_table"]["meshes"][0]
    assert {"z", "x", "module_mm", "b_mm", "d_mm", "d_a_mm", "a_w_mm", "contact_ratio", "S_F", "S_H", "mass_kg"} <= set(mesh)


@pytest.mark.parametrize("extra, message", [('material = "wood"\n', "gears.material must be one of"),
                                            ("min_safety = [1]\n", "gears.min_safety"),
                                            ("shift = 1\n", "gears.shift must be true or false"),
                                            ("pressure_angle = 45\n", "between 10 and 30")])
def test_bad_gear_keys_are_one_line(extra, message):
    with pytest.raises(InputError, match=message):
        requirement_from_text(EXAMPLE.read_text() + extra)


@pytest.mark.slow
def test_the_designs_document(readme_result, tmp_path):
    from synthesis.design import plot_pareto, write_design_folder
    fig = plot_pareto(readme_result)
    ax = fig.axes[0]
    assert all(float(t).is_integer() for t in ax.get_xticks())
    assert "[N m]" in ax.get_ylabel() and "wheels" in ax.get_xlabel()
    out = write_design_folder(readme_result, tmp_path / "out", top=1)
    tex = (out / "designs.tex").read_text()
    assert "pattern" in tex and "[N\\,m]" in tex and "~total" not in tex and "textasciitilde" not in tex
    assert "\\displaystyle" in tex and "pareto.pdf" in tex and "01-" in tex and "drawing.pdf" in tex
    assert (out / "designs.pdf").exists() and (out / "01-" f"{readme_result.designs[0].pattern}-drawing.svg").exists()
    import subprocess
    text = subprocess.run(["pdftotext", str(out / "designs.pdf"), "-"], capture_output=True, text=True).stdout
    assert "Pareto fronts" in text and "Design 1" in text
