"""The available joint-torque domain: Eq. 19, facets against a convex hull, the closed form."""

import itertools
import json
import random

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull
from sympy import Rational as R

from random_matrices import rational_matrix
from synthesis import InputError
from synthesis.boundary import closed_form
from synthesis.domain import limit_symbols, torque_domain
from synthesis.minors import minor_form
from synthesis.statics import null_vector

EQ17 = sympy.Matrix([[R(1024, 25), R(-1024, 25), 0], [R(128, 25), 0, -24]])


def test_eq_19_in_the_json_form():
    data = torque_domain(EQ17).to_dict()
    assert [{k: q[k] for k in ("normal", "lower", "upper")} for q in data["inequalities"]] == [
        {"normal": [1, 0], "lower": "-1024*xi2/25", "upper": "1024*xi1/25"},
        {"normal": [0, 1], "lower": "-24*xi3", "upper": "128*xi1/25"},
        {"normal": [1, -8], "lower": "-1024*xi2/25", "upper": "192*xi3"},
    ]
    # the bounds are sympy-parsable and give back the exact expressions
    xi1, xi2, xi3 = sympy.symbols("xi1 xi2 xi3")
    assert sympy.sympify(data["inequalities"][2]["upper"]) == 192 * xi3
    assert len(data["vertices"]) == 6


def test_numeric_limits_give_numbers():
    data = torque_domain(EQ17, [25, 25, 1]).to_dict()
    assert data["inequalities"][0] == {"normal": [1, 0], "lower": -1024, "upper": 1024, "spanning": [3]}
    assert data["vertices"][0] == [-1024, -24]


def test_bad_limits():
    with pytest.raises(InputError, match="needs 3 entries"):
        torque_domain(EQ17, [1, 2])
    with pytest.raises(InputError, match="limit 2 is negative"):
        torque_domain(EQ17, [1, -2, 3])


def _hull_facets(A, limits):
    """Unit normals and offsets of the hull of all 2^k corner images (floats)."""
    k = A.cols
    Af = np.array(A.tolist(), dtype=float)
    pts = np.array([Af @ (np.array(bits) * np.array(limits, dtype=float)) for bits in itertools.product((0, 1), repeat=k)])
    hull = ConvexHull(pts)
    facets = {tuple(np.round(eq, 6)) for eq in hull.equations}
    vertices = {tuple(np.round(pts[i], 6)) for i in hull.vertices}
    return facets, vertices


def _exact_facets(domain):
    out = set()
    for q in domain.inequalities:
        c = np.array([float(x) for x in q.normal])
        norm = np.linalg.norm(c)
        out.add(tuple(np.round(np.append(c / norm, -float(q.upper) / norm), 6)))
        out.add(tuple(np.round(np.append(-c / norm, float(q.lower) / norm), 6)))
    return out


@pytest.mark.parametrize("n,extra", [(2, 1), (2, 2), (3, 1), (3, 2), (4, 1), (4, 2)])
def test_facets_equal_the_convex_hull_of_the_corners(n, extra):
    rng = random.Random(100 * n + extra)
    for _ in range(3):
        A = rational_matrix(rng, n, n + extra)
        limits = [R(rng.randint(1, 9), rng.randint(1, 3)) for _ in range(A.cols)]
        D = torque_domain(A, limits)
        hull_facets, hull_vertices = _hull_facets(A, limits)
        assert _exact_facets(D) == hull_facets
        assert {tuple(np.round([float(x) for x in v], 6)) for v in D.vertices} == hull_vertices
        if extra == 1:
            assert len(D.inequalities) == n * (n + 1) // 2  # n(n+1) facets, Eq. 23
        for q in D.inequalities:  # primitive integer normals, first non-zero positive
            assert all(x.is_Integer for x in q.normal)
            assert sympy.igcd(*q.normal) == 1 and next(x for x in q.normal if x) > 0


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(st.integers(2, 3), st.integers(1, 2), st.integers(0, 10**6), st.booleans())
def test_every_vertex_lies_on_its_facets(n, extra, seed, both):
    rng = random.Random(seed)
    A = rational_matrix(rng, n, n + extra)
    limits = [R(rng.randint(1, 9), rng.randint(1, 3)) for _ in range(A.cols)]
    D = torque_domain(A, limits, both_senses=both)
    assert D.vertices
    for v in D.vertices:
        assert D.contains(v)
        tight = [q.normal for q in D.inequalities if (q.normal.T * v)[0] in (q.lower, q.upper)]
        assert sympy.Matrix.hstack(*tight).rank() == n
    # symbolic limits, substituted, give the numeric domain
    S = torque_domain(A, both_senses=both)
    subs = dict(zip(limit_symbols(A.cols), limits))
    assert [(q.lower.subs(subs), q.upper.subs(subs)) for q in S.inequalities] == [(q.lower, q.upper) for q in D.inequalities]
    assert [v.subs(subs) for v in S.vertices] == list(D.vertices)


