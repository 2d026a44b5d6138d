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
from synthesis.spec import load_spec, spec_from_text

from identities import is_identity

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "experimental-arm.toml"


def pdf_text(pdf: Path) -> str:
    """The PDF's text in reading order, white space collapsed (pdftotext, poppler-utils)."""
    done = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True)
    return " ".join(done.stdout.split())


#: Specs beside the experimental arm (a compound idler and motor reductions) and the spatial arm
#: (bevel meshes): derived mechanisms with a simple idler and a motor reduction, and with an internal
#: mesh; and the densest 3-DOF basic mechanism, whose minors are sums (definitions broken over lines).
SPECS = {
    "dense g4-1": 'pattern = "g4-1"\n[teeth]\n'
                  + "".join(f"N{i} = {t}\n" for i, t in enumerate([42, 28, 59, 72, 20, 13, 72, 45, 41, 36, 72, 72, 62, 31, 41, 31], 1)),
    "simple idler": 'pattern = "g2s-2"\n[[line]]\ndrive = 1\nidlers = [{ link = 1, kind = "simple" }]\n'
                    '[[line]]\ndrive = 3\nreductions = 1\n[teeth]\nN1 = 15\nN2 = 60\nN3 = 40\nN4 = 20\nN5 = 30\n',
    "internal mesh": 'pattern = "g2se-6"\n[[line]]\ndrive = 1\nmeshes = ["internal", "external"]\nreductions = 1\n'
                     '[teeth]\nN1 = 20\nN2 = 80\nN3 = 30\nN4 = 60\nN5 = 25\nN6 = 50\n',
}


def report_specs():
    yield "experimental arm", load_spec(EXAMPLE)
    yield "spatial arm", load_spec(ROOT / "examples" / "spatial-arm.toml")
    for name, text in SPECS.items():
        yield name, spec_from_text(text, name)


def parsed(text: str) -> sympy.Expr:
    """An exact string of the report, read back with plain symbols (no assumptions)."""
    return sympy.sympify(text)


def expanded(text: str, definitions: dict) -> sympy.Expr:
    """A string by names with every definition substituted, repeatedly: in tooth numbers."""
    subs = {sympy.Symbol(k): parsed(v) for k, v in definitions.items()}
    x = parsed(text)
    while x.free_symbols & set(subs):
        x = x.xreplace(subs)
    return x


@pytest.fixture(scope="module")
def example_report(tmp_path_factory):
    """The experimental arm's report folder as ``build_report`` writes it (with its PDF), built once for
    the tests that read it (none changes it)."""
    return build_report(EXAMPLE, tmp_path_factory.mktemp("example") / "r")


@pytest.mark.parametrize("name, spec", list(report_specs()), ids=[n for n, _ in report_specs()])
@pytest.mark.slow
def test_stage_ratios_multiply_back_to_a_of_n(name, spec):
    """Each entry of A in ratios, every ratio replaced by its legend's teeth, is the entry of A(N) (Eq. 15);
    with the design's ratio values and Eq. 17's senses it is the sign-normalised A."""
    data = report_data(spec)
    legend = {r["ratio"]: r["teeth"] for r in data["ratio_legend"]}
    assert {k: v for k, v in data["definitions"].items() if k.startswith("rho")} == legend
    teeth = {sympy.Symbol(k): v for k, v in spec.teeth.items()}
    for ratio_row, teeth_row, normalized_row, numeric_row in zip(
            data["structure_matrix_ratios"], data["symbolic"], data["normalized_ratios"], data["normalized"]):
        for r, a, rn, x in zip(ratio_row, teeth_row, normalized_row, numeric_row):
            assert is_identity(expanded(r, legend), parsed(a)), (r, a)
            assert expanded(rn, legend).xreplace(teeth) == parsed(x), (rn, x)
    for r in data["ratio_legend"]:
        assert parsed(r["teeth"]).xreplace(teeth) == parsed(r["value"])


