"""The minor form of Eq. 22-25: named minors substitute back to the full bounds exactly."""

import itertools
import random

import pytest
import sympy
from sympy import Rational as R

from synthesis.construction import basic_mechanism
from synthesis.boundary import closed_form
from synthesis.domain import torque_domain
from synthesis.kinematics import stage_ratios, structure_matrix, structure_matrix_ratios
from synthesis.minors import expand_names, minor_form
from synthesis.patterns import admissible_patterns

from identities import is_identity

EQ17 = sympy.Matrix([[R(1024, 25), R(-1024, 25), 0], [R(128, 25), 0, -24]])


def _sample(n, k, count, seed):
    patterns = list(admissible_patterns(n, k))
    return random.Random(seed).sample(patterns, min(count, len(patterns)))


def _teeth(form, mechanism, x):
    """A named expression in tooth numbers: names, then ratios, substituted."""
    return expand_names(x, form.definitions | {r.symbol: r.teeth for r in stage_ratios(mechanism)})


@pytest.mark.parametrize("n", [2, 3, pytest.param(4, marks=pytest.mark.slow)])
def test_named_minors_substitute_back_to_the_determinants_in_tooth_numbers(n):
    # independent: sympy's own Matrix.det of the sub-matrices of A(N); each identity exact, in the field
    # of rational functions of the tooth numbers (is_identity)
    k = n + 1
    for pattern in _sample(n, k, 3 if n == 4 else 6, n):
        m = basic_mechanism(pattern)
        A = structure_matrix(m)
        form = minor_form(structure_matrix_ratios(m, A))
        assert all(str(s).isidentifier() for s in form.definitions)
        for j, d in enumerate(form.maximal):
            expected = A[:, [c for c in range(k) if c != j]].det(method="berkowitz")
            assert is_identity(_teeth(form, m, d), expected)
        for plane in form.planes:
            i, j = (x - 1 for x in plane.omitted)
            keep = [c for c in range(k) if c not in (i, j)]
            for r, c in enumerate(plane.normal):
                minor = A[[q for q in range(n) if q != r], keep].det(method="berkowitz") if n > 1 else 1
                assert is_identity(_teeth(form, m, c), (-1) ** r * minor)
            normal = sympy.Matrix([_teeth(form, m, c) for c in plane.normal])
            for col, d in zip((i, j), plane.coefficients):
                assert is_identity(_teeth(form, m, d), (normal.T * A[:, col])[0])
                assert all(is_identity(x) for x in normal.T * A[:, [c for c in keep]])


@pytest.mark.parametrize("n", [2, pytest.param(3, marks=pytest.mark.slow)])
def test_k_above_n_plus_1_gives_the_hyperplanes_of_the_full_domain(n):
    for pattern in _sample(n, n + 2, 4, 10 + n):
        m = basic_mechanism(pattern)
        A = structure_matrix(m)
        form = minor_form(structure_matrix_ratios(m, A))
        ours = [sympy.Matrix([_teeth(form, m, c) for c in p.normal]) for p in form.planes]
        theirs = [q.normal for q in torque_domain(A).inequalities]
        at = dict(zip(sorted(A.free_symbols, key=str), itertools.count(11, 7)))  # distinct teeth, a cheap screen

        def parallel(c, d):  # numerically parallel first (necessary), then exactly
            return ((c * d.T - d * c.T).xreplace(at) == sympy.zeros(n, n)
                    and all(is_identity(x) for x in c * d.T - d * c.T))
        # the same hyperplanes; minor_form keeps a normal scaled by a ratio (the catalog's planes), while
        # torque_domain lists each hyperplane once (issue 26)
        assert all(sum(parallel(c, d) for d in theirs) == 1 for c in ours)
        assert all(sum(parallel(c, d) for d in ours) >= 1 for c in theirs) and len(ours) >= len(theirs)


