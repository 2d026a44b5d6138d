"""The per-mechanism report against hand derivations and the lower-level API (issue 26, mutation runs).

The expectations come from outside synthesis.report:

- by hand: the 1-DOF train of Fig. 1 with one reduction a line (examples/one-dof.toml:
  N2/N1 = 3, N4/N3 = 2, each a single external mesh, so A = [−3, −2], μ = (2, −3), drive 2
  redefined, −3ξ̂₁ ≤ τ₁ ≤ 2ξ̂₂, and for |τ₁| ≤ 6 the limits ξ̂ = (2, 3) of Eq. 25); the
  experimental arm's Eq. 16, 17 and 19 (DESIGN §4–5, the third facet worked from the cofactor
  normal (1, −8));
- by a second method: each inequality of the report checked at the corner images A·ξ of the
  drive box (brute force), the ratios' values put back into A in ratios, the JSON parsed and
  compared with what synthesis.statics, synthesis.domain and synthesis.sizing give for the
  same matrix.

The PDF is left to the slow tests of tests/test_report.py: here the .tex text is read.
Each docstring names the wrong answers (mutants) it catches.
"""

from __future__ import annotations

import itertools
import json
from pathlib import Path

import pytest
import sympy

from synthesis import report
from synthesis.analysis import analyze
from synthesis.boundary import closed_form
from synthesis.diagrams import to_dot
from synthesis.domain import torque_domain
from synthesis.io import InputError
from synthesis.report import build_report, ratio_domain, report_data, report_json
from synthesis.sizing import size_actuators
from synthesis.spec import load_spec, spec_from_text
from test_mutants_catalog import read_bmatrix, read_tex

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "experimental-arm.toml"
ONE_DOF = (ROOT / "examples" / "one-dof.toml").read_text() + "\n[requirements]\nbox = [6]\n"
G2S2 = 'pattern = "g2s-2"\n[teeth]\nN1 = 20\nN2 = 40\n[requirements]\nbox = [1, 1]\n'
TAU = sympy.symbols("tau1:4")
XI = sympy.symbols("xi1:5")


def numbers(text: str, definitions: dict, values: dict) -> sympy.Expr:
    """A report string by name, its definitions substituted until none is left, then ``values`` put in."""
    defs = {sympy.Symbol(k): sympy.sympify(v) for k, v in definitions.items()}
    x = sympy.sympify(text)
    while x.free_symbols & defs.keys():
        x = x.xreplace(defs)
    return x.xreplace(values)


def by_name(x: sympy.Expr, values: dict) -> sympy.Expr:
    """``values`` (keyed by symbols) put into x by the symbols' names, whatever their assumptions."""
    names = {str(k): v for k, v in values.items()}
    return sympy.sympify(x).xreplace({s: names[str(s)] for s in sympy.sympify(x).free_symbols if str(s) in names})


def canonical(lower, expression, upper) -> tuple:
    """An inequality divided by its first non-zero τ coefficient (turned when that is negative)."""
    expression = sympy.expand(expression)
    first = next(expression.coeff(t) for t in TAU if expression.coeff(t) != 0)
    lower, upper = lower / first, upper / first
    return (sympy.expand(min(lower, upper, key=_at_one)), sympy.expand(expression / first),
            sympy.expand(max(lower, upper, key=_at_one)))


def _at_one(x):
    return x.xreplace(dict.fromkeys(XI, 1))


# --- 1 DOF: the whole folder, by hand ------------------------------------------------------------

