"""synthesis.io and output hygiene: exact reading, atomic files, folders the tool may replace."""

import json
import os
import shutil
from pathlib import Path

import pytest
import sympy

from synthesis.cli import main
from synthesis.io import (MANIFEST, InputError, atomic_directory, atomic_open, atomic_write, check_output_folder,
                          parse_json, parse_matrix, parse_number)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "experimental-arm.toml"


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    return err


# reading numbers -------------------------------------------------------------

@pytest.mark.parametrize("text", ["[NaN]", "[[1, Infinity]]", "[-Infinity, 2]", '{"a": [NaN]}'])
def test_json_non_finite_constants_are_input_errors(text):
    with pytest.raises(InputError, match="not a finite number"):
        parse_json(text, "--box")


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf"), "oo", "-oo", "zoo", "nan", "1/0",
                                   sympy.oo, "N1 + oo"])
def test_non_finite_numbers_are_input_errors(value):
    with pytest.raises(InputError, match="finite"):
        parse_number(value, "box entry 1")


def test_huge_and_tiny_numbers_stay_exact():
    assert parse_json("[1e300, 1e-300]") == [sympy.Integer(10) ** 300, sympy.Rational(1, 10 ** 300)]
    assert parse_matrix("[[123456789012345678901234567890]]")[0, 0] == 123456789012345678901234567890


def test_deep_nesting_is_an_input_error():
    with pytest.raises(InputError, match="nested too deeply"):
        parse_json("[" * 100000 + "]" * 100000, "--matrix")


def test_matrix_with_nan_through_the_cli_is_one_line(capsys):
    assert main(["statics", "--matrix", "[[1, NaN, 0], [1, 0, 1]]"]) == 2
    assert "NaN is not a finite number" in one_line_error(capsys)


# atomic files ----------------------------------------------------------------

def test_atomic_open_failing_midway_leaves_no_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    with pytest.raises(RuntimeError):
        with atomic_open(target) as fh:
            fh.write("half of the result")
            raise RuntimeError("disk full")
    assert list(tmp_path.iterdir()) == []


def test_atomic_open_failing_midway_keeps_the_earlier_file(tmp_path):
    target = atomic_write(tmp_path / "out.txt", "earlier")
    with pytest.raises(KeyboardInterrupt):
        with atomic_open(target) as fh:
            fh.write("later")
            raise KeyboardInterrupt
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"] and target.read_text() == "earlier"


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_files_honour_the_umask(tmp_path, mask, mode):
    old = os.umask(mask)
    try:
        assert main(["enumerate", "--dof", "2", "--out", str(tmp_path / "e.txt")]) == 0
        written = atomic_write(tmp_path / "b.bin", b"\x00")
    finally:
        os.umask(old)
    assert (tmp_path / "e.txt").stat().st_mode & 0o777 == mode
    assert written.stat().st_mode & 0o777 == mode
    assert "g2s-2" in (tmp_path / "e.txt").read_text()


@pytest.mark.parametrize("out", ["/proc/nope/x.txt", "/proc/version/x.txt"])
def test_unwritable_out_file_is_one_line_and_status_2(capsys, out):
    assert main(["enumerate", "--dof", "2", "--out", out]) == 2
    assert "cannot write /proc" in one_line_error(capsys)


def test_out_file_that_is_a_folder_is_refused_and_kept(tmp_path, capsys):
    (tmp_path / "d").mkdir()
    assert main(["enumerate", "--dof", "2", "--out", str(tmp_path / "d")]) == 2
    assert "it is a folder" in one_line_error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"] and (tmp_path / "d").is_dir()


# folders -----------------------------------------------------------------------

def test_manifest_lists_every_file_written(tmp_path):
    with atomic_directory(tmp_path / "out") as tmp:
        (tmp / "sub").mkdir()
        (tmp / "sub" / "b.txt").write_text("b")
        (tmp / "a.txt").write_text("a")
    manifest = json.loads((tmp_path / "out" / MANIFEST).read_text())
    assert manifest == {"tool": "synthesis", "files": ["a.txt", "sub/b.txt"]}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_own_folder_is_replaced_whole_and_others_refused(tmp_path):
    out = tmp_path / "out"
    for content in ("first", "second"):
        with atomic_directory(out) as tmp:
            (tmp / f"{content}.txt").write_text(content)
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "second.txt"]
    (out / "notes.txt").write_text("mine")  # a user's file inside the tool's folder
    with pytest.raises(InputError, match=r"holds files synthesis did not write \(notes.txt\)"):
        with atomic_directory(out) as tmp:
            raise AssertionError("the block must not run")
    assert (out / "notes.txt").read_text() == "mine"
    with atomic_directory(out, force=True) as tmp:
        (tmp / "third.txt").write_text("third")
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "third.txt"]


