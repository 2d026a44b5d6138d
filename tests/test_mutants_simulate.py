"""The simulation's plant, controller, meshes, trajectory and integrator against hand derivations (issue 26).

Fast tests for the mutation runs of ``synthesis/simulate/*`` (one file at a
time): one-DOF or two-DOF bodies of constant inertia, horizons of a few
milliseconds.  Each expectation comes from outside the code under test: the
reflection of a line's parameters through its ratio r (K/r², C/r², J/r², r b)
and the dead-zone contact written out element by element, the free response of
a linear oscillator in closed form, the quintic's values and derivatives at
chosen times by hand, the allocation against a brute force or
``scipy.optimize.linprog``.  Each docstring names the wrong answer it catches.
"""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest
import sympy
from scipy.optimize import linprog, minimize

from synthesis.io import InputError
from synthesis.simulate.control import (
    conventional_controller,
    drive_law,
    least_norm_allocation,
    motor_senses,
    redundant_controller,
)
from synthesis.simulate.plant import (
    NumericArm,
    Parameters,
    constant_inertia,
    dead_zone_torque,
    default_arm,
    energy,
    line_model,
    line_ratios,
    numeric_model,
)
from synthesis.simulate.trajectory import Trajectory, bidirectional_moves


def two_dof_body(M=((2.0, 0.5), (0.5, 1.0)), h=(0.3, -0.2)) -> NumericArm:
    """A 2-DOF body of constant inertia M and constant bias h (no end point)."""
    return NumericArm(2, lambda q: np.array(M), lambda q, qd: np.array(h))


def contact(delta: float, rate: float, b: float, K: float, C: float) -> float:
    """The Kelvin–Voigt dead zone of one element written out by hand: 0 for |δ| ≤ b/2."""
    if delta > b / 2:
        return K * (delta - b / 2) + C * rate
    if delta < -b / 2:
        return K * (delta + b / 2) + C * rate
    return 0.0


# --- plant ----------------------------------------------------------------------------------------

def test_parameters_refuse_what_is_not_a_finite_non_negative_number():
    """Each of negative, NaN, infinite, boolean and text values is refused with the parameter's name, and a zero
    stiffness or motor inertia is refused, while zero backlash, damping and preload are accepted.  Catches a
    check that lets any of them through (a test of one field only would miss the loop over the others)."""
    for name in ("backlash", "stiffness", "damping", "motor_inertia", "preload", "kp", "kd", "line_damping"):
        for bad in (-1.0, float("nan"), float("inf"), True, "1"):
            with pytest.raises(InputError, match=f"^parameter {name} must be a finite number >= 0, got {re.escape(repr(bad))}$"):
                Parameters(**{name: bad})
    for name in ("stiffness", "motor_inertia"):
        with pytest.raises(InputError, match="^parameters stiffness and motor_inertia must be positive$"):
            Parameters(**{name: 0})
    zero = Parameters(backlash=0, damping=0, preload=0, kp=0, kd=0, line_damping=0)
    assert (zero.backlash, zero.damping, zero.preload) == (0, 0, 0)


def test_the_defaults_are_the_documented_numbers():
    """The documented defaults (b = 1 mrad, K = 2000, C = 2, J = 0.01, ξ_min = 0.5, kp = 400, kd = 40, ζ = 0.7):
    catches a changed default, which every simulation in the docs would then use silently."""
    p = Parameters()
    assert (p.backlash, p.stiffness, p.damping, p.motor_inertia, p.preload, p.kp, p.kd, p.line_damping) == \
        (1e-3, 2000.0, 2.0, 0.01, 0.5, 400.0, 40.0, 0.7)


def test_line_ratios_are_the_largest_magnitude_of_each_column():
    """r_j = max_i |A_ij|: for the columns (−4, 3) and (1, −2) that is 4 and 2.  Catches the max without the
    absolute value (3 and 1) and the min (3 and 1)."""
    assert line_ratios(sympy.Matrix([[-4, 1], [3, -2]])) == (4, 2)