@pytest.mark.parametrize("n", [2, 3])
def test_closed_form_is_made_of_maximal_minors(n):
    a = sympy.Matrix(n, n + 1, lambda i, j: sympy.Symbol(f"a{i + 1}{j + 1}"))
    planes = closed_form(a)
    assert len(planes) == n * (n + 1) // 2
    for p in planes:
        i, j = p.omitted
        for col, coeff, other in ((i, p.coefficients[0], j), (j, p.coefficients[1], i)):
            minor = a[:, [c for c in range(n + 1) if c != other - 1]].det()
            assert sympy.expand(coeff - minor) == 0 or sympy.expand(coeff + minor) == 0
            assert sympy.expand((p.normal.T * a[:, col - 1])[0] - coeff) == 0
        assert r"\hat\xi" in p.latex()
    # substituted, the closed form bounds the same values as the numeric domain
    rng = random.Random(n)
    A = rational_matrix(rng, n, n + 1)
    if any(m < 0 for m in null_vector(A)):
        A = A * sympy.diag(*[1 if m > 0 else -1 for m in null_vector(A)])
    values = dict(zip(a, A))
    D = torque_domain(A, [1] * (n + 1))
    def scaled(c, lo, hi):  # the normal with its first non-zero entry 1
        g = next(x for x in c if x)
        return tuple(c / g), *sorted((lo / g, hi / g))

    numeric = {scaled(q.normal, q.lower, q.upper) for q in D.inequalities}
    assert {scaled(p.normal.subs(values), *(x.subs(values) for x in p.bounds([1] * (n + 1)))) for p in planes} == numeric


def test_symbolic_matrix_has_bounds_but_no_vertices():
    a, b = sympy.symbols("a b")
    D = torque_domain([[a, 1, 1], [1, 1, b]])
    assert len(D.inequalities) == 3 and D.vertices == ()
    assert D.inequalities[0].upper.subs({a: 2, b: 3}) == 5 * sympy.Symbol("xi1", positive=True) + 2 * sympy.Symbol("xi2", positive=True)


def test_latex_fragment():
    tex = torque_domain(EQ17).latex()
    assert r"\tau_{1} - 8 \tau_{2} \le 192 \hat{\xi}_{3}" in tex


# ---- mutation-testing additions (issue 15): values derived by hand from Eq. 17's A and ξ̂ = (10, 12, 6) ----

LIMITS = [10, 12, 6]


def _corner_images(A, limits, low):
    """Aξ at every corner ξ_j ∈ {low_j, ξ̂_j}: a brute force the domain's vertices must come from."""
    A = sympy.Matrix(A)
    return {tuple(A * sympy.Matrix(c)) for c in itertools.product(*zip(low, limits))}