@pytest.mark.parametrize("manifest", [None, "not json", '{"tool": "other", "files": []}', '{"files": 3}'])
def test_folder_without_a_valid_manifest_is_refused(tmp_path, manifest):
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / "x.txt").write_text("x")
    if manifest is not None:
        (tmp_path / "d" / MANIFEST).write_text(manifest)
    with pytest.raises(InputError, match="not a folder synthesis wrote"):
        check_output_folder(tmp_path / "d")


def test_failed_build_leaves_the_earlier_folder_and_nothing_else(tmp_path):
    out = tmp_path / "out"
    with atomic_directory(out) as tmp:
        (tmp / "a.txt").write_text("a")
    with pytest.raises(RuntimeError):
        with atomic_directory(out) as tmp:
            (tmp / "b.txt").write_text("b")
            raise RuntimeError("pdflatex failed")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    assert sorted(p.name for p in out.iterdir()) == [MANIFEST, "a.txt"]


def test_catalog_refuses_a_users_folder(tmp_path, capsys):
    d = tmp_path / "d"
    d.mkdir()
    (d / "notes.txt").write_text("x\n")
    assert main(["catalog", "--dof", "2", "--out", str(d), "--no-pdf", "--no-sketches"]) == 2
    assert "not a folder synthesis wrote" in one_line_error(capsys)
    assert [p.name for p in d.iterdir()] == ["notes.txt"] and (d / "notes.txt").read_text() == "x\n"
    assert main(["catalog", "--dof", "2", "--out", str(d), "--no-pdf", "--no-sketches", "--force"]) == 0
    assert json.loads((d / "catalog.json").read_text())["count"] == 4 and not (d / "notes.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


def test_catalog_replaces_its_own_folder(tmp_path, capsys):
    d = tmp_path / "d"
    for dof, count in ((2, 4), (1, 1)):
        assert main(["catalog", "--dof", str(dof), "--out", str(d), "--no-pdf", "--no-sketches"]) == 0
        assert json.loads((d / "catalog.json").read_text())["count"] == count
    assert not any(p.name.startswith("g3") for p in (d / "graphs").iterdir())  # nothing of the 2-DOF run is left
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


@pytest.mark.slow
def test_report_refuses_to_turn_a_file_into_a_folder(tmp_path, capsys):
    f = tmp_path / "f"
    f.write_text("x\n")
    assert main(["report", str(EXAMPLE), "--out", str(f), "--no-pdf"]) == 2
    assert "is a file" in one_line_error(capsys)
    assert f.read_text() == "x\n"
    assert main(["report", str(EXAMPLE), "--out", str(f), "--no-pdf", "--force"]) == 0
    assert "Null vector: [75, 75, 16]" in (f / "report.md").read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f"]


@pytest.mark.slow
def test_design_without_pdfs_writes_the_rest_of_its_folder(tmp_path, capsys):
    """``design --out DIR --no-pdf``, as ``report`` and ``catalog`` take it: the LaTeX sources, no PDF compiled
    from them (pdflatex is installed, so the default would have compiled designs.pdf and report.pdf)."""
    assert shutil.which("pdflatex"), "pdflatex is installed by scripts/setup.sh"
    requirement = tmp_path / "r.toml"
    requirement.write_text('dof = 1\ndrives = 2\n\n[requirements]\nbox = [10]\njoint_speed = [1]\n\n[motor]\n'
                           'max_speed = 50\n\n[gears]\nteeth = "10..40"\nmax_stages = 2\n')
    out = tmp_path / "d"
    assert main(["design", str(requirement), "--top", "1", "--jobs", "1", "--out", str(out), "--no-pdf"]) == 0
    capsys.readouterr()
    names = {p.name for p in out.iterdir()}
    report = next(out.glob("01-*-report"))
    assert {"designs.md", "designs.tex", "design.json", "pareto.svg", report.name} <= names
    assert "designs.pdf" not in names
    assert (report / "report.tex").is_file() and not (report / "report.pdf").exists()


def test_force_keeps_the_users_folder_when_the_build_fails(tmp_path, capsys):
    d = tmp_path / "d"
    d.mkdir()
    (d / "notes.txt").write_text("x\n")
    assert main(["catalog", "--dof", "0", "--out", str(d), "--force"]) == 2
    one_line_error(capsys)
    assert [p.name for p in d.iterdir()] == ["notes.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d"]


@pytest.mark.slow
def test_catalog_into_the_current_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for _ in range(2):  # an empty folder, then the tool's own
        assert main(["catalog", "--dof", "2", "--out", ".", "--no-pdf", "--no-sketches"]) == 0
        assert json.loads(Path("catalog.json").read_text())["count"] == 4
        assert sorted(p.name for p in tmp_path.iterdir()) == [MANIFEST, "browser", "catalog.duckdb", "catalog.json",
                                                               "catalog.tex", "graphs", "index.html", "index.md", "store"]
    Path("notes.txt").write_text("x")
    assert main(["catalog", "--dof", "2", "--out", ".", "--no-pdf", "--no-sketches"]) == 2
    assert "notes.txt" in one_line_error(capsys)
    assert Path("notes.txt").read_text() == "x"


def test_version(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    out = capsys.readouterr().out.split()
    assert out[0] == "synthesis" and out[1].count(".") == 2


# printing in natural order -------------------------------------------------------

from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from synthesis.io import exact_str, latex  # noqa: E402

N = sympy.symbols("N1:25")


def test_products_print_in_natural_order():
    N9, N11, N2, N12 = N[8], N[10], N[1], N[11]
    assert exact_str(N11 * N9) == "N9*N11" and str(N11 * N9) == "N11*N9"
    assert exact_str(-N12 * N2 / (N11 * N9)) == "-N2*N12/(N9*N11)"
    assert latex(sympy.Matrix([[N11 * N9 / 25, 0]]), mat_str="bmatrix", mat_delim="") == \
        r"\begin{bmatrix}\frac{N_{9} N_{11}}{25} & 0\end{bmatrix}"


products = st.builds(
    lambda c, ups, downs: sympy.Rational(*c) * sympy.Mul(*[N[i] for i in ups]) / sympy.Mul(*[N[i] for i in downs]),
    st.tuples(st.integers(-50, 50).filter(bool), st.integers(1, 30)),
    st.lists(st.integers(0, 23), max_size=4), st.lists(st.integers(0, 23), max_size=4),
)


@settings(max_examples=60, deadline=None)
@given(terms=st.lists(products, min_size=1, max_size=3))
def test_natural_order_reads_back_and_each_product_is_sorted(terms):
    expr = sympy.Add(*terms)
    text = exact_str(expr)
    assert sympy.sympify(text) == expr  # the string is the same expression
    for product in text.replace("(", " ").replace(")", " ").replace("+", " ").replace("-", " ").replace("/", " ").split():
        numbers = [int(f[1:].split("**")[0]) for f in product.split("*") if f.startswith("N")]
        assert numbers == sorted(numbers), (text, product)


# sums of monomials: the terms keep sympy's order, only the factors are reordered ----------------------------

SYMBOLS = N[:12] + sympy.symbols("rho1_1 rho1_2 rho2_10 rho10_1 a b")
monomials = st.builds(
    lambda c, factors: c * sympy.Mul(*[SYMBOLS[i] ** e for i, e in factors]),
    st.integers(-6, 6).filter(bool), st.lists(st.tuples(st.integers(0, len(SYMBOLS) - 1), st.integers(1, 3)),
                                              min_size=1, max_size=5),
)


def _terms(text: str, plus: str, minus: str) -> list[tuple[str, list[str]]]:
    """(sign, sorted factors) of each term of a printed sum of monomials."""
    text = text if text.startswith("-") else "+" + text
    out = []
    for chunk in text.replace(minus, "\0-").replace(plus, "\0+").split("\0"):
        chunk = chunk.strip()
        if chunk:
            sign, body = chunk[0], chunk[1:].strip()
            out.append((sign, sorted(body.replace("*", " ").replace("\\cdot", " ").split())))
    return out


@settings(max_examples=80, deadline=None)
@given(terms=st.lists(monomials, min_size=2, max_size=8))
def test_sums_of_monomials_keep_sympys_term_order(terms):
    expr = sympy.Add(*terms)
    text = exact_str(expr)
    assert sympy.sympify(text, locals={str(s): s for s in SYMBOLS}) == expr
    # sympy's own printers order the terms themselves (as_ordered_terms); the natural
    # printers order them faster, and must agree term by term
    assert _terms(text.replace("**", "^"), " + ", " - ") == _terms(str(expr).replace("**", "^"), " + ", " - ")
    assert _terms(latex(expr), " + ", " - ") == _terms(sympy.latex(expr), " + ", " - ")


TRICKY = ["2", "x_{1}", r"\frac{1}{2}", r"\alpha", "N_{11}", "3a", r"\hat\xi_2"]


@settings(max_examples=80, deadline=None)
@given(picks=st.lists(st.tuples(st.integers(0, len(SYMBOLS) - 1), st.sampled_from([None, *TRICKY])), min_size=2,
                      max_size=6, unique_by=lambda p: p[0]), negative=st.booleans())
@pytest.mark.slow
def test_products_of_symbols_print_as_sympys_unevaluated_products(picks, negative):
    from synthesis.io import natural_key
    factors = [SYMBOLS[i] for i, _ in picks]
    names = {SYMBOLS[i]: name for i, name in picks if name is not None}
    expr = (-1 if negative else 1) * sympy.Mul(*factors)
    # sympy's own printers on the product in natural order, unevaluated
    ordered = sympy.Mul(*([-1] if negative else []), *sorted(factors, key=natural_key), evaluate=False)
    assert exact_str(expr) == sympy.sstr(ordered, order="none")
    assert latex(expr, symbol_names=names) == sympy.latex(ordered, order="none", symbol_names=names)