def test_line_model_reflects_every_parameter_through_the_column_ratio():
    """For A = [[−4, 1], [3, −2]] the ratios are 4 and 2, so by hand b_j = r b, K_j = K/r², C_j = C/r², J_j = J/r²,
    and A in floats is A.  Catches a parameter reflected by r instead of r² (or not at all), r taken without the
    absolute value (3 and 1), and the backlash divided instead of multiplied."""
    p = Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0, motor_inertia=0.32)
    m = line_model([[-4, 1], [3, -2]], two_dof_body(), p)
    r = np.array([4.0, 2.0])
    assert m.ratios == (4, 2) and m.ratio_floats().tolist() == [4.0, 2.0]
    np.testing.assert_allclose(m.backlash, 2e-3 * r)
    np.testing.assert_allclose(m.stiffness, 1600.0 / r**2)
    np.testing.assert_allclose(m.damping, 8.0 / r**2)
    np.testing.assert_allclose(m.inertia, 0.32 / r**2)
    assert m.A.tolist() == [[-4.0, 1.0], [3.0, -2.0]] and m.gaps.tolist() == m.backlash.tolist()
    np.testing.assert_allclose(m.arm_scale, 1 / r)
    assert m.element_lines == (0, 1)


def test_line_model_refuses_a_wrong_shape_and_a_zero_column():
    """A 1-row A on a 2-DOF body, and a column of zeros (a drive that moves nothing), are input errors."""
    with pytest.raises(InputError, match="^the structure matrix has 1 joints but the arm has 2$"):
        line_model([[1, 2]], two_dof_body())
    with pytest.raises(InputError, match="^a column of the structure matrix is zero: that drive moves nothing$"):
        line_model([[1, 0], [2, 0]], two_dof_body())


def test_the_dead_zone_torque_element_by_element():
    """Elements × samples: each element has its own b, K, C (so a parameter broadcast along the samples instead of
    the elements is caught).  At δ = ±b/2 exactly the contact is still open, so a rate there gives no torque
    (catches ≥ for >); inside the zone neither spring nor damper acts; outside, K(δ ∓ b/2) + Cδ̇ by hand."""
    b, K, C = np.array([2e-3, 4e-3]), np.array([1000.0, 300.0]), np.array([5.0, 7.0])
    delta = np.array([[3e-3, -3e-3, 1e-3, -1e-3, 5e-4], [2e-3, -2e-3, 5e-3, -6e-3, 0.0]])
    rate = np.array([[0.1, 0.2, 0.3, -0.4, 0.5], [0.6, -0.7, 0.8, 0.9, 1.0]])
    got = dead_zone_torque(delta, rate, b, K, C)
    want = [[contact(d, v, b[i], K[i], C[i]) for d, v in zip(delta[i], rate[i])] for i in range(2)]
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-15)
    assert got[0, 2] == got[0, 3] == got[1, 0] == got[1, 1] == 0.0
    # one sample (a 1-D state), the same numbers as the first column
    np.testing.assert_allclose(dead_zone_torque(delta[:, 0], rate[:, 0], b, K, C), np.array(want)[:, 0])


def _state_2dof():
    """A state of the 2-DOF body on A = [[−4, 1], [3, −2]], both lines out of their dead zones."""
    theta, omega = np.array([0.1, -0.2]), np.array([0.5, 0.3])
    A = np.array([[-4.0, 1.0], [3.0, -2.0]])
    phi = A.T @ theta + np.array([0.011, -0.009])
    phid = A.T @ omega + np.array([0.2, -0.1])
    return np.concatenate([theta, omega, phi, phid]), A


def test_the_derivative_is_the_lumped_equations_of_motion_by_hand():
    """ẏ = (θ̇, M⁻¹(A f − h), φ̇, (ξ − f)/J_j) with f_j the contact written out by hand on δ_j = φ_j − (Aᵀθ)_j,
    δ̇_j = φ̇_j − (Aᵀθ̇)_j and the reflected b, K, C of each line.  Catches a sign in P or V, the arm's torque
    A f taken with the wrong sign or as Aᵀ, a missing bias, the motor's acceleration not divided by its own
    reflected inertia, and the blocks of y in the wrong order."""
    p = Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0, motor_inertia=0.32)
    M, h = np.array([[2.0, 0.5], [0.5, 1.0]]), np.array([0.3, -0.2])
    model = line_model([[-4, 1], [3, -2]], two_dof_body(M, h), p)
    y, A = _state_2dof()
    r = np.array([4.0, 2.0])
    delta, rate = y[4:6] - A.T @ y[:2], y[6:8] - A.T @ y[2:4]
    f = np.array([contact(delta[j], rate[j], 2e-3 * r[j], 1600 / r[j] ** 2, 8 / r[j] ** 2) for j in range(2)])
    assert (f != 0).all()
    xi = np.array([0.7, -1.3])
    want = np.concatenate([y[2:4], np.linalg.solve(M, A @ f - h), y[6:8], (xi - f) / (0.32 / r**2)])
    np.testing.assert_allclose(model.derivative(y, xi, M, h), want, rtol=1e-12)
    torque, deflection = model.line_torques(y)
    np.testing.assert_allclose(torque, f, rtol=1e-12)
    np.testing.assert_allclose(deflection, delta, rtol=1e-12)


