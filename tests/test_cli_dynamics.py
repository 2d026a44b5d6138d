"""The end-effector arguments of ``synthesis size`` through a small parser (synthesis.cli._dynamics)."""

import argparse
import json
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest
import sympy
from sympy import Rational as R

from synthesis import InputError
from synthesis.cli._common import add_output
from synthesis.cli._dynamics import add_end_effector_arguments, run_end_effector
from synthesis.dynamics import arm_from_table

EXAMPLE = Path(__file__).parent.parent / "examples" / "experimental-arm.toml"
EQ16 = sympy.Matrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])


@pytest.fixture(scope="module")
def arm():
    return arm_from_table(tomllib.loads(EXAMPLE.read_text())["arm"], str(EXAMPLE))


def size(arm, capsys, *argv):
    parser = argparse.ArgumentParser(prog="size")
    add_end_effector_arguments(parser)
    add_output(parser, ["text", "json", "latex"])
    try:
        status = run_end_effector(parser.parse_args(list(argv)), EQ16, arm)
    except InputError as err:
        status = 2
        print(f"size: error: {err}", file=__import__("sys").stderr)
    out, err = capsys.readouterr()
    return status, out, err


def test_json_per_drive_terms_total_and_binding_facet(arm, capsys):
    status, out, _ = size(arm, capsys, "--pose", '[0, "pi/2"]', "--accel", "2", "--vel", "0.5", "--format", "json")
    assert status == 0
    data = json.loads(out)
    assert list(data) == ["pose", "accel", "vel", "weights", "structure_matrix", "flipped_drives", "drives"]
    assert data["structure_matrix"] == [["1024/25", "-1024/25", "0"], ["128/25", "0", "-24"]]
    assert data["flipped_drives"] == [2] and data["vel"] == "1/2"
    for d in data["drives"]:
        assert list(d) == ["drive", "acceleration", "velocity", "gravity", "total", "binding_facet", "facets"]
        assert len(d["facets"]) == 2
        best = max(d["facets"], key=lambda f: f["total"]["float"])
        assert d["binding_facet"]["omits"] == best["omits"] and d["total"] == best["total"]
        total = sum(d[k]["float"] for k in ("acceleration", "velocity", "gravity"))
        assert d["total"]["float"] == pytest.approx(total, rel=1e-12)
        assert float(sympy.sympify(d["total"]["exact"])) == pytest.approx(d["total"]["float"], rel=1e-12)
    # at q = (0, π/2) gravity pulls on joint 1 only: f = ((m1 c1 + m2 l1) g, 0) and drive 1's facet (2, 1)
    # of Eq. 19 gives g_1 = 25/1024 f_1
    facet = next(f for f in data["drives"][0]["facets"] if f["omits"] == [2, 1])
    assert sympy.sympify(facet["g"]) == R(25, 1024) * (R(6, 5) * R(3, 25) + R(1, 2) * R(3, 10)) * R(981, 100)


def test_output_is_deterministic_and_written_atomically(arm, capsys, tmp_path):
    out_file = tmp_path / "ratings.json"
    argv = ("--pose", '["pi/3", "3*pi/4"]', "--accel", "2", "--vel", "1", "--weights", "[1, 2]", "[[2, 0], [0, 1]]",
            "--format", "json", "--out", str(out_file))
    assert size(arm, capsys, *argv)[0] == 0
    first = out_file.read_bytes()
    assert size(arm, capsys, *argv)[0] == 0
    assert out_file.read_bytes() == first
    assert json.loads(first)["weights"]["accel"] == [["1", "0"], ["0", "2"]]


def test_text_table(arm, capsys):
    status, out, _ = size(arm, capsys, "--pose", '["pi/4", "pi/2"]', "--accel", "1", "--vel", "1")
    assert status == 0
    lines = out.splitlines()
    assert lines[0] == "pose (pi/4, pi/2) rad; a_s = 1, v_s = 1; drive sense 2 redefined (Eq. 17)"
    assert lines[1].split() == ["drive", "Eq.", "38", "Eq.", "44", "Eq.", "30", "rating", "binding", "facet"]
    assert [line.split()[0] for line in lines[2:5]] == ["1", "2", "3"]
    assert lines[6].startswith("xi_hat_1 = ")


@pytest.mark.skipif(shutil.which("pdflatex") is None, reason="pdflatex not installed")
def test_latex_derivation_compiles(arm, capsys, tmp_path):
    status, out, _ = size(arm, capsys, "--pose", '["pi/6", "pi/2"]', "--accel", "2", "--vel", "1", "--format", "latex")
    assert status == 0 and r"\paragraph{Drive 3.}" in out
    (tmp_path / "derivation.tex").write_text(out)
    (tmp_path / "paper.tex").write_text(
        "\\documentclass{article}\\usepackage{amsmath}\\begin{document}\\input{derivation.tex}\\end{document}\n"
    )
    run = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "paper.tex"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout[-2000:]
    assert (tmp_path / "paper.pdf").stat().st_size > 1000


def test_workspace_json_and_plot(arm, capsys, tmp_path):
    plot = tmp_path / "ratings.png"
    status, out, _ = size(arm, capsys, "--over-workspace", "4", "--accel", "2", "--vel", "1", "--plot", str(plot),
                          "--format", "json")
    assert status == 0
    data = json.loads(out)
    assert data["points"] == 4 and data["skipped"] == 0
    assert data["axes"][1] == pytest.approx([0.5375, 1.2125, 1.8875, 2.5625])
    assert [d["drive"] for d in data["drives"]] == [1, 2, 3] and all(d["rating"] > 0 for d in data["drives"])
    assert plot.read_bytes().startswith(b"\x89PNG")
    status, out, _ = size(arm, capsys, "--over-workspace", "4", "--accel", "2", "--vel", "1")
    assert status == 0 and out.splitlines()[1].split()[:3] == ["drive", "largest", "rating"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--pose", "[0, 0]", "--accel", "1", "--vel", "1"], "singular pose"),
        (["--pose", "[0, 1]", "--accel", "1"], "needs both --accel A_S and --vel V_S"),
        (["--accel", "1", "--vel", "1"], "give a --pose or --over-workspace N"),
        (["--pose", "[0, 1", "--accel", "1", "--vel", "1"], "malformed JSON in --pose"),
        (["--pose", "[0, 1, 2]", "--accel", "1", "--vel", "1"], "list of 2 joint angles"),
        (["--pose", "[0, 1]", "--accel", "-1", "--vel", "1"], "a_s must be a number >= 0"),
        (["--pose", "[0, 1]", "--accel", "1", "--vel", "1", "--weights", "[1, -1]", "[1, 1]"], "W_a must be positive definite"),
        (["--pose", "[0, 1]", "--accel", "1", "--vel", "1", "--plot", "x.png"], "--plot needs --over-workspace"),
        (["--over-workspace", "3", "--accel", "1", "--vel", "1", "--format", "latex"], "no LaTeX form"),
        (["--over-workspace", "0", "--accel", "1", "--vel", "1"], "positive integer"),
    ],
)
def test_bad_input_is_one_line_and_status_2(arm, capsys, argv, message):
    status, out, err = size(arm, capsys, *argv)
    assert status == 2 and out == ""
    assert message in err and err.count("\n") == 1
