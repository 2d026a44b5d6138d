"""Null vector and sign normalisation (Eq. 16, 17)."""

import functools
import math

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R

from synthesis import InputError
from synthesis.statics import normalize_signs, null_vector

EQ16 = sympy.Matrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])


def test_eq_16_null_vector():
    assert list(null_vector(EQ16)) == [75, -75, 16]


def test_eq_17_normalisation():
    out = normalize_signs(EQ16)
    assert out.structure_matrix == sympy.Matrix([[R(1024, 25), R(-1024, 25), 0], [R(128, 25), 0, -24]])
    assert list(out.null_vector) == [75, 75, 16]
    assert out.flipped_drives == (2,)


def test_one_dof_train_of_fig_1():
    # Eq. 2: τ_f = [-(N_f/N_1), -(N_f/N_2)] ξ; drives in opposite senses.
    n1, n2, nf = sympy.symbols("N1 N2 Nf", positive=True)
    A = sympy.Matrix([[-nf / n1, -nf / n2]])
    mu = null_vector(A)
    assert sympy.simplify(A * mu) == sympy.zeros(1, 1)
    assert sympy.simplify(mu[0] / mu[1] + n1 / n2) == 0


def test_symbolic_null_vector():
    a = sympy.Matrix(2, 3, sympy.symbols("a11 a12 a13 a21 a22 a23"))
    mu = null_vector(a)
    assert sympy.expand(a * mu) == sympy.zeros(2, 1)


def test_rank_deficient_and_wrong_shapes():
    with pytest.raises(InputError, match="rank below 2"):
        null_vector([[1, 2, 3], [2, 4, 6]])
    with pytest.raises(InputError, match="at least 3 drives"):
        null_vector([[1, 2], [3, 4]])
    with pytest.raises(InputError, match="entry 3 is zero"):
        normalize_signs([[1, 1, 1], [1, 1, 2]])


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.lists(st.lists(st.fractions(-20, 20, max_denominator=12), min_size=n + 1, max_size=n + 1), min_size=n, max_size=n)))
def test_null_vector_of_random_rational_matrices(rows):
    A = sympy.Matrix([[R(x.numerator, x.denominator) for x in row] for row in rows])
    if A.rank() < A.rows:
        with pytest.raises(InputError):
            null_vector(A)
        return
    mu = null_vector(A)
    assert A * mu == sympy.zeros(A.rows, 1)
    assert all(m.is_integer for m in mu)
    assert functools.reduce(math.gcd, [int(m) for m in mu]) == 1
    assert next(m for m in mu if m != 0) > 0
    # the same line as sympy's own null space
    (basis,) = A.nullspace()
    assert sympy.Matrix.hstack(basis, mu).rank() == 1
    if all(m != 0 for m in mu):
        out = normalize_signs(A)
        assert all(m > 0 for m in out.null_vector)
        assert out.structure_matrix * out.null_vector == sympy.zeros(A.rows, 1)


def test_drive_bounds_are_eq_19():
    from synthesis.sizing import drive_bounds

    A = normalize_signs(EQ16).structure_matrix
    bounds = {(b.drive, b.other): list(b.weights) for b in drive_bounds(A)}
    # Eq. 19 read as xi_j >= w . tau on each facet
    assert bounds == {
        (1, 2): [R(25, 1024), 0],                # tau1 <= 40.96 xi1
        (1, 3): [0, R(25, 128)],                 # tau2 <= 5.12 xi1
        (2, 1): [-R(25, 1024), 0],               # -40.96 xi2 <= tau1
        (2, 3): [-R(25, 1024), R(25, 128)],      # -40.96 xi2 <= tau1 - 8 tau2
        (3, 1): [0, -R(1, 24)],                  # -24 xi3 <= tau2
        (3, 2): [R(1, 192), -R(8, 192)],         # tau1 - 8 tau2 <= 192 xi3
    }