def test_eq_19_reads_as_in_the_paper():
    form = closed_form(EQ17)
    assert form.definitions == {}
    rows = [(p.omitted, list(p.named_normal), p.bounds(named=True)) for p in form]
    xi1, xi2, xi3 = sympy.symbols("xi1:4", positive=True)
    # omitting (1, 2): 24 tau1 ... scaled by the cofactor -24; the paper's Eq. 19 after dividing it out
    scaled = [(o, [x / next(y for y in c if y) for x in c], sorted(b / next(y for y in c if y) for b in bs))
              for o, c, bs in rows]
    assert sorted((c, sorted(map(str, b))) for _, c, b in scaled) == sorted([
        ([1, -8], sorted(["-1024*xi2/25", "192*xi3"])),
        ([1, 0], sorted(["-1024*xi2/25", "1024*xi1/25"])),
        ([0, 1], sorted(["-24*xi3", "128*xi1/25"])),
    ])
    text = torque_domain(EQ17).text()
    assert "-1024*xi2/25 <= tau1 - 8*tau2 <= 192*xi3" in text


def test_equal_minors_share_a_name_and_zero_minors_vanish():
    a, b, c = sympy.symbols("a b c")
    form = minor_form(sympy.Matrix([[1, 1, 1, 0], [a, b, 0, 1], [a * c, b * c, 0, 0]]))
    assert all(sympy.expand(v) != 0 for v in form.definitions.values())
    values = [sympy.expand(v) for v in form.definitions.values()]
    assert len(values) == len(set(values)) and not any(-v in values for v in values)
    assert 0 in [x for p in form.planes for x in p.normal]


# ---- mutation-testing additions (issue 15): names, LaTeX and shared minors by hand ----

from synthesis.minors import name_latex  # noqa: E402


def test_name_latex_of_every_kind_of_name():
    S = sympy.Symbol
    assert name_latex(S("rho2_3")) == r"\rho_{2,3}" and name_latex(S("rho12_1")) == r"\rho_{12,1}"
    assert name_latex(S("D3")) == r"\Delta_3" and name_latex(S("D_1_12")) == r"\Delta_{1_12}"
    assert name_latex(S("M1_23")) == r"\Delta^{(1)}_{23}"
    assert name_latex(S("sigma4")) == r"\sigma_4" and name_latex(S("xi2")) == r"\hat{\xi}_{2}"
    assert name_latex(S("N7")) == "N_{7}"


def test_expand_names_repeats_and_refuses_a_cycle():
    a, b, D1, D2 = sympy.symbols("a b D1 D2")
    assert expand_names(D2 * a, {D2: D1 + a, D1: b}) == a * (a + b)  # two rounds
    assert expand_names(3, {D1: b}) == 3
    with pytest.raises(ValueError, match="^the definitions refer to each other in a cycle$"):
        expand_names(D1, {D1: D2, D2: D1})


def test_content_and_monomial_are_pulled_out_of_a_named_minor():
    a, b, c = sympy.symbols("a b c")
    f = minor_form(sympy.Matrix([[1, 2 * a, 4 * a], [1, c, b]]))
    # |A without column 1| = 2a·b − 4a·c = 2a(b − 2c); without 2: b − 4a; without 3: c − 2a
    assert [str(v) for v in f.definitions.values()] == ["2*a*(b - 2*c)", "-4*a + b", "-2*a + c"]
    assert sympy.expand(f.expand(f.maximal[0])) == 2 * a * b - 4 * a * c
    mu = [f.expand(x) for x in f.null_vector()]  # μ_j = (−1)^(j+1)|A_j| : A μ = 0 by Cramer's rule
    assert sympy.expand(sympy.Matrix([[1, 2 * a, 4 * a], [1, c, b]]) * sympy.Matrix(mu)) == sympy.zeros(2, 1)
    assert f.null_vector()[1] == -sympy.Symbol("D2")