def test_one_dof_report_folder_by_hand(tmp_path):
    """The 1-DOF train with |τ₁| ≤ 6, worked on paper: A(N) = [−N2/N1, −N4/N3], A = [−3, −2],
    μ = (2, −3), drive 2 redefined, A = [−3, 2] with μ = (2, 3), −3ξ̂₁ ≤ τ₁ ≤ 2ξ̂₂ (in ratios
    −ρ1,1 ξ̂₁ ≤ τ₁ ≤ ρ2,1 ξ̂₂), ξ̂ = (2, 3) (Eq. 25); losing either drive keeps τ reachable and
    loses backlash control.  The folder holds the graph (the DOT of synthesis.diagrams), the
    sketch, the drawing, the three texts and no plot (n = 1, k = 2) and no PDF (pdf=False).
    report.json is laid out as every JSON file of the toolkit (two-space indent, UTF-8, a final
    newline).  The sizing and the gear table appear as synthesis.sizing and synthesis.gears.table print them,
    the drawing and the sketch carry the spec's name, the sketch its tooth numbers.
    Catches a wrong or unflipped matrix or null vector, a bound of the wrong drive, the sizing
    not handed the required torques or left out of a text, a plot drawn for 1 DOF, report.json
    missing a key or holding another stage's value, the fail-safe table's yes/no swapped or its
    drives misnamed, a drawing titled by the pattern and a sketch without teeth."""
    spec_path = tmp_path / "one.toml"
    spec_path.write_text(ONE_DOF)
    out = build_report(spec_path, tmp_path / "r", pdf=False)
    assert out == tmp_path / "r"
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert names == ["drawing.svg", "mechanism.dot", "mechanism.pdf", "mechanism.svg", "report.json", "report.md",
                     "report.tex", "sketch.svg"]
    spec = load_spec(spec_path)
    assert (out / "mechanism.dot").read_text() == to_dot(spec.mechanism, spec.teeth, name="one-DOF train (Fig. 1)")
    assert (out / "mechanism.pdf").read_bytes().startswith(b"%PDF") and b"<svg" in (out / "mechanism.svg").read_bytes()
    sketch = (out / "sketch.svg").read_text()
    assert "one-DOF train (Fig. 1)" in sketch and ">N1=20<" in sketch and ">N4=60<" in sketch  # teeth shown
    assert "<svg" in (out / "drawing.svg").read_text() and "one-DOF train (Fig. 1)" in (out / "drawing.svg").read_text()

    text = (out / "report.json").read_text()
    got = json.loads(text)
    assert text == json.dumps(got, indent=2, ensure_ascii=False) + "\n"  # laid out as the toolkit's JSON files
    assert got["title"] == "one-DOF train (Fig. 1)" and got["redefined_drives"] == [2]
    assert got["senses"] == "motor senses: redefined for drive 2, so that the null vector is positive (Eq. 17)"
    (q,) = got["domain"]["inequalities"]
    assert (q["normal"], sympy.sympify(q["lower"]), sympy.sympify(q["upper"])) == ([1], -3 * XI[0], 2 * XI[1])
    assert got["closed_form"]["definitions"] == {"rho1_1": "N2/N1", "rho2_1": "N4/N3"}
    (plane,) = got["closed_form"]["planes"]
    rho = sympy.symbols("rho1_1 rho2_1")
    assert plane["omitted"] == [1, 2]
    assert [sympy.sympify(plane[key]) for key in ("lower", "expression", "upper")] == [-rho[0] * XI[0], TAU[0],
                                                                                      rho[1] * XI[1]]
    assert got["sizing"]["actuator_limits"] == ["2", "3"]
    assert got["ratings"] is None and got["drawing_findings"] == []

    md = (out / "report.md").read_text()
    assert "[-N2/N1, -N4/N3]" in md and "[-3, -2]" in md and "Null vector: [2, -3]." in md
    assert "[-3, 2]" in md and "Null vector: [2, 3]." in md and "[-rho1_1, rho2_1]" in md
    assert "| 1 | 2 | yes | no |" in md and "| 2 | 1 | yes | no |" in md
    assert "mutcat" not in md and "`one.toml`" in md  # the spec named by its file name

    tex = (out / "report.tex").read_text()
    assert tex.lstrip().startswith("\\documentclass") and tex.rstrip().endswith("\\end{document}")
    matrices = [read_bmatrix(m) for m in _bmatrices(tex)]
    for expected in ([[-3, -2]], [[-3, 2]]):
        assert sympy.Matrix(expected) in matrices
    assert sympy.Matrix([[-rho[0], -rho[1]]]) in matrices and sympy.Matrix([[-rho[0], rho[1]]]) in matrices
    assert "Eq.~17" in tex
    # the sizing and the gear table as their own modules print them, in both texts
    from synthesis.gears.table import gear_table

    sizing = size_actuators(analyze(sympy.Matrix([[-3, 2]])), list(spec.required.torques))
    table = gear_table(spec, [2, 3])
    assert sizing.to_text() in md and table.to_text() in md
    assert sizing.to_latex() in tex and table.to_latex() in tex


