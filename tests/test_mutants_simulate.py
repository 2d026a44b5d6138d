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

import importlib
import itertools
import re
from pathlib import Path

import numpy as np
import pytest
import sympy
from scipy.optimize import linprog, minimize

from synthesis.io import InputError
from synthesis.spec import spec_from_text
from synthesis.simulate.control import (
    conventional_controller,
    drive_law,
    least_norm_allocation,
    motor_senses,
    redundant_controller,
)
from synthesis.simulate.integrate import Response, equilibrium, integrate
from synthesis.simulate.meshes import MeshParameters, mesh_energy, mesh_model, mesh_train
from synthesis.simulate.plant import (
    Model,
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
from synthesis.simulate.simulation import Comparison, Simulation, compare, simulate, simulate_spec, spec_arm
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
                               [[1, 1, 0], [1, 0, -2]], [[2, 2, -3, 0], [0, 0, 1, -1]]])
def test_motor_senses_flip_exactly_the_named_drives_into_a_positive_null_vector(A):
    """The returned A is the given one with the named columns negated (nothing else changed), and an LP finds a
    null vector μ ≥ 1 of it.  Catches a flip of the wrong drives, 0-based drive numbers, and a k > n + 1 matrix
    returned unflipped (its null vectors all have a negative entry); the last matrix's null vector (1/2, 1, 1, 1)
    has an entry below 1, which a test of "< 1" for "< 0" would flip."""
    A = sympy.Matrix(A)
    got, flipped = motor_senses(A)
    signs = [-1 if j + 1 in flipped else 1 for j in range(A.cols)]
    assert got == A * sympy.diag(*signs)
    assert _positive_null_vector(np.array(got.tolist(), dtype=float)) is not None


def test_motor_senses_refuse_a_matrix_whose_null_vectors_all_have_a_zero():
    """Drive 1 of [[1, 0, 0, 0], [0, 1, 1, 1]] is on no null vector (τ₁ = ξ₁ alone): no preload can load it.  For
    k = n + 1 ([[1, 0, 0], [0, 1, 1]]) the refusal is Eq. 17's (statics.normalize_signs), naming the drive: a
    k = n + 1 matrix sent down the k > n + 1 route would give the other message."""
    with pytest.raises(InputError, match="^no null vector of the structure matrix is free of zeros: the drives "
                                         "cannot all be preloaded$"):
        motor_senses([[1, 0, 0, 0], [0, 1, 1, 1]])
    with pytest.raises(InputError, match="^null vector entry 1 is zero: drive 1 cannot be kept unidirectional$"):
        motor_senses([[1, 0, 0], [0, 1, 1]])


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