def test_eq_19_with_numbers_text_and_vertices():
    D = torque_domain(EQ17, LIMITS)
    # 1024/25·10 = 2048/5, 1024/25·12 = 12288/25, 128/25·10 = 256/5, 24·6 = 144, 192·6 = 1152
    assert D.text() == ("-12288/25 <= tau1 <= 2048/5\n-144 <= tau2 <= 256/5\n-12288/25 <= tau1 - 8*tau2 <= 1152\n"
                        "vertices (6):\n  (-12288/25, -144)\n  (0, -144)\n  (2048/5, -464/5)\n  (2048/5, 256/5)\n"
                        "  (-2048/25, 256/5)\n  (-12288/25, 0)\n")
    corners = _corner_images(EQ17, LIMITS, [0, 0, 0])
    assert all(tuple(v) in corners for v in D.vertices) and len(corners) == 8
    assert D.to_dict()["inequalities"][0] == {"normal": [1, 0], "lower": "-12288/25", "upper": "2048/5", "spanning": [3]}
    assert D.to_dict()["vertices"][1] == [0, -144]
    assert D.to_dict()["senses"] == "motor senses: given; the null vector is positive (Eq. 17)"
    assert D.latex() == ("% Available joint-torque domain; needs amsmath.\n\\begin{align*}\n"
                         "  - \\frac{12288}{25} &\\le \\tau_{1} \\le \\frac{2048}{5} \\\\\n"
                         "  -144 &\\le \\tau_{2} \\le \\frac{256}{5} \\\\\n"
                         "  - \\frac{12288}{25} &\\le \\tau_{1} - 8 \\tau_{2} \\le 1152\n\\end{align*}\n")
    assert D._repr_latex_() == "\n".join(D.latex().splitlines()[1:])


def test_contains_on_and_off_the_boundary():
    D = torque_domain(EQ17, LIMITS)
    assert D.contains([0, 0]) and D.contains([R(2048, 5), R(256, 5)])  # a vertex is inside
    assert not D.contains([R(2048, 5) + R(1, 100), 0])  # beyond τ1 ≤ 2048/5
    assert D.contains([-400, 10])  # τ1 − 8τ2 = −480 ≥ −12288/25 = −491.52
    assert not D.contains([0, 145]) and not D.contains([-480, 10])  # τ1 − 8τ2 = −560 < −491.52


def test_both_senses_are_symmetric_half_widths():
    # Σ|c·A_j| ξ̂_j: (1024/25)(10 + 12), (128/25)·10 + 24·6, (1024/25)·12 + 192·6
    D = torque_domain(EQ17, LIMITS, both_senses=True)
    assert [(q.lower, q.upper) for q in D.inequalities] == [
        (R(-22528, 25), R(22528, 25)), (R(-976, 5), R(976, 5)), (R(-41088, 25), R(41088, 25))]
    corners = _corner_images(EQ17, LIMITS, [-10, -12, -6])
    assert len(D.vertices) == 6 and all(tuple(v) in corners for v in D.vertices)
    assert D.senses == "both senses: -xi_hat <= xi <= xi_hat" and D.both_senses
    assert D.latex().startswith("% Available joint-torque domain (drives in both senses); needs amsmath.\n")
    from synthesis.analysis import analyze

    assert torque_domain(analyze(EQ17), LIMITS, both_senses=True).inequalities == D.inequalities


def test_senses_of_unnormalised_a_and_bad_limits_named():
    eq16 = EQ17 * sympy.diag(1, -1, 1)
    assert torque_domain(eq16).senses == "motor senses: given; redefining drive 2 makes the null vector positive (Eq. 17)"
    with pytest.raises(InputError, match=r"^limit 2 is negative \(-1\); drive limits must be at least 0"):
        torque_domain(EQ17, [1, -1, 1])
    with pytest.raises(InputError, match="^the limits"):
        torque_domain(EQ17, [1, 1])


A23 = sympy.Matrix(2, 3, sympy.symbols("a11 a12 a13 a21 a22 a23"))


