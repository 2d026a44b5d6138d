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


@pytest.mark.slow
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


# -- pseudo-inverse, Eq. 11-12, the bias and the controllability test ----------

import random  # noqa: E402

from scipy.optimize import linprog  # noqa: E402

from random_matrices import biased_matrix, rational_matrix, rational_vector  # noqa: E402
from synthesis.statics import (  # noqa: E402
    exact_linprog,
    least_bias,
    null_space,
    pseudo_inverse,
    solve_torques,
    unidirectional_controllability,
)

EQ17 = normalize_signs(EQ16).structure_matrix


def test_pseudo_inverse_is_moore_penrose():
    P = pseudo_inverse(EQ17)
    assert EQ17 * P == sympy.eye(2)
    assert P == sympy.Matrix(EQ17).pinv()


def test_least_bias_of_eq_17_by_hand():
    # tau = (100, 50), preload 1: tau2 = 5.12 xi1 - 24 xi3 with xi3 = 1 gives xi1 = 925/64
    s = solve_torques(EQ17, [100, 50], preload=1)
    assert list(s.drive_torques) == [R(925, 64), R(3075, 256), 1]
    b = least_bias(EQ17, [100, 50], preload=1, limits=[10, 10, 10])
    assert b.binding == 3 and not b.feasible  # xi1 = 925/64 > 10
    assert solve_torques(EQ17, [100, 50], preload=1, limits=[10, 10, 10]) is None


def test_least_bias_refuses_unnormalised_senses():
    with pytest.raises(InputError, match="entry 2 is -75"):
        least_bias(EQ16, [1, 1])


def test_dead_drive_is_named():
    A = [[1, 1, 0, 0], [0, 0, 1, 0]]  # xi3 = 0 on every null vector
    assert unidirectional_controllability(A).dead_drives == (3,)
    with pytest.raises(InputError, match="zero on drive 3"):
        solve_torques(A, [1, 1])
    assert unidirectional_controllability([[1, -1, 0, 0], [0, 1, -1, -1]]).controllable


def test_null_space_of_k_n_plus_2():
    A = rational_matrix(random.Random(4), 3, 5)
    N = null_space(A)
    assert N.shape == (5, 2) and A * N == sympy.zeros(3, 2) and N.rank() == 2


@settings(max_examples=40, deadline=None)
@given(st.tuples(st.integers(2, 4), st.integers(1, 2), st.integers(0, 10**6)), st.integers(0, 5))
def test_eq_11_and_12_properties(case, preload):
    n, extra, seed = case
    rng = random.Random(seed)
    A = biased_matrix(rng, n, n + extra)
    tau = rational_vector(rng, n)
    s = solve_torques(A, tau, preload=preload)
    assert A * s.drive_torques == tau
    assert A * s.homogeneous == sympy.zeros(n, 1)          # the homogeneous term never changes tau
    assert (s.particular.T * s.homogeneous)[0] == 0        # Eq. 12
    assert s.particular == pseudo_inverse(A) * tau
    assert min(s.drive_torques) == preload                 # the least bias: some drive sits at the preload
    if extra == 1:
        b = least_bias(A, tau, preload)
        assert s.drive_torques[b.binding - 1] == preload   # exactly the binding drive
        # an independent LP: min lambda with A+tau + lambda mu >= preload
        p, mu = [float(x) for x in s.particular], [float(x) for x in null_vector(A)]
        res = linprog([1], A_ub=[[-m] for m in mu], b_ub=[x - preload for x in p], bounds=[(None, None)], method="highs")
        assert abs(res.x[0] - float(b.least)) < 1e-6 * max(1, abs(res.x[0]))
    else:
        # the LP bias is the least total drive torque (checked against HiGHS on floats)
        res = linprog([1] * A.cols, A_eq=[[float(x) for x in A.row(i)] for i in range(n)],
                      b_eq=[float(x) for x in tau], bounds=[(preload, None)] * A.cols, method="highs")
        assert abs(res.fun - float(sum(s.drive_torques))) < 1e-6 * max(1, abs(res.fun))


def test_exact_linprog_is_exact_and_reports_infeasible():
    x = exact_linprog([1, 1], ub=([[-1, -2], [-3, -1]], [-2, -3]))
    assert list(x) == [R(4, 5), R(3, 5)]
    assert exact_linprog([1], ub=([[1]], [-1])) is None