def _bmatrices(tex: str) -> list[str]:
    """Every bmatrix of a LaTeX text, with the spaces and line breaks of a template taken out."""
    import re

    return [re.sub(r"\s+", " ", m) for m in re.findall(r"\\begin\{bmatrix\}.*?\\end\{bmatrix\}", tex, flags=re.S)]


def test_report_data_of_one_dof_against_the_lower_level_api():
    """report_data of the 1-DOF train against the stages called on their own: the senses and the
    domain of synthesis.analysis and synthesis.domain for A = [−3, −2], the sizing of
    synthesis.sizing for the box [6], the legend's values N2/N1 = 3 and N4/N3 = 2, no end-effector
    ratings (no [arm]), the title from the spec's name, the fail-safe of every drive.  Catches a
    key holding the unnormalised analysis, the limits not the sizing's, a legend value in the
    wrong teeth, the flipped drives or singular drives misreported, and the fail-safe domains
    worked out without the sized limits."""
    spec = spec_from_text(ONE_DOF, "one.toml")
    data = report_data(spec)
    analysis = analyze(sympy.Matrix([[-3, -2]])).sign_normalized()
    assert data["title"] == "one-DOF train (Fig. 1)" and data["pattern"].name == "g2-1"
    assert (data["symbolic"], data["numeric"], data["null_vector"], data["flipped"]) == (
        [["-N2/N1", "-N4/N3"]], [["-3", "-2"]], ["2", "-3"], [2])
    assert (data["normalized"], data["normalized_null_vector"], data["singular"]) == ([["-3", "2"]], ["2", "3"], [])
    assert data["senses"] == analysis.senses and data["domain"].to_dict() == torque_domain(analysis).to_dict()
    torques = list(spec.required.torques)
    assert sorted(t[0] for t in torques) == [-6, 6]  # the box |τ1| ≤ 6 is its two corners
    sizing = size_actuators(analysis, torques)
    assert data["sizing"].to_dict() == sizing.to_dict() and data["limits"] == [2, 3] and data["box"] == [6]
    assert data["ratings"] is None
    assert [(x.drive, x.drives, x.every_torque_reachable, x.backlash_control) for x in data["failsafe"]] == [
        (1, (2,), True, False), (2, (1,), True, False)]
    from synthesis.failsafe import failsafe

    # the lost-drive domains at the sized limits: with drive 1 lost, τ1 = 2ξ2 spans [−2ξ̂2, 2ξ̂2] = [−6, 6]
    assert [str(q.upper) for x in data["failsafe"] for q in x.domain.inequalities] == [
        str(q.upper) for x in failsafe(analysis, [2, 3]) for q in x.domain.inequalities] == ["6", "6"]
    legend = [(r["ratio"], r["teeth"], r["value"], r["teeth_latex"], r["value_latex"]) for r in data["ratio_legend"]]
    assert legend == [("rho1_1", "N2/N1", "3", "\\frac{N_{2}}{N_{1}}", "3"), ("rho2_1", "N4/N3", "2", "\\frac{N_{4}}{N_{3}}", "2")]
    assert data["normalized_ratios"] == [["-rho1_1", "rho2_1"]]
    assert [name for name, _ in data["where"]] == ["\\rho_{1,1}", "\\rho_{2,1}"]


def test_a_spec_without_a_name_is_titled_by_its_pattern():
    """No ``name`` in the spec: the report and report.json are titled by the pattern (g2s-2), and
    without an [arm] there are no ratings.  Catches a title of None and the name taken first."""
    data = report_data(spec_from_text(G2S2))
    assert data["title"] == "g2s-2" and report_json(data)["title"] == "g2s-2" and report_json(data)["ratings"] is None


# --- 2 DOF: Eq. 16, 17, 19 of the experimental arm -----------------------------------------------

#: Eq. 19 of the paper for Eq. 17's A (DESIGN §5), the third facet by hand: the plane omitting
#: drives 2, 3 is spanned by A_1 = (1024/25, 128/25), normal c = (1, −8); c·A_2 = −1024/25, c·A_3 = 192.
EQ19 = [(-sympy.Rational(1024, 25) * XI[1], TAU[0], sympy.Rational(1024, 25) * XI[0]),
        (-24 * XI[2], TAU[1], sympy.Rational(128, 25) * XI[0]),
        (-sympy.Rational(1024, 25) * XI[1], TAU[0] - 8 * TAU[1], 192 * XI[2])]


