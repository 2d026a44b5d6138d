"""``synthesis catalog``: content, schema, LaTeX, determinism, atomicity."""

import ast
import collections
import functools
import hashlib
import itertools
import json
import operator
import os
import random
import signal
import subprocess
import sys
import xml.etree.ElementTree as ET
from fractions import Fraction
from pathlib import Path

import jsonschema
import pytest
import sympy

from synthesis.catalog import build_catalog, catalog_schema
from synthesis.render.latex import compile_latex
from synthesis.cli import main

from identities import is_identity

ROOT = Path(__file__).resolve().parents[1]


def digest(folder: Path) -> dict[str, str]:
    """Every file's sha256 but the DuckDB index's (not byte-deterministic: an index rebuilt from the shards)."""
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*")) if p.is_file() and p.name != "catalog.duckdb"
    }


@pytest.fixture(scope="module")
def two_dof(tmp_path_factory):
    return build_catalog(2, tmp_path_factory.mktemp("c") / "2dof")


@pytest.fixture(scope="module")
def fresh_build(tmp_path_factory):
    """``fresh_build(n)``: a fresh build of the n-DOF catalog (jobs=2, once a module) and pdflatex's log of its
    catalog.tex, kept aside (the folder is the build's own: the log leaves it before it is renamed into place)."""
    import synthesis.catalog_build as catalog_build

    built = {}

    def build(dof: int) -> tuple[Path, str]:
        if dof not in built:
            home = tmp_path_factory.mktemp(f"fresh{dof}")
            compiled = []

            def compile_keeping_the_log(tex, **options):
                pdf = compile_latex(tex, keep_log=True, **options)
                os.replace(tex.with_suffix(".log"), home / "catalog.log")
                compiled.append(tex.name)
                return pdf

            with pytest.MonkeyPatch.context() as patch:
                patch.setattr(catalog_build, "compile_latex", compile_keeping_the_log)
                fresh = build_catalog(dof, home / f"{dof}dof", jobs=2)
            assert compiled == ["catalog.tex"]  # compiled once, by the build
            built[dof] = fresh, (home / "catalog.log").read_text(errors="replace")
        return built[dof]

    return build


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


def _evaluator(e: dict, teeth: dict):
    """Parse an entry's strings; substitute the definitions (each once, innermost first), then the teeth ``teeth``.

    A definition's value is its text with the values of the definitions it names and the tooth numbers
    put in, worked out once a call (with integer teeth, a number), so that a string costs one parse and
    one substitution; the texts are parsed once an entry.
    """
    names = {name: sympy.Symbol(name) for name in e["definitions"]}
    texts = _parsed(e)
    defs = {names[k]: texts(v) for k, v in e["definitions"].items()}
    given = {sympy.Symbol(str(s)): v for s, v in teeth.items()}
    values, open_ = {}, set()

    def value(name):
        if name not in values:
            assert name not in open_, "the definitions refer to each other in a cycle"
            open_.add(name)
            x = defs[name]
            values[name] = x.xreplace({s: value(s) for s in x.free_symbols & defs.keys()} | given)
            open_.discard(name)
        return values[name]

    def parse(text, values=None):
        x = texts(text)
        x = x.xreplace({s: value(s) for s in x.free_symbols & defs.keys()} | given)
        return x.xreplace(values) if values else x

    return parse


_PARSED: dict[int, tuple] = {}


def _parsed(e: dict):
    """sympify of an entry's strings with its definition names as symbols, memoised for the entry."""
    key = id(e)
    if key not in _PARSED or _PARSED[key][0] is not e:
        names = {name: sympy.Symbol(name) for name in e["definitions"]}
        _PARSED[key] = (e, functools.lru_cache(maxsize=None)(lambda text: sympy.sympify(text, locals=names)))
    return _PARSED[key][1]