def test_line_torques_of_many_states_are_those_of_each_state():
    """States as columns (the integrator's samples): each column's torques are the single state's.  Catches the
    rate matrix or the deflection matrix built for one state only."""
    model = line_model([[-4, 1], [3, -2]], two_dof_body(), Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0))
    y, _ = _state_2dof()
    states = np.column_stack([y, -y, 0.5 * y])
    f, delta = model.line_torques(states)
    for s in range(3):
        fs, ds = model.line_torques(states[:, s])
        np.testing.assert_allclose(f[:, s], fs, rtol=1e-12)
        np.testing.assert_allclose(delta[:, s], ds, rtol=1e-12)


def test_the_rest_state_holds_the_motor_torques_in_equilibrium():
    """At θ with ξ held (one drive pushing each way) the rest state is at rest: every rate zero, φ_j = (Aᵀθ)_j +
    sign(ξ_j) b_j/2 + ξ_j/K_j (the flank plus the spring, by hand), and the line torques are ξ, so that with
    the arm's load A ξ = h balanced the whole derivative vanishes.  Catches the flank on the wrong side, the
    spring deflection ξK instead of ξ/K, θ left out of φ."""
    p = Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0, motor_inertia=0.32)
    A = np.array([[-4.0, 1.0], [3.0, -2.0]])
    xi = np.array([0.8, -0.6])
    M, h = np.array([[2.0, 0.5], [0.5, 1.0]]), A @ xi
    model = line_model(A.astype(int).tolist(), two_dof_body(M, h), p)
    theta = np.array([0.2, -0.1])
    y = model.rest_state(theta, xi)
    r = np.array([4.0, 2.0])
    np.testing.assert_allclose(y[:2], theta)
    np.testing.assert_allclose(y[4:6], A.T @ theta + np.sign(xi) * 2e-3 * r / 2 + xi / (1600 / r**2), rtol=1e-12)
    assert (y[2:4] == 0).all() and (y[6:8] == 0).all()
    np.testing.assert_allclose(model.line_torques(y)[0], xi, rtol=1e-9)
    assert np.abs(model.derivative(y, xi, M, h)).max() < 1e-9


def test_energy_by_hand():
    """½θ̇ᵀMθ̇ + ½ΣJ_jφ̇_j² + ½ΣK_j(|δ_j| − b_j/2)² on two states (columns), one line stretched each way and one
    inside its dead zone (no spring energy).  Catches a missing ½, the spring energy counted inside the dead
    zone or from δ instead of |δ| − b/2, and the motor rates taken from the wrong block of y."""
    p = Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0, motor_inertia=0.32)
    M = np.array([[2.0, 0.5], [0.5, 1.0]])
    model = line_model([[-4, 1], [3, -2]], two_dof_body(M), p)
    r = np.array([4.0, 2.0])
    b, K, J = 2e-3 * r, 1600 / r**2, 0.32 / r**2
    y1, A = _state_2dof()
    y2 = y1.copy()
    y2[4:6] = A.T @ y2[:2] + np.array([-0.002, 0.001])  # line 1 inside (b_1/2 = 4 mrad), line 2 inside (2 mrad)
    want = []
    for y in (y1, y2):
        delta = y[4:6] - A.T @ y[:2]
        spring = np.maximum(np.abs(delta) - b / 2, 0)
        want.append(0.5 * y[2:4] @ M @ y[2:4] + 0.5 * (J * y[6:8] ** 2).sum() + 0.5 * (K * spring**2).sum())
    np.testing.assert_allclose(energy(model, np.column_stack([y1, y2])), want, rtol=1e-12)
    assert want[0] > want[1] > 0


