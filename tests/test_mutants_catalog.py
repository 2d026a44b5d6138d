"""Catalog entries of 1- and 2-DOF patterns against hand derivations and second methods (issue 26, mutation runs).

The expectations come from outside synthesis.catalog:

- by hand from the seed paper: the 1-DOF train of Fig. 1 (two motors in opposition,
  −ξ̂₂ ≤ τ₁ ≤ ξ̂₁), and the basic mechanisms of Table 1 (A in stage ratios, its null vector
  μ_j = (−1)^(j+1) |A_j| turned so that μ₁ > 0 (DESIGN §4), the motor senses of Eq. 17 and
  the facets of Eq. 23 worked out on paper from the cofactor normal of each pair of drives);
- by a second method: each entry's strings read back with sympy at random tooth numbers,
  the null vector checked by A·μ = 0 and its signs read off the numbers, each bound checked
  against the joint torques A·diag(σ)·ξ at every corner of the drive box (a linear function
  on a box takes its extremes at corners) and at random interior drive torques, the
  fail-safe flags by sympy's rank and null space of the remaining columns;
- the LaTeX keys read back by a small reader written here (names of DESIGN §9) and
  compared with the entry's own sympy strings.

Each docstring names the wrong answers (mutants) it catches.
"""

from __future__ import annotations

import itertools
import random
import re

import jsonschema
import pytest
import sympy
from sympy.parsing.sympy_parser import parse_expr

from synthesis import catalog
from synthesis.catalog import catalog_entry, catalog_schema, least_coupled, names_latex
from synthesis.minors import name_latex
from synthesis.patterns import admissible_patterns

RHO = sympy.symbols("rho1_1 rho2_1")
TAU = sympy.symbols("tau1:4")
XI = sympy.symbols("xi1:5")


def entries(n: int, k: int | None = None, names=None) -> dict[str, dict]:
    """The catalog entries (``catalog_entry``) of the admissible n-DOF patterns with k drives, by name
    (those of ``names`` only, when given)."""
    return {p.name: catalog_entry(p) for p in admissible_patterns(n, k) if names is None or p.name in names}


def reader(e: dict):
    """Read an entry's sympy string in tooth numbers: its definitions substituted until none is left."""
    defs = {sympy.Symbol(k): sympy.sympify(v) for k, v in e["definitions"].items()}

    def read(text: str) -> sympy.Expr:
        x = sympy.sympify(text)
        while x.free_symbols & defs.keys():
            x = x.xreplace(defs)
        return x

    return read


def matrix(rows: list[list[str]], read=sympy.sympify) -> sympy.Matrix:
    return sympy.Matrix([[read(x) for x in row] for row in rows])


def random_teeth(symbols, rnd: random.Random) -> dict:
    return {s: sympy.Integer(rnd.randint(11, 97)) for s in symbols}


def corners(A: sympy.Matrix, limits: list) -> list[sympy.Matrix]:
    """A·ξ at every corner of the box 0 ≤ ξ ≤ ξ̂ (brute force, 2^k corners)."""
    return [A * sympy.Matrix([v if bit else 0 for bit, v in zip(bits, limits)])
            for bits in itertools.product((0, 1), repeat=A.cols)]


def canonical(inequality: tuple) -> tuple:
    """(lower, expression, upper) turned so that the expression's first τ coefficient is positive."""
    lower, expression, upper = (sympy.expand(x) for x in inequality)
    first = next(expression.coeff(t) for t in TAU if expression.coeff(t) != 0)
    return (lower, expression, upper) if first > 0 else (-upper, -expression, -lower)


# --- a reader of the catalog's LaTeX (DESIGN §9 names: ρ_{j,s}, Δ, ξ̂_j, τ_j, σ_j) ----------------

_TEX = [
    (r"\\hat\{?\\xi\}?_\{?(\d+)\}?", r" xi\1 "),
    (r"\\tau_\{?(\d+)\}?", r" tau\1 "),
    (r"\\sigma_\{?(\d+)\}?", r" sigma\1 "),
    (r"\\rho_\{(\d+),(\d+)\}", r" rho\1_\2 "),
    (r"\\Delta\^\{\((\d+)\)\}_\{?(\d+)\}?", r" M\1_\2 "),
    (r"\\Delta_\{?(\d+)\}?", r" D\1 "),
    (r"N_\{(\d+)\}", r" N\1 "),
    (r"\\frac\{([^{}]*)\}\{([^{}]*)\}", r" ((\1)/(\2)) "),
    (r"\\min\\left\(", " Min( "), (r"\\max\\left\(", " Max( "), (r"\\min\(", " Min( "), (r"\\max\(", " Max( "),
    (r"\\left\(", " ( "), (r"\\right\)", " ) "), (r"\\cdot", " * "),
]
_TOKEN = re.compile(r"Abs\(|Min\(|Max\(|[A-Za-z]+\d*(?:_\d+)?|\d+|[-+*/(),]")