class _Affine:
    """c·τ + c0 with exact (Fraction) coefficients: a boundary expression at given teeth, senses and limits.

    Only an affine form's operations exist: a sum, a multiple or quotient by a number, a product by a
    form without τ.  A product or quotient of two forms in τ, a power, Abs, sign or a comparison of one
    raise TypeError, so a string that evaluates to an _Affine is affine in τ identically, not at sample τ.
    """

    __slots__ = ("coefficients", "constant")

    def __init__(self, coefficients, constant):
        self.coefficients, self.constant = tuple(coefficients), constant

    @classmethod
    def unit(cls, r: int, n: int) -> "_Affine":
        return cls((Fraction(int(i == r)) for i in range(n)), Fraction(0))

    def _number(self):
        """The form's value when it holds no τ, else None."""
        return None if any(self.coefficients) else self.constant

    def __add__(self, other):
        if isinstance(other, _Affine):
            return _Affine(map(operator.add, self.coefficients, other.coefficients), self.constant + other.constant)
        if isinstance(other, Fraction):
            return _Affine(self.coefficients, self.constant + other)
        return NotImplemented

    __radd__ = __add__

    def __neg__(self):
        return _Affine((-x for x in self.coefficients), -self.constant)

    def __pos__(self):
        return self

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __mul__(self, other):
        if isinstance(other, _Affine):
            if other._number() is not None:
                return self * other._number()
            if self._number() is None:
                raise TypeError("a product of two forms in tau is not affine")
            return other * self._number()
        if isinstance(other, Fraction):
            return _Affine((x * other for x in self.coefficients), self.constant * other)
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, _Affine):
            if (other := other._number()) is None:
                raise TypeError("a quotient by a form in tau is not affine")
        if isinstance(other, Fraction):
            return self * (1 / other)
        return NotImplemented

    def __rtruediv__(self, other):
        if (x := self._number()) is None:
            raise TypeError("a quotient by a form in tau is not affine")
        return other / x


def _exact_sign(x: Fraction) -> Fraction:
    if not isinstance(x, Fraction):
        raise TypeError(f"sign of {x!r}")
    return Fraction((x > 0) - (x < 0))


def _exact_abs(x: Fraction) -> Fraction:
    if not isinstance(x, Fraction):
        raise TypeError(f"Abs of {x!r}")
    return abs(x)


_EXACT_GLOBALS = {"__builtins__": {}, "Fraction": Fraction, "Abs": _exact_abs, "sign": _exact_sign}
_EXACT_NODES = (ast.Expression, ast.BinOp, ast.UnaryOp, ast.Add, ast.Sub, ast.Mult, ast.Div, ast.Pow,
                ast.USub, ast.UAdd, ast.Call, ast.Name, ast.Load, ast.Constant)


class _IntegersAsFractions(ast.NodeTransformer):
    def visit_Constant(self, node):
        assert type(node.value) is int, node.value  # sympy prints a rational as p/q, never a float
        return ast.Call(ast.Name("Fraction", ast.Load()), [node], [])


@functools.lru_cache(maxsize=None)
def _compiled(text: str):
    """A sympy string (sums, products, quotients, integer powers, Abs, sign) as Python code in Fractions.

    sympy's printed form is Python's expression syntax with the same precedence; the integers are made
    Fractions, so that p/q is the exact rational p/q.
    """
    tree = ast.parse(text, mode="eval")
    assert all(isinstance(node, _EXACT_NODES) for node in ast.walk(tree)), text
    assert all(node.func.id in ("Abs", "sign") for node in ast.walk(tree) if isinstance(node, ast.Call)), text
    return compile(ast.fix_missing_locations(_IntegersAsFractions().visit(tree)), "<catalog string>", "eval")


def _exact_evaluator(e: dict, teeth: dict):
    """The value of an entry's string at integer teeth, exactly (Fractions): its names' definitions worked
    out once a call each (innermost first, a cycle refused), then ``values`` (senses, limits, τ) put in."""
    definitions = e["definitions"]
    open_ = set()

    class Names(dict):
        def __missing__(self, name):
            if name not in definitions:
                raise KeyError(name)
            assert name not in open_, "the definitions refer to each other in a cycle"
            open_.add(name)
            self[name] = eval(_compiled(definitions[name]), _EXACT_GLOBALS, self)
            open_.discard(name)
            return self[name]

    names = Names((str(s), Fraction(v)) for s, v in teeth.items())

    def value(text, values=None):
        return eval(_compiled(text), _EXACT_GLOBALS, collections.ChainMap(values, names) if values else names)

    return value


def _det(rows: list) -> Fraction:
    """The determinant by Laplace expansion along the first row (Fractions; the minors here are at most 4 x 4)."""
    if not rows:
        return Fraction(1)
    return sum((-1) ** c * x * _det([row[:c] + row[c + 1:] for row in rows[1:]])
               for c, x in enumerate(rows[0]) if x)


def _tooth_names(e: dict) -> list[str]:
    """The tooth numbers A(N) holds, sorted by name."""
    return sorted({node.id for row in e["structure_matrix"] for x in row
                   for node in ast.walk(ast.parse(x, mode="eval")) if isinstance(node, ast.Name)})