def test_closed_form_text_latex_and_json_of_a_2x3_matrix():
    # omitting drives (1, 2): c = (a23, −a13) ⊥ column 3; c·A_1 = |A_23|, c·A_2 = |A_13| (2×2 minors by hand)
    c = closed_form(A23)
    assert c.to_text() == (
        "omitting drives 1, 2: xi1*Min(0, D2) + xi2*Min(0, D1) <= -a13*tau2 + a23*tau1 <= xi1*Max(0, D2) + xi2*Max(0, D1)\n"
        "omitting drives 1, 3: xi1*Min(0, D3) + xi3*Min(0, -D1) <= -a12*tau2 + a22*tau1 <= xi1*Max(0, D3) + xi3*Max(0, -D1)\n"
        "omitting drives 2, 3: xi2*Min(0, -D3) + xi3*Min(0, -D2) <= -a11*tau2 + a21*tau1 <= xi2*Max(0, -D3) + xi3*Max(0, -D2)\n"
        "where\n  D1 = a12*a23 - a13*a22\n  D2 = a11*a23 - a13*a21\n  D3 = a11*a22 - a12*a21\n")
    tex = c.to_latex()
    assert tex.startswith("% Closed form (Eq. 22-24)")
    assert ("  & \\min\\left(0, \\Delta_2\\right)\\hat\\xi_{1} + \\min\\left(0, \\Delta_1\\right)\\hat\\xi_{2}"
            " \\le - a_{13} \\tau_{2} + a_{23} \\tau_{1} \\le \\max\\left(0, \\Delta_2\\right)\\hat\\xi_{1} + "
            "\\max\\left(0, \\Delta_1\\right)\\hat\\xi_{2} \\\\\n") in tex
    assert tex.endswith("where\n\\begin{align*}\n  \\Delta_1 &= a_{12} a_{23} - a_{13} a_{22} \\\\\n"
                        "  \\Delta_2 &= a_{11} a_{23} - a_{13} a_{21} \\\\\n"
                        "  \\Delta_3 &= a_{11} a_{22} - a_{12} a_{21}\n\\end{align*}\n")
    d = c.to_dict()
    assert d["definitions"] == {"D1": "a12*a23 - a13*a22", "D2": "a11*a23 - a13*a21", "D3": "a11*a22 - a12*a21"}
    assert d["planes"][1] == {"omitted": [1, 3], "normal": ["a22", "-a12"],
                              "coefficients": ["a11*a22 - a12*a21", "-a12*a23 + a13*a22"],
                              "bounds": ["xi1*(a11*a22 - a12*a21)", "xi3*(-a12*a23 + a13*a22)"],
                              "normal_named": ["a22", "-a12"], "coefficients_named": ["D3", "-D1"],
                              "bounds_named": ["D3*xi1", "-D1*xi3"],
                              "lower": "xi1*Min(0, a11*a22 - a12*a21) + xi3*Min(0, -a12*a23 + a13*a22)",
                              "upper": "xi1*Max(0, a11*a22 - a12*a21) + xi3*Max(0, -a12*a23 + a13*a22)",
                              "lower_named": "xi1*Min(0, D3) + xi3*Min(0, -D1)",
                              "upper_named": "xi1*Max(0, D3) + xi3*Max(0, -D1)"}
    assert len(c) == 3 and [p.omitted for p in c] == [(1, 2), (1, 3), (2, 3)] and c[2].omitted == (2, 3)
    a11, a21 = sympy.symbols("a11 a21")
    t1, t2 = sympy.symbols("t1 t2")
    assert c[2].expression(torques=[t1, t2]) == a21 * t1 - a11 * t2
    x = sympy.symbols("x1:4")
    d1, d2 = c[0].coefficients
    assert c[0].bounds(x) == (sympy.Min(0, d1, evaluate=False) * x[0] + sympy.Min(0, d2, evaluate=False) * x[1],
                              sympy.Max(0, d1, evaluate=False) * x[0] + sympy.Max(0, d2, evaluate=False) * x[1])


def test_closed_form_of_k_n_plus_2_sums_min_and_max():
    b = sympy.Matrix(2, 4, sympy.symbols("a11 a12 a13 a14 a21 a22 a23 a24"))
    c = closed_form(b)
    assert len(c) == 4 and c[0].omitted == (1, 2, 3)  # C(4, 1) planes, each bounded by three drives
    assert c[0].latex(named=True) == (
        "\\min\\left(0, \\Delta_{14}\\right)\\hat\\xi_{1} + \\min\\left(0, \\Delta_{24}\\right)\\hat\\xi_{2} + "
        "\\min\\left(0, \\Delta_{34}\\right)\\hat\\xi_{3} \\le - a_{14} \\tau_{2} + a_{24} \\tau_{1} \\le "
        "\\max\\left(0, \\Delta_{14}\\right)\\hat\\xi_{1} + \\max\\left(0, \\Delta_{24}\\right)\\hat\\xi_{2} + "
        "\\max\\left(0, \\Delta_{34}\\right)\\hat\\xi_{3}")
    assert "\\min\\left(0, a_{11} a_{24} - a_{14} a_{21}\\right)\\hat\\xi_{1}" in c[0].latex()
    with pytest.raises(InputError, match="^the closed form of Eq. 23 needs k >= n \\+ 1 drives; this matrix has n = 2, k = 2$"):
        closed_form(sympy.Matrix(2, 2, sympy.symbols("a b c d")))