def test_experimental_arm_report_data():
    """The experimental arm's report data (one report_data: the checks share it), in three parts below:
    the ratio domain is Eq. 19, report.json holds the stages' results, the LaTeX keys read back."""
    arm = report_data(load_spec(EXAMPLE))
    _ratio_domain_is_eq_19(arm)
    _report_json_is_the_stages(arm)
    _latex_keys_read_back(arm)


def _ratio_domain_is_eq_19(arm):
    """The closed form by named ratios (Eq. 22–24), its ratios put back at the arm's teeth, is
    Eq. 19 up to a positive factor, facet by facet in drive order (omitting 1,2; 1,3; 2,3), and its
    first τ coefficient is positive at the design (Eq. 19's form); the ClosedForm handed on has
    those three planes.  Catches a plane turned the wrong way (bounds swapped and negated), a bound
    of the wrong drive, the wrong ratio values, the closed form left out."""
    assert [p.omitted for p in arm["closed_form"]] == [(1, 2), (1, 3), (2, 3)]
    values = {sympy.Symbol(r["ratio"]): sympy.sympify(r["value"]) for r in arm["ratio_legend"]}
    teeth = {sympy.Symbol(str(w)): v for w, v in load_spec(EXAMPLE).teeth.items()}
    rows = arm["ratio_domain"]
    assert [r["omitted"] for r in rows] == [[1, 2], [1, 3], [2, 3]]
    for row, eq19 in zip(rows, EQ19):
        lower, expression, upper = (by_name(numbers(row[key], arm["definitions"], teeth), {})
                                    for key in ("lower", "expression", "upper"))
        first = next(sympy.expand(expression).coeff(t) for t in TAU if sympy.expand(expression).coeff(t) != 0)
        assert first > 0
        assert canonical(lower, expression, upper) == canonical(*eq19)
    assert matrix_at(arm["normalized_ratios"], values) == sympy.Matrix(sympy.sympify(arm["normalized"]))
    assert matrix_at(arm["structure_matrix_ratios"], values) == sympy.Matrix(sympy.sympify(arm["numeric"]))


def matrix_at(rows, values) -> sympy.Matrix:
    return sympy.Matrix([[sympy.sympify(x).xreplace(values) for x in row] for row in rows])


def _report_json_is_the_stages(arm):
    """report.json of the experimental arm, through json: the senses (drive 2 redefined), the
    domain as synthesis.domain gives it for Eq. 17's A, the closed form's planes as the rows of
    ratio_domain, the sizing for the box [100, 50] as synthesis.sizing gives it (Eq. 25: ξ̂ =
    625/64, 3125/256, 125/48), and the ratings' JSON.  Catches a key dropped or holding another
    value, the unnormalised domain and a sizing for other torques."""
    got = json.loads(json.dumps(report_json(arm)))
    A17 = analyze(sympy.Matrix([[sympy.Rational(1024, 25), sympy.Rational(1024, 25), 0],
                                [sympy.Rational(128, 25), 0, -24]])).sign_normalized()
    assert got["redefined_drives"] == [2] and got["senses"] == A17.senses
    assert got["domain"] == json.loads(json.dumps(torque_domain(A17).to_dict()))
    corners = [[s * 100, t * 50] for s, t in itertools.product((1, -1), repeat=2)]
    assert [sympy.sympify(x) for x in got["sizing"]["actuator_limits"]] == [
        sympy.Rational(625, 64), sympy.Rational(3125, 256), sympy.Rational(125, 48)]
    assert got["sizing"]["actuator_limits"] == json.loads(json.dumps(size_actuators(A17, corners).to_dict()))["actuator_limits"]
    assert got["closed_form"]["definitions"] == arm["definitions"]
    assert got["closed_form"]["planes"] == [{key: r[key] for key in ("omitted", "lower", "expression", "upper")}
                                            for r in arm["ratio_domain"]]
    assert got["ratings"] == json.loads(json.dumps(arm["ratings"].to_dict())) and got["ratings"] is not None
    assert got["title"] == "experimental 2-DOF arm (Fig. 3)"