def _check_entry(e: dict, rnd: random.Random, draws: int = 2) -> int:
    """The boundary of one k = n + 1 entry at random tooth numbers and limits, exactly, two ways.

    Eq. 23 from A(N) itself (cofactors c of the columns kept, bounds σ_i (c·A_i) ξ̂_i and
    σ_j (c·A_j) ξ̂_j) and the corner images A diag(σ) ξ of the drive box (each inequality
    holds at every corner and is tight at one); the names substituted back repeatedly.
    Every string is evaluated exactly (Fractions, :func:`_exact_evaluator`), the expression as an
    affine form in τ (:class:`_Affine`), so that its coefficients and affinity hold identically in τ.
    Returns the number of inequalities checked."""
    n, k = len(e["structure_matrix"]), len(e["structure_matrix"][0])
    symbols = _tooth_names(e)
    taus = {f"tau{r}": _Affine.unit(r - 1, n) for r in range(1, n + 1)}
    checked = 0
    for _ in range(draws):
        teeth = {s: rnd.randint(10, 120) for s in symbols}
        value = _exact_evaluator(e, teeth)
        An = [[value(x) for x in row] for row in e["structure_matrix"]]
        mu = [value(m) for m in e["null_vector"]]
        assert all(sum(a * m for a, m in zip(row, mu)) == 0 for row in An)
        if any(m == 0 for m in mu):
            continue
        senses = [_exact_sign(m) for m in mu]
        assert [value(x) for x in e["senses"]] == senses
        limits = [Fraction(rnd.randint(1, 9)) for _ in range(k)]
        values = {f"sigma{j}": s for j, s in enumerate(senses, 1)} | {f"xi{j}": v for j, v in enumerate(limits, 1)}
        # the corners A diag(σ) (b∘ξ̂) of the drive box's image, b in {0, 1}^k: sums of the columns σ_c ξ̂_c A_c
        columns = [[row[c] * senses[c] * limits[c] for row in An] for c in range(k)]
        corners = list(itertools.product((0, 1), repeat=k))
        for q in e["boundary"]:
            i, j = q["omitted"]
            keep = [c for c in range(k) if c not in (i - 1, j - 1)]
            c = [(-1) ** r * _det([[An[x][y] for y in keep] for x in range(n) if x != r]) for r in range(n)]
            assert [value(x) for x in q["normal"]] == c, (e["name"], q["omitted"])
            expr = value(q["expression"], values | taus)
            assert isinstance(expr, _Affine), (e["name"], q["expression"])  # affine in τ, identically
            coefficients, constant = list(expr.coefficients), expr.constant
            s = next(x / y for x, y in zip(coefficients, c) if y)
            assert s in (1, -1) and coefficients == [s * y for y in c]
            a = senses[i - 1] * sum(x * row[i - 1] for x, row in zip(c, An)) * limits[i - 1]
            b = senses[j - 1] * sum(x * row[j - 1] for x, row in zip(c, An)) * limits[j - 1]
            lower, upper = (value(q[key], values) for key in ("lower", "upper"))
            assert (lower, upper) == (min(s * a, s * b), max(s * a, s * b)), (e["name"], q["omitted"])
            # expr is c·τ + its constant (an _Affine), so its value at a corner Σ_c b_c σ_c ξ̂_c A_c is
            # Σ_c b_c (c·σ_c ξ̂_c A_c) + the constant
            along = [sum(x * y for x, y in zip(coefficients, column)) for column in columns]
            at = [sum(w for w, bit in zip(along, b) if bit) + constant for b in corners]
            assert (min(at), max(at)) == (lower, upper), (e["name"], q["expression"])
            checked += 1
    return checked


def test_symbolic_boundary_agrees_with_eq_23_and_the_corner_images(two_dof):
    data = json.loads((two_dof / "catalog.json").read_text())
    rnd = random.Random(7)
    assert sum(_check_entry(e, rnd, draws=4) for e in data["entries"]) >= 4 * 3 * 3