def read_tex(tex: str) -> sympy.Expr:
    """A catalog LaTeX formula as sympy: names back to identifiers, |x| to Abs, juxtaposition to a product."""
    for pattern, replacement in _TEX:
        tex = re.sub(pattern, replacement, tex)
    parts = tex.split("|")
    tex = "".join(p + ("" if i == len(parts) - 1 else " Abs( " if i % 2 == 0 else " ) ") for i, p in enumerate(parts))
    leftover = re.sub(_TOKEN, "", tex).strip()
    assert leftover == "", f"unread LaTeX {leftover!r}"
    out, previous = [], None
    for token in _TOKEN.findall(tex):
        ends = previous is not None and (previous[-1].isalnum() or previous == ")")
        starts = token[0].isalnum() or token.endswith("(")
        out.append(("*" if ends and starts else "") + token)
        previous = token
    return parse_expr(" ".join(out), local_dict={"Min": sympy.Min, "Max": sympy.Max, "Abs": sympy.Abs})


def read_bmatrix(tex: str) -> sympy.Matrix:
    body = re.fullmatch(r"\\begin\{bmatrix\}(.*)\\end\{bmatrix\}", tex).group(1)
    return sympy.Matrix([[read_tex(cell) for cell in row.split("&")] for row in body.split("\\\\")])


def plain(text: str) -> sympy.Expr:
    """An entry's sympy string with D_14 written D14 (the one Δ name the LaTeX reader gives back)."""
    return sympy.sympify(re.sub(r"\bD_(\d+)", r"D\1", text))


# --- 1 DOF: Fig. 1 ------------------------------------------------------------------------------

def test_one_dof_entry_is_the_opposed_pair_of_fig_1():
    """g2-1, two motors on one joint (Fig. 1, Eq. 1–3), by hand: A = [1 1], μ = (1, −1) (A·μ = 0,
    first entry positive), senses (+1, −1), one plane: −ξ̂₂ ≤ τ₁ ≤ ξ̂₁; no gear wheel, no motor on a
    moving link; losing either drive keeps τ reachable and loses backlash control.  Catches μ not
    turned by the first-sign rule, senses not read from μ, bounds swapped or of the wrong drive,
    the two counts off and the fail-safe flags negated."""
    (e,) = [x["data"] for x in entries(1).values()]
    assert (e["name"], e["index"], e["pattern"]) == ("g2-1", 1, [[1, 1]])
    assert matrix(e["structure_matrix"]) == sympy.Matrix([[1, 1]])
    assert [sympy.sympify(m) for m in e["null_vector"]] == [1, -1]
    assert e["null_vector_signs"] == ["+", "-"] and e["senses"] == ["1", "-1"] and e["senses_latex"] == ["1", "-1"]
    (q,) = e["boundary"]
    assert q["omitted"] == [1, 2] and q["normal"] == ["1"]
    assert (plain(q["lower"]), plain(q["expression"]), plain(q["upper"])) == (-XI[1], TAU[0], XI[0])
    assert (e["gear_wheels"], e["motors_on_moving_links"]) == (0, 0)
    assert e["failsafe"]["every_torque_reachable"] is True and e["failsafe"]["backlash_control_survives"] == [False, False]
    assert e["failsafe"]["note"].startswith("Losing any one drive leaves every joint torque reachable")
    assert e["failsafe"]["note"].endswith("backlash control is lost")


# --- 2 DOF, k = 3: Table 1 by hand ----------------------------------------------------------------

def _hand_planes(R: sympy.Matrix, senses: list) -> set:
    """Eq. 23 on paper for n = 2, k = 3: the plane omitting drives i, j is spanned by the third column
    a = (a1, a2) of A' = A·diag(σ); its normal is c = (a2, −a1) (c·a = 0), and c·τ lies between
    c·A'_i ξ̂_i and c·A'_j ξ̂_j."""
    A = R * sympy.diag(*senses)
    out = set()
    for i, j in itertools.combinations(range(3), 2):
        (s,) = {0, 1, 2} - {i, j}
        c = sympy.Matrix([A[1, s], -A[0, s]])
        bounds = sorted([(c.T * A[:, i])[0] * XI[i], (c.T * A[:, j])[0] * XI[j]], key=lambda b: b.xreplace(dict.fromkeys(XI, 1)))
        out.add(canonical((bounds[0], c[0] * TAU[0] + c[1] * TAU[1], bounds[1])))
    return out