def test_the_follower_and_the_default_arm():
    """constant_inertia(I) has M = [[I]], h = 0 and no tip; the default arm is the documented 2R: links of
    0.3 m, 3/2 kg and 0.25 m, 1 kg, centres at mid-length, I = m l²/12 (by hand 9/800 and 1/192), planar,
    no gravity, and only n = 2 has one.  Catches a changed follower inertia or bias and any changed link number."""
    body = constant_inertia(0.07)
    assert body.dof == 1 and body.mass_matrix([0.3]).tolist() == [[0.07]]
    assert body.bias([0.3], [2.0]).tolist() == [0.0] and body.tip is None and body.jacobian is None
    assert constant_inertia().mass_matrix([0.0]).tolist() == [[0.05]]
    arm = default_arm(2)
    R = sympy.Rational
    assert [(lk.length, lk.mass, lk.com, lk.inertia) for lk in arm.links] == \
        [(R(3, 10), R(3, 2), R(3, 20), (R(9, 800),)), (R(1, 4), 1, R(1, 8), (R(1, 192),))]
    assert arm.kind == "planar" and tuple(arm.gravity) == (0, 0)
    for dof in (1, 3):
        with pytest.raises(InputError, match=rf"^simulation has default arms for 1 and 2 joints, not {dof}: give the spec an \[arm\] table$"):
            default_arm(dof)


def test_the_numeric_model_keeps_the_arms_tip_and_jacobian():
    """The 2R default arm's tip is (l₁cos q₁ + l₂cos(q₁+q₂), l₁sin q₁ + l₂sin(q₁+q₂)) with l = 0.3, 0.25, and its
    Jacobian that point's derivative (by hand).  Catches the tip or the Jacobian dropped (None) or swapped."""
    model = numeric_model(default_arm(2))
    q1, q2 = 0.3, 0.5
    c1, s1, c12, s12 = np.cos(q1), np.sin(q1), np.cos(q1 + q2), np.sin(q1 + q2)
    assert model.dof == 2
    np.testing.assert_allclose(model.tip([q1, q2]), [0.3 * c1 + 0.25 * c12, 0.3 * s1 + 0.25 * s12], rtol=1e-12)
    np.testing.assert_allclose(model.jacobian([q1, q2]), [[-0.3 * s1 - 0.25 * s12, -0.25 * s12],
                                                          [0.3 * c1 + 0.25 * c12, 0.25 * c12]], rtol=1e-12)


def test_exact_inputs_give_float_states_and_energies():
    """θ and ξ given as sympy rationals (the project's exact numbers) give the same float rest state as their
    floats, and energy of exact states is a float array equal to the floats' energy.  Catches the conversion
    to floats dropped (an object array of sympy numbers, or a failure in numpy's sign), and the exact A
    not kept on the model (``structure_matrix`` is the sympy matrix given)."""
    R = sympy.Rational
    p = Parameters(backlash=2e-3, stiffness=1600.0, damping=8.0, motor_inertia=0.32)
    model = line_model([[-4, 1], [3, R(-3, 2)]], two_dof_body(), p)
    assert model.structure_matrix == sympy.Matrix([[-4, 1], [3, R(-3, 2)]])
    exact = model.rest_state([R(1, 5), R(-1, 10)], [R(4, 5), R(-3, 5)])
    floats = model.rest_state([0.2, -0.1], [0.8, -0.6])
    assert exact.dtype == np.float64
    np.testing.assert_allclose(exact, floats, rtol=1e-15)
    states = [[R(i + 1, 7) * (-1) ** (i + j) for j in range(2)] for i in range(8)]
    e = energy(model, states)
    assert e.dtype == np.float64
    np.testing.assert_allclose(e, energy(model, np.array(states, dtype=float)), rtol=1e-15)


# --- control --------------------------------------------------------------------------------------

def _positive_null_vector(A: np.ndarray) -> np.ndarray | None:
    """Some μ ≥ 1 with A μ = 0, by a linear programme of its own (HiGHS), or None."""
    res = linprog(np.ones(A.shape[1]), A_eq=A, b_eq=np.zeros(A.shape[0]), bounds=[(1, None)] * A.shape[1],
                  method="highs")
    return res.x if res.status == 0 else None


@pytest.mark.parametrize("A", [[[1, 1, 0, 0], [0, 1, 1, 1]], [[3, 2, -4, 0], [-3, 8, 0, 10]], [[2, 3]],
                               [[1, 1, 0], [1, 0, -2]]])
def test_motor_senses_flip_exactly_the_named_drives_into_a_positive_null_vector(A):
    """The returned A is the given one with the named columns negated (nothing else changed), and an LP finds a
    null vector μ ≥ 1 of it.  Catches a flip of the wrong drives, 0-based drive numbers, and a k > n + 1 matrix
    returned unflipped (its null vectors all have a negative entry)."""
    A = sympy.Matrix(A)
    got, flipped = motor_senses(A)
    signs = [-1 if j + 1 in flipped else 1 for j in range(A.cols)]
    assert got == A * sympy.diag(*signs)
    assert _positive_null_vector(np.array(got.tolist(), dtype=float)) is not None