def test_parallel_normals_give_one_plane_for_k_above_n_plus_1():
    a, b, c, d, e, g = sympy.symbols("a b c d e g")
    # columns 1 and 2 are parallel (A_2 = 2 A_1): the planes spanned by either are the same one
    f = minor_form(sympy.Matrix([[a, 2 * a, b, c], [d, 2 * d, e, g]]))
    assert [(p.spanning, p.omitted) for p in f.planes] == [((4,), (1, 2, 3)), ((3,), (1, 2, 4)), ((1, 2), (1, 3, 4))]
    assert f.planes[0].normal == (g, -c) and f.maximal == ()
    numeric = minor_form(sympy.Matrix([[1, 2, 0, 1], [1, 2, 1, 0]]))
    # c = (0, −1) ⊥ column 4: c·A = (−1, −2, −1, 0) — integers, nothing to name
    assert numeric.planes[0].coefficients == (-1, -2, -1) and numeric.definitions == {}
    assert len(numeric.planes) == 3


def test_labels_of_ten_or_more_drives_are_separated():
    A = sympy.Matrix(1, 11, sympy.symbols("a1:12"))  # n = 1: one plane, c = (1), bounded by every drive
    f = minor_form(A)
    assert len(f.planes) == 1 and f.planes[0].normal == (1,) and f.planes[0].omitted == tuple(range(1, 12))
    B = sympy.Matrix(2, 10, sympy.symbols("b1:21"))
    g = minor_form(B)
    # C(10, 1) = 10 planes, C(10, 2) = 45 distinct 2×2 minors; k ≥ 10 joins column numbers with "_"
    assert len(g.planes) == 10 and len(g.definitions) == 45
    assert [str(s) for s in g.definitions][:2] == ["D_1_10", "D_2_10"]
    assert minor_form(sympy.Matrix(2, 4, sympy.symbols("c1:9"))).planes[0].coefficients[0] == sympy.Symbol("D_14")


def test_long_products_of_ratios_get_a_name_and_short_ones_stay_written_out():
    r = sympy.symbols("r1:5", positive=True)
    A = sympy.Matrix([[1, 1, 0], [r[0] * r[1] * r[2], 0, r[3]]])
    form = minor_form(A)
    # |A_2| = r4 (written out); |A_3| = -r1 r2 r3 (three factors: named, the definition is the product)
    assert form.maximal[1] == r[3]
    named = form.maximal[2]
    assert named.free_symbols <= set(form.definitions) and form.expand(named) == -r[0] * r[1] * r[2]
    for d, j in zip(form.maximal, range(3)):  # and each substitutes back to sympy's determinant
        assert sympy.expand(form.expand(d) - A[:, [c for c in range(3) if c != j]].det()) == 0


# ---- mutation-testing additions (round 3): each naming rule on a matrix small enough to work by hand ----


def test_a_zero_column_spans_no_plane_and_the_others_still_do():
    # n = 2: S = {3} is the zero column (no normal); S = {2} gives c = (2, −1), S = {1} gives c = (1, −1)
    f = minor_form(sympy.Matrix([[1, 1, 0], [1, 2, 0]]))
    assert [(p.omitted, p.normal) for p in f.planes] == [((1, 3), (2, -1)), ((2, 3), (1, -1))]


def test_k_equal_n_plus_1_keeps_one_plane_per_omitted_pair_even_when_two_coincide():
    # columns 1 and 2 parallel: the planes omitting (2, 3) and (1, 3) are the same line, both kept (Eq. 22)
    f = minor_form(sympy.Matrix([[1, 2, 0], [1, 2, 1]]))
    assert [p.omitted for p in f.planes] == [(1, 2), (1, 3), (2, 3)]