@pytest.mark.parametrize("name, R, mu, signs", [
    ("g2s-2", [[1, 1, 0], [-RHO[0], 0, 1]], [1, -1, RHO[0]], ["+", "-", "+"]),
    ("g3-2", [[1, 1, 1], [-RHO[0], -RHO[1], 0]], [RHO[1], -RHO[0], RHO[0] - RHO[1]], ["+", "-", "?"]),
    ("g2s-1", [[1, 1, 0], [-RHO[0], -RHO[1], 1]], [1, -1, RHO[0] - RHO[1]], ["+", "-", "?"]),
])
def test_two_dof_entries_by_hand(name, R, mu, signs):
    """Table 1's 2-DOF patterns g2s-2 (Eq. 15's form), g3-2 and g2s-1 worked on paper in ρ: A in
    ratios, μ_j = (−1)^(j+1)|A_j| (first entry positive), the signs (ρ1 − ρ2 has no sign of its own),
    and the three facets of Eq. 23 at ρ1 > ρ2 and ρ1 < ρ2 (σ3 = sign(ρ1 − ρ2)), the sense symbol σ3 set
    to it.  Catches a flipped μ or sign, a sign said known where the teeth decide it, a bound of the
    other drive, a bound not sized by |Δ| or a sense product s of the wrong sign in the paper's form."""
    e = entries(2)[name]["data"]
    definitions = {sympy.Symbol(k): sympy.sympify(v) for k, v in e["definitions"].items()}
    ratios = lambda x: sympy.sympify(x).xreplace({d: v for d, v in definitions.items() if not str(d).startswith("rho")})  # noqa: E731
    assert matrix(e["structure_matrix_ratios"]) == sympy.Matrix(R)
    assert [sympy.expand(ratios(m)) for m in e["null_vector"]] == [sympy.expand(m) for m in mu]
    assert e["null_vector_signs"] == signs
    for values in ({RHO[0]: 3, RHO[1]: sympy.Rational(1, 2)}, {RHO[0]: sympy.Rational(1, 3), RHO[1]: 2}):
        senses = [sympy.sign(sympy.sympify(m).xreplace(values)) for m in mu]
        at = {sympy.Symbol(f"sigma{j}"): s for j, s in enumerate(senses, 1)} | values
        got = {canonical(tuple(ratios(q[key]).xreplace(at) for key in ("lower", "expression", "upper")))
               for q in e["boundary"]}
        assert got == _hand_planes(sympy.Matrix(R).xreplace(values), senses)
        assert [ratios(x).xreplace(at) for x in e["senses"]] == senses


def test_two_dof_entry_names_counts_and_files():
    """Table 1 / Fig. 6 for 2 DOF, counted by hand from the columns [s, e] of each pattern: a line
    [s, e] has 2(e − s) gear wheels, its motor sits on a moving link when s > 1, the index counts
    within the family from 1, and the files are named after the pattern.  Catches a wheel or motor
    count off, the index from 0, file names swapped and a sketch titled without its columns."""
    got = entries(2)
    assert list(got) == ["g3-1", "g3-2", "g2s-1", "g2s-2"]
    seen: dict[str, int] = {}
    for name, entry in got.items():
        e = entry["data"]
        seen[e["family"]] = seen.get(e["family"], 0) + 1
        assert e["index"] == seen[e["family"]] == int(name.rsplit("-", 1)[1])
        assert e["gear_wheels"] == sum(2 * (t - s) for s, t in e["columns"])
        assert e["motors_on_moving_links"] == sum(1 for s, _ in e["columns"] if s > 1)
        assert e["files"] == {"dot": f"graphs/{name}.dot", "graph": f"graphs/{name}.svg",
                              "sketch": f"sketches/{name}.svg"}
        columns = " ".join(f"[{s},{t}]" for s, t in e["columns"])
        assert f"{name}  {columns}" in entry["sketch"] and entry["sketch"].lstrip().startswith("<svg")
        assert "graph" in entry["dot"].split("{")[0] and name in entry["dot"]
        document = {"dof": 2, "drives": 3, "count": 1, "families": {e["family"]: 1}, "entries": [e | {"least_coupled": False}],
                    "names_latex": [list(x) for x in catalog.NAMES_LATEX]}
        jsonschema.validate(document, catalog_schema())


# --- a second method: every 1-, 2- and 3-DOF k = n + 1 entry at random teeth ---------------------

def in_ratios(e: dict):
    """Read an entry's sympy string in stage ratios (positive symbols): its named minors substituted."""
    defs = {sympy.Symbol(k): sympy.sympify(v) for k, v in e["definitions"].items() if not k.startswith("rho")}

    def read(text) -> sympy.Expr:
        x = sympy.sympify(text)
        while x.free_symbols & defs.keys():
            x = x.xreplace(defs)
        return x.xreplace({s: sympy.Symbol(str(s), positive=True) for s in x.free_symbols if str(s).startswith("rho")})

    return read


def sign_in_ratios(x: sympy.Expr) -> str:
    """The sign of a polynomial in positive ratios read off its coefficients: + or − when all share it, else ?."""
    x = sympy.expand(x)
    if x == 0:
        return "0"
    signs = {sympy.sign(c) for c in sympy.Poly(x, *sorted(x.free_symbols, key=str)).coeffs()} if x.free_symbols else {sympy.sign(x)}
    return {frozenset({1}): "+", frozenset({-1}): "-"}.get(frozenset(signs), "?")


def _check_minimal_form(e: dict) -> None:
    """The paper's form where it is needed only (Eq. 23): a bound sized by |X| only for an X whose
    sign the ratios do not decide, σ_j only for a drive whose μ_j sign is unknown, and a plane
    whose two senses are known written as c·τ itself (scale 1), its bounds free of σ and |·|."""
    ratios = in_ratios(e)
    signs = e["null_vector_signs"]
    for j, (m, stated) in enumerate(zip(e["null_vector"], signs), 1):
        assert stated == sign_in_ratios(ratios(m)), (e["name"], j)  # known exactly when the ratios decide it
        assert (e["senses"][j - 1] in ("1", "-1")) == (stated != "?"), (e["name"], j)
    for q in e["boundary"]:
        for key in ("lower", "upper"):
            for a in sympy.sympify(q[key]).atoms(sympy.Abs):
                assert sign_in_ratios(ratios(a.args[0])) == "?", (e["name"], q["omitted"], q[key])
        sigmas = {str(s) for s in sympy.sympify(q["expression"]).free_symbols if str(s).startswith("sigma")}
        assert sigmas <= {f"sigma{j}" for j in q["omitted"] if signs[j - 1] == "?"}, (e["name"], q["omitted"])
        if all(signs[j - 1] != "?" for j in q["omitted"]):
            expression = sympy.expand(sympy.sympify(q["expression"]))
            taus = sympy.symbols(f"tau1:{len(q['normal']) + 1}")
            assert [expression.coeff(t) for t in taus] == [sympy.sympify(x) for x in q["normal"]], (e["name"], q)
            assert "Abs" not in q["lower"] + q["upper"] and "sigma" not in q["lower"] + q["upper"]