def test_hyperplanes_skip_zero_and_repeated_normals():
    from synthesis.domain import hyperplanes

    # columns 2 and 3 parallel: their normals repeat, and the plane of column 1 must still follow
    assert [(list(c), s) for c, s in hyperplanes([[0, 1, 2], [1, 1, 2]])] == [([1, -1], (2, 3)), ([1, 0], (1,))]
    # column 2 zero: its "normal" is zero and skipped, the plane of column 1 still follows
    assert [(list(c), s) for c, s in hyperplanes([[1, 0, -1], [1, 0, 1]])] == [([1, 1], (2, 3)), ([1, -1], (1, 2))]
    # a square A (k = n) is allowed here: the coordinate planes of the identity
    assert [(list(c), s) for c, s in hyperplanes(sympy.eye(2))] == [([1, 0], (2,)), ([0, 1], (1,))]


def test_square_both_senses_is_a_box_and_vertex_order_is_counterclockwise():
    D = torque_domain(sympy.eye(2), [1, 2], both_senses=True)  # |τ1| ≤ 1, |τ2| ≤ 2
    assert D.text() == ("-1 <= tau1 <= 1\n-2 <= tau2 <= 2\nvertices (4):\n"
                        "  (-1, -2)\n  (1, -2)\n  (1, 2)\n  (-1, 2)\n")
    both = torque_domain(EQ17, LIMITS, both_senses=True)
    # the hexagon of Eq. 19 in both senses, from the lower-left corner counterclockwise (symmetric about 0)
    assert [tuple(v) for v in both.vertices] == [
        (R(-22528, 25), R(-976, 5)), (R(2048, 25), R(-976, 5)), (R(22528, 25), R(-464, 5)),
        (R(22528, 25), R(976, 5)), (R(-2048, 25), R(976, 5)), (R(-22528, 25), R(464, 5))]


def test_small_coefficients_scale_the_vertices():
    # A/1000 has every c·A_j below 1; its domain is Eq. 17's scaled by 1/1000, vertex for vertex
    big, small = torque_domain(EQ17, LIMITS), torque_domain(EQ17 / 1000, LIMITS)
    assert [v / 1000 for v in big.vertices] == list(small.vertices)
    assert [(q.lower * 1000, q.upper * 1000) for q in small.inequalities] == [(q.lower, q.upper) for q in big.inequalities]


def test_symbolic_limits_and_symbolic_normals_in_the_outputs():
    D = torque_domain(EQ17)
    assert D.limits == sympy.symbols("xi1:4", positive=True) and len(D.limits) == 3
    assert "  - \\frac{1024 \\hat{\\xi}_{2}}{25} &\\le \\tau_{1} \\le \\frac{1024 \\hat{\\xi}_{1}}{25} \\\\\n" in D.latex()
    assert "192 \\hat{\\xi}_{3}\n\\end{align*}" in D.latex()
    q = torque_domain(A23).to_dict()["inequalities"][0]
    assert q["normal"] == ["a23", "-a13"] and q["spanning"] == [3]
    assert q["upper"] == "xi1*Max(0, a11*a23 - a13*a21) + xi2*Max(0, a12*a23 - a13*a22)"


