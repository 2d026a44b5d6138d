"""``synthesis catalog``: content, schema, LaTeX, determinism, atomicity."""

import hashlib
import itertools
import json
import os
import random
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import jsonschema
import pytest
import sympy

from synthesis.catalog import build_catalog, catalog_schema, compile_latex
from synthesis.cli import main

ROOT = Path(__file__).resolve().parents[1]


def digest(folder: Path) -> dict[str, str]:
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*")) if p.is_file()
    }


@pytest.fixture(scope="module")
def two_dof(tmp_path_factory):
    return build_catalog(2, tmp_path_factory.mktemp("c") / "2dof")


def test_catalog_json_validates_and_holds_table_1(two_dof):
    data = json.loads((two_dof / "catalog.json").read_text())
    jsonschema.validate(data, catalog_schema())
    assert (data["dof"], data["drives"], data["count"]) == (2, 3, 4)
    assert [e["name"] for e in data["entries"]] == ["g3-1", "g3-2", "g2s-1", "g2s-2"]
    eq15 = data["entries"][3]
    assert eq15["pattern"] == [[1, 1, 0], [1, 0, 1]]
    assert eq15["structure_matrix"] == [["1", "1", "0"], ["-N2/N1", "0", "1"]]
    assert eq15["null_vector_signs"] == ["+", "-", "+"] and eq15["senses"] == ["1", "-1", "1"]
    for e in data["entries"]:
        dot = (two_dof / e["files"]["dot"]).read_text()
        assert dot.startswith("graph") or dot.startswith("strict graph") or "graph" in dot.split("{")[0]
        for key in ("graph", "sketch"):
            root = ET.parse(two_dof / e["files"][key]).getroot()
            assert root.tag.endswith("svg")
            texts = "".join(t.text or "" for t in root.iter() if t.tag.endswith("text"))
            assert "A1" in texts or "L0" in texts, (e["name"], key)
    # Fig. 6 by hand from Table 1: fewest non-zeros in each family
    assert [e["name"] for e in data["entries"] if e["least_coupled"]] == ["g3-2", "g2s-2"]
    assert [e["nonzeros"] for e in data["entries"]] == [sum(map(sum, e["pattern"])) for e in data["entries"]] == [6, 5, 5, 4]
    assert eq15["structure_matrix_ratios"] == [["1", "1", "0"], ["-rho1_1", "0", "1"]]
    assert eq15["definitions"] == {"rho1_1": "N2/N1"}


@pytest.mark.slow
def test_symbolic_boundary_agrees_with_the_corner_images(two_dof):
    # Independent check: with random tooth numbers and limits, in the motor
    # senses that make the null vector positive (Eq. 17), every corner image
    # A xi (xi_j in {0, limit_j}) satisfies each catalogued inequality, and
    # each inequality is tight at some corner.
    data = json.loads((two_dof / "catalog.json").read_text())
    rnd = random.Random(7)
    for e in data["entries"]:
        names = {name: sympy.Symbol(name) for name in e["definitions"]}
        defs = {}

        def parse(text):
            x = sympy.sympify(text, locals=names)
            while x.free_symbols & set(defs):
                x = x.xreplace(defs)
            return x

        A = sympy.Matrix([[sympy.sympify(x) for x in row] for row in e["structure_matrix"]])
        symbols = sorted(A.free_symbols, key=str)
        names.update({str(s): sympy.Symbol(str(s), positive=True) for s in symbols})
        defs.update({names[k]: sympy.sympify(v, locals=names) for k, v in e["definitions"].items()})
        for _ in range(4):
            values = {names[str(s)]: rnd.randint(10, 120) for s in symbols}
            limits = [rnd.randint(1, 9) for _ in range(A.cols)]
            mu = [parse(m).subs(values) for m in e["null_vector"]]
            if any(m == 0 for m in mu):
                continue
            senses = [sympy.sign(m) for m in mu]
            values.update({sympy.Symbol(f"sigma{j}"): s for j, s in enumerate(senses, 1)})
            values.update({sympy.Symbol(f"xi{j}"): l for j, l in enumerate(limits, 1)})
            assert [parse(x).subs(values) for x in e["senses"]] == senses
            An = A.subs({s: values[names[str(s)]] for s in symbols}) * sympy.diag(*senses)
            corners = [An * sympy.Matrix([l if b else 0 for b, l in zip(bits, limits)])
                       for bits in itertools.product((0, 1), repeat=A.cols)]
            taus = sympy.symbols(f"tau1:{A.rows + 1}")
            for q in e["boundary"]:
                lower, upper = (parse(q[k]).subs(values) for k in ("lower", "upper"))
                expr = parse(q["expression"]).subs(values)
                at = [expr.subs(dict(zip(taus, c))) for c in corners]
                assert min(at) == lower and max(at) == upper, (e["name"], q["expression"])