def _check_null_vector_is_statics(e: dict) -> None:
    """The entry's μ in ratios is synthesis.statics.null_vector of A in ratios: the same signed
    maximal minors and the same sign rule for the first entry."""
    from synthesis.statics import null_vector

    ratios = in_ratios(e)
    R = matrix(e["structure_matrix_ratios"], ratios)
    assert [sympy.expand(ratios(m)) for m in e["null_vector"]] == [sympy.expand(m) for m in null_vector(R)], e["name"]


def _check_by_numbers(e: dict, rnd: random.Random, draws: int) -> None:
    read = reader(e)
    A = matrix(e["structure_matrix"])
    n, k = A.shape
    assert matrix(e["structure_matrix_ratios"], read) == A  # the definitions give back A(N) (Eq. 15)
    _check_minimal_form(e)
    _check_null_vector_is_statics(e)
    mu_text = e["null_vector"]
    assert len(e["boundary"]) == k * (k - 1) // 2
    assert [q["omitted"] for q in e["boundary"]] == [list(p) for p in itertools.combinations(range(1, k + 1), 2)]
    seen_signs: list[set] = [set() for _ in range(k)]
    symbols = sorted(A.free_symbols | set().union(*(read(m).free_symbols for m in mu_text)), key=str)
    for _ in range(draws):
        for _ in range(50):  # teeth at which no μ_j vanishes (equal ratios make a minor 0): each draw counts
            teeth = random_teeth(symbols, rnd)
            An = A.xreplace(teeth)
            mu = sympy.Matrix([read(m).xreplace(teeth) for m in mu_text])
            assert An * mu == sympy.zeros(n, 1) and mu != sympy.zeros(k, 1)
            if 0 not in mu:
                break
        senses = [sympy.sign(m) for m in mu]
        for j, s in enumerate(senses):
            seen_signs[j].add(s)
        assert [read(x).xreplace(teeth) for x in e["senses"]] == senses
        limits = [sympy.Integer(rnd.randint(1, 9)) for _ in range(k)]
        values = {sympy.Symbol(f"sigma{j}"): s for j, s in enumerate(senses, 1)}
        values |= {sympy.Symbol(f"xi{j}"): v for j, v in enumerate(limits, 1)}
        Ap = An * sympy.diag(*senses)  # Eq. 17: every drive used in its positive sense, 0 ≤ ξ ≤ ξ̂
        images = corners(Ap, limits)
        inside = [Ap * sympy.Matrix([sympy.Rational(rnd.randint(0, 12), 12) * v for v in limits]) for _ in range(4)]
        taus = sympy.symbols(f"tau1:{n + 1}")
        for q in e["boundary"]:
            c = sympy.Matrix([read(x).xreplace(teeth) for x in q["normal"]])
            kept = [s for s in range(k) if s + 1 not in q["omitted"]]
            assert c != sympy.zeros(n, 1) and all((c.T * An[:, s])[0] == 0 for s in kept)  # c ⊥ the spanning columns
            expression = read(q["expression"]).xreplace(values | teeth)
            assert {sympy.expand(expression).coeff(t) for t in taus} != {0}
            lower, upper = (read(q[key]).xreplace(values | teeth) for key in ("lower", "upper"))
            at = [expression.xreplace(dict(zip(taus, tau))) for tau in images]
            assert (min(at), max(at)) == (lower, upper), (e["name"], q["omitted"])
            assert all(lower <= expression.xreplace(dict(zip(taus, tau))) <= upper for tau in inside)
    for j, stated in enumerate(e["null_vector_signs"]):
        if stated != "?":
            assert seen_signs[j] == {1 if stated == "+" else -1}, (e["name"], j)
    assert e["null_vector_signs"][0] != "-", e["name"]  # the first-sign rule (DESIGN §4)


#: The 3-DOF entries checked: the first of each family, g3s-8 (a named minor D4 of known sign in μ) and
#: g2se-8 (planes whose drive-i bound is the negative one).
THREE_DOF = ("g4-1", "g4-5", "g3s-1", "g3s-8", "g3e-1", "g3e-5", "g2s2-1", "g2se-1", "g2se-8")