def test_legend_of_the_experimental_arm_by_hand():
    """Fig. 3 / Eq. 15 with the paper's tooth names (examples/experimental-arm.toml maps them):
    A11 = N17 N19 / (N18 N20) is the two reduction stages, ours N4/N3 and N2/N1; A21 adds the
    line's mesh N4/N3 (ours N6/N5, the idler's 16 over the line gear's 64) and the idler's
    second mesh N6/N5 (ours N8/N7, 12 over 24)."""
    data = report_data(load_spec(EXAMPLE))
    legend = {r["ratio"]: (r["teeth"], r["value"], r["idlers"]) for r in data["ratio_legend"]}
    assert legend["rho1_1"] == ("N2/N1", "32/5", []) and legend["rho1_2"] == ("N4/N3", "32/5", [])
    assert legend["rho1_3"] == ("N6/N5", "1/4", []) and legend["rho1_4"] == ("N8/N7", "1/2", [])
    assert legend["rho3_3"] == ("N18/N17", "5", [])
    assert data["structure_matrix_ratios"] == [["rho1_1*rho1_2", "rho2_1*rho2_2", "0"],
                                               ["rho1_1*rho1_2*rho1_3*rho1_4", "0", "-rho3_1*rho3_2*rho3_3"]]
    idler = report_data(spec_from_text(SPECS["simple idler"]))
    assert [(r["ratio"], r["teeth"], r["idlers"]) for r in idler["ratio_legend"]] == [
        ("rho1_1", "N3/N1", ["N2"]), ("rho3_1", "N5/N4", [])]


def cofactor_plane(A: sympy.Matrix, omitted: tuple) -> tuple[list, dict]:
    """Eq. 22 by sympy's determinants: c_r = (−1)^(r+1) |A^r_ij| over the spanning columns, and c·A_j."""
    n, k = A.shape
    S = [c for c in range(k) if c + 1 not in omitted]
    c = [(-1) ** r * A.extract([i for i in range(n) if i != r], S).det() for r in range(n)]
    return c, {j: sum(c[r] * A[r, j - 1] for r in range(n)) for j in omitted}


