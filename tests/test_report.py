"""``synthesis report``: the derivation for the experimental arm."""

import hashlib
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import sympy

from synthesis.cli import main
from synthesis.report import build_report, report_data
from synthesis.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "experimental-arm.toml"


def pdf_text(pdf: Path) -> str:
    """The PDF's text in reading order, white space collapsed (pdftotext, poppler-utils)."""
    done = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True)
    return " ".join(done.stdout.split())


def test_report_data_reproduces_eq_15_to_19_and_25():
    data = report_data(load_spec(EXAMPLE))
    assert data["numeric"] == [["1024/25", "1024/25", "0"], ["128/25", "0", "-24"]]       # Eq. 16
    assert data["null_vector"] == ["75", "-75", "16"]
    assert data["normalized"] == [["1024/25", "-1024/25", "0"], ["128/25", "0", "-24"]]   # Eq. 17
    assert data["normalized_null_vector"] == ["75", "75", "16"] and data["flipped"] == [2]
    assert data["domain"].text().splitlines()[:3] == [                                      # Eq. 19
        "-1024*xi2/25 <= tau1 <= 1024*xi1/25",
        "-24*xi3 <= tau2 <= 128*xi1/25",
        "-1024*xi2/25 <= tau1 - 8*tau2 <= 192*xi3",
    ]
    assert list(data["sizing"].actuator_limits) == [sympy.Rational(625, 64), sympy.Rational(3125, 256),
                                                    sympy.Rational(125, 48)]
    assert [x.backlash_control for x in data["failsafe"]] == [False, False, False]
    assert [d.drive for d in data["ratings"].drives] == [1, 2, 3]


@pytest.mark.slow
def test_report_folder_compiles_and_is_reproducible(tmp_path, capsys):
    assert main(["report", str(EXAMPLE), "--out", str(tmp_path / "a")]) == 0
    out = tmp_path / "a"
    text = pdf_text(out / "report.pdf")
    for words in ("experimental 2-DOF arm (Fig. 3)", "Structure matrix", "Available joint-torque domain",
                  "The required joint torques are the box", "its 4 corners are the samples", "sample 2 is",
                  "Facet omitting drives 1, 2:", "Fail-safe (Sec. 7)"):
        assert words in text, words
    assert "Facet omitting drives 2, 1" not in text  # drives in natural order
    graph = ET.parse(out / "mechanism.svg").getroot()
    labels = {t.text for t in graph.iter("{http://www.w3.org/2000/svg}text")}
    assert {"L0 (ground)", "L1", "L2", "N5 = 64", "φ1"} <= labels
    sketch = ET.parse(out / "sketch.svg").getroot()
    assert {f"A{j}" for j in (1, 2, 3)} <= {t.text for t in sketch.iter("{http://www.w3.org/2000/svg}text")}
    for name in ("domain.png", "actuators.png"):
        head = (out / name).read_bytes()[:24]
        assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (600, 500 if name == "domain.png" else 600)
    md = (out / "report.md").read_text()
    assert "[1024/25, -1024/25, 0]" in md and "Null vector: [75, 75, 16]" in md
    build_report(EXAMPLE, tmp_path / "b")
    digest = lambda d: {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(d.iterdir())}  # noqa: E731
    assert digest(tmp_path / "a") == digest(tmp_path / "b")


def test_report_bad_input(tmp_path, capsys):
    spec = tmp_path / "s.toml"
    spec.write_text('pattern = "g2s-2"\n[requirements]\nbox = [1]\n[teeth]\nN1 = 10\nN2 = 20\n')
    assert main(["report", str(spec), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "box needs 2 numbers" in err
    assert not (tmp_path / "r").exists()


def test_requirements_are_checked_by_the_shared_readers():
    from synthesis import InputError
    from synthesis.sizing import requirements_from_table

    for table, words in (({"box": [100]}, "box needs 2 numbers"),
                         ({"box": [100, -5]}, "box entry 2 must be a number at least 0"),
                         ({"vertices": [[1, 2], [3]]}, "ragged rows"),
                         ({"vertices": [[1, 2, 3]]}, "each torque needs 2 entries")):
        try:
            requirements_from_table(table, 2, "s.toml")
        except InputError as err:
            assert "s.toml: [requirements]." in str(err) and words in str(err), err
        else:
            raise AssertionError(f"{table} was accepted")


@pytest.mark.slow
def test_fresh_report_has_no_overfull_box(tmp_path):
    from synthesis.render.latex import compile_latex, overfull_boxes

    out = build_report(EXAMPLE, tmp_path / "r", pdf=False)
    compile_latex(out / "report.tex", keep_log=True)
    log = (out / "report.log").read_text(errors="replace")
    assert "Output written on report.pdf" in log
    assert overfull_boxes(log) == []


@pytest.mark.slow
@pytest.mark.parametrize("folder", ["2dof", "3dof", "reports/experimental-arm"])
def test_committed_documents_have_no_overfull_box(tmp_path, folder):
    from synthesis.render.latex import compile_latex, overfull_boxes

    shutil.copytree(ROOT / "catalogs" / folder, tmp_path / "d")
    (tex,) = (tmp_path / "d").glob("*.tex")
    compile_latex(tex, keep_log=True)
    log = tex.with_suffix(".log").read_text(errors="replace")
    assert f"Output written on {tex.stem}.pdf" in log
    assert overfull_boxes(log) == []


@pytest.mark.slow
def test_committed_report_is_up_to_date(tmp_path):
    """The committed experimental-arm report is what `bash scripts/main.sh` writes now, byte for byte."""
    fresh = build_report(EXAMPLE, tmp_path / "r")
    committed = ROOT / "catalogs" / "reports" / "experimental-arm"
    names = sorted(p.relative_to(fresh).as_posix() for p in fresh.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(committed).as_posix() for p in committed.rglob("*") if p.is_file())
    stale = [n for n in names if (fresh / n).read_bytes() != (committed / n).read_bytes()]
    assert stale == [], f"regenerate with bash scripts/main.sh: {stale}"
