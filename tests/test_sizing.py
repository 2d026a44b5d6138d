"""Actuator sizing (Eq. 25): Eq. 17's arm exactly, random matrices against an independent LP."""

import random

import numpy as np
import pytest
import sympy
from scipy.optimize import linprog
from sympy import Rational as R

from random_matrices import biased_matrix, rational_vector
from synthesis import InputError
from synthesis.domain import torque_domain
from synthesis.sizing import box_vertices, read_samples, size_actuators

EQ17 = sympy.Matrix([[R(1024, 25), R(-1024, 25), 0], [R(128, 25), 0, -24]])


def test_eq_17_box_is_exact_and_every_vertex_realisable():
    box = box_vertices([100, 50])
    s = size_actuators(EQ17, box)
    # by hand from Eq. 19: xi1 >= tau2/5.12, xi2 >= (8 tau2 - tau1)/40.96, xi3 >= (tau1 - 8 tau2)/192
    assert s.actuator_limits == (R(625, 64), R(3125, 256), R(125, 48))
    assert [(b.drive, list(b.normal), b.side) for b in s.binding] == [(1, [0, 1], "upper"), (2, [1, -8], "lower"), (3, [1, -8], "upper")]
    for tau, xi in zip(box, s.drive_torques):
        assert EQ17 * xi == tau
        assert all(0 <= x <= hi for x, hi in zip(xi, s.actuator_limits))
    D = torque_domain(EQ17, s.actuator_limits)
    assert all(D.contains(t) for t in box)
    # least: any smaller limit on one drive loses a corner of the box
    for j in range(3):
        smaller = list(s.actuator_limits)
        smaller[j] -= R(1, 1000)
        assert not all(torque_domain(EQ17, smaller).contains(t) for t in box)
    assert s.to_dict()["actuator_limits"] == ["625/64", "3125/256", "125/48"]


def _lp_check(A, taus, objective):
    """An independent LP on floats: limits xi_hat and one xi per sample, A xi = tau, 0 <= xi <= xi_hat."""
    n, k = A.shape
    m = len(taus)
    size = k * (m + 1) + 1  # xi_hat, xi^(1..m), t
    Af = np.array(A.tolist(), dtype=float)
    A_eq = np.zeros((n * m, size))
    b_eq = np.zeros(n * m)
    A_ub = np.zeros((k * m + k, size))
    for s, tau in enumerate(taus):
        A_eq[n * s:n * (s + 1), k * (s + 1):k * (s + 2)] = Af
        b_eq[n * s:n * (s + 1)] = [float(x) for x in tau]
        for j in range(k):
            A_ub[k * s + j, k * (s + 1) + j] = 1
            A_ub[k * s + j, j] = -1
    for j in range(k):
        A_ub[k * m + j, j] = 1
        A_ub[k * m + j, size - 1] = -1
    cost = np.zeros(size)
    if objective == "total":
        cost[:k] = 1
    else:
        cost[-1] = 1
    res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(len(A_ub)), A_eq=A_eq, b_eq=b_eq, bounds=[(0, None)] * size, method="highs")
    assert res.status == 0
    return res.fun


@pytest.mark.parametrize("n,extra", [(2, 1), (2, 2), (3, 1), (3, 2), (4, 1), (4, 2)])
@pytest.mark.parametrize("objective", ["total", "max"])
def test_sizing_equals_a_linear_programme(n, extra, objective):
    rng = random.Random(10 * n + extra)
    for _ in range(2):
        A = biased_matrix(rng, n, n + extra)
        taus = [rational_vector(rng, n) for _ in range(5)]
        s = size_actuators(A, taus, objective)
        # for k = n + 1 the decoupled limits are least drive by drive, so both objectives hold
        value = sum(s.actuator_limits) if objective == "total" else max(s.actuator_limits)
        expected = _lp_check(A, taus, objective)
        assert abs(float(value) - expected) <= 1e-6 * max(1.0, expected)
        for tau, xi in zip(taus, s.drive_torques):
            assert A * xi == tau and all(0 <= x <= hi for x, hi in zip(xi, s.actuator_limits))
        assert all(x.is_Rational for x in s.actuator_limits)


def test_samples_from_csv():
    taus = read_samples("tau1,tau2\n100,50\n\n-100,-50.5\n", 2)
    assert taus == [sympy.Matrix([100, 50]), sympy.Matrix([-100, R(-101, 2)])]
    with pytest.raises(InputError, match="sample 2 has 3 torques"):
        read_samples("1,2\n1,2,3\n", 2)
    with pytest.raises(InputError, match="no torques"):
        read_samples("tau1,tau2\n", 2)


def test_bad_sizing_input():
    with pytest.raises(InputError, match="box entry 2 must be a number at least 0"):
        box_vertices([1, -1])
    with pytest.raises(InputError, match="redefine motor 2"):
        size_actuators([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]], box_vertices([1, 1]))
    with pytest.raises(InputError, match="objective"):
        size_actuators(EQ17, box_vertices([1, 1]), "least")
    with pytest.raises(InputError, match="needs 2 entries"):
        size_actuators(EQ17, [[1, 2, 3]])