def test_closed_form_latex_in_full_and_by_named_cofactors():
    full = closed_form(A23)[0].latex()  # the 2×2 minors |A_23|, |A_13| written out (Eq. 23)
    assert full == ("\\min\\left(0, a_{11} a_{23} - a_{13} a_{21}\\right)\\hat\\xi_{1} + \\min\\left(0, a_{12} a_{23} - "
                    "a_{13} a_{22}\\right)\\hat\\xi_{2} \\le - a_{13} \\tau_{2} + a_{23} \\tau_{1} \\le "
                    "\\max\\left(0, a_{11} a_{23} - a_{13} a_{21}\\right)\\hat\\xi_{1} + \\max\\left(0, a_{12} a_{23} - "
                    "a_{13} a_{22}\\right)\\hat\\xi_{2}")
    # n = 3: the normal's entries are 2×2 cofactors (Eq. 22), named M<r>_<ij> and written Δ^{(r)}_{ij}
    b = sympy.Matrix(3, 4, sympy.symbols("b11:15 b21:25 b31:35"))
    plane = closed_form(b)[0]
    assert plane.named_normal == tuple(sympy.Symbol(s) * f for s, f in (("M1_12", 1), ("M2_12", -1), ("M3_12", 1)))
    assert ("\\le \\Delta^{(1)}_{12} \\tau_{1} - \\Delta^{(2)}_{12} \\tau_{2} + \\Delta^{(3)}_{12} \\tau_{3} \\le"
            in plane.latex(named=True))


def test_three_d_vertices_are_the_hull_vertices_of_the_corners():
    # a 3 × 4 zonotope in general position has 2·(C(3,0) + C(3,1) + C(3,2)) = 14 vertices (Zaslavsky);
    # the 16 corner images Aξ, ξ ∈ {0, ξ̂}⁴, have exactly those as their convex hull's vertices
    A = sympy.Matrix([[2, -1, 0, 1], [1, 1, -1, 0], [0, 1, 1, -1]])
    limits = [1, 2, 1, 3]
    D = torque_domain(A, limits)
    points = np.array([[float(x) for x in p] for p in _corner_images(A, limits, [0, 0, 0, 0])])
    hull = {tuple(np.round(points[i], 9)) for i in ConvexHull(points).vertices}
    assert len(D.vertices) == 14 == len(hull)
    assert {tuple(round(float(x), 9) for x in v) for v in D.vertices} == hull