def test_a_k_n_plus_3_arm_losing_a_drive_allocates_the_least_norm_of_the_three_left():
    """A = [[1, −1, 1, −1]] (μ = (1, 1, 1, 1) > 0, no sense redefined), ξ_min = 0.5 on each drive (r_j = 1).  By
    hand, the least-norm ξ ≥ 0.5 with aᵀξ = τ is max(0.5, ν a_j) with ν solving aᵀξ = τ: intact, τ = 2 gives
    ν = 1.5, ξ = (1.5, 0.5, 1.5, 0.5); drive 1 lost, the others (−1, 1, −1) keep (1, 2, 1) > 0 as null vector
    and τ = 2 gives ν = 3, ξ = (0, 0.5, 3, 0.5), τ = −2 gives ν = −1.25, ξ = (0, 1.25, 0.5, 1.25).  Catches the
    k = n + 1 closed form (a null vector by n × n minors) taken for n + 2 drives left: those minors are not
    square."""
    c = redundant_controller([[1, -1, 1, -1]], Parameters(preload=0.5))
    assert c.A.tolist() == [[1.0, -1.0, 1.0, -1.0]] and c.senses((0,)).tolist() == [0.0, 1.0, 1.0, 1.0]
    np.testing.assert_allclose(c.allocate([2.0]), [1.5, 0.5, 1.5, 0.5], atol=1e-12)
    np.testing.assert_allclose(c.allocate([2.0], lost=(0,)), [0.0, 0.5, 3.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(c.allocate([-2.0], lost=(0,)), [0.0, 1.25, 0.5, 1.25], atol=1e-12)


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
    assert c.name == "redundant" and c.bidirectional is False and (c.kp, c.kd) == (300.0, 30.0)
    np.testing.assert_allclose(A @ c.pseudo_inverse, np.eye(2), atol=1e-12)
    assert np.allclose(A @ c.null_vector, 0) and (c.null_vector > 0).all() and c.null_vector.dtype == np.float64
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
    assert c.name == "conventional" and c.bidirectional is True and (c.kp, c.kd) == (100.0, 20.0)
    assert c.pseudo_inverse.tolist() == np.eye(3).tolist()
    assert c.A.tolist() == np.eye(3).tolist() and c.preload.tolist() == [0.0] * 3 and c.line_gain.tolist() == [0.0] * 3
    np.testing.assert_allclose(c.allocate([3.0, -1.0, 0.5]), [3.0, -1.0, 0.5])
    assert c.senses().tolist() == [1.0, 1.0, 1.0]


def test_a_conventional_controller_losing_a_drive_allocates_by_least_squares():
    """With drive 2 of A = I (3 joints) gone, the columns left are e₁, e₃: the least-squares ξ (by hand) is
    τ₁ and τ₃ on them, 0 on the lost drive, and τ₂ is not produced.

    Catches ξ = τ taken for the identity also with a drive lost (τ does not fit the two drives left), or
    least squares skipped by a test of a lost drive instead of none."""
    c = conventional_controller(3)
    np.testing.assert_allclose(c.allocate([3.0, -1.0, 0.5], lost=(1,)), [3.0, 0.0, 0.5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(c.allocate([3.0, -1.0, 0.5]), [3.0, -1.0, 0.5], rtol=0, atol=1e-12)


def _quintic(t: float, a: float, b: float, T: float):
    """θ_d and its first four derivatives for s = 10u³ − 15u⁴ + 6u⁵, u = t/T (by hand)."""
    u = t / T
    return (a + (b - a) * (10 * u**3 - 15 * u**4 + 6 * u**5), (b - a) * (30 * u**2 - 60 * u**3 + 30 * u**4) / T,
            (b - a) * (60 * u - 180 * u**2 + 120 * u**3) / T**2, (b - a) * (60 - 360 * u + 360 * u**2) / T**3,
            (b - a) * (-360 + 720 * u) / T**4)


# The drive law's body: M(q) = I(1 + q), h(q, q̇) = c₁q + c₂q̇ (so that the plan's τ_p = M(θ_d)θ̈_d + h(θ_d, θ̇_d)
# reads the reference's position, rate and acceleration), on A = [[−2, 3]] (r = 2, 3; ξ_min = 0.5 at the arm).
I0, C1, C2 = 0.05, -2.0, 0.3
DRIVE_PARAMETERS = Parameters(backlash=1e-3, stiffness=200.0, damping=0.5, motor_inertia=0.1, preload=0.5, kp=400.0,
                              kd=40.0, line_damping=0.7)


def _drive_body() -> NumericArm:
    return NumericArm(1, lambda q: np.array([[I0 * (1 + q[0])]]), lambda q, qd: np.array([C1 * q[0] + C2 * qd[0]]))


def _drive_by_hand(t, lost_at, *, move_time=0.1, dwell=0.05, goal=0.2, error=1e-3, rate_error=-0.02,
                   ddelta=(0.03, -0.01)):
    """The drive law (module docstring of control) at one state, every term by hand; returns (y, M, h, ξ)."""
    p, A, r = DRIVE_PARAMETERS, np.array([-2.0, 3.0]), np.array([2.0, 3.0])
    T = move_time
    ref, rate, acc, jerk, snap = _quintic(min(t, T), 0.0, goal, T) if t < T else (goal, 0.0, 0.0, 0.0, 0.0)
    theta, omega = ref + error, rate + rate_error
    y = np.array([theta, omega, 0.0, 0.0, *(A * omega + np.array(ddelta))])
    M, h = I0 * (1 + theta), C1 * theta + C2 * omega
    u = acc + p.kd * (rate - omega) + p.kp * (ref - theta)
    Jj, Kj = p.motor_inertia / r**2, p.stiffness / r**2
    c = (2 * p.line_damping * np.sqrt(p.stiffness * p.motor_inertia) - p.damping) / r**2
    lost = lost_at is not None and t >= lost_at
    carried = Jj[0] * 4 if lost else 0.0  # the idle motor's J₁ through A₁² = 4 rides on the arm
    tau = (M + carried) * u + h
    # the plan τ_p(t) = (M(θ_d) + carried)θ̈_d + c₁θ_d + c₂θ̇_d and its first two derivatives
    tau_p = (I0 * (1 + ref) + carried) * acc + C1 * ref + C2 * rate
    dtau_p = I0 * rate * acc + (I0 * (1 + ref) + carried) * jerk + C1 * rate + C2 * acc
    ddtau_p = I0 * (acc**2 + 2 * rate * jerk) + (I0 * (1 + ref) + carried) * snap + C1 * acc + C2 * jerk
    if lost:  # drive 2 alone: f₂ = τ/3
        f, slope = np.array([0.0, tau / 3]), np.array([0.0, 1 / 3])
    elif tau_p > 0:  # drive 1 at its preload 0.5/2, drive 2 carries f₂ = (τ + 2·0.25)/3
        assert tau > 0
        f, slope = np.array([0.25, (tau + 0.5) / 3]), np.array([0.0, 1 / 3])
    else:  # drive 2 at its preload 0.5/3, drive 1 carries f₁ = (3·(1/6) − τ)/2
        assert tau < 0
        f, slope = np.array([(0.5 - tau) / 2, 1 / 6]), np.array([-1 / 2, 0.0])
    plan_rate, plan_acc = slope * dtau_p, slope * ddtau_p
    xi = f + Jj * (A * u + plan_acc / Kj) - c * (np.array(ddelta) - plan_rate / Kj)
    if lost:
        xi[0] = 0.0
    return y, np.array([[M]]), np.array([h]), xi, (Jj * plan_acc / Kj, c * plan_rate / Kj)


@pytest.mark.parametrize("t, lost_at", [(0.0101, None), (0.0101, 0.02), (0.0101, 0.005), (0.0101, 0.0101),
                                        (0.08, None), (0.08, 0.005)])
def test_the_drive_law_by_hand_on_a_one_dof_train(t, lost_at):
    """A = [[−2, 3]] on the body above, a 0.2 rad quintic in 0.1 s, at 10.1 ms (accelerating: drive 1 held at its
    preload, drive 2 carrying) and at 80 ms (decelerating: the other way round), the state off the reference:
    by hand u = θ̈_d + kd ė + kp e, τ = M u + h, the least-bias line torques f, the plan's rates ḟ_p, f̈_p from
    τ_p = M(θ_d)θ̈_d + h(θ_d, θ̇_d) through the same allocation, then ξ_j = f_j + J_j(A_j u + f̈_p,j/K_j) −
    c_j(δ̇_j − ḟ_p,j/K_j) with J_j = J/r_j², K_j = K/r_j², c_j = (2ζ√(KJ) − C)/r_j².  With drive 1 lost (from
    5 ms, or from exactly the time asked) drive 2 alone carries τ = (M + J)u + h and the plan after the loss
    is (M(θ_d) + J)θ̈_d + h, allocated without drive 1; drive 1 delivers 0.  A loss at 20 ms changes nothing at
    10.1 ms.  Catches a sign of either gain, of h in the law or in the plan, the plan's M or h read at the
    wrong arguments, the feedforward of the motor inertia or of the planned deflection dropped or turned, the
    line damping on the total deflection rate, a plan after the loss allocated with every drive, and a loss
    that comes a moment late, early or not at all.  The tolerance is the plan's finite differences (below)."""
    model = line_model([[-2, 3]], _drive_body(), DRIVE_PARAMETERS)
    control = redundant_controller([[-2, 3]], DRIVE_PARAMETERS)
    trajectory = Trajectory(((0.0,), (0.2,)), move_time=0.1, dwell=0.05)
    drive = drive_law(model, control, trajectory, lose_drive=None if lost_at is None else (1, lost_at))
    y, M, h, xi, (inertia_term, damping_term) = _drive_by_hand(t, lost_at)
    # the plan is differentiated by central differences every 0.2 ms and interpolated linearly: its rate is
    # off by about (h²/6 + h²/8)·f⃛_p ≈ 3e-3 N·m/s here, 1e-4 N·m in ξ
    np.testing.assert_allclose(drive(t, y, M, h), xi, rtol=0, atol=5e-4)
    assert np.abs(inertia_term).max() > 0.05 * np.abs(xi).max()  # the plan's terms matter here
    assert np.abs(damping_term).max() > 0.05 * np.abs(xi).max()


def test_the_drive_law_at_the_end_of_a_move_without_dwell():
    """With no dwell the reference stops at the end of the move, 0.1 s: 0.5 ms before it (inside the plan's last
    three steps) the law is still the hand law above, and long after it (1 s), at rest on the goal, the plan is
    still (its rates 0): ξ is the least-bias allocation of the held load h = c₁θ = −0.4 N·m, (0.45, 1/6).
    Catches a plan tabulated short of the trajectory's end, and the plan read one entry before its last after
    the end (where the kink of the stopping reference lives in the differences)."""
    model = line_model([[-2, 3]], _drive_body(), DRIVE_PARAMETERS)
    control = redundant_controller([[-2, 3]], DRIVE_PARAMETERS)
    drive = drive_law(model, control, Trajectory(((0.0,), (0.2,)), move_time=0.1, dwell=0.0))
    y, M, h, xi, _ = _drive_by_hand(0.0995, None, dwell=0.0)
    np.testing.assert_allclose(drive(0.0995, y, M, h), xi, rtol=0, atol=5e-4)
    y = np.array([0.2, 0.0, 0.0, 0.0, 0.0, 0.0])
    # to 1e-3 N·m: the plan's grid straddles the stop, so its one-sided differences at the table's end leave
    # 2e-4 N·m (one entry earlier they hold the stop's kink: some 200 N·m)
    np.testing.assert_allclose(drive(1.0, y, np.array([[I0 * 1.2]]), np.array([C1 * 0.2])), [0.45, 1 / 6], atol=1e-3)


def test_the_drive_law_reads_the_per_mesh_state_as_the_lumped_one():
    """The drive law on the two-reduction mesh model at a state with gear bodies equals the law on a lumped
    model with that model's lumped numbers at the same θ, θ̇, φ, φ̇ (the law reads nothing else).  Catches the
    motor rates read past their block of y (into the gear bodies')."""
    train = _two_reductions()
    meshes = mesh_model(train, [[6, -2]], _drive_body(), DRIVE_PARAMETERS)
    lumped = Model(meshes.arm, meshes.structure_matrix, meshes.ratios, meshes.A, meshes.backlash, meshes.stiffness,
                   meshes.damping, meshes.inertia)
    control = redundant_controller([[6, -2]], DRIVE_PARAMETERS)
    trajectory = Trajectory(((0.0,), (0.2,)), move_time=0.1, dwell=0.05)
    y = _mesh_state()
    M, h = np.array([[I0 * (1 + y[0])]]), np.array([C1 * y[0] + C2 * y[1]])
    got = drive_law(meshes, control, trajectory)(0.03, y, M, h)
    np.testing.assert_allclose(got, drive_law(lumped, control, trajectory)(0.03, y[:6], M, h), rtol=1e-12)

# --- meshes ---------------------------------------------------------------------------------------
# Fig. 1's train with drive 1 through two reductions: motor M1.2 (pinion N1 = 10) turns the gear body M1.1
# (N2 = 20), whose pinion N3 = 10 turns the follower L1 (N4 = 30); motor M2.1 (N5 = 10) turns L1 (N6 = 20).
# Every body turns on the ground L0, every mesh is external.  By hand: rigid teeth give g = −3θ, φ₁ = −2g = 6θ,
# φ₂ = −2θ, so A = [[6, −2]], r = (6, 2).  A mesh's arm-side deflection is the motor-side slip it allows,
# divided by r_j:  δ₁ = (φ₁ + 2g)/6 (N1-N2),  δ₂ = −2(g + 3θ)/6 (N3-N4, the slip of M1.1 seen at the motor),
# δ₃ = (φ₂ + 2θ)/2 (N5-N6).
TWO_REDUCTIONS = ('pattern = "g2-1"\n[[line]]\ndrive = 1\nreductions = 2\n[[line]]\ndrive = 2\nreductions = 1\n'
                  '[teeth]\nN1 = 10\nN2 = 20\nN3 = 10\nN4 = 30\nN5 = 10\nN6 = 20')
# δ = W x, x = (θ, φ₁, φ₂, g), from the slips above
W_BY_HAND = np.array([[0, 1 / 6, 0, 1 / 3], [-1, 0, 0, -1 / 3], [1, 0, 1 / 2, 0]])


def _two_reductions():
    spec = spec_from_text(TWO_REDUCTIONS)
    return mesh_train(spec.mechanism, spec.teeth)


def test_the_mesh_train_of_two_reductions_by_hand():
    """Names (driving wheel first), lines, bodies, the gear coordinates (motors first), the circuit forms
    N_q ω_q + N_p ω_p of external meshes (N1-N2: 20g + 10φ₁, N3-N4: 30θ + 10g, N5-N6: 20θ + 10φ₂), their
    coupling D_g⁻¹ (a unit of one form with the arm held and the other meshes rigid: N1-N2 turns M1.2 by 1/10;
    N3-N4 turns M1.1 by 1/10 and so M1.2 by −1/5; N5-N6 turns M2.1 by 1/10) and A = [[6, −2]].  Catches meshes
    named or assigned to the wrong line, the motors not first among the gears, and B taken without its sign."""
    train = _two_reductions()
    assert train.dof == 1 and train.drives == 2
    assert train.names == ("N1-N2", "N3-N4", "N5-N6") and train.lines == (0, 0, 1)
    assert train.bodies == (("M1.2", "M1.1"), ("M1.1", "L1"), ("M2.1", "L1"))
    assert train.gears == ("M1.2", "M2.1", "M1.1")
    assert train.circuits == sympy.Matrix([[0, 10, 0, 20], [30, 0, 0, 10], [20, 0, 10, 0]])
    R = sympy.Rational
    assert train.coupling == sympy.Matrix([[R(1, 10), R(-1, 5), 0], [0, 0, R(1, 10)], [0, R(1, 10), 0]])
    assert train.structure_matrix() == sympy.Matrix([[6, -2]])


def test_mesh_train_refuses_missing_teeth_and_a_line_without_a_mesh():
    """A missing N6 (named, in the message's order) and g2s-2, whose drive 2 turns L1 directly, are refused."""
    spec = spec_from_text(TWO_REDUCTIONS)
    teeth = {k: v for k, v in spec.teeth.items() if str(k) not in ("N6", "N2")}
    with pytest.raises(InputError, match="^per-mesh backlash needs every tooth number; missing N2, N6$"):
        mesh_train(spec.mechanism, teeth)
    direct = spec_from_text('pattern = "g2s-2"\n[teeth]\nN1 = 64\nN2 = 16\n')
    with pytest.raises(InputError, match=r"^per-mesh backlash: line 2's motor turns L1 directly, with no mesh to "
                                         r"model \(give the line a reduction\)$"):
        mesh_train(direct.mechanism, direct.teeth)


def test_the_mesh_model_of_two_reductions_by_hand():
    """Weights W (δ = W x) from the slips by hand; the default split b_m = b/M_j, K_m = M_j K, C_m = M_j C over the
    M = (2, 1) meshes of each line; the gear body M1.1 (turned ½ as fast as its motor: ρ = 2) of inertia
    I (ρ/r)² = 1e-4/9; at the motors J/r², and for the controller (J + I)/r² on line 1, the lumped r Σ b_m,
    (Σ 1/K_m)⁻¹/r², (Σ 1/C_m)⁻¹/r².  The state y = (θ, θ̇, φ, φ̇, g, ġ) puts x at 0, 2, 3, 6 and ẋ at 1, 4, 5, 7;
    each line's output mesh is its last (N3-N4, N5-N6).  Catches a weight not divided by r_j or not from D_g⁻¹,
    the split the wrong way round, the gear inertia reflected by ρ or r alone, a gear body left out of the
    controller's inertia, and the lumped numbers summed instead of in series."""
    train = _two_reductions()
    p = Parameters(backlash=1e-3, stiffness=2000.0, damping=2.0, motor_inertia=0.01)
    m = mesh_model(train, [[6, -2]], constant_inertia(), p, MeshParameters(gear_inertia=1e-4))
    np.testing.assert_allclose(m.weights, W_BY_HAND, atol=1e-15)
    np.testing.assert_allclose(m.mesh_backlash, [5e-4, 5e-4, 1e-3])
    np.testing.assert_allclose(m.mesh_stiffness, [4000, 4000, 2000])
    np.testing.assert_allclose(m.mesh_damping, [4, 4, 2])
    np.testing.assert_allclose(m.gear_inertia, [1e-4 / 9])
    r = np.array([6.0, 2.0])
    np.testing.assert_allclose(m.motor_inertia, 0.01 / r**2)
    np.testing.assert_allclose(m.inertia, [(0.01 + 1e-4) / 36, 0.01 / 4])
    np.testing.assert_allclose(m.backlash, r * [1e-3, 1e-3])
    np.testing.assert_allclose(m.stiffness, [2000 / 36, 2000 / 4])
    np.testing.assert_allclose(m.damping, [2 / 36, 2 / 4])
    assert m.positions.tolist() == [0, 2, 3, 6] and m.velocities.tolist() == [1, 4, 5, 7]
    assert m.output_meshes.tolist() == [1, 2] and m.element_lines == (0, 0, 1)
    assert m.gaps.tolist() == m.mesh_backlash.tolist() and m.arm_scale.tolist() == [1.0, 1.0, 1.0]
    assert m.ratio_floats().tolist() == [6.0, 2.0] and m.A.tolist() == [[6.0, -2.0]]
    assert m.structure_matrix == sympy.Matrix([[6, -2]]) and m.ratios == (6, 2)
    P, V = m.deflection_matrix, m.rate_matrix
    np.testing.assert_allclose(P[:, [0, 2, 3, 6]], W_BY_HAND, atol=1e-15)
    np.testing.assert_allclose(V[:, [1, 4, 5, 7]], W_BY_HAND, atol=1e-15)
    assert not P[:, [1, 4, 5, 7]].any() and not V[:, [0, 2, 3, 6]].any()


def test_a_flipped_motor_sense_flips_its_meshes_deflections():
    """A = [[−6, −2]] (drive 1's sense redefined, as the controller may): φ₁' = −φ₁, so line 1's meshes deflect
    the other way, δ₁' = (φ₁' − 2g)/6 = −δ₁ and δ₂' = −δ₂ at the same physical state, line 2's unchanged.  A
    column that is not the mechanism's up to its sign (−3 for −2) is refused.  Catches the senses ignored
    or applied to the wrong coordinates."""
    train = _two_reductions()
    flipped = mesh_model(train, [[-6, -2]], constant_inertia())
    # in x' = (θ, φ₁', φ₂, g): δ₁' = (φ₁' − 2g)/6, δ₂' = (g + 3θ)/3, δ₃ = (φ₂ + 2θ)/2
    np.testing.assert_allclose(flipped.weights, [[0, 1 / 6, 0, -1 / 3], [1, 0, 0, 1 / 3], [1, 0, 1 / 2, 0]],
                               atol=1e-15)
    assert flipped.A.tolist() == [[-6.0, -2.0]]
    with pytest.raises(InputError, match=r"^per-mesh backlash: column 2 of the structure matrix is not the "
                                         r"mechanism's$"):
        mesh_model(train, [[6, -3]], constant_inertia())
    with pytest.raises(InputError, match="^the structure matrix has 1 joints but the arm has 2$"):
        mesh_model(train, [[6, -2]], NumericArm(2, lambda q: np.eye(2), lambda q, qd: np.zeros(2)))
    with pytest.raises(InputError, match="^parameter mesh_stiffness must be positive$"):
        mesh_model(train, [[6, -2]], constant_inertia(), meshes=MeshParameters(stiffness={"N3-N4": 0}))


def _mesh_state():
    """A state y = (θ, θ̇, φ₁, φ₂, φ̇₁, φ̇₂, g, ġ) of the two-reduction train with every mesh out of its play."""
    theta, g = 0.01, -0.03 + 0.004
    phi1, phi2 = -2 * g + 0.02, -2 * theta - 0.006
    return np.array([theta, 0.4, phi1, phi2, 0.9, -1.1, g, -1.3])


def test_the_mesh_models_equations_of_motion_by_hand():
    """ẏ from the hand weights: δ = W x, δ̇ = W ẋ, f_m the dead-zone contact of each mesh written out, the meshes'
    generalised forces Q = −Wᵀf (virtual work of their springs and dampers), then I θ̈ = Q_θ − h,
    J_j φ̈_j = ξ_j + Q_φ,j, I_X g̈ = Q_g.  The line torques are the output meshes' f (N3-N4, N5-N6) divided by r
    and the deflections r_j Σ δ_m, which equal φ_j − (Aᵀθ)_j (Eq. 1 of the module).  Catches a force applied
    with the wrong sign or to the wrong body, the motor torque subtracted, the gear body's inertia not its own,
    and a line's torque read from a mesh that does not turn the arm."""
    train = _two_reductions()
    p = Parameters(backlash=1e-3, stiffness=2000.0, damping=2.0, motor_inertia=0.01)
    m = mesh_model(train, [[6, -2]], constant_inertia(0.05), p, MeshParameters(gear_inertia=1e-4))
    y = _mesh_state()
    x, xd = y[[0, 2, 3, 6]], y[[1, 4, 5, 7]]
    delta, rate = W_BY_HAND @ x, W_BY_HAND @ xd
    b, K, C = [5e-4, 5e-4, 1e-3], [4000, 4000, 2000], [4, 4, 2]
    f = np.array([contact(delta[i], rate[i], b[i], K[i], C[i]) for i in range(3)])
    assert (f != 0).all()
    Q = -W_BY_HAND.T @ f
    xi, h = np.array([0.3, -0.2]), np.array([0.1])
    acc = [(Q[0] - h[0]) / 0.05, (xi[0] + Q[1]) / (0.01 / 36), (xi[1] + Q[2]) / (0.01 / 4), Q[3] / (1e-4 / 9)]
    want = np.array([xd[0], acc[0], xd[1], xd[2], acc[1], acc[2], xd[3], acc[3]])
    np.testing.assert_allclose(m.derivative(y, xi, np.array([[0.05]]), h), want, rtol=1e-10)
    torques, deflections = m.line_torques(y)
    np.testing.assert_allclose(torques, [f[1] / 6, f[2] / 2], rtol=1e-12)
    np.testing.assert_allclose(deflections, [y[2] - 6 * y[0], y[3] + 2 * y[0]], rtol=1e-12)
    np.testing.assert_allclose(m.contact_torques(y)[0], f, rtol=1e-12)
    # states as columns: each column as the single state
    many = np.column_stack([y, 0.5 * y])
    np.testing.assert_allclose(m.line_torques(many)[0][:, 1], m.line_torques(0.5 * y)[0], rtol=1e-12)
    np.testing.assert_allclose(m.line_torques(many)[1][:, 1], m.line_torques(0.5 * y)[1], rtol=1e-12)


@pytest.mark.parametrize("xi", [[1 / 6, 1 / 2], [-0.2, 0.3]])
def test_the_mesh_models_rest_state_carries_r_xi_in_every_mesh_of_the_line(xi):
    """Held at θ = 0.05 with ξ (either sign): at rest, each mesh of line j carries F_j = r_j ξ_j at the arm side
    (0.5 N·m for the first ξ), the arm's load A ξ balanced by h, so the derivative is zero; each mesh deflected
    to its flank plus F_j/K_m (by hand from the default split).  Catches the flank on the wrong side, F not
    reflected by r, and the gear coordinates not solved from the meshes."""
    train = _two_reductions()
    m = mesh_model(train, [[6, -2]], constant_inertia(0.05))
    xi = np.array(xi)
    y = m.rest_state([0.05], xi)
    F = np.array([6 * xi[0], 6 * xi[0], 2 * xi[1]])
    b, K = np.array([5e-4, 5e-4, 1e-3]), np.array([4000, 4000, 2000])
    np.testing.assert_allclose(W_BY_HAND @ y[[0, 2, 3, 6]], np.sign(F) * b / 2 + F / K, rtol=1e-12)
    np.testing.assert_allclose(m.contact_torques(y)[0], F, rtol=1e-9)
    assert y[0] == 0.05 and not y[[1, 4, 5, 7]].any()
    h = np.array([6 * xi[0] - 2 * xi[1]])
    assert np.abs(m.derivative(y, xi, np.array([[0.05]]), h)).max() < 1e-8


def test_the_mesh_energy_by_hand():
    """½Iθ̇² + ½Σ J_j φ̇_j² + ½ I_X ġ² + ½Σ K_m (|δ_m| − b_m/2)²₊ on two states, the second with mesh N1-N2 inside
    its play.  Catches the gear body's kinetic energy left out, the spring energy inside the play, a missing ½."""
    train = _two_reductions()
    m = mesh_model(train, [[6, -2]], constant_inertia(0.05))
    y1 = _mesh_state()
    y2 = y1.copy()
    y2[2] = -2 * y2[6] + 0.001  # δ₁ = 0.001/6 < b₁/2 = 2.5e-4
    want = []
    for y in (y1, y2):
        delta = W_BY_HAND @ y[[0, 2, 3, 6]]
        spring = np.maximum(np.abs(delta) - np.array([5e-4, 5e-4, 1e-3]) / 2, 0)
        want.append(0.5 * 0.05 * y[1] ** 2 + 0.5 * (0.01 / 36 * y[4] ** 2 + 0.01 / 4 * y[5] ** 2)
                    + 0.5 * 1e-4 / 9 * y[7] ** 2 + 0.5 * (np.array([4000, 4000, 2000]) * spring**2).sum())
    np.testing.assert_allclose(mesh_energy(m, np.column_stack([y1, y2])), want, rtol=1e-12)
    np.testing.assert_allclose(mesh_energy(m, y1), want[:1], rtol=1e-12)


def test_mesh_parameters_override_by_name_and_in_series():
    """One number for every mesh, a dict over the default split, and a zero damping on one mesh of a line: the
    lumped line damping is then 0 (a damper in series with none transmits none), the other line's stays
    (Σ 1/C_m)⁻¹/r².  Stiffness overrides lump in series: 1/(1/1000 + 1/4000)/36.  Catches a dict override
    applied to the wrong mesh, the scalar ignored, and the zero-damping rule turned."""
    train = _two_reductions()
    m = mesh_model(train, [[6, -2]], constant_inertia(),
                   meshes=MeshParameters(backlash=2e-4, stiffness={"N1-N2": 1000.0}, damping={"N3-N4": 0.0}))
    np.testing.assert_allclose(m.mesh_backlash, [2e-4] * 3)
    np.testing.assert_allclose(m.mesh_stiffness, [1000, 4000, 2000])
    np.testing.assert_allclose(m.mesh_damping, [4, 0, 2])
    np.testing.assert_allclose(m.stiffness, [1 / (1 / 1000 + 1 / 4000) / 36, 2000 / 4])
    np.testing.assert_allclose(m.damping, [0.0, 2 / 4])
    np.testing.assert_allclose(m.backlash, [6 * 4e-4, 2 * 2e-4])


def test_mesh_parameters_refuse_bad_numbers_and_unknown_meshes():
    """Negative, NaN, boolean or text values (scalar or in a dict), a zero gear inertia, and an override naming no
    mesh are refused with the parameter's name; check returns the parameters themselves."""
    for name in ("backlash", "stiffness", "damping", "gear_inertia"):
        for bad in (-1.0, float("nan"), True, "1"):
            for value in ((bad,) if name == "gear_inertia" else (bad, {"N1-N2": bad})):
                with pytest.raises(InputError, match=rf"^parameter mesh_{name} must be finite numbers >= 0, got "
                                                     rf"{re.escape(repr(bad))}$"):
                    MeshParameters(**{name: value})
    with pytest.raises(InputError, match="^parameter gear_inertia must be positive: a massless gear body has no "
                                         "dynamics$"):
        MeshParameters(gear_inertia=0)
    meshes = ("N1-N2", "N3-N4")
    for name in ("backlash", "stiffness", "damping"):
        with pytest.raises(InputError, match=f"^mesh_{name}: no mesh 'N7-N8'; the meshes are N1-N2, N3-N4$"):
            MeshParameters(**{name: {"N7-N8": 1.0}}).check(meshes)
    ok = MeshParameters(damping={"N3-N4": 1.0})
    assert ok.check(meshes) is ok
    assert ok.values("damping", meshes, np.array([5.0, 6.0])).tolist() == [5.0, 1.0]
    assert ok.values("stiffness", meshes, np.array([5.0, 6.0])).tolist() == [5.0, 6.0]
    assert MeshParameters(backlash=3).values("backlash", meshes, np.zeros(2)).tolist() == [3.0, 3.0]


def _experimental():
    from synthesis.spec import load_spec

    spec = load_spec(Path(__file__).parents[1] / "examples" / "experimental-arm.toml")
    return spec, mesh_train(spec.mechanism, spec.teeth)


def test_the_experimental_arms_senses_are_read_column_by_column():
    """The experimental arm's A = [[1024/25, 1024/25, 0], [128/25, 0, −24]] with drive 3's sense turned: column 3
    is (0, 24), whose sense shows only in its second entry, so the model's line 3 deflects the other way (its
    meshes' weights negated) and the others keep theirs; a zero column is refused as not the mechanism's.
    Catches the sense read from a zero entry (refusing the matrix) and a missing default for a zero column."""
    spec, train = _experimental()
    A = spec.numeric_structure_matrix()
    arm = two_dof_body()
    plain = mesh_model(train, A, arm)
    turned = mesh_model(train, A * sympy.diag(1, 1, -1), arm)
    lines = np.array(train.lines)
    signs = np.where(lines == 2, -1.0, 1.0)
    # φ₃ is a coordinate of its own: the line-3 meshes' forms read −φ₃ where they read φ₃ (and vice versa)
    columns = np.ones(plain.weights.shape[1])
    columns[2 + 2] = -1.0  # x = (θ₁, θ₂, φ₁, φ₂, φ₃, g...)
    np.testing.assert_allclose(turned.weights, signs[:, None] * plain.weights * columns, atol=1e-12)
    with pytest.raises(InputError, match="^per-mesh backlash: column 3 of the structure matrix is not the "
                                         "mechanism's$"):
        mesh_model(train, A * sympy.diag(1, 1, 0), arm)


def test_missing_teeth_are_named_in_the_order_of_their_numbers():
    """Without N2 and N10 the message names N2 before N10 (by number, not as text, where "N10" < "N2")."""
    spec, _ = _experimental()
    teeth = {k: v for k, v in spec.teeth.items() if str(k) not in ("N2", "N10")}
    with pytest.raises(InputError, match="^per-mesh backlash needs every tooth number; missing N2, N10$"):
        mesh_train(spec.mechanism, teeth)


def test_the_mesh_model_takes_exact_numbers_and_an_undamped_mesh_quietly():
    """θ, ξ and states as sympy rationals give the floats' rest state and energy, as floats; a default given as
    integers comes back as floats; a line with an undamped mesh has no damping, computed without a division
    by zero (no warning), and a line whose meshes are all damped below 1 N·m·s/rad keeps its series damping
    (0.5 on N5-N6: 0.5/r² = 1/8).  Catches the conversions to floats dropped and the zero-damping guard
    turned (or loosened to C ≥ 0, or C > 1)."""
    import warnings

    R = sympy.Rational
    train = _two_reductions()
    m = mesh_model(train, [[6, -2]], constant_inertia(0.05))
    exact = m.rest_state([R(1, 20)], [R(1, 6), R(1, 2)])
    assert exact.dtype == np.float64
    np.testing.assert_allclose(exact, m.rest_state([0.05], [1 / 6, 1 / 2]), rtol=1e-15)
    states = [[R(i + 1, 9) * (-1) ** (i + j) for j in range(2)] for i in range(8)]
    e = mesh_energy(m, states)
    assert e.dtype == np.float64
    np.testing.assert_allclose(e, mesh_energy(m, np.array(states, dtype=float)), rtol=1e-15)
    got = MeshParameters().values("damping", ("N1-N2", "N3-N4"), [5, 6])
    assert got.dtype == np.float64 and got.tolist() == [5.0, 6.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        quiet = mesh_model(train, [[6, -2]], constant_inertia(), meshes=MeshParameters(damping={"N3-N4": 0.0,
                                                                                                "N5-N6": 0.5}))
    np.testing.assert_allclose(quiet.damping, [0.0, 0.5 / 4])


# --- trajectory -----------------------------------------------------------------------------------

def _derivative(f, t: float, h: float = 1e-6) -> np.ndarray:
    """The central difference (f(t + h) − f(t − h))/2h."""
    return (f(t + h) - f(t - h)) / (2 * h)


def test_the_reference_by_hand_and_by_finite_differences():
    """Three waypoints in 2-D, moves of T = 0.5 s and dwells of 0.25 s.  By hand: at the quarter of move 1
    (u = ¼) s = 10/64 − 15/256 + 6/1024 = 0.103515625, ṡ = (30/16 − 60/64 + 30/256)/T, s̈ = (15 − 11.25 + 1.875)/T²;
    at the middle of move 2 (u = ½) the midpoint at 1.875 (b − a)/T and no acceleration; at rest on a waypoint in
    each dwell, before the start and after the end.  Velocity and acceleration are the central differences of
    position and velocity inside both moves.  Catches the wrong segment (a move taken from the previous or next
    waypoints), a dwell that moves, u not clamped, a coefficient of the quintic or of its derivatives changed."""
    w = ((0.0, 1.0), (2.0, -1.0), (1.0, 3.0))
    t = Trajectory(w, move_time=0.5, dwell=0.25)
    a, b, c = (np.array(x) for x in w)
    q, v, acc = t.reference(0.125)
    np.testing.assert_allclose(q, a + (b - a) * 0.103515625, rtol=1e-12)
    np.testing.assert_allclose(v, (b - a) * (30 / 16 - 60 / 64 + 30 / 256) / 0.5, rtol=1e-12)
    np.testing.assert_allclose(acc, (b - a) * (15 - 11.25 + 1.875) / 0.25, rtol=1e-12)
    q, v, acc = t.reference(0.75 + 0.25)
    np.testing.assert_allclose(q, (b + c) / 2, rtol=1e-12)
    np.testing.assert_allclose(v, 1.875 * (c - b) / 0.5, rtol=1e-12)
    np.testing.assert_allclose(acc, 0.0, atol=1e-12)
    for time, point in ((-1.0, a), (0.0, a), (0.5, b), (0.6, b), (0.75, b), (1.25, c), (1.4, c), (1.5, c), (9.0, c)):
        q, v, acc = t.reference(time)
        np.testing.assert_allclose(q, point, atol=1e-12)
        np.testing.assert_allclose(v, 0.0, atol=1e-12)
        np.testing.assert_allclose(acc, 0.0, atol=1e-12)
    for time in (0.07, 0.31, 0.45, 0.83, 1.02, 1.2):
        np.testing.assert_allclose(_derivative(lambda s: t.reference(s)[0], time), t.reference(time)[1],
                                   rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(_derivative(lambda s: t.reference(s)[1], time), t.reference(time)[2],
                                   rtol=1e-6, atol=1e-5)


def test_duration_arrivals_and_the_bidirectional_moves_by_hand():
    """bidirectional_moves((0, 1), (0.5, 0.5), 2) is start, then (goal, mirror, goal, start) twice with the mirror
    2·goal − start = (1, 0): nine waypoints, 8 (T + dwell) long; the goal is reached at the ends of moves 1, 3,
    5, 7.  Catches a mirror of start − goal, a cycle count off by one, a duration without the dwells, and
    arrivals counted from the start (index 0) or at the start of their dwell."""
    t = bidirectional_moves((0, 1), (0.5, 0.5), 2, move_time=0.3, dwell=0.2)
    cycle = ((0.5, 0.5), (1.0, 0.0), (0.5, 0.5), (0.0, 1.0))
    assert t.waypoints == ((0.0, 1.0),) + cycle * 2
    assert (t.move_time, t.dwell) == (0.3, 0.2) and t.duration == pytest.approx(4.0)
    np.testing.assert_allclose(t.arrivals((0.5, 0.5)), [0.5, 1.5, 2.5, 3.5])
    np.testing.assert_allclose(t.arrivals((0.0, 1.0)), [2.0, 4.0])
    assert t.points.tolist() == [list(p) for p in t.waypoints]
    assert Trajectory(((0,), (1,))).points.dtype == np.float64  # integer waypoints, float points
    assert bidirectional_moves([0.0], [1.0]).waypoints == ((0.0,),) + ((1.0,), (2.0,), (1.0,), (0.0,)) * 2
    default = Trajectory(((0.0,), (1.0,)))
    assert (default.move_time, default.dwell) == (0.4, 0.3)
    again = bidirectional_moves([0.0], [1.0], 1)
    assert (again.move_time, again.dwell) == (0.4, 0.3)


def test_exact_waypoints_are_read_as_their_floats():
    """Waypoints given as sympy rationals (0 and 1/2) are accepted and give the floats' reference.  Catches the
    finiteness check made on the numbers as given (numpy cannot test sympy numbers for finiteness)."""
    exact = Trajectory(((sympy.Integer(0),), (sympy.Rational(1, 2),)), move_time=1.0, dwell=0.5)
    floats = Trajectory(((0.0,), (0.5,)), move_time=1.0, dwell=0.5)
    for t in (0.25, 0.5, 1.2):
        for got, want in zip(exact.reference(t), floats.reference(t)):
            np.testing.assert_allclose(got, want, rtol=1e-15)


@pytest.mark.parametrize("make, message", [
    (lambda: Trajectory(((0.0,),)), "a trajectory needs two or more waypoints of one length"),
    (lambda: Trajectory(((0.0,), (1.0, 2.0))), "a trajectory needs two or more waypoints of one length"),
    (lambda: Trajectory(((0.0,), (float("nan"),))), "the trajectory's waypoints must be finite numbers"),
    (lambda: Trajectory(((0.0,), (float("inf"),))), "the trajectory's waypoints must be finite numbers"),
    (lambda: Trajectory(((0.0,), (1.0,)), move_time=0.0), "move_time must be positive and dwell not negative, both finite"),
    (lambda: Trajectory(((0.0,), (1.0,)), move_time=float("inf")),
     "move_time must be positive and dwell not negative, both finite"),
    (lambda: Trajectory(((0.0,), (1.0,)), dwell=-0.1), "move_time must be positive and dwell not negative, both finite"),
    (lambda: Trajectory(((0.0,), (1.0,)), dwell=float("inf")),
     "move_time must be positive and dwell not negative, both finite"),
    (lambda: Trajectory(((0.0,), (1.0,)), move_time=200.0, dwell=100.5),
     "the trajectory lasts 300.5 s; at most 300 s are simulated (fewer cycles, or shorter moves and dwells)"),
    (lambda: bidirectional_moves([0.0], [1.0, 2.0]), "start and goal need the same length, and cycles must be at least 1"),
    (lambda: bidirectional_moves([0.0], [1.0], 0), "start and goal need the same length, and cycles must be at least 1"),
    (lambda: bidirectional_moves([0.0], [1.0], 1001, move_time=0.01, dwell=0),
     "at most 1000 cycles are simulated, got 1001"),
])
def test_bad_trajectories_are_refused(make, message):
    """Each refusal with its whole message; the limits themselves pass (below).  Catches a bound moved or an
    inequality turned (a zero dwell refused, a zero move time accepted)."""
    with pytest.raises(InputError, match=f"^{re.escape(message)}$"):
        make()


def test_the_limits_themselves_are_accepted():
    """A zero dwell, exactly 300 s, and 1000 cycles (4000 moves of 0.05 s: 200 s) are accepted."""
    assert Trajectory(((0.0,), (1.0,)), move_time=1.0, dwell=0.0).duration == 1.0
    assert Trajectory(((0.0,), (1.0,)), move_time=200.0, dwell=100.0).duration == 300.0
    assert len(bidirectional_moves([0.0], [1.0], 1000, move_time=0.05, dwell=0.0).waypoints) == 4001


# --- integrate ------------------------------------------------------------------------------------
# One line of ratio 2 (A = [[2]]) between a follower I = 0.05 and a motor: at the motor K_m = K/4, C_m = C/4,
# J_m = J/4.  By hand, with z = φ − 2θ and f = K_m z + C_m ż:  I θ̈ = 2f, J_m φ̈ = ξ − f, so
# z̈ + (1/J_m + 4/I)(K_m z + C_m ż) = ξ/J_m (a damped oscillator about z* = ξ/(J_m K_m (1/J_m + 4/I))) and
# I θ + 2 J_m φ = ξ t² (from rest at the origin).


def _oscillator(t, z0: float, xi: float, I=0.05, K=500.0, C=0.5, J=0.0025):
    """θ(t), φ(t) of the one-line model without play from θ = 0, φ = z0 at rest, ξ held (closed form)."""
    a = 1 / J + 4 / I
    w0, zeta = np.sqrt(K * a), C * a / (2 * np.sqrt(K * a))
    wd, zs = w0 * np.sqrt(1 - zeta**2), xi / (J * K * a)
    z = zs + (z0 - zs) * np.exp(-zeta * w0 * t) * (np.cos(wd * t) + zeta * w0 / wd * np.sin(wd * t))
    momentum = xi * t**2 + 2 * J * z0  # I θ + 2 J φ
    theta = (momentum - 2 * J * z) / (I + 4 * J)
    return theta, z + 2 * theta


@pytest.mark.parametrize("xi", [0.0, 0.3])
def test_the_free_and_the_driven_response_of_a_line_without_play(xi):
    """No play (b = 0): no flank, no event, and the states at the samples (and at an extra time ``at``) are the
    closed form above to 1e-6 of the amplitude.  Catches the drive not applied (ξ = 0.3), the tolerances or the
    step bound of the integrator loosened (an error far above 1e-6), samples not joined with ``at``, and a
    spring without play given flanks."""
    p = Parameters(backlash=0.0, stiffness=2000.0, damping=2.0, motor_inertia=0.01)
    model = line_model([[2]], constant_inertia(0.05), p)
    z0 = 2e-3
    r = integrate(model, [0.0, 0.0, z0, 0.0], 0.02, lambda t, y, M, h: np.array([xi]), samples=11, at=(0.0137,))
    assert r.times.tolist() == sorted(np.linspace(0, 0.02, 11).tolist() + [0.0137])
    theta, phi = _oscillator(r.times, z0, xi)
    np.testing.assert_allclose(r.states[0], theta, rtol=0, atol=1e-6 * z0)
    np.testing.assert_allclose(r.states[2], phi, rtol=0, atol=1e-6 * z0)
    assert r.losses == ((),) and r.regains == ((),) and r.impact_velocities == ((),)
    assert r.evaluations >= 6 * 20  # steps of 1 ms at most (RK45: six evaluations a step)


def test_equilibrium_is_the_models_rest_state():
    """equilibrium(model, θ, ξ) is the model's own rest state (lumped here): φ = Aᵀθ + sign(ξ) b/2 + ξ/K by hand."""
    model = line_model([[2]], constant_inertia(0.05), Parameters(backlash=1e-3, stiffness=2000.0))
    y = equilibrium(model, [0.1], np.array([0.5]))
    np.testing.assert_allclose(y, [0.1, 0.0, 0.2 + 1e-3 + 0.5 / 500, 0.0], rtol=1e-12)


def test_a_struck_and_left_flank_of_a_two_to_one_line():
    """Undamped, play b = 2 mrad at the arm (4 mrad at the motor), follower at 1 rad/s, motor at rest in
    mid-play: δ = φ − 2θ = −2t reaches the lower flank −b_m/2 at t = 1 ms, struck at |δ̇|/r = 1 rad/s at the arm;
    the contact lasts half a period π/ω₀ (ω₀² = K_m(1/J_m + 4/I), 6.4 ms), the two separate at the same speed (no
    damping), cross the play b_m at 2 rad/s of δ̇ (2 ms) and strike the upper flank, again at 1 rad/s.  Catches
    a loss taken for a regain (the sign of rate·side), the impact speed not reflected to the arm (2 rad/s), and
    the events of one flank given to the other element or unsorted."""
    p = Parameters(backlash=2e-3, stiffness=2000.0, damping=0.0, motor_inertia=0.01)
    model = line_model([[2]], constant_inertia(0.05), p)
    r = integrate(model, [0.0, 1.0, 0.0, 0.0], 0.012, samples=3)
    w0 = np.sqrt(500.0 * (1 / 0.0025 + 4 / 0.05))
    (regains,), (losses,), (impacts,) = r.regains, r.losses, r.impact_velocities
    assert len(regains) == 2 and len(losses) == 1 and len(impacts) == 2
    assert regains[0] == pytest.approx(1e-3, rel=1e-6)
    assert losses[0] == pytest.approx(1e-3 + np.pi / w0, rel=1e-4)
    # after the contact the relative speed is 2 rad/s (restitution 1), across b_m = 4 mrad
    assert regains[1] == pytest.approx(losses[0] + 2e-3, rel=1e-4)
    np.testing.assert_allclose(impacts, [1.0, 1.0], rtol=1e-4)


def test_progress_is_told_every_500_evaluations_and_at_the_end():
    """progress(t) every PROGRESS_EVERY = 500 right-hand-side evaluations (documented), then once with t_end.  The
    drive is called once per evaluation, so it counts them: progress comes at evaluation 500, 1000, …, told the
    time of that evaluation, then t_end.  Catches a count off by one or another period, progress not told the
    end, and times not the simulated ones."""
    model = line_model([[2]], constant_inertia(0.05), Parameters(backlash=0.0))
    calls, seen = [], []

    def drive(t, y, M, h):
        calls.append(t)
        return np.zeros(1)

    r = integrate(model, [0.0, 0.0, 1e-3, 0.0], 0.2, drive, samples=3,
                  progress=lambda t: seen.append((len(calls), t)))
    assert len(calls) == r.evaluations > 1000
    told = [(c, t) for c, t in seen[:-1]]
    assert [c for c, _ in told] == list(range(499, r.evaluations, 500))  # told before the 500th drive call
    assert [t for _, t in told] == [calls[c] for c, _ in told]
    assert seen[-1] == (r.evaluations, 0.2)


def test_an_integration_that_needs_too_many_evaluations_stops(monkeypatch):
    """With the bound lowered to 100 evaluations a 0.2 s run (some 1200) stops at the 101st, the bound in the
    message: the drive has been asked 100 times.  Catches the bound taken as ≥ (one evaluation early)."""
    module = importlib.import_module("synthesis.simulate.integrate")  # the package's name is the function
    monkeypatch.setattr(module, "MAX_EVALUATIONS", 100)
    model = line_model([[2]], constant_inertia(0.05), Parameters(backlash=0.0))
    calls = []
    with pytest.raises(RuntimeError, match=r"^the integration needs more than 100 evaluations \(the model is too "
                                           r"stiff or the motion too long\), stopped at t = [0-9.e-]+ s$"):
        integrate(model, [0.0, 0.0, 1e-3, 0.0], 0.2, lambda t, y, M, h: calls.append(t) or np.zeros(1), samples=3)
    assert len(calls) == 100


def test_the_per_mesh_model_is_integrated_by_lsoda_unless_told_otherwise():
    """The per-mesh model's default method is its own (LSODA, stiff gear bodies), the lumped model's RK45: the
    default run makes exactly the evaluations of the run told that method, and not those of the other.
    Catches the model's integrator ignored (solve_ivp's RK45 for both)."""
    m = mesh_model(_two_reductions(), [[6, -2]], constant_inertia(0.05))
    y0 = m.rest_state([0.0], [0.2, 0.3])
    y0[1] = 0.5  # the follower set moving
    default, lsoda, rk45 = (integrate(m, y0, 0.003, samples=3, method=method) for method in (None, "LSODA", "RK45"))
    assert default.evaluations == lsoda.evaluations != rk45.evaluations
    np.testing.assert_allclose(default.states, lsoda.states)
    assert m.integrator == "LSODA" and line_model([[2]], constant_inertia()).integrator == "RK45"


def test_steps_of_one_millisecond_at_most_and_the_default_samples():
    """A follower coasting at 0.1 rad/s inside a play of 1 rad (no contact for 50 ms, a constant derivative that
    RK45 would cross in a few long steps): the integrator still takes steps of 1 ms at most (documented), so
    50 steps of six evaluations or more; by default the samples are 1000 equally spaced times; exact sample
    times ``at`` are read as floats.  Catches the step bound dropped or loosened, another default count, and
    ``at`` left as sympy numbers."""
    model = line_model([[1]], constant_inertia(0.05), Parameters(backlash=1.0))
    r = integrate(model, [0.0, 0.1, 0.0, 0.0], 0.05)
    assert r.evaluations >= 6 * 50 and r.losses == ((),) and r.regains == ((),)
    np.testing.assert_allclose(r.times, np.linspace(0, 0.05, 1000))
    np.testing.assert_allclose(r.states[0], 0.1 * r.times, rtol=1e-9, atol=1e-15)
    exact = integrate(model, [0, sympy.Rational(1, 10), 0, 0], 0.05, samples=3, at=(sympy.Rational(137, 10000),))
    assert exact.times.dtype == np.float64 and exact.times.tolist() == [0.0, 0.0137, 0.025, 0.05]
    np.testing.assert_allclose(exact.states[0], 0.1 * exact.times, rtol=1e-9, atol=1e-15)


def test_a_failed_integration_is_an_error():
    """A drive torque that becomes infinite at 2 ms leaves RK45 no step that meets its tolerance: solve_ivp fails
    (status −1), and integrate says so instead of returning the states it has.  Catches the failure passed over."""
    model = line_model([[2]], constant_inertia(0.05), Parameters(backlash=0.0))
    with pytest.raises(RuntimeError, match="^the integration failed: Required step size is less than spacing"):
        with np.errstate(invalid="ignore"):
            integrate(model, [0.0, 0.0, 1e-3, 0.0], 0.01, lambda t, y, M, h: np.array([np.inf if t > 0.002 else 0.0]),
                      samples=3)


# --- simulation -----------------------------------------------------------------------------------
# Simulations assembled from responses written by hand (no integration): what each measure must be is
# counted or computed from those numbers here.

def _hand_simulation(controller="redundant", *, losses=((0.2, 1.2), ()), lost_drive=(1, 1.0), senses=(0.0, 1.0),
                     table=False, ends=((0.2001,), (0.1998,), (0.2000,))):
    model = line_model([[-2, 3]], constant_inertia(), Parameters(backlash=1e-3))
    times = np.array([0.0, 0.5, 1.0, 1.5, 2.0])
    response = Response(times, np.zeros((6, 5)), losses, ((0.1, 1.1), (0.3,)), ((0.5, 0.7), (0.2,)), 10)
    err = np.array([[1e-4, -3e-4, 2e-4, 0.0, -1e-4]])
    torques = np.array([[0.5, 1.0, -0.25, 0.75, 0.5], [0.5, 2.0, 0.5, 0.5, 1.5]])
    return Simulation(controller, model, response, err, torques, np.array(ends), None, lost_drive, table, senses)


def test_a_simulations_measures_from_its_response():
    """Counted from the hand response: losses per line (2, 0), from t = 1 on (1, 0); impacts per line; the spread
    of the end positions 3e-4; drive 1 lost at 1 s with line 2 never losing contact: control kept.  The JSON: max
    |error| 3e-4 and the rms √(15e-8/5), each line's losses, largest impact (0 with none) and torque range, the
    lost drive's block.  Catches a count over the wrong lines, losses before the loss counted after it, the
    spread taken as max alone, the rms without its root or mean, and max for min in a range."""
    s = _hand_simulation()
    assert s.contact_losses == (2, 0) and s.losses_after(1.0) == (1, 0) and s.losses_after(1.3) == (0, 0)
    assert s.impact_velocities == ((0.5, 0.7), (0.2,))
    np.testing.assert_allclose(s.repeatability, [3e-4], rtol=1e-9)
    assert s.tip_repeatability is None and not s.per_mesh and s.mesh_contact_losses is None
    assert s.structure_matrix == sympy.Matrix([[-2, 3]])
    assert s.redefined_senses == () and s.backlash_control_kept is True
    d = s.to_dict()
    assert d["controller"] == "redundant" and d["structure_matrix"] == [["-2", "3"]]
    assert d["max_tracking_error"] == [3e-4]
    assert d["rms_tracking_error"] == [float(f"{np.sqrt(15e-8 / 5):.6g}")]
    assert d["lines"] == [{"line": 1, "contact_losses": 2, "max_impact_velocity": 0.7, "torque_range": [-0.25, 1.0]},
                          {"line": 2, "contact_losses": 0, "max_impact_velocity": 0.2, "torque_range": [0.5, 2.0]}]
    assert d["end_positions"] == [[0.2001], [0.1998], [0.2]] and d["repeatability"] == [0.0003]
    assert d["tip_end_positions"] is None and d["tip_repeatability"] is None
    assert d["lost_drive"] == {"drive": 1, "time": 1.0, "contact_losses_after": [1, 0], "redefined_senses": [],
                               "backlash_control_kept": True, "failsafe_backlash_control": False}
    assert "contact_losses_per_mesh" not in d
    text = s.to_text().splitlines()
    assert text[0] == "redundant: max tracking error [0.0003] rad, repeatability [0.0003] rad"
    assert text[1] == "  line 1: 2 contact losses, max impact velocity 0.7 rad/s, torque -0.25 .. 1 N m"
    assert text[2] == "  line 2: 0 contact losses, max impact velocity 0.2 rad/s, torque 0.5 .. 2 N m"
    assert text[3] == ("  drive 1 lost at 1 s: backlash control kept (fail-safe table: lost), contact losses "
                       "after [1, 0]")
    assert len(text) == 4 and s.to_text().endswith("\n")


@pytest.mark.parametrize("losses, senses, kept", [
    (((), (1.1,)), (0.0, -1.0), True),          # a redefined line crosses its play once: allowed
    (((), (1.1, 1.5)), (0.0, -1.0), False),     # twice: lost
    (((), (1.1,)), (0.0, 1.0), False),          # once without a redefined sense: lost
    (((), (0.5,)), (0.0, 1.0), True),           # before the loss: not counted
    (((1.1, 1.2), ()), (0.0, 1.0), True),       # the lost drive's own line: not counted
    (((), (1.0,)), (0.0, 1.0), False),          # at the very time of the loss: counted ("from time T on")
])
def test_backlash_control_after_a_lost_drive(losses, senses, kept):
    """Backlash control is kept when no remaining line loses contact after the loss, one loss allowed on a line
    whose sense was redefined (it crosses to its new flank once).  Catches the allowance given to every line or
    none, losses before the loss counted, and the lost drive's line counted; without a loss the verdict is None."""
    s = _hand_simulation(losses=losses, senses=senses)
    assert s.redefined_senses == ((2,) if senses[1] < 0 else ())
    assert s.backlash_control_kept is kept
    assert s.to_dict()["lost_drive"]["redefined_senses"] == list(s.redefined_senses)
    shown = "kept" if kept else "lost"
    assert f"backlash control {shown} (fail-safe table: kept)" in _hand_simulation(
        losses=losses, senses=senses, table=True).to_text()
    plain = _hand_simulation(lost_drive=None, senses=())
    assert plain.backlash_control_kept is None and plain.redefined_senses == () and plain.to_dict()["lost_drive"] is None
    assert "lost at" not in plain.to_text()


def test_a_per_mesh_simulations_measures_and_mesh_summary():
    """The two-reduction train's per-mesh model with hand losses and impacts per mesh: per line the sums over
    its meshes (line 1: meshes 1 and 2), impacts gathered the same way; the mesh summary gives each mesh's
    numbers, losses, largest impact and its torque range over the states (the hand contact torques of two
    states).  Catches meshes summed into the wrong line, the summary's fields from the wrong mesh, and the
    per-mesh lines missing from the text."""
    train = _two_reductions()
    model = mesh_model(train, [[6, -2]], constant_inertia(0.05))
    y1 = _mesh_state()
    states = np.column_stack([y1, -y1])
    response = Response(np.array([0.0, 1.0]), states, ((0.1,), (0.2, 0.3), ()), ((0.05,), (), (0.4,)),
                        ((0.5,), (), (0.9,)), 4)
    s = Simulation("redundant", model, response, np.zeros((1, 2)), np.zeros((2, 2)), np.array([[0.1], [0.1]]))
    assert s.per_mesh and s.contact_losses == (3, 0) and s.mesh_contact_losses == (1, 2, 0)
    assert s.impact_velocities == ((0.5,), (0.9,))
    b, K, C = [5e-4, 5e-4, 1e-3], [4000, 4000, 2000], [4, 4, 2]
    f = np.array([[contact(d, v, b[i], K[i], C[i]) for d, v in zip(W_BY_HAND[i] @ states[[0, 2, 3, 6]],
                                                                    W_BY_HAND[i] @ states[[1, 4, 5, 7]])]
                  for i in range(3)])
    summary = s.mesh_summary()
    assert [m["mesh"] for m in summary] == ["N1-N2", "N3-N4", "N5-N6"] and [m["line"] for m in summary] == [1, 1, 2]
    assert [m["bodies"] for m in summary] == [["M1.2", "M1.1"], ["M1.1", "L1"], ["M2.1", "L1"]]
    assert [(m["backlash"], m["stiffness"], m["damping"]) for m in summary] == list(zip(b, K, C))
    assert [m["contact_losses"] for m in summary] == [1, 2, 0]
    assert [m["max_impact_velocity"] for m in summary] == [0.5, 0.0, 0.9]
    for m, fm in zip(summary, f):
        assert m["torque_range"] == pytest.approx([fm.min(), fm.max()], rel=1e-5)
    assert s.to_dict()["contact_losses_per_mesh"] == summary
    text = s.to_text().splitlines()
    assert text[3] == (f"    mesh N1-N2 (line 1, M1.2-M1.1): 1 contact losses, max impact velocity 0.5 rad/s, "
                       f"torque {summary[0]['torque_range'][0]:g} .. {summary[0]['torque_range'][1]:g} N m")
    assert len(text) == 6


def test_a_comparisons_ratios_and_summary():
    """Conventional spreads (4e-4, 0) over redundant (1e-4, 0): ratio 4 and None where the redundant spread is 0;
    the conventional line 2 never lost contact, so it is kept loaded and its ratio is not shown; in units of the
    backlash 1e-3: 0.4 and 0.1.  Catches the ratio upside down, kept-loaded lines counted from 0 or from the
    lines that did lose contact, the backlash unit inverted, and the JSON's keys or the text's lines dropped."""
    def sim(name, ends, losses):
        s = _hand_simulation(name, losses=losses, lost_drive=None, senses=())
        model = line_model([[1, 0], [0, 1]], two_dof_body(), Parameters(backlash=1e-3)) if name == "conventional" \
            else line_model([[-4, 1, 1], [3, -2, 1]], two_dof_body(), Parameters(backlash=1e-3))
        k = model.A.shape[1]
        response = Response(s.response.times, np.zeros((4 + 2 * k, 5)), losses, ((),) * k, ((),) * k, 1)
        return Simulation(name, model, response, np.zeros((2, 5)), np.zeros((k, 5)), np.array(ends))
    conventional = sim("conventional", [[0.1, 0.2], [0.1004, 0.2]], ((0.5,), ()))
    redundant = sim("redundant", [[0.1, 0.2], [0.1001, 0.2]], ((), (), ()))
    t = Trajectory(((0.0, 0.0), (0.1, 0.2)), move_time=0.5, dwell=0.25)
    c = Comparison(sympy.Matrix([[-4, 1, 1], [3, -2, 1]]), Parameters(backlash=1e-3), t, (conventional, redundant))
    assert c.repeatability_ratio == [4.0, None]
    assert c.kept_loaded == [2] and c.repeatability_ratio_where_unloaded == [4.0, None]
    assert c.repeatability_in_backlash() == {"conventional": [0.4, 0.0], "redundant": [0.1, 0.0]}
    d = c.to_dict()
    assert d["structure_matrix"] == [["-4", "1", "1"], ["3", "-2", "1"]]
    assert d["parameters"]["backlash"] == 1e-3 and d["parameters"]["stiffness"] == 2000.0
    assert d["trajectory"] == {"waypoints": [[0.0, 0.0], [0.1, 0.2]], "move_time": 0.5, "dwell": 0.25,
                               "duration": 0.75}
    assert [s["controller"] for s in d["simulations"]] == ["conventional", "redundant"]
    assert d["repeatability_ratio"] == [4.0, None] and d["kept_loaded"] == [2]
    assert d["repeatability_ratio_where_unloaded"] == [4.0, None] and "backlash_model" not in d
    assert d["repeatability_in_backlash"] == {"conventional": [0.4, 0.0], "redundant": [0.1, 0.0]}
    text = c.to_text()
    assert text.startswith("1 moves, 0.75 s\nconventional: ")
    assert "repeatability in backlashes (0.001 rad): conventional [0.4, 0.0]; redundant [0.1, 0.0]\n" in text
    assert "conventional line 2 never unloaded (kept loaded by gravity): nothing to remove\n" in text
    assert text.endswith("repeatability conventional / redundant, where the conventional drive lost contact: "
                         "joint 1: 4.0\n")
    # one controller: no ratio; none kept loaded without a conventional run
    alone = Comparison(c.structure_matrix, c.parameters, t, (redundant,))
    assert alone.repeatability_ratio is None and alone.kept_loaded is None
    assert alone.repeatability_ratio_where_unloaded is None and "never unloaded" not in alone.to_text()
    both_lost = sim("conventional", [[0.1, 0.2], [0.1004, 0.2]], ((0.5,), (0.7,)))
    two = Comparison(c.structure_matrix, c.parameters, t, (both_lost, redundant))
    assert two.kept_loaded == [] and "never unloaded" not in two.to_text()
    zero = Comparison(c.structure_matrix, Parameters(backlash=0), t, (conventional, redundant))
    assert zero.repeatability_in_backlash() == {"conventional": [None, None], "redundant": [None, None]}
    meshes = Comparison(c.structure_matrix, c.parameters, t, (redundant,), MeshParameters(gear_inertia=2e-4))
    assert meshes.to_dict()["backlash_model"] == "mesh"
    assert meshes.to_dict()["mesh_parameters"] == {"gear_inertia": 2e-4}
    assert meshes.to_text().startswith("1 moves, 0.75 s, backlash in every mesh\n")


TRAIN_A = [[-2, -3]]  # Fig. 1, N_F/N_1 = 2, N_F/N_2 = 3 (Eq. 2)
THERE_AND_BACK = Trajectory(((0.0,), (0.002,), (0.0,)), move_time=0.002, dwell=0.001)
STILL = Trajectory(((0.0,), (0.0,), (0.0,)), move_time=0.002, dwell=0.001)  # held at rest: a cheap integration
STILL_LONG = Trajectory(((0.0,), (0.0,), (0.0,)), move_time=0.002, dwell=0.01)


def test_simulate_measures_what_its_response_holds():
    """A 6 ms run of the redundant train: the senses redefined so that an LP finds a positive null vector; the
    samples are the 4 equal times and the arrival at the goal (3 ms); the tracking error is θ_d − θ with θ_d the
    quintic by hand; the line torques f_j r_j from the contact written out on the states; the start at rest on
    the first waypoint with both lines at the preload 0.5 N·m (μ = (3, 2) gives ξ_min,j/μ_j = 1/12 for both);
    the end position θ at the arrival.  Catches the tracking error's sign, torques not reflected to the arm, the
    arrival not sampled, and a start off the flanks (contact lost at once)."""
    s = simulate(TRAIN_A, "redundant", THERE_AND_BACK, samples=4)
    A = np.array(s.structure_matrix.tolist(), dtype=float)
    assert np.abs(A).tolist() == [[2.0, 3.0]] and _positive_null_vector(A) is not None
    times = s.response.times
    np.testing.assert_allclose(times, [0.0, 0.002, 0.003, 0.004, 0.006], atol=1e-15)
    theta = s.response.states[0]
    reference = [_quintic(min(t, 0.002), 0.0, 0.002, 0.002)[0] if t < 0.003
                 else _quintic(min(t - 0.003, 0.002), 0.002, 0.0, 0.002)[0] for t in times]
    np.testing.assert_allclose(s.tracking_error[0], np.array(reference) - theta, atol=1e-15)
    r, p = np.array([2.0, 3.0]), Parameters()
    delta = s.response.states[2:4] - A.T @ s.response.states[:1]
    rate = s.response.states[4:6] - A.T @ s.response.states[1:2]
    f = [[contact(delta[j, i], rate[j, i], p.backlash * r[j], p.stiffness / r[j] ** 2, p.damping / r[j] ** 2)
          for i in range(5)] for j in range(2)]
    np.testing.assert_allclose(s.line_torques, np.array(f) * r[:, None], rtol=1e-12)
    np.testing.assert_allclose(s.line_torques[:, 0], [0.5, 0.5], rtol=1e-9)
    assert (s.response.states[[1, 4, 5], 0] == 0).all() and s.response.states[0, 0] == 0.0
    np.testing.assert_allclose(s.end_positions, [[theta[2]]])
    assert s.tip_end_positions is None and s.lost_drive is None and s.senses_after == ()
    assert s.controller == "redundant" and s.failsafe_backlash_control is None


def test_simulate_a_lost_drive_and_the_conventional_controller():
    """The train (held at rest) losing drive 1 at 4 ms: the loss and the fail-safe table's verdict (k = n + 1: lost)
    are kept, drive 2 keeps its sense (σ = (0, 1)), and drive 1 delivers nothing from then on, so its motor
    leaves its flank.  The conventional controller drives the joint through A = I (one line
    of ratio 1, no mesh graph even when one is given).  Catches the table's verdict or the senses of the wrong
    drive, and the conventional run on the redundant matrix."""
    lost = simulate(TRAIN_A, "redundant", STILL_LONG, samples=4, lose_drive=(1, 0.004))
    assert lost.lost_drive == (1, 0.004) and lost.failsafe_backlash_control is False
    assert lost.senses_after == (0.0, 1.0)
    # the lost motor, no longer pushed, is driven back off its flank by its line's spring: line 1 loses contact
    assert lost.losses_after(0.004)[0] >= 1 and lost.contact_losses[0] == lost.losses_after(0.004)[0]
    train = mesh_train(spec_from_text(TWO_REDUCTIONS).mechanism, spec_from_text(TWO_REDUCTIONS).teeth)
    conventional = simulate([[6, -2]], "conventional", STILL, samples=4, meshes=train)
    assert conventional.structure_matrix == sympy.Matrix([[1]]) and not conventional.per_mesh
    assert conventional.model.A.tolist() == [[1.0]] and conventional.line_torques.shape == (1, 5)
    per_mesh = simulate([[6, -2]], "redundant", STILL, samples=4, meshes=train)
    assert per_mesh.per_mesh and per_mesh.model.train is train


def test_the_conventional_controller_uses_the_parameters_gains():
    """A fast move (2 ms) leaves a tracking error from the lines' compliance; the feedback acts on it, so with
    kp = kd = 0 the conventional run ends elsewhere than with the default gains (by more than 1e-9 rad).
    Catches the conventional controller built with the default gains whatever the parameters say."""
    runs = [simulate(TRAIN_A, "conventional", THERE_AND_BACK, samples=3, parameters=p).response.states[0]
            for p in (Parameters(), Parameters(kp=0.0, kd=0.0))]
    assert np.abs(runs[0] - runs[1]).max() > 1e-9


def test_simulate_on_the_default_2r_arm_measures_the_tip():
    """n = 2 without an arm: the default 2R arm (l = 0.3, 0.25 m); the tip's end positions are its forward
    kinematics at the end positions (by hand), their spread the tip repeatability.  Catches the tip left out or
    taken at the wrong states."""
    t = Trajectory(((0.3, 0.5),) * 3, move_time=0.002, dwell=0.001)
    s = simulate([[1, -1, 0], [0, 1, -1]], "redundant", t, samples=3)
    q = s.end_positions
    tip = np.column_stack([0.3 * np.cos(q[:, 0]) + 0.25 * np.cos(q.sum(1)),
                           0.3 * np.sin(q[:, 0]) + 0.25 * np.sin(q.sum(1))])
    np.testing.assert_allclose(s.tip_end_positions, tip, rtol=1e-12)
    np.testing.assert_allclose(s.tip_repeatability, tip.max(0) - tip.min(0), atol=1e-15)
    assert s.to_dict()["tip_end_positions"] == [[float(f"{x:.6g}") for x in row] for row in tip]


@pytest.mark.parametrize("call, message", [
    (lambda: simulate([[sympy.Symbol("N1"), 1]], "redundant", THERE_AND_BACK),
     "simulation needs a numeric structure matrix: give the tooth numbers"),
    (lambda: simulate([[1]], "redundant", THERE_AND_BACK),
     "simulation needs k >= n + 1 drives; this structure matrix has n = 1, k = 1"),
    (lambda: simulate([[1, -1, 0], [0, 1, -1]], "redundant", THERE_AND_BACK),
     "the trajectory has 1 coordinates, the arm 2 joints"),
    (lambda: simulate(TRAIN_A, "hybrid", THERE_AND_BACK), "controller must be conventional or redundant, not 'hybrid'"),
    (lambda: simulate(TRAIN_A, "redundant", THERE_AND_BACK, lose_drive=(3, 0.01)),
     "--lose-drive: drive 3 is not one of 1..2"),
    (lambda: simulate(TRAIN_A, "redundant", THERE_AND_BACK, lose_drive=(0, 0.01)),
     "--lose-drive: drive 0 is not one of 1..2"),
    (lambda: simulate(TRAIN_A, "conventional", THERE_AND_BACK, lose_drive=(1, 0.01)),
     "a lost drive is simulated on the redundant controller only"),
    (lambda: compare(TRAIN_A, THERE_AND_BACK, lose_drive=(3, 0.01)), "--lose-drive: drive 3 is not one of 1..2"),
    (lambda: compare(TRAIN_A, THERE_AND_BACK, lose_drive=(0, 0.01)), "--lose-drive: drive 0 is not one of 1..2"),
    (lambda: simulate_spec(spec_from_text(TWO_REDUCTIONS), THERE_AND_BACK, backlash_model="meshes"),
     "the backlash model is lumped or mesh, not 'meshes'"),
])
def test_simulation_refusals(call, message):
    """Each refusal with its whole message, before anything is integrated."""
    with pytest.raises(InputError, match=f"^{re.escape(message)}$"):
        call()


def test_compare_runs_each_controller_and_tells_progress_by_name():
    """Both controllers in the order asked, the lost drive on the redundant one only, progress told each
    controller's name with times rising to the duration; an unknown mesh in the per-mesh numbers is refused
    before any run (progress never told).  Catches the controllers' names swapped in progress, the loss given
    to the conventional run, and the check after the simulations."""
    seen = []
    c = compare(TRAIN_A, STILL, samples=3, lose_drive=(1, 0.004), progress=lambda name, t: seen.append((name, t)))
    assert [s.controller for s in c.simulations] == ["conventional", "redundant"]
    assert c.simulations[0].lost_drive is None and c.simulations[1].lost_drive == (1, 0.004)
    assert c.structure_matrix == sympy.Matrix(TRAIN_A) and c.mesh_parameters is None and c.trajectory is STILL
    assert seen == [("conventional", 0.006), ("redundant", 0.006)]  # fewer than 500 evaluations each: the end only
    spec = spec_from_text(TWO_REDUCTIONS)
    seen.clear()
    with pytest.raises(InputError, match="^mesh_damping: no mesh 'N9-N10'; the meshes are N1-N2, N3-N4, N5-N6$"):
        compare([[6, -2]], STILL, meshes=mesh_train(spec.mechanism, spec.teeth),
                mesh_parameters=MeshParameters(damping={"N9-N10": 1.0}), progress=lambda *a: seen.append(a))
    assert seen == []


def test_simulate_spec_and_spec_arm():
    """A spec's exact A and arm: the two-reduction train (n = 1) is the follower of 0.05 kg·m², with a joint
    inertia 0.01 added on M (0.06); the mesh model runs through its graph with the mesh numbers kept; a 2-DOF
    pattern without [arm] gets the default 2R arm (M₂₂ = I₂ + m₂c₂² = 1/192 + 1/64 by hand); an [arm] table of
    the wrong size is refused.  Catches the joint inertia dropped or replacing the follower's, and the mesh
    model ignored."""
    spec = spec_from_text(TWO_REDUCTIONS)
    assert spec_arm(spec).mass_matrix([0.0]).tolist() == [[0.05]]
    assert spec_arm(spec, joint_inertia=[0.01]).mass_matrix([0.0]) == pytest.approx(np.array([[0.06]]))
    c = simulate_spec(spec, STILL, controllers=("redundant",), samples=3, backlash_model="mesh",
                      mesh_parameters=MeshParameters(gear_inertia=2e-4), joint_inertia=[0.01])
    s, = c.simulations
    assert s.per_mesh and c.mesh_parameters == MeshParameters(gear_inertia=2e-4)
    assert c.structure_matrix == sympy.Matrix([[6, -2]])
    assert s.model.arm.mass_matrix([0.0]) == pytest.approx(np.array([[0.06]]))
    assert s.model.gear_inertia == pytest.approx([2e-4 / 9])
    lumped = simulate_spec(spec, STILL, controllers=("redundant",), samples=3)
    assert not lumped.simulations[0].per_mesh and lumped.mesh_parameters is None


@pytest.mark.parametrize("A, lost", [([[-4, -2, 1, 3]], 2), ([[-1, -1, 2, 2]], 0), ([[-1, 3, 4, 4]], 1),
                                     ([[4, -1, 2, -4]], 3), ([[-3, 4, -2, -2, -4], [-3, 3, -3, 1, -1]], 0),
                                     ([[1, 1, 0, 0, -1], [0, 0, 1, 1, -1]], 4)])
def test_after_a_loss_of_one_of_n_plus_3_drives_the_senses_redefine_the_fewest(A, lost):
    """k = n + 3: after a loss the n + 2 others have a plane of null vectors.  The senses must be, as documented,
    a choice under which an LP finds a positive null vector and that redefines the fewest drives (a brute force
    over the sense choices here).  One combination of the null space's SVD basis found a positive vector only
    for some choices: it redefined a drive of [[−4, −2, 1, 3]] that needs none, and refused losses (of
    [[−1, −1, 2, 2]], say) that a sense choice survives.  The last case needs two of its four remaining drives
    redefined (one in each pair on a joint), so a search that stops short of half the drives refuses it."""
    c = redundant_controller(A)
    keep = [j for j in range(c.A.shape[1]) if j != lost]
    choices = [signs for signs in itertools.product((1, -1), repeat=len(keep))
               if _positive_null_vector(c.A[:, keep] * np.array(signs)) is not None]
    assert choices  # this loss can be survived
    sigma = c.senses((lost,))
    assert sigma[lost] == 0
    assert _positive_null_vector(c.A[:, keep] * sigma[keep]) is not None
    assert (sigma[keep] < 0).sum() == min(sum(s < 0 for s in signs) for signs in choices)
    if len(A) == 2 and len(A[0]) == 5 and lost == 4:
        assert (sigma[keep] < 0).sum() == 2


def test_exact_torques_are_allocated_as_their_floats():
    """τ given as sympy rationals (the project's exact numbers) is allocated as its floats by each route: one
    bidirectional drive per joint, k = n + 1 and k = n + 2.  Catches τ not converted to floats (an object array
    that numpy's solvers refuse)."""
    R = sympy.Rational
    for c, tau in ((conventional_controller(2), [R(3), R(-1, 2)]),
                   (redundant_controller([[1, -1, 0], [1, 0, -2]]), [R(3), R(-1, 2)]),
                   (redundant_controller(K4_A), [R(6), R(-2)])):
        got = c.allocate(tau)
        assert got.dtype == np.float64
        np.testing.assert_allclose(got, c.allocate([float(x) for x in tau]), rtol=1e-15)


def test_the_summary_rounds_to_six_digits_and_shows_the_tip():
    """The JSON's floats have 6 significant digits (0.123456789 → 0.123457, 1.23456789e-5 → 1.23457e-05); an arm
    with a tip shows its end positions and their spread (max − min per coordinate, by hand 0.1 and 0.0002) in
    the JSON and a line of the text.  Catches more or fewer digits and the tip left out of either."""
    s = _hand_simulation(lost_drive=None, senses=(), ends=((0.123456789,), (0.1234,), (0.12345,)))
    tips = np.array([[0.5, 1.23456789e-5], [0.4, 0.0002], [0.45, 0.0001]])
    s = Simulation(s.controller, s.model, s.response, s.tracking_error, s.line_torques, s.end_positions, tips)
    d = s.to_dict()
    assert d["end_positions"] == [[0.123457], [0.1234], [0.12345]]
    assert d["repeatability"] == [float(f"{0.123456789 - 0.1234:.6g}")]
    assert d["tip_end_positions"] == [[0.5, 1.23457e-05], [0.4, 0.0002], [0.45, 0.0001]]
    assert d["tip_repeatability"] == pytest.approx([0.1, 0.0002 - 1.23456789e-5], rel=1e-5)
    np.testing.assert_allclose(s.tip_repeatability, [0.1, 0.0002 - 1.23456789e-5])
    assert s.to_text().splitlines()[1] == f"  tip repeatability {d['tip_repeatability']}"


def test_a_comparison_names_every_line_kept_loaded():
    """Two conventional lines that never lost contact are named together ("lines 1, 2"); no ratio is shown where
    no conventional line lost contact.  Catches the plural dropped and the ratio line shown with nothing in it."""
    t = Trajectory(((0.0, 0.0), (0.1, 0.2)), move_time=0.5, dwell=0.25)
    model = line_model([[1, 0], [0, 1]], two_dof_body(), Parameters(backlash=1e-3))
    response = Response(np.zeros(5), np.zeros((8, 5)), ((), ()), ((), ()), ((), ()), 1)
    conventional = Simulation("conventional", model, response, np.zeros((2, 5)), np.zeros((2, 5)),
                              np.array([[0.1, 0.2], [0.1004, 0.2]]))
    redundant = Simulation("redundant", model, response, np.zeros((2, 5)), np.zeros((2, 5)),
                           np.array([[0.1, 0.2], [0.1001, 0.2]]))
    c = Comparison(sympy.eye(2), Parameters(backlash=1e-3), t, (conventional, redundant))
    assert c.kept_loaded == [1, 2] and c.repeatability_ratio_where_unloaded == [None, None]
    text = c.to_text()
    assert "conventional lines 1, 2 never unloaded (kept loaded by gravity): nothing to remove\n" in text
    assert "where the conventional drive lost contact" not in text


def test_the_fail_safe_verdict_is_the_lost_drives_own():
    """[[1, 0, −1, −1], [0, 1, −1, 0]] (μ = (2, 1, 1, 1)) on the default 2R arm, held still, losing drive 4: the
    others [[1, 0, −1], [0, 1, −1]] have the positive null vector (1, 1, 1) (an LP finds it), so the fail-safe
    verdict is kept, while losing drive 3 would leave (1, 0, 1) with a zero (not kept).  Catches the verdict read
    for the wrong drive."""
    A = [[1, 0, -1, -1], [0, 1, -1, 0]]
    assert _positive_null_vector(np.array(A, dtype=float)[:, :3]) is not None
    assert _positive_null_vector(np.array(A, dtype=float)[:, [0, 1, 3]]) is None
    t = Trajectory(((0.0, 0.0),) * 3, move_time=0.002, dwell=0.001)
    s = simulate(A, "redundant", t, samples=3, lose_drive=(4, 0.002))
    assert s.failsafe_backlash_control is True and s.senses_after == (1.0, 1.0, 1.0, 0.0)


def test_the_default_sample_count_and_the_parameters_are_passed_on():
    """simulate, compare and simulate_spec sample 1000 equal times by default, and the arrival at the goal (3 ms,
    not on that grid; 1001 equal times would put it on theirs), and pass samples, parameters and progress on: 3 samples give 3 times (0, 3 and 6 ms; the arrival is one), the backlash 2 mrad at the arm
    is 4 and 6 mrad at the train's motors, progress is told each controller's end.  Catches a default of 1001
    and an argument not passed on."""
    p = Parameters(backlash=2e-3)
    grid = np.union1d(np.linspace(0.0, 0.006, 1000), [0.003])

    def default_grid(times):
        return len(times) == 1001 and np.allclose(times, grid, rtol=0, atol=1e-15)

    assert default_grid(simulate(TRAIN_A, "redundant", STILL).response.times)
    assert all(default_grid(s.response.times) for s in compare(TRAIN_A, STILL).simulations)
    spec = spec_from_text(TWO_REDUCTIONS)
    assert default_grid(simulate_spec(spec, STILL, controllers=("redundant",)).simulations[0].response.times)
    c = compare(TRAIN_A, STILL, parameters=p, samples=3, lose_drive=(1, 0.004))
    assert c.parameters is p and [len(s.response.times) for s in c.simulations] == [3, 3]
    np.testing.assert_allclose(c.simulations[1].model.backlash, [4e-3, 6e-3])
    assert c.simulations[1].lost_drive == (1, 0.004)
    seen = []
    c = simulate_spec(spec, STILL, parameters=p, samples=3, progress=lambda name, t: seen.append((name, t)))
    assert seen == [("conventional", 0.006), ("redundant", 0.006)] and c.parameters is p
    assert [len(s.response.times) for s in c.simulations] == [3, 3]
    np.testing.assert_allclose(c.simulations[1].model.backlash, [12e-3, 4e-3])


def test_a_dynamics_arm_is_compiled_for_the_plant():
    """An Arm (the dynamics stage's) given to simulate is compiled to its equations: the plant's M at rest is the
    default 2R's by hand, M₂₂ = I₂ + m₂c₂² = 1/48.  Catches the arm dropped for another."""
    s = simulate([[1, -1, 0], [0, 1, -1]], "redundant", Trajectory(((0.1, 0.2),) * 3, move_time=0.002, dwell=0.001),
                 arm=default_arm(2), samples=3)
    assert s.model.arm.mass_matrix([0.1, 0.2])[1, 1] == pytest.approx(1 / 48)


def test_a_urdf_arm_takes_no_joint_inertia():
    """The spatial arm read from URDF has no joint-side inertia to set: refused with the spec's name."""
    from synthesis.spec import load_spec

    path = Path(__file__).parents[1] / "examples" / "spatial-arm-urdf.toml"
    with pytest.raises(InputError, match=f"^{re.escape(str(load_spec(path).source))}: a URDF arm takes no "
                                         "joint_inertia$"):
        spec_arm(load_spec(path), joint_inertia=[0.01, 0.01, 0.01])


def test_a_line_without_impacts_and_ratios_on_two_joints():
    """A line that was never struck reports 0 as its largest impact (none, not a default of its own); with both
    joints' conventional lines unloaded the text gives both ratios, comma-separated.  Catches another default
    and another separator."""
    s = _hand_simulation(lost_drive=None, senses=())
    s = Simulation(s.controller, s.model, Response(s.response.times, s.response.states, s.response.losses,
                                                  ((0.1,), ()), ((0.5,), ()), 1), s.tracking_error, s.line_torques,
                   s.end_positions)
    assert [line["max_impact_velocity"] for line in s.to_dict()["lines"]] == [0.5, 0.0]
    t = Trajectory(((0.0, 0.0), (0.1, 0.2)), move_time=0.5, dwell=0.25)
    model = line_model([[1, 0], [0, 1]], two_dof_body(), Parameters(backlash=1e-3))
    lost = Response(np.zeros(5), np.zeros((8, 5)), ((0.1,), (0.2,)), ((), ()), ((), ()), 1)
    conventional = Simulation("conventional", model, lost, np.zeros((2, 5)), np.zeros((2, 5)),
                              np.array([[0.1, 0.2], [0.1004, 0.2002]]))
    redundant = Simulation("redundant", model, lost, np.zeros((2, 5)), np.zeros((2, 5)),
                           np.array([[0.1, 0.2], [0.1001, 0.2001]]))
    c = Comparison(sympy.eye(2), Parameters(backlash=1e-3), t, (conventional, redundant))
    assert c.to_text().endswith("where the conventional drive lost contact: joint 1: 4.0, joint 2: 2.0\n")


# --- plot -----------------------------------------------------------------------------------------

def test_the_figure_draws_the_largest_error_and_each_lines_torque_with_legends_outside():
    """Two hand simulations: the top axes (log scale) carry one curve per controller, max_j |e_j| at each sample;
    the bottom axes one curve per line, f_j at the arm against time, and a thin black zero line; the legends sit
    right of the axes, top-aligned with them, so they cover no curve, and inside the figure, so nothing is cut;
    θ_d is a mathtext subscript.  Catches the error's max taken over time instead of the joints, a curve against
    its sample index, a line or a label missing, a legend inside the axes or pushed off the figure (no
    constrained layout, or anchored further out), and a linear error scale."""
    import matplotlib

    from synthesis.simulate.plot import plot_simulations

    a, b = _hand_simulation(), _hand_simulation("conventional")
    fig = plot_simulations([a, b])
    top, bottom = fig.axes
    assert top.get_yscale() == "log" and bottom.get_yscale() == "linear"
    assert [ln.get_label() for ln in top.get_lines()] == ["redundant", "conventional"]
    np.testing.assert_allclose(top.get_lines()[0].get_ydata(), np.abs(a.tracking_error).max(0))
    np.testing.assert_allclose(top.get_lines()[0].get_xdata(), a.response.times)
    curves = [ln for ln in bottom.get_lines() if not ln.get_label().startswith("_")]
    assert [ln.get_label() for ln in curves] == ["redundant, line 1", "redundant, line 2", "conventional, line 1",
                                                 "conventional, line 2"]
    np.testing.assert_allclose(curves[1].get_ydata(), a.line_torques[1])
    np.testing.assert_allclose(curves[1].get_xdata(), a.response.times)
    zero = [ln for ln in bottom.get_lines() if ln.get_label().startswith("_")]
    assert len(zero) == 1 and list(zero[0].get_ydata()) == [0.0, 0.0]
    # the zero line is a thin black reference, thinner than the curves
    assert matplotlib.colors.to_rgb(zero[0].get_color()) == (0.0, 0.0, 0.0)
    assert zero[0].get_linewidth() < min(ln.get_linewidth() for ln in curves)
    assert top.get_ylabel() == r"max $|\theta_d - \theta|$ (rad)" and bottom.get_xlabel() == r"$t$ (s)"
    assert bottom.get_ylabel() == r"line torque at the arm (N$\cdot$m)"
    fig.canvas.draw()
    canvas = fig.bbox
    for ax in (top, bottom):
        extent = ax.get_legend().get_window_extent()
        box = extent.transformed(ax.transAxes.inverted())
        # beside the axes, its top left corner at the axes' top right (within 5 % of their size: the frame's pad)
        assert 1.0 < box.x0 < 1.05 and box.y1 == pytest.approx(1.0, abs=0.05)
        # and inside the figure: not cut at its edge
        assert canvas.x0 <= extent.x0 and extent.x1 <= canvas.x1 and canvas.y0 <= extent.y0 and extent.y1 <= canvas.y1
    assert bottom.get_legend().get_texts()[0].get_fontsize() < top.get_legend().get_texts()[0].get_fontsize()
    assert top.get_shared_x_axes().joined(top, bottom)
    matplotlib.pyplot.close(fig)


def test_a_run_starts_holding_the_arms_load():
    """A body under a constant load h = 0.4 N·m held still, preload 0.8 N·m: the start carries the load, so at t = 0
    the line torques at the arm are r_j ξ_j of the least-bias ξ with Aξ = h (by hand below), the lines are the
    parameters' (b = 2 mrad at the arm: r b), and the arm does not move (θ within 1e-6 rad).  Catches a start
    that holds −h or nothing, and the parameters not given to the controller or to the lines."""
    body = NumericArm(1, lambda q: np.array([[0.05]]), lambda q, qd: np.array([0.4]))
    s = simulate(TRAIN_A, "redundant", STILL, arm=body, samples=4, parameters=Parameters(preload=0.8, backlash=2e-3))
    A = np.array(s.structure_matrix.tolist(), dtype=float)
    assert A.tolist() == [[-2.0, 3.0]]
    # ξ₁ at its preload 0.8/2, ξ₂ = (0.4 + 2·0.4)/3: 0.8 and 1.2 N·m at the arm
    np.testing.assert_allclose(s.line_torques[:, 0], [0.8, 1.2], rtol=1e-9)
    np.testing.assert_allclose(s.model.backlash, [4e-3, 6e-3])
    assert np.abs(s.response.states[0]).max() < 1e-6


def test_spec_arm_of_a_two_dof_spec():
    """Without [arm] a 2-DOF spec gets the default 2R arm (M₂₂ = I₂ + m₂c₂² = 1/192 + 1/64 = 1/48 by hand at any
    q), a joint inertia goes on M's diagonal, its [arm] table is used when given (the experimental arm's link 2:
    M₂₂ = 0.004 + 0.5·0.15²).  Catches the default or the table ignored and the joint inertia dropped.  (An [arm]
    of the wrong size never reaches spec_arm: the spec reader refuses it.)"""
    spec, _ = _experimental()
    text = (Path(__file__).parents[1] / "examples" / "experimental-arm.toml").read_text()
    plain = spec_from_text(text.split("[arm]")[0])
    assert spec_arm(plain).mass_matrix([0.3, 0.5])[1, 1] == pytest.approx(1 / 48)
    loaded = spec_arm(plain, joint_inertia=[0.01, 0.02]).mass_matrix([0.3, 0.5])
    np.testing.assert_allclose(loaded - spec_arm(plain).mass_matrix([0.3, 0.5]), np.diag([0.01, 0.02]), atol=1e-12)
    assert spec_arm(spec).mass_matrix([0.3, 0.5])[1, 1] == pytest.approx(0.004 + 0.5 * 0.15**2)