@pytest.mark.parametrize("n, draws, names", [(1, 3, None), (2, 8, None), (3, 1, THREE_DOF)])
def test_null_vectors_senses_and_bounds_by_numbers(n, draws, names):
    """Every k = n + 1 entry of 1, 2 and 3 DOF at random tooth numbers: A(N)·μ = 0, the stated
    signs and senses are those of the numbers, each plane's normal is orthogonal to the columns it
    keeps, and each bound is the least and the greatest value of its expression over the corner
    images of the drive box in Eq. 17's senses (and holds at random interior drive torques).
    The signs are also read off μ's polynomial in the ratios (stated exactly when its coefficients
    share a sign), μ in ratios is synthesis.statics.null_vector's (the first-sign rule), and the
    paper's form (σ, |Δ|) appears only where a sign is unknown.  Catches μ flipped against the
    first-sign rule, a sign or sense read wrong or said unknown when the ratios decide it, a bound of
    the wrong drive or side, |D| for a minor of known sign, a missing or extra plane and an expression
    that is not the normal's."""
    rnd = random.Random(26 + n)
    for entry in entries(n, names=names).values():
        _check_by_numbers(entry["data"], rnd, draws)


# --- k > n + 1: the facets and the fail-safe of 2-DOF, 4-drive entries ---------------------------

@pytest.mark.parametrize("name", ["g4-3", "g3s-3", "g2s2-3"])
def test_four_drive_facets_and_failsafe_by_numbers(name):
    """2-DOF entries with 4 drives: the null space has k − n = 2 dimensions and no null vector is
    stated; there is one facet pair per distinct column direction (counted from the numbers); each
    facet's bounds are the extremes of its expression over the corner images A·ξ, 0 ≤ ξ ≤ ξ̂ (the
    basic mechanism's senses); its normal is synthesis.domain.hyperplanes' for A in ratios, first
    entry positive, and min(0, d)/max(0, d) appear only for a d of unknown sign; losing drive j keeps every
    torque when the other columns have rank 2 and keeps backlash control when their null vector has
    no zero entry (sympy's rank and nullspace).  Catches a wrong null-space dimension, facets not
    turned, Σ min(0, d)ξ̂ and Σ max(0, d)ξ̂ swapped or a term dropped, and fail-safe flags or note
    naming the wrong drives."""
    from synthesis.domain import hyperplanes

    e = catalog_entry(next(p for p in admissible_patterns(2, 4) if p.name == name))["data"]
    assert (e["null_space_dimension"], e["null_vector"], e["null_vector_signs"], e["senses"], e["senses_latex"]) == (
        2, None, None, None, None)
    ratios = in_ratios(e)
    planes = {spanning: list(c) for c, spanning in hyperplanes(matrix(e["structure_matrix_ratios"], ratios))}
    assert {tuple(q["spanning"]): [ratios(x) for x in q["normal"]] for q in e["boundary"]} == planes
    _check_min_max_only_where_unknown(e)
    read = reader(e)
    A = matrix(e["structure_matrix"])
    rnd = random.Random(4)
    teeth = random_teeth(sorted(A.free_symbols, key=str), rnd)
    An = A.xreplace(teeth)
    directions = {tuple(An[:, s] / next(x for x in An[:, s] if x != 0)) for s in range(4)}
    assert len(e["boundary"]) == len(directions)
    limits = [sympy.Integer(rnd.randint(1, 9)) for _ in range(4)]
    xi = dict(zip(XI, limits))
    images = corners(An, limits)
    for q in e["boundary"]:
        c = [read(x).xreplace(teeth) for x in q["normal"]]
        assert next(x for x in c if x != 0) > 0
        assert all(c[0] * An[0, s - 1] + c[1] * An[1, s - 1] == 0 for s in q["spanning"])
        expression = read(q["expression"]).xreplace(teeth)
        assert sympy.expand(expression - c[0] * TAU[0] - c[1] * TAU[1]) == 0
        at = [expression.xreplace({TAU[0]: t[0], TAU[1]: t[1]}) for t in images]
        assert (read(q["lower"]).xreplace(teeth | xi), read(q["upper"]).xreplace(teeth | xi)) == (min(at), max(at))
    survives = []
    for j in range(4):
        rest = An[:, [s for s in range(4) if s != j]]
        assert rest.rank() == 2
        (v,) = rest.nullspace()
        survives.append(all(x != 0 for x in v))
    assert e["failsafe"]["backlash_control_survives"] == survives and e["failsafe"]["every_torque_reachable"] is True
    kept = [str(j + 1) for j, s in enumerate(survives) if s]
    note = e["failsafe"]["note"]
    assert note.startswith("Losing any one drive leaves every joint torque reachable")  # Sec. 7, DESIGN §4
    assert note.endswith("backlash control is lost") == (not kept)
    assert (f"drive(s) {', '.join(kept)}" in note) == bool(kept)


def _check_min_max_only_where_unknown(e: dict) -> None:
    ratios = in_ratios(e)
    for q in e["boundary"]:
        for key in ("lower", "upper"):
            for m in sympy.sympify(q[key]).atoms(sympy.Min, sympy.Max):
                assert sign_in_ratios(ratios(m.args[1] if m.args[0] == 0 else m.args[0])) == "?", (e["name"], q[key])