def _latex_keys_read_back(arm):
    """The arm's matrices in LaTeX (A(N), A, Eq. 17's A, A in ratios in both senses) read back by a
    reader of this test suite to the exact strings beside them; the senses sentence is LaTeX's
    (Eq.~17, capital M); the facets' LaTeX reads back to their strings.  Catches a matrix printed
    unflipped, a ratio named wrong, a bound's LaTeX of the other side."""
    for key in ("symbolic", "numeric", "normalized", "structure_matrix_ratios", "normalized_ratios"):
        assert read_bmatrix(arm[f"{key}_latex"]) == sympy.Matrix(sympy.sympify(arm[key])), key
    assert arm["senses_latex"] == "Motor senses redefined for drive 2, so that the null vector is positive (Eq.~17)"
    for row in arm["ratio_domain"]:
        for key in ("lower", "expression", "upper"):
            assert sympy.expand(read_tex(row[f"{key}_latex"]) - sympy.sympify(row[key])) == 0


# --- ratio_domain on its own: corners and the turn of a plane -------------------------------------

R, S = sympy.symbols("r s", positive=True)
P = sympy.symbols("a b c d", positive=True)
#: A in the ratios of the 3-DOF pattern g4-5 (lines [1,3], [1,3], [1,2], [1,1]): the first normal entry
#: of some planes is a minor such as a − c whose sign only the design's ratios tell.
G45 = [[1, 1, 1, 1], [-P[0], -P[2], -S, 0], [P[0] * P[1], P[2] * P[3], 0, 0]]


@pytest.mark.parametrize("rows, values", [
    ([[1, -1, 0], [R, 0, -1]], {"r": 2}),
    ([[-1, 1, 1], [R, -S, 0]], {"r": 1, "s": 3}),
    ([[-1, 1, 1], [R, -S, 0]], {"r": 3, "s": 1}),
    (G45, {"a": 2, "b": 3, "c": 5, "d": 1, "s": 7}),
    (G45, {"a": 5, "b": 1, "c": 2, "d": 3, "s": 1}),
])
def test_ratio_domain_rows_are_the_extremes_over_the_drive_box(rows, values):
    """ratio_domain of a k = n + 1 matrix in ratios, at the ratios ``values``: each row's first τ
    coefficient is positive there, and its lower and upper bounds are the least and greatest value
    of its expression over the corner images A·ξ of the box 0 ≤ ξ ≤ ξ̂ (brute force over 2^k
    corners, ξ̂ = (2, 3, 5, 7)), A in the senses of its null vector at the design (sympy's null space),
    with every LaTeX key beside its value, every coefficient a single term (a minor that is a sum
    written by its name).  Catches the bounds or the expression in full instead of by name, a plane not turned,
    turned twice (bounds not swapped), the turn read at a zero entry, a bound of unknown sign
    taken with the wrong sign at the design, and LaTeX of another key."""
    A = sympy.Matrix(rows)
    n, k = A.shape
    at = {s: values[str(s)] for s in A.free_symbols}
    (mu,) = A.xreplace(at).nullspace()
    A = A * sympy.diag(*[sympy.sign(m) for m in mu])  # Eq. 17's senses at the design, as the report hands A over
    An = A.xreplace(at)
    limits = dict(zip(XI, (2, 3, 5, 7)))
    images = [An * sympy.Matrix([v if bit else 0 for bit, v in zip(bits, limits.values())])
              for bits in itertools.product((0, 1), repeat=k)]
    form = closed_form(A)
    out = ratio_domain(form, at)
    assert [tuple(r["omitted"]) for r in out] == list(itertools.combinations(range(1, k + 1), 2))
    for row in out:
        defs = form.definitions
        expand = lambda x: by_name(_expand(x, defs), at | limits)  # noqa: E731
        expression = sympy.expand(_plain(expand(row["expression"])))
        first = next(expression.coeff(t) for t in TAU if expression.coeff(t) != 0)
        assert first > 0
        seen = [expression.xreplace(dict(zip(TAU, tau))) for tau in images]
        assert (expand(row["lower"]), expand(row["upper"])) == (min(seen), max(seen)), row
        for key in ("lower", "expression", "upper"):
            assert sympy.expand(read_tex(row[f"{key}_latex"]) - _plain(row[key])) == 0
            x = sympy.expand(row[key])  # by named minors (Eq. 22–24): each coefficient one term, no sum of ratios
            for s in x.free_symbols & (set(XI) | set(TAU) | {sympy.Symbol(f"xi{j}", positive=True) for j in range(1, 5)}):
                assert len(sympy.Add.make_args(sympy.expand(x.coeff(s)))) == 1, (row["omitted"], key, x)