def test_normals_parallel_by_a_symbol_are_one_plane_for_k_above_n_plus_1():
    """Column 2 = x·column 1, so S = {2} and S = {1} span one line: its normals x·(x, −1) and (x, −1) are
    one plane pair of D̂ (both bounds scale by x), kept once with both columns spanning it and the normal
    of least degree, the one that does not vanish at x = 0 (the earlier code listed both, as two facets)."""
    x = sympy.Symbol("x", positive=True)
    f = minor_form(sympy.Matrix([[1, x, 1, 0], [x, x**2, 0, 1]]))
    assert [p.normal for p in f.planes] == [(1, 0), (0, -1), (x, -1)]
    assert [p.spanning for p in f.planes] == [(4,), (3,), (1, 2)]
    # the bounds are those of (x, −1)·τ over the drives 2, 3, 4 of S = {1}: c·A = (0, 0, x, −1) by hand
    assert [f.expand(c) for c in f.planes[2].coefficients] == [0, x, -1]


def test_a_catalog_entry_of_five_drives_lists_each_facet_once():
    """g3s2-13 (3 DOF, 5 drives): the spanning sets of its facets are distinct, and no two normals are
    parallel (every 2 × 2 minor of [c c'] vanishing) — it listed τ3 and ρ_{2,1}·τ3 as two facets, both
    spanned by drives 2, 3, 5.  The count equals domain.hyperplanes' at random stage ratios."""
    from synthesis.catalog import catalog_entry
    from synthesis.domain import hyperplanes
    from synthesis.patterns import admissible_patterns

    e = catalog_entry(next(p for p in admissible_patterns(3, 5) if p.name == "g3s2-13"))["data"]
    spans = [tuple(b["spanning"]) for b in e["boundary"]]
    assert len(spans) == len(set(spans))
    defs = {sympy.Symbol(k): sympy.sympify(v) for k, v in e["definitions"].items()}
    normals = [[sympy.sympify(c).xreplace(defs) for c in b["normal"]] for b in e["boundary"]]
    for a, b in itertools.combinations(normals, 2):
        assert any(sympy.expand(a[r] * b[s] - a[s] * b[r]) != 0 for r in range(3) for s in range(r + 1, 3))
    A = sympy.Matrix([[sympy.sympify(c) for c in row] for row in e["structure_matrix_ratios"]])
    ratios = {s: v for s, v in zip(sorted(A.free_symbols, key=str), (2, 3, 5, 7, 11, 13))}
    assert len(hyperplanes(A.xreplace(ratios))) == len(normals)


def test_the_cofactor_names_of_a_generic_3_by_4():
    a = sympy.Matrix(3, 4, sympy.symbols("a1:4(1:5)"))
    f = minor_form(a)
    M1, M2, M3, D1, D2 = sympy.symbols("M1_12 M2_12 M3_12 D1 D2")
    # the plane omitting drives 1, 2 is spanned by columns 3, 4: c_r = (−1)^(r+1) |A^r_12| (rows without r)
    assert f.planes[0].normal == (M1, -M2, M3) and f.planes[0].coefficients == (D2, D1)
    s = {str(v): v for v in a}
    assert f.definitions[M1] == s["a23"] * s["a34"] - s["a24"] * s["a33"]
    assert f.definitions[M2] == s["a13"] * s["a34"] - s["a14"] * s["a33"]
    assert f.definitions[M3] == s["a13"] * s["a24"] - s["a14"] * s["a23"]
    assert [str(p.normal[0]) for p in f.planes] == ["M1_12", "M1_13", "M1_14", "M1_23", "M1_24", "M1_34"]


def test_a_named_minor_has_its_numeric_content_and_monomial_outside():
    x, y, z = sympy.symbols("x y z")
    # |A_1| = x²·y + x²·z and |A_3| = 2y + 2z (columns 2, 3 and 1, 2)
    f = minor_form(sympy.Matrix([[1, x**2, x**2], [-1, -z, y]]))
    D1 = sympy.Symbol("D1")
    assert str(f.definitions[D1]) == "x**2*(y + z)"
    g = minor_form(sympy.Matrix([[2, -2, 1], [z, y, 0]]))
    assert str(g.definitions[sympy.Symbol("D3")]) == "2*(y + z)"
    # a negative minor keeps its sign inside, the positive content 2 outside (as the committed catalogs print it)
    h = minor_form(sympy.Matrix([[-2, 2, 1], [z, y, 0]]))
    assert str(h.definitions[sympy.Symbol("D3")]) == "2*(-y - z)"