def test_three_dof_five_drive_facets_by_numbers():
    """g3s2-13, 3 DOF with 5 drives (a facet normal whose first entry is the minor −Δ of unknown sign,
    named minors of known sign among the coefficients): at random teeth each facet's bounds are the
    extremes of its expression over the 2⁵ corner images A·ξ, every spanning column is orthogonal to
    its normal, min/max appear only for a coefficient of unknown sign, and the first normal entry is
    positive where the ratios decide its sign.  Catches a facet not turned or turned twice, the known
    signs of named minors ignored (min(0, d) for a d of known sign), and a bound term dropped."""
    e = catalog_entry(next(p for p in admissible_patterns(3, 5) if p.name == "g3s2-13"))["data"]
    ratios, read = in_ratios(e), reader(e)
    _check_min_max_only_where_unknown(e)
    A = matrix(e["structure_matrix"])
    rnd = random.Random(35)
    teeth = random_teeth(sorted(A.free_symbols, key=str), rnd)
    An = A.xreplace(teeth)
    limits = [sympy.Integer(rnd.randint(1, 9)) for _ in range(5)]
    images = corners(An, limits)
    for q in e["boundary"]:
        first = next(ratios(x) for x in q["normal"] if x != "0")
        assert sign_in_ratios(first) in ("+", "?"), q
        c = sympy.Matrix([read(x).xreplace(teeth) for x in q["normal"]])
        assert all((c.T * An[:, s - 1])[0] == 0 for s in q["spanning"])
        expression = read(q["expression"]).xreplace(teeth)
        at = [expression.xreplace(dict(zip(TAU, t))) for t in images]
        xi = dict(zip(XI[:4], limits)) | {sympy.Symbol("xi5"): limits[4]}
        assert (read(q["lower"]).xreplace(teeth | xi), read(q["upper"]).xreplace(teeth | xi)) == (min(at), max(at))


def test_a_facet_of_unknown_sign_is_bounded_by_min_and_max():
    """g4-1 (2 DOF, 4 drives, every line [1, 2]): on the facet spanned by drive 4 the coefficient of
    drive 1 is c·A_1 = ρ4 − ρ1 (by hand, c = (ρ4, 1)), whose sign the teeth decide, so the bounds hold
    min(0, ·)ξ̂₁ and max(0, ·)ξ̂₁; at ρ1 = 2, ρ2 = 3, ρ3 = 5, ρ4 = 4 the facet reads
    ξ̂₁ min(0, 2) + ξ̂₂ min(0, 1) + ξ̂₃ min(0, −1) = −ξ̂₃ ≤ 4τ₁ + τ₂ ≤ 2ξ̂₁ + ξ̂₂.  Catches min and max
    swapped, a known-sign term taken as unknown, and a dropped term."""
    e = catalog_entry(next(p for p in admissible_patterns(2, 4) if p.name == "g4-1"))["data"]
    (q,) = [q for q in e["boundary"] if q["spanning"] == [4]]
    assert "Min(" in q["lower"] and "Max(" in q["upper"]
    values = {sympy.Symbol(f"rho{j}_1"): v for j, v in zip((1, 2, 3, 4), (2, 3, 5, 4))}
    defs = {sympy.Symbol(k): sympy.sympify(v).xreplace(values) for k, v in e["definitions"].items() if k.startswith("D")}
    at = lambda key: sympy.sympify(q[key]).xreplace(defs | values)  # noqa: E731
    assert (at("lower"), sympy.expand(at("expression")), at("upper")) == (
        -XI[2], 4 * TAU[0] + TAU[1], 2 * XI[0] + XI[1])


# --- the LaTeX keys, read back ----------------------------------------------------------------

def _parentheses_hold_sums(tex: str) -> bool:
    """Each ( … ) of a formula (other than min/max's) encloses a sum at its own level, and no factor 1
    stands before one: the parentheses a reader needs and no more."""
    for start in [m.end() for m in re.finditer(r"(?<!\\min)(?<!\\max)(?<!\\left)(?<!\^\{)\(", tex)]:
        depth, i = 1, start
        while depth:
            depth += {"(": 1, ")": -1}.get(tex[i], 0)
            i += 1
        inner, level = tex[start:i - 1], 0
        split = False
        for pos, ch in enumerate(inner):
            level += {"(": 1, ")": -1, "{": 1, "}": -1}.get(ch, 0)
            split |= level == 0 and pos > 0 and ch in "+-"
        if not split or re.search(r"(?<![\w{}])1$", tex[:start - 1]):
            return False
    return True


@pytest.mark.parametrize("n, k, names", [(1, None, None), (2, None, None), (2, 4, ("g4-1", "g2s2-2")),
                                         (3, None, ("g2s2-1", "g3s-8"))])