def test_no_formula_is_scaled_down(tmp_path, capsys):
    out = build_catalog(2, tmp_path / "c")
    tex = (out / "catalog.tex").read_text()
    assert "resizebox" not in tex and "scalebox" not in tex
    assert "wider than the page" not in capsys.readouterr().err
    # and a build that has to overflow says so on stderr
    (tmp_path / "wide.tex").write_text("\\documentclass{article}\\begin{document}\n\\[" + "x+" * 200 + "x\\]\n\\end{document}\n")
    compile_latex(tmp_path / "wide.tex", runs=1)
    assert "1 line(s) wider than the page" in capsys.readouterr().err


def test_latex_compiles_and_graphs_render(two_dof):
    assert (two_dof / "catalog.pdf").read_bytes().startswith(b"%PDF")
    assert b"<svg" in (two_dof / "graphs" / "g2s-2.svg").read_bytes()
    assert (two_dof / "graphs" / "g2s-2.pdf").read_bytes().startswith(b"%PDF")
    md = (two_dof / "index.md").read_text()
    assert "## g2s-2" in md and "![sketch of g2s-2](sketches/g2s-2.svg)" in md
    assert "rho1_1 = N2/N1" in md and "| g2s | g2s-2 | 2 |" in md
    tex = (two_dof / "catalog.tex").read_text()
    assert r"\rho_{1,1} &= \frac{N_{2}}{N_{1}}" in tex
    assert "Losing any one drive" in tex


def test_builds_are_byte_identical_for_any_jobs(tmp_path, two_dof):
    again = build_catalog(2, tmp_path / "again", jobs=2)
    assert digest(again) == digest(two_dof)


# The build in a child process announces each finished entry on stdout and then waits on its stdin: the
# parent reads the first announcement (a blocking readline, no polling) and interrupts the build at that
# point, midway by construction, with one entry written into the temporary folder and the rest to come.
MIDWAY_BUILD = """
import signal, sys
signal.signal(signal.SIGINT, signal.default_int_handler)  # a background shell starts children with SIGINT ignored
from synthesis.catalog import build_catalog
def on_entry(data):
    print(data["name"], flush=True)
    sys.stdin.readline()
build_catalog(2, sys.argv[1], pdf=False)
build_catalog(2, sys.argv[1], pdf=False, on_entry=on_entry)
"""