def test_a_product_of_two_ratios_stays_written_out_and_equal_minors_share_a_name():
    x, y, z = sympy.symbols("x y z")
    assert minor_form(sympy.Matrix([[x, 0, 1], [0, y, 1]])).maximal == (-y, x, x * y)
    # columns 1 and 2 equal: |A_1| = |A_2| = xz − y, |A_3| = 0
    f = minor_form(sympy.Matrix([[x, x, 1], [y, y, z]]))
    D1 = sympy.Symbol("D1")
    assert f.maximal == (D1, D1, 0) and f.definitions == {D1: x * z - y}


def test_minors_in_tooth_numbers_are_named_as_cancelled_fractions():
    N1, N2, N3 = sympy.symbols("N1 N2 N3", positive=True)
    f = minor_form(sympy.Matrix([[N2 / N1, N3 / N1, 1], [N3 / N2, 1, N2 / N3]]))
    D2, D3 = sympy.symbols("D2 D3")
    # |A_3| = N2/N1 − N3²/(N1 N2), |A_2| = N2²/(N1 N3) − N3/N2 (by hand)
    assert sympy.cancel(f.maximal[0] - (N2 - N1) / N1) == 0 and f.maximal[1:] == (D2, D3)
    assert sympy.cancel(f.definitions[D3] - (N2**2 - N3**2) / (N1 * N2)) == 0
    assert sympy.cancel(f.definitions[D2] - (N2**3 - N1 * N3**2) / (N1 * N2 * N3)) == 0


# ---- maximal_by_cofactors (Eq. 22): each Δ_j by its shortest cofactor expansion ----

def _substituted(expr, definitions):
    for _ in range(4):
        expr = sympy.sympify(expr).subs(definitions)
    return sympy.expand(expr)


def test_maximal_minors_by_cofactors_substitute_back_to_the_determinants():
    from synthesis.minors import maximal_by_cofactors

    a, b, c, d, e, f, g, h = sympy.symbols("a:h", positive=True)
    ones = sympy.Matrix([[1, 1, 1, 1], [-a, -b, -c, -d], [a * e, b * f, c * g, d * h]])
    generic = sympy.Matrix(3, 4, lambda i, j: sympy.Symbol(f"a{i + 1}{j + 1}"))
    for A in (ones, generic):
        form = minor_form(A)
        defs = maximal_by_cofactors(form, A)
        assert list(defs) == list(form.definitions)  # the same names, in the same order
        for j in range(1, 5):
            D = sympy.Symbol(f"D{j}")
            if D not in defs:
                continue
            named = defs[D].free_symbols & {sympy.Symbol(f"D{i}") for i in range(1, 5)}
            assert not named  # a Δ never refers to another Δ: no cycles
            minor = A[:, [c for c in range(4) if c != j - 1]].det()  # |A_j|, sympy's own determinant
            assert _substituted(defs[D], defs) == sympy.expand(minor)
            assert len(str(defs[D])) <= len(str(form.definitions[D]))
    # the first row of ones: expanding |A_1| = |A2 A3 A4| along it gives the three minors of rows 2 and 3, by hand
    defs = maximal_by_cofactors(minor_form(ones), ones)
    M = sympy.symbols("M1_12 M1_13 M1_14")
    assert defs[sympy.Symbol("D1")] == M[0] - M[1] + M[2]


def test_maximal_minors_are_left_expanded_when_k_exceeds_n_plus_1():
    from synthesis.minors import maximal_by_cofactors

    A = sympy.Matrix(2, 4, lambda i, j: sympy.Symbol(f"a{i + 1}{j + 1}"))
    form = minor_form(A)
    assert maximal_by_cofactors(form, A) == dict(form.definitions)