def test_latex_keys_read_back_to_the_sympy_strings(n, k, names):
    """Every LaTeX key of the 1- and 2-DOF entries (matrices, senses, bounds, expressions), read
    by this file's own LaTeX reader, is the entry's sympy string; the LaTeX has no space TeX would
    not need (only one between a control word and a letter), parentheses only around sums (σ1σ2(… + …),
    never σ1σ2(Δ1 τ1) or 1(…)), the names' LaTeX needs no
    entry-specific list, and the "where" lines read back to the definitions.  Catches a ξ̂ or τ misnamed or misnumbered, |Δ| or min/max misprinted, a
    sense product lost from σ(expression), a bmatrix with rows or cells mis-joined, spaces left in."""
    for entry in entries(n, k, names).values():
        e = entry["data"]
        assert read_bmatrix(e["structure_matrix_latex"]) == matrix(e["structure_matrix"])
        assert read_bmatrix(e["structure_matrix_ratios_latex"]) == matrix(e["structure_matrix_ratios"], plain)
        if e["senses_latex"] is not None:
            expected = [sympy.sympify(s) if s in ("1", "-1") else sympy.Symbol(f"sigma{j}")
                        for j, s in enumerate(e["senses"], 1)]
            assert [read_tex(x) for x in e["senses_latex"]] == expected
        for q in e["boundary"]:
            for key in ("lower", "expression", "upper"):
                tex = q[f"{key}_latex"]
                assert sympy.expand(read_tex(tex) - plain(q[key])) == 0, (e["name"], key, tex)
                assert not re.search(r"(?<![a-zA-Z]) | (?![a-zA-Z])", tex), tex
                assert _parentheses_hold_sums(tex), tex
        assert e["definitions_latex"] == {}
        assert [name for name, _ in entry["where"]] == [name_latex(sympy.Symbol(x)) for x in e["definitions"]]
        for (_, lines), text in zip(entry["where"], e["definitions"].values()):
            assert sympy.expand(read_tex(" ".join(lines)) - plain(text)) == 0, (e["name"], lines)


def test_names_latex_agrees_with_the_minors_names():
    """names_latex (the rules shipped in catalog.json) against synthesis.minors.name_latex, the LaTeX
    the entries print, for every name of the 2- and 3-DOF entries and for hand-made ones (ρ_{12,3},
    Δ^{(12)}_3, Δ_{1_12}); a name no rule matches gives None.  Catches a rule's pattern or template
    garbled, groups put in the wrong place, the first match not taken."""
    names = {x for n in (2, 3) for entry in entries(n, names=THREE_DOF if n == 3 else None).values()
             for x in entry["data"]["definitions"]}
    names |= {"rho12_3", "M12_3", "M1_24", "D_1_12", "D7", "D_3"}
    for name in sorted(names):
        assert names_latex(name) == name_latex(sympy.Symbol(name)), name
    assert names_latex("N3") is None and names_latex("xi1") is None


def test_catalog_names_of_limits_and_torques_by_hand():
    r"""ξ̂ and τ with one- and two-digit indices, |Δ| and min/max as the catalog writes them
    (DESIGN §9): ξ_12 → \hat\xi_{12}, τ_3 → \tau_3, Abs(D1)·ξ3 → |\Delta_1|\hat\xi_3.  Catches a
    two-digit index without braces, the ξ hat lost and a min printed as max."""
    xi12, tau3, d1 = sympy.symbols("xi12 tau3 D1")
    assert read_tex(catalog._latex(xi12 * tau3)) == xi12 * tau3
    assert "\\hat\\xi_{12}" in catalog._latex(xi12) and "\\tau_3" in catalog._latex(tau3)
    assert read_tex(catalog._latex(-sympy.Abs(d1) * XI[2])) == -sympy.Abs(d1) * XI[2]
    low = sympy.Min(d1, XI[1], evaluate=False)
    assert read_tex(catalog._latex(low)) == sympy.Min(d1, XI[1]) and catalog._latex(low).startswith("\\min(")
    assert catalog._latex(sympy.Max(d1, XI[1], evaluate=False)).startswith("\\max(")


# --- least-coupled patterns (Fig. 6) and the module's lazy names --------------------------------

def test_least_coupled_by_hand():
    """Fig. 6 for 2 DOF: in each family the fewest non-zeros (g3-2: 5, g2s-2: 4), counted from
    Table 1; ties broken by gear wheels, then motors on moving links, an exact tie keeping both.
    Catches the order of the keys changed, max for min, and families mixed."""
    data = [entry["data"] for entry in entries(2).values()]
    assert least_coupled(data) == {"g3-2", "g2s-2"}
    e = lambda name, fam, z, w, m: {"name": name, "family": fam, "nonzeros": z, "gear_wheels": w,  # noqa: E731
                                    "motors_on_moving_links": m}
    assert least_coupled([e("a", "f", 4, 6, 0), e("b", "f", 4, 4, 2), e("c", "f", 5, 0, 0)]) == {"b"}
    assert least_coupled([e("a", "f", 4, 4, 1), e("b", "f", 4, 4, 0), e("c", "g", 9, 9, 9)]) == {"b", "c"}
    assert least_coupled([e("a", "f", 4, 4, 1), e("b", "f", 4, 4, 1)]) == {"a", "b"}


def test_build_catalog_and_its_companions_are_reached_through_the_module():
    """``synthesis.catalog.build_catalog`` (and ``shard_task``, ``DOCUMENTS_DOF``) are those of
    synthesis.catalog_build; any other missing name is an AttributeError naming it.  Catches the
    lazy lookup returning None or the wrong module's name."""
    from synthesis import catalog_build

    for name in ("build_catalog", "shard_task", "DOCUMENTS_DOF"):
        assert getattr(catalog, name) is getattr(catalog_build, name)
    with pytest.raises(AttributeError, match="no attribute 'nothing_here'"):
        catalog.nothing_here  # noqa: B018


# --- the sign and orientation helpers, by hand ----------------------------------------------------