def _expand(x: sympy.Expr, definitions: dict) -> sympy.Expr:
    x = sympy.sympify(x)
    while x.free_symbols & definitions.keys():
        x = x.xreplace(definitions)
    return x


def _plain(x: sympy.Expr) -> sympy.Expr:
    """An expression with every symbol replaced by a plain one of its name (the LaTeX reader's)."""
    return x.xreplace({s: sympy.Symbol(str(s)) for s in x.free_symbols})


# --- refusals ----------------------------------------------------------------------------------

@pytest.mark.parametrize("text, words", [
    ('columns = [[1, 2], [1, 2], [1, 1], [1, 1]]\n[teeth]\nN1 = 20\nN2 = 40\nN3 = 30\nN4 = 45\n',
     "s.toml: the report covers k = n + 1 drives; this mechanism has n = 2, k = 4"),
    ('pattern = "g3-2"\n[teeth]\nN1 = 20\nN2 = 40\nN3 = 20\nN4 = 40\n', "s.toml: null vector entry 3 is zero"),
    (EXAMPLE.read_text().replace("accel = 2", ""), "s.toml: [requirements] with a pose needs accel and vel too"),
])
def test_report_refuses_what_it_cannot_derive(text, words):
    """Four drives on two joints (k = n + 2, no single null vector), equal ratios N2/N1 = N4/N3 in g3-2
    (μ₃ = ρ1 − ρ2 = 0, drive 3 cannot be kept unidirectional) and a pose without an acceleration are
    refused with one line naming the spec.  Catches the k = n + 1 test inverted or dropped, the
    analysis's objection ignored and ratings attempted without accel."""
    with pytest.raises(InputError) as refused:
        report_data(spec_from_text(text, "s.toml"))
    assert str(refused.value).startswith(words) and "\n" not in str(refused.value)


# --- the folder's pictures and PDF, with the drawing stubbed -----------------------------------

def test_two_dof_folder_draws_both_plots_of_eq_17s_matrix(tmp_path, monkeypatch):
    """A sized 2-DOF, 3-drive spec draws the domain plot (Fig. 8) with Eq. 17's A, the limits and the
    required box, and the actuator box (Fig. 9) with A and the limits, each as SVG and PNG; the
    report.tex names the PNGs.  The plotting itself (slow, tested in test_report.py) is replaced by
    recorders.  Catches a plot skipped for n = 2 or k = 3, drawn from the unnormalised A, a picture
    written in one format only, or a picture's bytes written under the other's name."""
    drawn = []
    monkeypatch.setattr(report, "plot_domain", lambda A, limits, box: drawn.append(("domain", A, limits, box)) or "D")
    monkeypatch.setattr(report, "plot_actuator_box", lambda A, limits: drawn.append(("actuators", A, limits)) or "B")
    monkeypatch.setattr(report, "figure_bytes", lambda figure, fmt: f"{figure}.{fmt}".encode())
    spec = tmp_path / "g.toml"
    spec.write_text(G2S2)
    out = build_report(spec, tmp_path / "r", pdf=False)
    limits = [1, sympy.Rational(3, 2), 3]  # Eq. 25 by hand for |τ| ≤ 1: ξ̂1 ≥ 1, ξ̂2 ≥ 3/2, ξ̂3 ≥ 3
    A17 = [["1", "-1", "0"], ["-2", "0", "1"]]
    assert sorted(set(map(str, drawn))) == sorted({str(("domain", A17, limits, [1, 1])), str(("actuators", A17, limits))})
    for name, mark in (("domain", "D"), ("actuators", "B")):
        for fmt in ("svg", "png"):
            assert (out / f"{name}.{fmt}").read_bytes() == f"{mark}.{fmt}".encode()
    tex = (out / "report.tex").read_text()
    assert "domain.png" in tex and "actuators.png" in tex and not (out / "report.pdf").exists()