def test_motor_senses_refuse_a_matrix_whose_null_vectors_all_have_a_zero():
    """Drive 1 of [[1, 0, 0, 0], [0, 1, 1, 1]] is on no null vector (τ₁ = ξ₁ alone): no preload can load it."""
    with pytest.raises(InputError, match="^no null vector of the structure matrix is free of zeros: the drives cannot all be preloaded$"):
        motor_senses([[1, 0, 0, 0], [0, 1, 1, 1]])


def _least_norm_by_enumeration_free(A: np.ndarray, tau: np.ndarray, low: np.ndarray) -> np.ndarray:
    """min ½‖ξ‖², Aξ = τ, ξ ≥ low on the null-space plane ξ = ξ₀ + N z, by SLSQP from an LP's feasible start."""
    k = A.shape[1]
    start = linprog(np.zeros(k), A_eq=A, b_eq=tau, bounds=[(lo + 0.5, None) for lo in low], method="highs")
    res = minimize(lambda x: 0.5 * x @ x, start.x, jac=lambda x: x, method="SLSQP",
                   constraints=[{"type": "eq", "fun": lambda x: A @ x - tau, "jac": lambda x: A}],
                   bounds=[(lo, None) for lo in low], options={"ftol": 1e-15, "maxiter": 500})
    return res.x


@pytest.mark.parametrize("tau", [[0.0, 0.0], [5.0, -2.0], [-7.0, 3.0], [1.0, 9.0]])
def test_least_norm_allocation_is_the_quadratic_programmes_answer_from_any_start(tau):
    """For A = [[1, −1, 0, 0], [0, −1, 1, 1]] (k = n + 2), preloads (1, 0.5, 1, 0.25): the answer agrees with
    scipy's SLSQP on the same programme, holds each drive of its active set at the preload, and is the same
    whatever active set it is started from (a wrong set, a singular one, the right one).  Catches a start that
    is returned without its check, a singular set not skipped, and a KKT test with a sign turned."""
    A = np.array([[1.0, -1, 0, 0], [0, -1, 1, 1]])
    low = np.array([1.0, 0.5, 1.0, 0.25])
    tau = np.array(tau)
    ref = _least_norm_by_enumeration_free(A, tau, low)
    xi, active = least_norm_allocation(A, tau, low)
    np.testing.assert_allclose(xi, ref, atol=1e-6)
    np.testing.assert_allclose(A @ xi, tau, atol=1e-12)
    assert all(xi[j] == low[j] for j in active) and (xi >= low - 1e-12).all()
    for start in [(), (0,), (2, 3), (0, 1), (1, 2), active]:
        again, _ = least_norm_allocation(A, tau, low, start)
        np.testing.assert_allclose(again, xi, atol=1e-12)


def test_least_norm_allocation_refuses_an_unreachable_torque():
    """With every drive pushing joint 1 the positive way (A = [[1, 1, 1]]) and ξ ≥ 0, τ₁ = −1 has no allocation."""
    with pytest.raises(InputError, match="^no drive torques at or above the preload produce this joint torque$"):
        least_norm_allocation(np.array([[1.0, 1.0, 1.0]]), np.array([-1.0]), np.zeros(3))


