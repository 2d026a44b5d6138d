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
from synthesis.domain import closed_form, limit_symbols, torque_domain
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
    assert "omitting drives (1, 2): -a13*tau2 + a23*tau1 between D2*xi1, D1*xi2" in text
    assert "where\n  D1 = a12*a23 - a13*a22\n" in text
    assert main(["domain", "--matrix", matrix, "--format", "latex"]) == 0
    assert r"\Delta_1 &= a_{12} a_{23} - a_{13} a_{22}" in capsys.readouterr().out