@pytest.mark.parametrize("pdf, installed, compiled", [(True, True, True), (True, False, False), (False, True, False),
                                                    (None, True, True)])
def test_pdf_is_compiled_only_when_asked_and_pdflatex_is_there(tmp_path, monkeypatch, pdf, installed, compiled):
    """report.tex is compiled (and the to-scale drawing turned into PDF for it, and placed in the
    .tex) exactly when pdf is asked (the default) and pdflatex is on the machine; pdflatex and the
    SVG conversion are replaced by recorders (the real compilation is test_report.py's slow test).
    Catches the two conditions joined by "or", the PDF asked for when pdflatex is missing or looked
    up under another name, pdf off by default, and the drawing's PDF made but left out of the .tex."""
    import shutil

    seen = []
    monkeypatch.setattr(shutil, "which", lambda name: "/usr/bin/pdflatex" if installed and name == "pdflatex" else None)
    monkeypatch.setattr(report, "compile_latex", lambda path, **kw: seen.append(("tex", Path(path).name)))
    monkeypatch.setattr(report, "svg_to_pdf", lambda svg, out: seen.append(("svg", Path(svg).name, Path(out).name)) or True)
    spec = tmp_path / "one.toml"
    spec.write_text(ONE_DOF)
    out = build_report(spec, tmp_path / "r") if pdf is None else build_report(spec, tmp_path / "r", pdf=pdf)
    assert seen == ([("svg", "drawing.svg", "drawing.pdf"), ("tex", "report.tex")] if compiled else [])
    assert ("{drawing.pdf}" in (out / "report.tex").read_text()) == compiled


def test_report_without_requirements_has_no_sizing_gear_table_or_drawing(tmp_path):
    """A spec with tooth numbers and nothing to size (no [requirements]): the report derives A, μ
    and the domain but has no sizing, no ratings, no gear table and no drawing, in report.json
    (null), in both texts and in the folder.  Its name (not ASCII) is written as it is, UTF-8.
    Catches the sizing's text asked of nothing, a drawing looked for that was never made, keys
    missing from the templates' context, and escaped JSON text."""
    spec = tmp_path / "plain.toml"
    spec.write_text('name = "Zahnräder à deux — g2s-2"\n' + G2S2.split("[requirements]")[0])
    out = build_report(spec, tmp_path / "r", pdf=False)
    names = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert names == ["mechanism.dot", "mechanism.pdf", "mechanism.svg", "report.json", "report.md", "report.tex",
                     "sketch.svg"]
    text = (out / "report.json").read_text(encoding="utf-8")
    assert '"Zahnräder à deux — g2s-2"' in text
    got = json.loads(text)
    assert (got["sizing"], got["ratings"], got["drawing_findings"]) == (None, None, None)
    assert got["redefined_drives"] == [2] and report_json(report_data(load_spec(spec)))["sizing"] is None
    md, tex = (out / "report.md").read_text(), (out / "report.tex").read_text()
    assert "Actuator sizing" not in md and "Gear table" not in md and "drawing.svg" not in md
    # A = [[1, 1, 0], [−2, 0, 1]] by hand: μ = (1, −1, 2), drive 2 turned to μ = (1, 1, 2)
    assert "drawing.pdf" not in tex and "Null vector: [1, -1, 2]." in md and "Null vector: [1, 1, 2]." in md
    assert "| 1 | 2, 3 | yes | no |" in md and "| 3 | 1, 2 | yes | no |" in md  # the drives left, in order


def test_user_templates_replace_the_shipped_ones(tmp_path):
    """A templates folder given to build_report overrides report.md and report.tex with the same
    context (a hand-written template naming the title, Eq. 16's matrix and the gear table).  Catches
    the folder not handed to the renderer of either text and the gear table missing from the context."""
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "report.md").write_text("md << title >>: << numeric >> << gear_table.to_text() == gear_table_text >>\n")
    (mine / "report.tex").write_text("tex << title >>: << null_vector >>\n")
    spec = tmp_path / "one.toml"
    spec.write_text(ONE_DOF)
    out = build_report(spec, tmp_path / "r", templates=mine, pdf=False)
    assert (out / "report.md").read_text() == "md one-DOF train (Fig. 1): [['-3', '-2']] True\n"
    assert (out / "report.tex").read_text() == "tex one-DOF train (Fig. 1): ['2', '-3']\n"