def test_sign_of_a_product_by_hand():
    """The sign of a product of numbers, positive symbols and named minors of known sign (the rule
    the catalog's signs and bounds are read with): −2·a·D1 with D1 < 0 is +, D1² is +, a/D1 is −,
    −2√2·a is − (two number factors), 0 is 0, a − b is unknown, −a − b is − (every term negative),
    σ1 (no sign) is unknown.  Catches an exponent multiplied instead of raised, the first number's
    sign overwritten, the named signs ignored, 0 misprinted, and a polynomial's sign read from its
    symbols instead of its coefficients or from only one term."""
    a, b = sympy.symbols("a b", positive=True)
    D1, sigma1 = sympy.symbols("D1 sigma1")
    known = {D1: -1}
    assert [catalog._sign(x, known) for x in (-2 * a * D1, D1 ** 2, a / D1, -2 * sympy.sqrt(2) * a)] == ["+", "+", "-", "-"]
    assert catalog._sign(sympy.Integer(0)) == "0" and catalog._sign(sympy.Integer(-3), known) == "-"
    assert [catalog._sign(x) for x in (a - b, -a - b, a * (a - 2 * b), sigma1, -sigma1 * a)] == ["?", "-", "?", "?", "?"]
    assert catalog._sign(-a - b, {}) == "-" and catalog._sign(2 * a * b, None) == "+"


def test_tight_keeps_only_the_spaces_tex_needs():
    r"""TeX ends a control word at the first non-letter, so a space is needed only between a control
    word and a letter (``\cdot N`` or ``\cdot x``, else ``\cdotN``); every other space goes.  By hand:
    ``\cdot N_{1} + \Delta_{2} \cdot x`` → ``\cdot N_{1}+\Delta_{2}\cdot x``.  Catches the letter
    classes cut to lower or upper case only."""
    assert catalog._tight(r"\cdot N_{1} + \Delta_{2} \cdot x") == r"\cdot N_{1}+\Delta_{2}\cdot x"
    assert catalog._tight(r"a B  \Delta C") == r"a B\Delta C"


def test_facet_orientation_does_not_depend_on_the_orientation_given():
    """A normal and its negative are one facet: the catalog's first-sign rule turns both the same way
    (flip·c is the same for c and −c), whether the first entry's sign is known (ρ), a ± named minor of
    unknown sign told from its polynomial (D1 of g3-1, 2 DOF), or a product of a ratio and such a
    minor (read from its expansion); a name of known sign is turned by that sign.  Catches a rule that
    never turns, always turns, turns by a factor other than ±1, reads the wrong name or ignores the
    known signs."""
    from synthesis.construction import basic_mechanism
    from synthesis.kinematics import structure_matrix, structure_matrix_ratios
    from synthesis.minors import minor_form

    pattern = next(p for p in admissible_patterns(2) if p.name == "g3-1")
    m = basic_mechanism(pattern)
    form = minor_form(structure_matrix_ratios(m, structure_matrix(m)))
    names = sorted(form.minors, key=str)
    rho = sympy.Symbol("rho1_1", positive=True)
    for first in (rho, -2 * rho, names[0], -names[0], rho * names[0], -rho * names[-1]):
        for normal in ((first, sympy.Integer(1)), (sympy.Integer(0), first, -rho)):
            turned = [catalog._first_sign(normal, form, form.signs) * x for x in normal]
            negated = [catalog._first_sign(tuple(-x for x in normal), form, form.signs) * -x for x in normal]
            assert turned == negated and catalog._first_sign(normal, form, form.signs) in (1, -1), normal
    assert [catalog._first_sign((x,), form, form.signs) for x in (rho, -rho)] == [1, -1]
    # a name of known sign is turned by that sign, whatever its polynomial reads (D1 = ρ2 − ρ3 here)
    assert [catalog._first_sign((names[0],), form, {names[0]: s}) for s in (-1, 1)] == [-1, 1]


def test_four_dof_null_vector_turned_by_its_polynomial():
    """4-DOF pattern 3.1.1.0-44, whose raw first null-vector entry is the minor D1 = M1_12 − M1_13 of
    unknown sign: its μ is synthesis.statics.null_vector of A in ratios exactly (the same first-sign
    rule, which here turns μ), and A·μ = 0 at random teeth.  Catches the turn skipped or doubled when
    the first sign is read from a minor's polynomial."""
    e = catalog_entry(next(p for p in admissible_patterns(4) if p.name == "3.1.1.0-44"))["data"]
    _check_null_vector_is_statics(e)
    read = reader(e)
    A = matrix(e["structure_matrix"])
    teeth = random_teeth(sorted(A.free_symbols, key=str), random.Random(44))
    assert A.xreplace(teeth) * sympy.Matrix([read(m).xreplace(teeth) for m in e["null_vector"]]) == sympy.zeros(4, 1)


def test_entries_do_not_share_their_lists():
    """Two entries of one pattern are separate values: changing one's boundary lists leaves the other
    as it was (the memoised inequalities are copied out).  Catches the memoised lists handed out
    themselves, so that one caller's edit shows in every later entry."""
    pattern = next(p for p in admissible_patterns(2) if p.name == "g3-1")
    first = catalog_entry(pattern)["data"]
    expected = [dict(q, normal=list(q["normal"]), omitted=list(q["omitted"])) for q in first["boundary"]]
    for q in first["boundary"]:
        q["normal"].append("edited")
        q["omitted"].append(99)
    assert catalog_entry(pattern)["data"]["boundary"] == expected