def _least_bias(A: np.ndarray, tau, low: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """The k = n + 1 allocation by an LP: min μ·ξ (the bias λ‖μ‖², as A⁺τ ⟂ μ) with Aξ = τ, σ_j ξ_j ≥ low_j."""
    mu = np.array(sympy.Matrix(A * sigma).nullspace()[0].T.tolist(), dtype=float).ravel()
    mu *= np.sign(mu[0])
    bounds = [(lo, None) if s > 0 else (None, -lo) for lo, s in zip(low, sigma)]
    res = linprog(mu * sigma, A_eq=A, b_eq=tau, bounds=bounds, method="highs")
    assert res.status == 0
    return res.x


@pytest.mark.parametrize("tau", [[3.0, -1.0], [-4.0, 6.0], [0.0, 0.0]])
def test_the_allocation_of_a_k_n_plus_1_arm_is_the_least_bias_one(tau):
    """Intact k = n + 1 ([[1, 1, 0], [1, 0, −2]], senses as given, preload 0.5 N·m at the arm, so 0.5/r_j at the
    motors): ξ is the LP's least-bias answer and each drive is at or above its preload, one exactly at it.
    Catches the least λ taken as the greatest (min for max), the preload not divided by r, and A⁺τ left out."""
    c = redundant_controller([[1, -1, 0], [1, 0, -2]], Parameters(preload=0.5))
    A = np.array([[1.0, -1, 0], [1, 0, -2]])
    low = 0.5 / np.array([1.0, 1.0, 2.0])
    np.testing.assert_allclose(c.preload, low)
    xi = c.allocate(tau)
    np.testing.assert_allclose(xi, _least_bias(A, tau, low, np.ones(3)), atol=1e-9)
    assert (xi >= low - 1e-12).all() and np.isclose(xi - low, 0, atol=1e-12).any()


K4_A = [[3, -2, -4, 0], [-3, 8, 0, -10]]


@pytest.mark.parametrize("lost", [0, 1, 2, 3])
def test_a_lost_drive_of_a_k_n_plus_2_arm_leaves_the_least_bias_of_the_others(lost):
    """K4_A losing one drive: the others are n + 1 = 3 with senses σ (σ_lost = 0) under which an LP finds a
    positive null vector, σ redefines the fewest drives (a brute force over the 2³ sense choices), and ξ is the
    LP's least-bias answer with σ_j ξ_j ≥ ξ_min,j and ξ_lost = 0.  Catches the intact senses kept after a loss,
    the null vector's sign left to chance (a drive pulling), and the lost drive still delivering."""
    c = redundant_controller(K4_A, Parameters(preload=0.5))
    A = np.array(K4_A, dtype=float)
    keep = [j for j in range(4) if j != lost]
    sigma = c.senses((lost,))
    assert sigma[lost] == 0 and set(np.abs(sigma[keep])) == {1.0}
    assert _positive_null_vector(A[:, keep] * sigma[keep]) is not None
    fewest = min(sum(s < 0 for s in signs) for signs in itertools.product((1, -1), repeat=3)
                 if _positive_null_vector(A[:, keep] * np.array(signs)) is not None)
    assert (sigma[keep] < 0).sum() == fewest
    for tau in ([2.0, -1.0], [-5.0, 4.0]):
        xi = c.allocate(tau, lost=(lost,))
        assert xi[lost] == 0
        np.testing.assert_allclose(xi[keep], _least_bias(A[:, keep], tau, c.preload[keep], sigma[keep]), atol=1e-9)
        np.testing.assert_allclose(A @ xi, tau, atol=1e-9)


def test_a_k_n_plus_2_arm_allocates_the_quadratic_programmes_answer_and_warm_starts():
    """K4_A intact: ξ is the SLSQP answer of min ½‖ξ‖², Aξ = τ, ξ ≥ ξ_min/r_j for a torque and its reverse (the
    active set changes between them, so the warm start is wrong the second time).  Catches a warm start
    returned without its check, and a preload taken at the arm side (not divided by r_j = 3, 8, 4, 10)."""
    c = redundant_controller(K4_A, Parameters(preload=0.5))
    A = np.array(K4_A, dtype=float)
    low = 0.5 / np.array([3.0, 8.0, 4.0, 10.0])
    np.testing.assert_allclose(c.preload, low)
    for tau in ([6.0, -2.0], [-6.0, 2.0], [6.0, -2.0]):
        np.testing.assert_allclose(c.allocate(tau), _least_norm_by_enumeration_free(A, np.array(tau), low), atol=1e-6)


def test_a_lost_drive_of_a_k_n_plus_1_arm_leaves_a_square_solve_and_the_senses_of_the_others():
    """[[1, 1, 0], [1, 0, −2]] losing drive 3: the others solve the square system, ξ₁ = τ₂, ξ₂ = τ₂ − τ₁ by hand,
    in either sense; the senses are (1, 1, 0).  Catches the lost drive kept, and a preload forced on a square
    system (which could not meet τ)."""
    c = redundant_controller([[1, -1, 0], [1, 0, -2]], Parameters(preload=0.5))
    assert c.senses((2,)).tolist() == [1.0, 1.0, 0.0]
    np.testing.assert_allclose(c.allocate([3.0, -1.0], lost=(2,)), [-1.0, -4.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(c.allocate([0.0, 0.0], lost=(2,)), [0.0, 0.0, 0.0], atol=1e-12)


def test_a_lost_drive_that_leaves_a_zero_in_every_null_vector_is_refused():
    """[[1, 0, −1, −1], [0, 1, −1, 0]] (μ = (2, 1, 1, 1) > 0) losing drive 2: the others' null vector (1, 0, 1)
    by hand has a zero, so drive 4 cannot be preloaded.  Catches the zero test dropped."""
    c = redundant_controller([[1, 0, -1, -1], [0, 1, -1, 0]])
    with pytest.raises(InputError, match=r"^with drive\(s\) \[2\] lost no bias loads every remaining drive$"):
        c.senses((1,))
    assert c.senses((3,)).tolist() == [1.0, 1.0, 1.0, 0.0]


def test_the_redundant_controller_carries_the_exact_pseudo_inverse_null_vector_and_gains():
    """For [[1, 1, 0], [1, 0, −2]]: A A⁺ = I, A μ = 0 with μ > 0, the gains kp, kd of the parameters, and the line
    gain c_j = (2ζ√(KJ) − C)/r_j² by hand (ζ = 0.7, K = 2000, J = 0.01, C = 2), 0 when that is negative.  Catches
    the gains swapped, the line gain reflected by r (not r²), the −C left out or added, and no clamp at 0."""
    p = Parameters(kp=300.0, kd=30.0)
    c = redundant_controller([[1, -1, 0], [1, 0, -2]], p)
    A = np.array([[1.0, -1, 0], [1, 0, -2]])
    assert c.name == "redundant" and not c.bidirectional and (c.kp, c.kd) == (300.0, 30.0)
    np.testing.assert_allclose(A @ c.pseudo_inverse, np.eye(2), atol=1e-12)
    assert np.allclose(A @ c.null_vector, 0) and (c.null_vector > 0).all()
    r = np.array([1.0, 1.0, 2.0])
    np.testing.assert_allclose(c.line_gain, (2 * 0.7 * np.sqrt(2000 * 0.01) - 2) / r**2)
    weak = redundant_controller([[1, -1, 0], [1, 0, -2]], Parameters(line_damping=0.1))
    assert weak.line_gain.tolist() == [0.0, 0.0, 0.0]  # 2·0.1·√20 ≈ 0.89 < C = 2
    assert redundant_controller(K4_A).null_vector is None


def test_the_redundant_controller_needs_k_at_least_n_plus_1():
    """A square A (k = n) has no preload: refused with the sizes in the message."""
    with pytest.raises(InputError, match=r"^redundant drives need k >= n \+ 1; this structure matrix has n = 2, k = 2$"):
        redundant_controller([[1, 0], [0, 1]])


def test_the_conventional_controller_is_one_bidirectional_drive_per_joint():
    """A = I, ξ = τ (both signs), no preload, no line damping, the parameters' gains."""
    c = conventional_controller(3, Parameters(kp=100.0, kd=20.0))
    assert c.name == "conventional" and c.bidirectional and (c.kp, c.kd) == (100.0, 20.0)
    assert c.A.tolist() == np.eye(3).tolist() and c.preload.tolist() == [0.0] * 3 and c.line_gain.tolist() == [0.0] * 3
    np.testing.assert_allclose(c.allocate([3.0, -1.0, 0.5]), [3.0, -1.0, 0.5])
    assert c.senses().tolist() == [1.0, 1.0, 1.0]


def _quintic(t: float, a: float, b: float, T: float):
    """θ_d and its first four derivatives for s = 10u³ − 15u⁴ + 6u⁵, u = t/T (by hand)."""
    u = t / T
    return (a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5), (b - a) * (30 * u**2 - 60 * u**3 + 30 * u**4) / T,
            (b - a) * (60 * u - 180 * u**2 + 120 * u**3) / T**2, (b - a) * (60 - 360 * u + 360 * u**2) / T**3,
            (b - a) * (-360 + 720 * u) / T**4)


@pytest.mark.parametrize("lost_at", [None, 0.02, 0.005])
def test_the_drive_law_by_hand_on_a_one_dof_train(lost_at):
    """A = [[−2, 3]] on a body of I = 0.05 kg·m², a 0.2 rad quintic in 0.1 s, at t = 10.1 ms (accelerating): by hand
    u = θ̈_d + kd ė + kp e, τ = I u; drive 1 sits at its preload 0.5/2 and drive 2 carries f₂ = (τ + 0.5)/3, so the
    plan has ḟ_p,2 = I θ⃛_d/3, f̈_p,2 = I θ⁗_d/3 (drive 1's plan is constant); then ξ_j = f_j + J_j(A_j u +
    f̈_p,j/K_j) − c_j(δ̇_j − ḟ_p,j/K_j) with J_j = J/r_j², K_j = K/r_j², c_j = (2ζ√(KJ) − C)/r_j².  With drive 1
    lost (from 5 ms) drive 2 alone carries τ = (I + J)u (the idle motor's J/4 through A₁² = 4 rides on the arm) and
    its plan is (I + J)θ̈_d/3; drive 1 delivers 0.  A loss at 20 ms changes nothing yet.  Catches a sign of
    either gain, the feedforward of the motor inertia or of the planned deflection dropped or turned, the plan's
    rates taken at the wrong time, the line damping on the total deflection rate, and a loss that comes early,
    late or not at all.  The tolerance is the plan's finite differences (below)."""
    I, K, J, C, zeta = 0.05, 200.0, 0.1, 0.5, 0.7
    p = Parameters(backlash=1e-3, stiffness=K, damping=C, motor_inertia=J, preload=0.5, kp=400.0, kd=40.0,
                   line_damping=zeta)
    model = line_model([[-2, 3]], constant_inertia(I), p)
    control = redundant_controller([[-2, 3]], p)
    trajectory = Trajectory(((0.0,), (0.2,)), move_time=0.1, dwell=0.05)
    drive = drive_law(model, control, trajectory, lose_drive=None if lost_at is None else (1, lost_at))
    t = 0.0101
    ref, rate, acc, jerk, snap = _quintic(t, 0.0, 0.2, 0.1)
    theta, omega = ref + 1e-3, rate - 0.02
    A, r = np.array([-2.0, 3.0]), np.array([2.0, 3.0])
    ddelta = np.array([0.03, -0.01])
    y = np.array([theta, omega, 0.0, 0.0, *(A * omega + ddelta)])
    u = acc + 40.0 * (rate - omega) + 400.0 * (ref - theta)
    Jj, Kj = J / r**2, K / r**2
    c = (2 * zeta * np.sqrt(K * J) - C) / r**2
    if lost_at is not None and t >= lost_at:
        carried = I + Jj[0] * 4
        f = np.array([0.0, carried * u / 3])
        plan_rate, plan_acc = np.array([0.0, carried * jerk / 3]), np.array([0.0, carried * snap / 3])
    else:
        f = np.array([0.25, (I * u + 0.5) / 3])
        plan_rate, plan_acc = np.array([0.0, I * jerk / 3]), np.array([0.0, I * snap / 3])
    xi = f + Jj * (A * u + plan_acc / Kj) - c * (ddelta - plan_rate / Kj)
    if lost_at is not None and t >= lost_at:
        xi[0] = 0.0
    got = drive(t, y, np.array([[I]]), np.zeros(1))
    # the plan is differentiated by central differences every 0.2 ms and interpolated: its rate is off by
    # h²/6·f⃛_p + h²/8·f⃛_p ≈ 3e-3 N·m/s (f⃛_p = (I + J)·θ⁽⁵⁾/3, θ⁽⁵⁾ = 720·0.2/T⁵), i.e. 1e-4 N·m in ξ
    np.testing.assert_allclose(got, xi, rtol=0, atol=5e-4)
    assert np.abs(Jj * plan_acc / Kj).max() > 0.1 * np.abs(xi).max()  # the plan's terms matter here
    assert np.abs(c * plan_rate / Kj).max() > 0.1 * np.abs(xi).max()


def test_after_the_last_move_the_drive_law_holds_the_goal():
    """Long after the trajectory ends (t = 1 s, the reference 0.15 s long), on the goal at rest with the lines
    at rest: u = 0, the plan is still (its rates 0), so each line gets exactly its preload (0.5 N·m at the
    arm: 0.25 and 1/6 at the motors).  Catches the plan's table read beyond its end (an index error) or its
    last rates not zero."""
    p = Parameters(stiffness=200.0, motor_inertia=0.1)
    model = line_model([[-2, 3]], constant_inertia(0.05), p)
    control = redundant_controller([[-2, 3]], p)
    drive = drive_law(model, control, Trajectory(((0.0,), (0.2,)), move_time=0.1, dwell=0.05))
    y = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(drive(1.0, y, np.array([[0.05]]), np.zeros(1)), [0.25, 1 / 6], rtol=1e-9)