def test_three_dof_folder_draws_the_domain_but_no_actuator_box(tmp_path, monkeypatch):
    """A sized 3-DOF spec (g3e-5, four drives): the domain plot is drawn (n = 2 or 3), the actuator box
    is not (it needs k = 3).  The plotting is replaced by recorders.  Catches the domain plot limited
    to other DOF."""
    drawn = []
    monkeypatch.setattr(report, "plot_domain", lambda A, limits, box: drawn.append("domain") or "D")
    monkeypatch.setattr(report, "plot_actuator_box", lambda A, limits: drawn.append("actuators") or "B")
    monkeypatch.setattr(report, "figure_bytes", lambda figure, fmt: f"{figure}.{fmt}".encode())
    spec = tmp_path / "three.toml"
    spec.write_text('pattern = "g3e-5"\n[teeth]\n' + "".join(f"N{i} = {t}\n" for i, t in enumerate([20, 50, 30, 45, 25, 60], 1))
                    + "[requirements]\nbox = [1, 1, 1]\n")
    out = build_report(spec, tmp_path / "r", pdf=False)
    assert drawn == ["domain", "domain"] and (out / "domain.svg").exists() and not (out / "actuators.svg").exists()


def test_arm_folder_writes_the_end_effector_derivation(tmp_path, monkeypatch):
    """The experimental arm with its [arm] and pose: report.tex holds the end-effector derivation
    (Eq. 26–44) as synthesis.effector.derivation_latex writes it for the ratings of
    synthesis.effector.end_effector_ratings at the pose, and report.json those ratings.  The plots
    are replaced by recorders.  Catches the derivation left out or written for other ratings."""
    from synthesis.dynamics import terms_at_pose
    from synthesis.effector import derivation_latex, end_effector_ratings

    monkeypatch.setattr(report, "plot_domain", lambda *a: "D")
    monkeypatch.setattr(report, "plot_actuator_box", lambda *a: "B")
    monkeypatch.setattr(report, "figure_bytes", lambda figure, fmt: b"")
    out = build_report(EXAMPLE, tmp_path / "r", pdf=False)
    spec = load_spec(EXAMPLE)
    analysis = spec.analysis.sign_normalized()
    ratings = end_effector_ratings(analysis, terms_at_pose(spec.arm_model, list(spec.required.pose)),
                                   spec.required.accel, spec.required.vel)
    assert derivation_latex(ratings) in (out / "report.tex").read_text()
    assert json.loads((out / "report.json").read_text())["ratings"] == json.loads(json.dumps(ratings.to_dict()))


def test_arm_without_a_pose_has_no_ratings():
    """The experimental arm's spec with its [arm] but no pose, accel or vel: the report sizes the
    drives (Eq. 25) and gives no end-effector ratings.  Catches ratings attempted when either the
    arm or the pose is missing."""
    text = EXAMPLE.read_text()
    for key in ('pose = ["pi/6", "pi/2"]', "accel = 2", "vel = 0.5"):
        text = text.replace(key, "")
    data = report_data(spec_from_text(text, "s.toml"))
    assert data["ratings"] is None and data["limits"] == [sympy.Rational(625, 64), sympy.Rational(3125, 256),
                                                          sympy.Rational(125, 48)]


def test_legend_lists_every_simple_idler():
    """Two simple idlers on line 1 of g2s-2 (teeth N1, idlers N2 and N3, output N4): by hand the idlers'
    teeth cancel, ρ1,1 = N4/N1 = 20/15 = 4/3, and the legend names both idlers, in LaTeX N_{2}, N_{3}.
    Catches the idlers' LaTeX joined wrong or printed from the wrong symbol."""
    text = ('pattern = "g2s-2"\n[[line]]\ndrive = 1\nidlers = [{ link = 1, kind = "simple" }, { link = 1, kind = "simple" }]\n'
            "[teeth]\nN1 = 15\nN2 = 60\nN3 = 40\nN4 = 20\n")
    (row,) = report_data(spec_from_text(text))["ratio_legend"]
    assert (row["ratio"], row["teeth"], row["value"], row["idlers"]) == ("rho1_1", "N4/N1", "4/3", ["N2", "N3"])
    assert row["idlers_latex"] == "N_{2}, N_{3}"
