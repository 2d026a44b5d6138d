"""``synthesis report``: the derivation for the experimental arm."""

import hashlib
from pathlib import Path

import sympy

from synthesis.cli import main
from synthesis.report import build_report, report_data
from synthesis.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "experimental-arm.toml"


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


def test_report_folder_compiles_and_is_reproducible(tmp_path, capsys):
    assert main(["report", str(EXAMPLE), "--out", str(tmp_path / "a")]) == 0
    out = tmp_path / "a"
    for name in ("report.md", "report.tex", "report.pdf", "mechanism.svg", "mechanism.pdf", "sketch.svg",
                 "domain.png", "actuators.png"):
        assert (out / name).stat().st_size > 200, name
    assert (out / "report.pdf").read_bytes().startswith(b"%PDF")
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