def test_the_domain_command_prints_the_named_form_with_its_where_block(capsys):
    from synthesis.cli import main

    matrix = '[["a11","a12","a13"],["a21","a22","a23"]]'
    assert main(["domain", "--matrix", matrix, "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    a = sympy.Matrix(2, 3, sympy.symbols("a11 a12 a13 a21 a22 a23"))
    names = {s: sympy.Symbol(s) for s in data["closed_form_definitions"]}
    definitions = {names[s]: sympy.sympify(v) for s, v in data["closed_form_definitions"].items()}
    assert definitions == {names["D1"]: a[:, [1, 2]].det(), names["D2"]: a[:, [0, 2]].det(),
                           names["D3"]: a[:, [0, 1]].det()}
    for plane in data["closed_form"]:  # the named coefficients substitute back to the full ones, exactly
        for named, full in zip(plane["coefficients_named"], plane["coefficients"]):
            assert sympy.expand(sympy.sympify(named, locals=names).xreplace(definitions) - sympy.sympify(full)) == 0
    assert main(["domain", "--matrix", matrix]) == 0
    text = capsys.readouterr().out
    assert ("omitting drives 1, 2: xi1*Min(0, D2) + xi2*Min(0, D1) <= -a13*tau2 + a23*tau1 <= "
            "xi1*Max(0, D2) + xi2*Max(0, D1)") in text and "between" not in text
    assert text.startswith("motor senses: given; not redefined, since the sign of null vector entry 1 ")
    assert "where\n  D1 = a12*a23 - a13*a22\n" in text
    assert main(["domain", "--matrix", matrix, "--format", "latex"]) == 0
    assert r"\Delta_1 &= a_{12} a_{23} - a_{13} a_{22}" in capsys.readouterr().out


# ---- mutation survivors of the second round (issue 15), each against a hand derivation ----

def test_a_vertex_on_two_lower_facets_is_in_the_domain():
    # Eq. 17 with ξ̂ = (10, 12, 6): ξ = (0, 12, 6) gives τ = (−12288/25, −144), the least τ1 and the least τ2
    D = torque_domain(EQ17, [10, 12, 6])
    corner = [R(-12288, 25), -144]
    assert D.contains(corner)
    assert not D.contains([R(-12288, 25) - R(1, 1000), -144]) and not D.contains([R(-12288, 25), -144 - R(1, 1000)])


def _generic(n, k):
    return sympy.Matrix(n, k, lambda i, j: sympy.Symbol(f"a{i + 1}{j + 1}"))


def test_the_closed_form_text_is_written_by_name():
    # generic 3 x 4: omitting drives 1, 2 the plane is spanned by A3, A4, so c = A3 × A4 (by hand), and
    # c·A1 = det[A1 A3 A4] = Δ2, c·A2 = det[A2 A3 A4] = Δ1
    a = _generic(3, 4)
    text = closed_form(a).to_text().splitlines()
    assert text[0] == ("omitting drives 1, 2: xi1*Min(0, D2) + xi2*Min(0, D1) <= M1_12*tau1 - M2_12*tau2 + M3_12*tau3"
                       " <= xi1*Max(0, D2) + xi2*Max(0, D1)")
    assert "  M1_12 = a23*a34 - a24*a33" in text


def test_a_boundary_plane_is_expanded_unless_asked_by_name():
    a = _generic(3, 4)
    plane = closed_form(a).planes[0]
    tau = sympy.symbols("tau1:4")
    cross = a[:, 2].cross(a[:, 3])  # c = A3 × A4, by hand
    assert sympy.expand(plane.expression() - sum(c * t for c, t in zip(cross, tau))) == 0
    M1, M2, M3 = sympy.symbols("M1_12 M2_12 M3_12")
    assert plane.expression(named=True) == M1 * tau[0] - M2 * tau[1] + M3 * tau[2]
    assert "a_{23} a_{34}" in plane.latex() and r"\Delta^{(1)}_{12}" not in plane.latex()
    assert r"\Delta^{(1)}_{12} \tau_{1}" in plane.latex(named=True)


def test_the_closed_form_latex_names_the_ratios_and_brackets_only_sums():
    # the experimental arm in stage ratios: A = [[ρ11ρ12, ρ21ρ22, 0], [ρ11ρ12ρ13ρ14, 0, −ρ31ρ32ρ33]]
    rho = {name: sympy.Symbol(name) for name in ("rho1_1", "rho1_2", "rho1_3", "rho1_4", "rho2_1", "rho2_2",
                                                  "rho3_1", "rho3_2", "rho3_3")}
    r = sympy.Matrix([[rho["rho1_1"] * rho["rho1_2"], rho["rho2_1"] * rho["rho2_2"], 0],
                      [rho["rho1_1"] * rho["rho1_2"] * rho["rho1_3"] * rho["rho1_4"], 0,
                       -rho["rho3_1"] * rho["rho3_2"] * rho["rho3_3"]]])
    tex = closed_form(r).to_latex()
    # In these senses (those of Eq. 16, μ2 < 0) the plane omitting drives 1, 2 has c = (1, 0) (after
    # dividing by ρ31ρ32ρ33) and c·A1 = ρ11ρ12 > 0, c·A2 = ρ21ρ22 > 0 by hand, so
    # 0 ≤ τ1 ≤ ρ11ρ12 ξ̂1 + ρ21ρ22 ξ̂2 (not "between" the two: that holds only once drive 2 is redefined);
    # every bound is then a product of ratios, written out, and no name is left to define
    assert r"& 0 \le \tau_{1} \le \rho_{1,1} \rho_{1,2}\hat\xi_{1} + \rho_{2,1} \rho_{2,2}\hat\xi_{2} \\" in tex
    assert r"& - \rho_{3,1} \rho_{3,2} \rho_{3,3}\hat\xi_{3} \le \tau_{2} \le \rho_{1,1} \rho_{1,2} \rho_{1,3} \rho_{1,4}\hat\xi_{1}" in tex
    assert "where" not in tex
    assert "rho1" not in tex and "rho2" not in tex and r"\left(\Delta_2\right)" not in tex


def test_a_unit_coefficient_is_written_as_the_limit_alone():
    # A = [[1, −1, 0], [1, 0, −1]]: omitting drives 1, 2 leaves A3 = (0, −1), so c = (1, 0) turned positive and
    # c·A1 = 1, c·A2 = −1 (by hand): −ξ̂2 ≤ τ1 ≤ ξ̂1, no "1" written, no brackets, no double negative
    rows = closed_form([[1, -1, 0], [1, 0, -1]]).to_latex().splitlines()
    assert rows[2] == r"  & - \hat\xi_{2} \le \tau_{1} \le \hat\xi_{1} \\"
    assert rows[3] == r"  & - \hat\xi_{3} \le \tau_{2} \le \hat\xi_{1} \\"


# ---- issue 26: a facet counted twice on a symbolic A ----

def _parallel_normals(a, b) -> bool:
    """Whether two normals are parallel: every 2 × 2 minor of [a b] vanishes identically (by hand)."""
    return all(sympy.expand(a[r] * b[s] - a[s] * b[r]) == 0 for r in range(len(a)) for s in range(r + 1, len(a)))


def test_issue_26_parallel_symbolic_normals_are_one_facet():
    """[[1, a, 0, 2a], [0, b, 1, 2b]]: columns 2 and 4 are parallel, so their normals [b, −a] and
    [2b, −2a] are one hyperplane (the wrong answer listed both, four planes for three)."""
    from synthesis.domain import hyperplanes

    a, b = sympy.symbols("a b")
    planes = hyperplanes([[1, a, 0, 2 * a], [0, b, 1, 2 * b]])
    assert [(list(c), s) for c, s in planes] == [([b, -a], (2, 4)), ([1, 0], (3,)), ([0, 1], (1,))]
    assert len(torque_domain([[1, a, 0, 2 * a], [0, b, 1, 2 * b]]).inequalities) == 3


@settings(max_examples=40, deadline=None)
@given(n=st.sampled_from([2, 3]), extra=st.sampled_from([1, 2]), symbolic=st.booleans(), data=st.data())
def test_no_two_facets_are_parallel_and_every_spanning_set_has_one(n, extra, symbolic, data):
    """For random numeric and symbolic matrices, some with a column that is a multiple of another,
    the facets of :func:`hyperplanes` and of the closed form are pairwise non-parallel (a facet counted
    twice fails), and every spanning set's cofactor normal (Eq. 22, sympy's determinants) is parallel
    to one of them (a facet dropped fails)."""
    from synthesis.domain import hyperplanes
    from synthesis.exact import cofactor_normal

    k = n + extra
    names = sympy.symbols("a b c")
    draw = lambda: data.draw(st.integers(-3, 3))  # noqa: E731
    entry = lambda: draw() * (names[draw() % 3] if symbolic and draw() > 0 else 1)  # noqa: E731
    columns = [[entry() for _ in range(n)] for _ in range(k - 1)]
    factor = data.draw(st.sampled_from([2, -3])) * (names[0] if symbolic else 1)
    columns.append([factor * x for x in columns[data.draw(st.integers(0, k - 2))]])  # parallel to another
    A = sympy.Matrix(columns).T
    if sympy.expand(A.subs({s: v for s, v in zip(names, (2, 3, 5))})).rank() < n:
        return
    planes = [list(c) for c, _ in hyperplanes(A)]
    for p, q in itertools.combinations(planes, 2):
        assert not _parallel_normals(p, q)
    for S in itertools.combinations(range(k), n - 1):
        c = [sympy.expand(x) for x in cofactor_normal(A[:, list(S)])]
        if any(x != 0 for x in c):
            assert sum(_parallel_normals(c, p) for p in planes) == 1
    # the closed form by named minors lists the same hyperplanes, each once
    closed = [list(p.normal) for p in closed_form(A)]
    for p, q in itertools.combinations(closed, 2):
        assert not _parallel_normals(p, q)
    assert len(closed) == len(planes) and all(sum(_parallel_normals(c, p) for p in planes) == 1 for c in closed)
    if k > n + 1:  # and the catalog's form by named minors (for k = n + 1 it keeps one plane per omitted pair)
        form = minor_form(A)
        named = [[form.expand(x) for x in p.normal] for p in form.planes]
        assert len(named) == len(planes) and all(sum(_parallel_normals(c, p) for p in planes) == 1 for c in named)