@pytest.mark.parametrize("stop", [signal.SIGINT, signal.SIGKILL], ids=["interrupted", "killed"])
def test_interrupted_run_leaves_the_earlier_catalog(tmp_path, stop):
    target = tmp_path / "cat"
    proc = subprocess.Popen([sys.executable, "-c", MIDWAY_BUILD, str(target)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        first = proc.stdout.readline().strip()
        # the first build is in place; the second one has written its first entry and waits
        before = digest(target)
        assert first == "g3-1" and "graphs/g3-1.svg" in before
        (midway,) = tmp_path.glob(".cat.*.tmp")
        assert sorted(p.name for p in (midway / "graphs").iterdir()) == ["g3-1.dot", "g3-1.svg"]
        assert ET.parse(midway / "graphs" / "g3-1.svg").getroot().tag.endswith("svg")
        assert not (midway / "catalog.json").exists()
        proc.send_signal(stop)
        assert proc.wait(timeout=120) != 0
    finally:
        proc.kill()
        proc.wait()
    assert digest(target) == before
    left = sorted(p.name for p in tmp_path.iterdir())
    if stop == signal.SIGINT:
        assert left == ["cat"]  # interrupted: the temporary folder is removed
    else:
        # killed outright: no clean-up can run, so at most the hidden temporary folder stays beside it
        (hidden,) = set(left) - {"cat"}
        assert "cat" in left and hidden.startswith(".cat.") and hidden.endswith(".tmp")


def test_user_templates_escape_tex_text(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "catalog.tex").write_text(
        "\\documentclass{article}\\begin{document}\n"
        "<< 'R&D: 100% of #1, a_b {x} ~^' | tex >>\n"
        "<% for e in entries %><< e.name|tex >>: << e.failsafe.note|tex >>\\par\n<% endfor %>"
        "\\end{document}\n"
    )
    out = build_catalog(2, tmp_path / "cat", templates=mine)
    tex = (out / "catalog.tex").read_text()
    assert r"R\&D: 100\% of \#1, a\_b \{x\} \textasciitilde{}\textasciicircum{}" in tex
    assert (out / "catalog.pdf").exists()
    assert (out / "index.md").read_text().startswith("# Admissible 2-DOF")  # the shipped one


def test_cli_catalog(tmp_path, capsys):
    assert main(["catalog", "--dof", "2", "--out", str(tmp_path / "c"), "--no-pdf", "--no-sketches"]) == 0
    assert not (tmp_path / "c" / "sketches").exists() and not (tmp_path / "c" / "catalog.pdf").exists()
    assert "4 entries" in capsys.readouterr().out
    with pytest.raises(SystemExit) as stop:
        main(["catalog", "--dof", "2"])
    assert stop.value.code == 2
    assert main(["catalog", "--dof", "0", "--out", str(tmp_path / "d")]) == 2
    assert main(["catalog", "--dof", "2", "--out", str(tmp_path / "d"), "--jobs", "0"]) == 2


@pytest.mark.slow
@pytest.mark.parametrize("dof", [2, 3])
def test_committed_catalogs_are_up_to_date(tmp_path, dof):
    fresh = build_catalog(dof, tmp_path / f"{dof}dof", jobs=2)
    committed = ROOT / "catalogs" / f"{dof}dof"
    assert digest(fresh) == digest(committed), f"catalogs/{dof}dof is stale: run bash scripts/main.sh"


def test_notebook_representations():
    from synthesis import basic_mechanism, pattern_from_name, torque_domain

    p = pattern_from_name("g2s-2")
    assert p._repr_latex_() == r"$\text{g2s-2}:\ \begin{bmatrix}\# & \# & 0 \\ \# & 0 & \#\end{bmatrix}$"
    from synthesis.sketch import Sketch  # the graph no longer draws itself (no mechanism -> sketch import)

    svg = Sketch(basic_mechanism(p))._repr_svg_()
    assert svg.startswith("<svg") and "A3" in svg
    tex = torque_domain([[40, -40, 0], [5, 0, -24]])._repr_latex_()
    assert tex.startswith(r"\begin{align*}") and r"\hat{\xi}_{1}" in tex and "%" not in tex


@pytest.mark.slow
@pytest.mark.parametrize("dof", [3, 4])
def test_no_line_of_the_committed_catalogs_is_too_wide(tmp_path, dof):
    # read pdflatex's own log: no overfull box (nothing is scaled down, so none may overflow)
    from synthesis.render.latex import overfull_boxes

    folder = ROOT / "catalogs" / f"{dof}dof"
    tex = tmp_path / "catalog.tex"
    tex.write_text((folder / "catalog.tex").read_text().replace("{graphs/", "{" + str(folder / "graphs") + "/"))
    compile_latex(tex, runs=1, keep_log=True)
    assert overfull_boxes((tmp_path / "catalog.log").read_text(errors="replace")) == []


@pytest.mark.slow
def test_committed_4dof_catalog_is_up_to_date(tmp_path):
    fresh = build_catalog(4, tmp_path / "4dof", jobs=2)
    assert digest(fresh) == digest(ROOT / "catalogs" / "4dof"), "catalogs/4dof is stale: run bash scripts/main.sh"


def test_4dof_boundary_lines_are_short_and_the_json_compact():
    data = json.loads((ROOT / "catalogs" / "4dof" / "catalog.json").read_text())
    lines = [len(b["expression"]) + len(b["lower"]) + len(b["upper"]) for e in data["entries"] for b in e["boundary"]]
    assert len(lines) == 4420 and max(lines) <= 160
    assert all(e["definitions_latex"].keys() == e["definitions"].keys() for e in data["entries"])
