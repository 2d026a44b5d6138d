"""The exact kernel (synthesis.exact), cross-checked against sympy's plain Matrix methods."""

import math

import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R

from synthesis.exact import (
    as_matrix,
    cofactor_normal,
    det,
    exact,
    is_zero,
    primitive_vector,
    rank,
    signed_minors,
    tidy,
)

fractions = st.fractions(-30, 30, max_denominator=9).map(lambda x: R(x.numerator, x.denominator))


def test_decimals_are_read_as_they_print():
    assert exact(sympy.Float(40.96)) == R(1024, 25)
    assert as_matrix([[40.96, 40.96, 0], [5.12, 0, -24]])[1, 0] == R(128, 25)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.lists(st.lists(fractions, min_size=n, max_size=n), min_size=n, max_size=n)))
def test_det_and_rank_agree_with_sympy_matrix(rows):
    M = sympy.Matrix(rows)
    assert det(M) == M.det(method="bareiss")
    assert rank(M) == M.rank()


@settings(max_examples=80, deadline=None)
@given(st.lists(fractions, min_size=1, max_size=5))
def test_primitive_vector_is_the_primitive_integer_multiple(v):
    out = primitive_vector(v)
    if all(x == 0 for x in v):
        assert out == [0] * len(v)
        return
    assert all(x.is_Integer for x in out) and math.gcd(*[int(x) for x in out]) == 1
    first = next(x for x in out if x != 0)
    assert first > 0
    # parallel to v: every 2 × 2 minor of [v; out] vanishes
    assert all(v[i] * out[j] == v[j] * out[i] for i in range(len(v)) for j in range(len(v)))


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 4).flatmap(lambda n: st.lists(st.lists(fractions, min_size=n + 1, max_size=n + 1), min_size=n, max_size=n)))
def test_signed_minors_and_cofactor_normals_are_orthogonal(rows):
    A = sympy.Matrix(rows)
    n = A.rows
    assert A * sympy.Matrix(signed_minors(A)) == sympy.zeros(n, 1)
    c = sympy.Matrix(cofactor_normal(A[:, : n - 1]))
    assert (c.T * A[:, : n - 1]) == sympy.zeros(1, n - 1)
    # and c·a is ± det[A_S | a] for a further column (Eq. 22)
    a = A[:, n - 1]
    assert (c.T * a)[0] == (-1) ** (n + 1) * A[:, :n].det()


def test_tidy_is_one_fraction_with_the_factors_out():
    N1, N2, N3 = sympy.symbols("N1 N2 N3", positive=True)
    x = tidy(N1 * N2 / (N2 * N3) + N1 / N3)
    assert x == 2 * N1 / N3 and tidy(R(3, 4)) == R(3, 4)
    assert is_zero(N1 / (N1 + 1) - 1 + 1 / (N1 + 1)) and not is_zero(N1)