@pytest.mark.slow
@pytest.mark.parametrize("dof, part", [(3, 0), (4, 0), (4, 1), (4, 2), (4, 3)])
def test_every_bound_of_the_committed_catalogs_substitutes_back(dof, part):
    # every bound of the committed 3- and 4-DOF catalogs, two random draws of teeth each; the 4-DOF
    # entries in four interleaved parts, so that the workers share them
    data = json.loads((ROOT / "catalogs" / f"{dof}dof" / "catalog.json").read_text())
    entries = data["entries"][part::4 if dof == 4 else 1]
    rnd = random.Random(10 * dof + part)
    checked = sum(_check_entry(e, rnd) for e in entries)
    assert checked >= 1.5 * sum(len(e["boundary"]) for e in entries)
    papers = [q for e in data["entries"] for q in e["boundary"] if "sigma" in q["expression"]]
    assert papers and not any("Min" in q["lower"] or "Max" in q["upper"] for e in data["entries"] for q in e["boundary"])
    assert any("Abs(" in q["upper"] for q in papers)  # a minor of unknown sign bounds by its size


@pytest.mark.parametrize("n", [2, 3, pytest.param(4, marks=pytest.mark.slow)])
def test_random_entries_substitute_back_to_the_minors_of_a_n(n):
    # symbolically: every definition, substituted repeatedly, is a minor of A(N) (sympy's
    # own det), the maximal minors among them written by cofactors; then Eq. 23 numerically
    from synthesis.catalog import catalog_entry
    from synthesis.patterns import admissible_patterns

    rnd = random.Random(100 + n)
    patterns = list(admissible_patterns(n))
    for pattern in rnd.sample(patterns, min(len(patterns), 3 if n == 4 else 5)):
        e = catalog_entry(pattern)["data"]
        A = sympy.Matrix([[sympy.sympify(x) for x in row] for row in e["structure_matrix"]])
        k = A.cols
        parse = _evaluator(e, {})
        for j, m in enumerate(e["null_vector"]):
            expected = A[:, [c for c in range(k) if c != j]].det(method="berkowitz")
            assert is_identity(parse(m), (-1) ** j * expected) or is_identity(parse(m), -(-1) ** j * expected)
        for q in e["boundary"]:
            keep = [c for c in range(k) if c + 1 not in q["omitted"]]
            for r, x in enumerate(q["normal"]):
                minor = A[[y for y in range(n) if y != r], keep].det(method="berkowitz")
                assert is_identity(parse(x), (-1) ** r * minor)
        assert _check_entry(e, rnd) > 0