@pytest.mark.parametrize("name, spec", list(report_specs()), ids=[n for n, _ in report_specs()])
@pytest.mark.slow
def test_named_domain_substitutes_back_to_the_determinants(name, spec):
    """Every inequality by named minors, the definitions put in repeatedly, is ± the cofactor
    normal and the bounds (c·A_j) ξ̂_j of A(N) in Eq. 17's senses (tooth numbers, sympy det);
    with the tooth numbers put in it is a positive multiple of the numeric inequality (Eq. 19)."""
    data = report_data(spec)
    n, k = spec.analysis.shape
    A = sympy.Matrix([[parsed(x) for x in row] for row in data["symbolic"]])
    A = A * sympy.diag(*[-1 if j in data["flipped"] else 1 for j in range(1, k + 1)])
    tau, xi = sympy.symbols(f"tau1:{n + 1}"), sympy.symbols(f"xi1:{k + 1}")
    teeth = {sympy.Symbol(t): v for t, v in spec.teeth.items()}
    numeric = list(data["domain"].inequalities)
    assert len(data["ratio_domain"]) == len(numeric) == n * (n + 1) // 2
    for row, q in zip(data["ratio_domain"], numeric):
        c, along = cofactor_plane(A, tuple(row["omitted"]))
        expression = expanded(row["expression"], data["definitions"])
        bounds = {expanded(row["lower"], data["definitions"]), expanded(row["upper"], data["definitions"])}
        # issue 30: the plane may be scaled (made primitive) by a factor of known sign, never by τ
        turn = sympy.cancel(expression / sum(x * t for x, t in zip(c, tau)))
        assert not turn.free_symbols & set(tau) and turn != 0
        assert {sympy.cancel(b) for b in bounds} == {sympy.cancel(turn * along[j] * xi[j - 1]) for j in row["omitted"]}
        # at the design: lower ≤ c·τ ≤ upper is Eq. 19's inequality times a positive number
        plain = [sympy.Symbol(f"xi{j}", positive=True) for j in range(1, k + 1)]
        at = lambda key: expanded(row[key], data["definitions"]).xreplace(teeth).xreplace(dict(zip(xi, plain)))  # noqa: E731
        scale = sympy.Poly(at("expression"), *tau).coeffs()[0] / next(x for x in q.normal if x != 0)
        assert scale > 0
        assert is_identity(at("expression"), scale * q.expression(tau))
        assert is_identity(at("lower"), scale * q.lower) and is_identity(at("upper"), scale * q.upper)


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
def test_report_folder_compiles_and_is_reproducible(tmp_path, capsys, example_report):
    assert main(["report", str(EXAMPLE), "--out", str(tmp_path / "a")]) == 0
    out = tmp_path / "a"
    text = pdf_text(out / "report.pdf")
    for words in ("experimental 2-DOF arm (Fig. 3)", "Structure matrix", "Available joint-torque domain",
                  "The required joint torques are the box", "its 4 corners are the samples", "sample 2 is",
                  "Facet omitting drives 1, 2:", "Fail-safe (Sec. 7)"):
        assert words in text, words
    assert "Facet omitting drives 2, 1" not in text  # drives in natural order
    # A in ratios, its legend, and the symbolic domain with its where block (pdftotext's reading of the maths)
    for words in ("The stage ratios, each from the teeth of its mesh", "In the stage ratios, by the minors of A",
                  # issue 30: the paper's form, one limit a bound, the normal primitive, products written out
                  "−ρ2,1 ρ2,2 ξˆ2 ≤ τ1 ≤ ρ1,1 ρ1,2 ξˆ1", "−ρ3,1 ρ3,2 ρ3,3 ξˆ3 ≤ τ2 ≤ ρ1,1 ρ1,2 ρ1,3 ρ1,4 ξˆ1",
                  "−ρ1,3 ρ1,4 ρ2,1 ρ2,2 ξˆ2 ≤ ρ1,3 ρ1,4 τ1 − τ2 ≤ ρ3,1 ρ3,2 ρ3,3 ξˆ3", "where",
                  "Motor senses redefined for drive 2, so that the null vector is positive (Eq. 17)"):
        assert words in text, words
    graph = ET.parse(out / "mechanism.svg").getroot()
    labels = {t.text for t in graph.iter("{http://www.w3.org/2000/svg}text")}
    assert {"L0 (ground)", "L1", "L2", "N5 = 64", "φ1"} <= labels
    sketch = ET.parse(out / "sketch.svg").getroot()
    assert {f"A{j}" for j in (1, 2, 3)} <= {t.text for t in sketch.iter("{http://www.w3.org/2000/svg}text")}
    for name in ("domain.png", "actuators.png"):
        head = (out / name).read_bytes()[:24]
        assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == ((750, 500) if name == "domain.png" else (600, 600))
    md = (out / "report.md").read_text()
    assert "[1024/25, -1024/25, 0]" in md and "Null vector: [75, 75, 16]" in md
    assert "| rho1_3 | N6/N5 | 1/4 |  |" in md and "[rho1_1*rho1_2*rho1_3*rho1_4, 0, -rho3_1*rho3_2*rho3_3]" in md
    assert "-rho3_1*rho3_2*rho3_3*xi3 <= tau2 <= rho1_1*rho1_2*rho1_3*rho1_4*xi1" in md and "  rho1_3 = N6/N5" in md
    assert "between" not in md and "D1" not in md  # every bound a product of ratios, so no minor is left to name
    # a second build (build_report, in this process) gives the same bytes
    digest = lambda d: {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(d.iterdir())}  # noqa: E731
    assert digest(tmp_path / "a") == digest(example_report)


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
@pytest.mark.parametrize("name", sorted(SPECS))
def test_derived_reports_have_no_overfull_box(tmp_path, name):
    from synthesis.render.latex import compile_latex, overfull_boxes

    (tmp_path / "spec.toml").write_text(SPECS[name])
    out = build_report(tmp_path / "spec.toml", tmp_path / "r", pdf=False)
    compile_latex(out / "report.tex", keep_log=True)
    log = (out / "report.log").read_text(errors="replace")
    assert "Output written on report.pdf" in log and overfull_boxes(log) == []
    assert "where" in pdf_text(out / "report.pdf")
    if name == "dense g4-1":  # a definition too long for a line is broken before a + or −, not shrunk
        tex = (out / "report.tex").read_text()
        assert "\\Delta_1 &= (" in tex and "  &\\quad - \\rho_{3,1} \\rho_{4,1} \\rho_{4,2})" in tex
        assert "resizebox" not in tex and "scalebox" not in tex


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
def test_committed_report_is_up_to_date(example_report):
    """The committed experimental-arm report is what `bash scripts/main.sh` writes now, byte for byte."""
    fresh = example_report
    committed = ROOT / "catalogs" / "reports" / "experimental-arm"
    names = sorted(p.relative_to(fresh).as_posix() for p in fresh.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(committed).as_posix() for p in committed.rglob("*") if p.is_file())
    stale = [n for n in names if (fresh / n).read_bytes() != (committed / n).read_bytes()]
    assert stale == [], f"regenerate with bash scripts/main.sh: {stale}"
