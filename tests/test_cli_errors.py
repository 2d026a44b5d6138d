"""Issue 31: each error a newcomer met says, in one line on stderr with exit status 2,
what is wrong and how to fix it (an example of the expected form, or "did you mean").

Plus the warning for a drive left at zero torque, and design's text: how many designs
are not shown, the top design's teeth and limits, and a legend.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from synthesis.cli import main

ROOT = Path(__file__).resolve().parents[1]
ARM = str(ROOT / "examples" / "experimental-arm.toml")
REQUIREMENT = ROOT / "examples" / "requirement-2dof.toml"


def fails(capsys, *argv) -> str:
    """The one stderr line of a run that must exit with status 2."""
    status = main(list(argv))
    out, err = capsys.readouterr()
    assert status == 2 and out == "", (status, out, err)
    lines = err.splitlines()
    assert len(lines) == 1, err
    return lines[0]


def test_a_misspelt_requirement_key_names_the_file_once_and_the_key_meant(capsys, tmp_path):
    path = tmp_path / "r1.toml"
    path.write_text(REQUIREMENT.read_text().replace("max_speed =", "max_speeds ="))
    line = fails(capsys, "design", str(path))
    assert line.count("r1.toml") == 1
    assert line.endswith("r1.toml: unknown key motor.max_speeds: did you mean motor.max_speed? (allowed: max_speed, max_torque)")


def test_a_misspelt_spec_key_gets_did_you_mean(capsys, tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('pattern = "g2s-2"\nofsets = [50]\n')
    line = fails(capsys, "statics", "--spec", str(path))
    assert line.count("s.toml") == 1 and "unknown key ofsets: did you mean offsets?" in line


def test_a_misspelt_pattern_name_gets_did_you_mean(capsys):
    line = fails(capsys, "mechanism", "g2s2")
    assert "not a pattern name: 'g2s2': did you mean g2s-2?" in line and "FAMILY-INDEX" in line
    assert "family g2s has 2 admissible patterns, g2s-1..g2s-2" in fails(capsys, "mechanism", "g2s-7")


def test_a_misspelt_family_gets_did_you_mean(capsys):
    assert "unknown family 'g2z': did you mean g2?" in fails(capsys, "enumerate", "--dof", "2", "--family", "g2z")


def test_meshes_on_a_line_that_crosses_no_link_say_what_the_line_is_and_what_to_do(capsys, tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('pattern = "g2s-2"\n[[line]]\ndrive = 2\nmeshes = ["external"]\n')
    line = fails(capsys, "mechanism", str(path))
    assert line.endswith("line[1].meshes has 1 entry, but the line of drive 2 (column [1, 1]) drives joint 1 "
                         "directly, with no step across a link: delete meshes (reductions = N adds gear stages)")
    path.write_text('pattern = "g2s-2"\n[[line]]\ndrive = 1\nmeshes = ["external", "internal"]\n')
    assert fails(capsys, "mechanism", str(path)).endswith(
        'drive 1 (column [1, 2]) has 1 step (on link 1): give one kind per step, e.g. meshes = ["external"]')
    path.write_text('pattern = "g2s-2"\n[[line]]\ndrive = 1\nmeshes = ["extrenal"]\n')
    assert "unknown kind 'extrenal': did you mean external?" in fails(capsys, "mechanism", str(path))


def test_a_flat_matrix_is_shown_as_rows(capsys):
    line = fails(capsys, "statics", "--matrix", "[40.96,40.96,0]")
    assert line == ("synthesis statics: error: --matrix must be a list of rows (a JSON list of lists), "
                    "e.g. --matrix '[[40.96, 40.96, 0], [5.12, 0, -24]]'")


def test_a_box_that_is_not_json_names_the_expected_form(capsys):
    line = fails(capsys, "domain", "--spec", ARM, "--box", "100,50")
    assert line == "synthesis domain: error: --box is not JSON (Extra data at column 4): write a JSON list, e.g. --box '[100, 50]'"
    assert fails(capsys, "size", "--spec", ARM, "--box", "[100, 50, 1]").endswith(
        "--box needs 2 entries, one per joint, got 3: e.g. --box '[100, 50]'")


def test_check_with_a_name_gives_the_matrix_to_pass(capsys):
    line = fails(capsys, "check", "g2s-2")
    assert line == ("synthesis check: error: check takes a 0/1 matrix, not a name: synthesis check --pattern "
                    "'[[1,1,0],[1,0,1]]' checks the matrix of g2s-2; synthesis mechanism g2s-2 builds it")
    assert fails(capsys, "check").endswith("give the pattern as --pattern '[[1,1,0],[1,0,1]]' (a 0/1 matrix, one row per joint)")
    # and the matrix it quotes is g2s-2's
    assert main(["check", "--pattern", "[[1,1,0],[1,0,1]]"]) == 0
    assert capsys.readouterr().out.startswith("admissible: g2s-2 ")


def test_a_drive_left_at_zero_torque_is_warned_about(capsys):
    assert main(["statics", "--spec", ARM, "--torque", "[30, 15]"]) == 0
    out, err = capsys.readouterr()
    assert "drive torques: [375/128, 1125/512, 0]" in out
    assert ("warning: drive 3 carries zero torque, so its mesh is not loaded and backlash is not taken up: "
            "pass --preload, e.g. --preload 1 (N m, the least drive torque)") in err.splitlines()
    assert main(["statics", "--spec", ARM, "--torque", "[30, 15]", "--preload", "1"]) == 0
    out, err = capsys.readouterr()
    assert "drive torques: [975/128, 3525/512, 1]" in out and "warning" not in err


@pytest.mark.slow
def test_a_torque_limit_rejection_is_in_decimals_with_units_and_says_what_to_relax(capsys, tmp_path):
    path = tmp_path / "r.toml"
    path.write_text(REQUIREMENT.read_text().replace("max_speed = 50", "max_speed = 50\nmax_torque = 0.3"))
    assert main(["design", str(path)]) == 1
    out = capsys.readouterr().out
    rejected = [line for line in out.splitlines() if line.startswith("rejected g2s-2:")]
    assert rejected == ["rejected g2s-2: the motor speed limit leaves no torque margin: the least largest rating "
                        "4.058 N m (50000/12321) exceeds max_torque 0.3 N m: raise [motor] max_torque (or max_speed), "
                        "or relax [requirements]"]
    assert 50000 / 12321 > 0.3


@pytest.mark.slow
def test_design_text_counts_the_designs_not_shown_and_explains_its_columns(capsys, monkeypatch):
    """The text of ``design --top 1`` against the JSON of the same search: the count it does not show,
    the top design's teeth and limits, the legend.

    The search runs once: its result is kept and printed as ``--format json`` prints it
    (``json.dumps(result.to_dict())`` read back: the data the CLI's JSON holds), so both views read the one result instead of searching twice.
    """
    import json

    import synthesis.design

    results, search = [], synthesis.design.design
    monkeypatch.setattr(synthesis.design, "design", lambda *a, **k: results.append(search(*a, **k)) or results[-1])
    assert main(["design", str(REQUIREMENT), "--top", "1"]) == 0
    text = capsys.readouterr().out
    assert len(results) == 1
    designs = json.loads(json.dumps(results[0].to_dict()))["designs"]
    lines = text.splitlines()
    assert lines[2] == f"... and {len(designs) - 1} more: --top {len(designs)} or --format json"
    best = designs[0]
    teeth = [line for line in best["spec"].splitlines() if line.startswith("N")]
    assert lines[3] == f"design 1 ({best['pattern']}): teeth {', '.join(teeth)}"
    assert lines[4].startswith("design 1 drive limits: xi_hat_1 = ")
    assert lines[4].count("N m") == len(best["actuator_limits"])
    assert "legend:" in lines and any(line.split()[0] == "fail-safe" for line in lines[5:])
    assert any(line.lstrip().startswith("total, ~total") for line in lines)


@pytest.mark.parametrize("argv, hint", [
    (["statics", "--matrix", "[[1, 1]]", "--limts", "[1, 1]"], "unrecognized arguments: --limts [1, 1]: did you mean --limits?"),
    (["desgn", "x.toml"], "invalid choice: 'desgn'"),
    (["statics", "--matrix", "[[1, 1]]", "--format", "jsno"], "invalid choice: 'jsno'"),
    (["enumerate", "--dof", "two"], "invalid int value: 'two': give a whole number, e.g. --dof 2"),
    (["enumerate"], "the following arguments are required: --dof; see synthesis enumerate --help"),
])
def test_a_misspelt_option_command_or_choice_gets_did_you_mean(capsys, argv, hint):
    with pytest.raises(SystemExit) as stop:
        main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and len(err.splitlines()) == 1 and hint in err
    assert err.rstrip().endswith(("did you mean --limits?", "did you mean design?", "did you mean json?", "--dof 2", "--help"))


def test_the_catalog_usage_shows_its_sub_command_as_optional(capsys, tmp_path):
    """`synthesis catalog --dof 1 --out DIR` builds with no sub-command, so the usage line brackets it
    (it read ``SUBCOMMAND ...``, as if one were required); a wrong one is still one error line."""
    with pytest.raises(SystemExit) as stop:
        main(["catalog", "--help"])
    usage = capsys.readouterr().out.split("\n\n")[0]
    assert stop.value.code == 0 and usage.rstrip().endswith("[SUBCOMMAND] ...")
    assert main(["catalog", "--dof", "1", "--no-pdf", "--no-sketches", "--out", str(tmp_path / "c")]) == 0
    assert (tmp_path / "c" / "catalog.json").is_file()
    capsys.readouterr()
    with pytest.raises(SystemExit) as stop:
        main(["catalog", "bogus"])
    err = capsys.readouterr().err.splitlines()
    assert stop.value.code == 2 and "invalid choice: 'bogus' (choose from 'query', 'browse')" in err[-1]


@pytest.mark.parametrize("option, value, says", [
    ("--parameters", '{"backlash": []}', "parameter backlash must be a number, got []"),
    ("--trajectory", '{"move_time": []}', "trajectory move_time must be a number, got []"),
])
def test_an_empty_list_for_a_simulation_number_is_one_line(capsys, option, value, says):
    """A number given as ``[]`` is one line and status 2, like any other non-number.

    Would catch: the first entry of an empty list taken, an IndexError traceback
    (tests/test_fuzz_cli.py's simulate fuzz drew ``{"backlash": []}``).
    """
    assert fails(capsys, "simulate", ARM, option, value).endswith(says)