def test_k_above_n_plus_1_entries_hold_every_facet(tmp_path):
    # k = n + 2: the facets in the basic mechanism's senses, checked at the corner images
    from synthesis.catalog import catalog_entry
    from synthesis.patterns import admissible_patterns

    rnd = random.Random(5)
    for pattern in rnd.sample(list(admissible_patterns(2, 4)), 3):
        e = catalog_entry(pattern)["data"]
        A = sympy.Matrix([[sympy.sympify(x) for x in row] for row in e["structure_matrix"]])
        teeth = {s: rnd.randint(10, 120) for s in A.free_symbols}
        parse = _evaluator(e, teeth)
        limits = [rnd.randint(1, 9) for _ in range(A.cols)]
        values = {sympy.Symbol(f"xi{j}"): v for j, v in enumerate(limits, 1)}
        corners = [A.xreplace(teeth) * sympy.Matrix([v if bit else 0 for bit, v in zip(bits, limits)])
                   for bits in itertools.product((0, 1), repeat=A.cols)]
        taus = sympy.symbols(f"tau1:{A.rows + 1}")
        for q in e["boundary"]:
            expr = parse(q["expression"])
            at = [expr.xreplace(dict(zip(taus, corner))) for corner in corners]
            assert (min(at), max(at)) == (parse(q["lower"], values), parse(q["upper"], values))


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
# point, midway by construction, with its first shard written into the shard folder and the rest to come.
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
@pytest.mark.slow
def test_interrupted_run_leaves_the_earlier_catalog(tmp_path, stop):
    target = tmp_path / "cat"
    proc = subprocess.Popen([sys.executable, "-c", MIDWAY_BUILD, str(target)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        first = proc.stdout.readline().strip()
        # the first build is in place; the second one has finished its first shard (family g3) and waits
        before = digest(target)
        assert first == "g3-1" and "graphs/g3-1.svg" in before
        assert sorted(p.name for p in (tmp_path / ".cat.shards").iterdir()) == ["00001-g3-1.parquet", "plan.json"]
        proc.send_signal(stop)
        assert proc.wait(timeout=120) != 0
    finally:
        proc.kill()
        proc.wait()
    assert digest(target) == before
    # interrupted or killed, the catalog is as it was and the finished shard is kept for --resume
    assert sorted(p.name for p in tmp_path.iterdir()) == [".cat.shards", "cat"]
    assert sorted(p.name for p in (tmp_path / ".cat.shards").iterdir()) == ["00001-g3-1.parquet", "plan.json"]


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
@pytest.mark.parametrize("dof", [2])
def test_committed_catalogs_are_up_to_date(fresh_build, dof):
    # catalogs/3dof and catalogs/4dof: their staleness is the first check of
    # test_no_line_of_the_committed_catalogs_is_too_wide[3, 4] (the same fresh build and digest, made once)
    fresh, _ = fresh_build(dof)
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
def test_no_line_of_the_committed_catalogs_is_too_wide(fresh_build, dof):
    # a fresh build equals the committed folder (the one staleness check of catalogs/3dof and catalogs/4dof), and
    # read pdflatex's own log: no overfull box (nothing is scaled down, so none may overflow); the log of the
    # one pass a fresh build makes of the same catalog.tex, graphs and templates as the committed folder's
    from synthesis.render.latex import overfull_boxes

    fresh, log = fresh_build(dof)
    committed = ROOT / "catalogs" / f"{dof}dof"
    assert digest(fresh) == digest(committed), f"catalogs/{dof}dof is stale: run bash scripts/main.sh"
    assert "Output written on catalog.pdf" in log  # the pass ran to its end
    assert overfull_boxes(log) == []


def test_4dof_catalog_json_is_under_3_mb_with_short_boundary_lines():
    path = ROOT / "catalogs" / "4dof" / "catalog.json"
    assert path.stat().st_size < 3_000_000
    data = json.loads(path.read_text())
    lines = [len(b["expression"]) + len(b["lower"]) + len(b["upper"]) for e in data["entries"] for b in e["boundary"]]
    assert len(lines) == 4420 and max(lines) <= 160


@pytest.mark.parametrize("dof", [2, 3, 4])
def test_names_latex_gives_the_latex_of_every_name(dof):
    # read back: the catalog's [pattern, template] rules give each name the LaTeX of
    # minors.name_latex, the one the LaTeX keys use; no entry needs its own
    import re

    from synthesis.minors import name_latex

    data = json.loads((ROOT / "catalogs" / f"{dof}dof" / "catalog.json").read_text())

    def by_rules(name):
        for pattern, template in data["names_latex"]:
            m = re.fullmatch(pattern, name)
            if m:
                return re.sub(r"\$(\d)", lambda g: m.group(int(g.group(1))), template)

    for e in data["entries"]:
        assert e["definitions_latex"] == {}
        tex = " ".join([e["structure_matrix_ratios_latex"]] + [q[k] for q in e["boundary"] for k in
                                                              ("expression_latex", "lower_latex", "upper_latex")])
        for name in e["definitions"]:
            assert by_rules(name) == name_latex(sympy.Symbol(name)), name
            assert by_rules(name) in tex or name.startswith("D"), (e["name"], name)  # a D may appear only in a definition


def test_signs_of_the_named_minors_hold_at_random_positive_ratios():
    # MinorForm.signs (from the coefficients) against sampling: a minor said positive or
    # negative has that sign at random positive ratios; one said unknown takes both signs
    # or is at least not of one sign in all its coefficients
    from synthesis.construction import basic_mechanism
    from synthesis.kinematics import structure_matrix, structure_matrix_ratios
    from synthesis.minors import minor_form
    from synthesis.patterns import admissible_patterns

    rnd = random.Random(11)
    seen = set()
    for pattern in rnd.sample(list(admissible_patterns(3)), 8):
        m = basic_mechanism(pattern)
        form = minor_form(structure_matrix_ratios(m, structure_matrix(m)))
        assert form.signs.keys() == form.definitions.keys()
        for name, x in form.definitions.items():
            values = [x.xreplace({s: sympy.Rational(rnd.randint(1, 60), rnd.randint(1, 60)) for s in x.free_symbols})
                      for _ in range(40)]
            signs = {sympy.sign(v) for v in values} - {0}
            if form.signs[name] is not None:
                assert signs == {form.signs[name]}, name
            else:
                coefficients = sympy.Poly(sympy.expand(x), *sorted(x.free_symbols, key=str)).coeffs()
                assert {sympy.sign(c) for c in coefficients} == {1, -1}
            seen.add(form.signs[name])
    assert {1, None} <= seen
