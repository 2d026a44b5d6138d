"""Backlash simulation: the redundant drives keep every mesh loaded, the conventional ones do not."""

import argparse
import json

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R

from synthesis.cli._simulate import add_simulate_arguments, run_simulate
from synthesis.io import InputError
from synthesis.simulate import (
    ConstantInertia,
    Parameters,
    Trajectory,
    TwoLinkArm,
    bidirectional_moves,
    energy,
    integrate,
    line_model,
    redundant_controller,
    simulate,
)
from synthesis.statics import normalize_signs, solve_torques

EQ16 = sympy.ImmutableMatrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])
TRAIN = sympy.ImmutableMatrix([[-2, -3]])  # Fig. 1 with N_F/N_1 = 2, N_F/N_2 = 3 (Eq. 2)


@pytest.fixture(scope="module")
def arm_runs():
    """The Eq. 16 arm through four 0.3-rad moves (every move reverses the joint torques)."""
    t = bidirectional_moves([0.0, 0.0], [0.3, -0.3], cycles=1, move_time=0.25, dwell=0.05)
    return {c: simulate(EQ16, c, t, samples=400) for c in ("conventional", "redundant")}


@pytest.fixture(scope="module")
def train_runs():
    t = bidirectional_moves([0.0], [0.4], cycles=1, move_time=0.25, dwell=0.15)
    return {c: simulate(TRAIN, c, t, samples=400) for c in ("conventional", "redundant")}


def test_the_trajectory_reverses_the_joint_torques(arm_runs):
    # the conventional drives deliver τ itself: both signs on each joint
    f = arm_runs["conventional"].line_torques
    assert (f.min(1) < -0.1).all() and (f.max(1) > 0.1).all()


def test_redundant_drives_never_lose_contact(arm_runs):
    s = arm_runs["redundant"]
    assert s.contact_losses == (0, 0, 0)
    assert s.line_torques.min() > 0  # every line torque stays positive at every sample
    _, delta = s.model.line_torques(s.response.states)
    assert (delta > s.model.backlash[:, None] / 2).all()  # every mesh stays on its loaded flank


def test_conventional_drives_lose_contact_and_impact(arm_runs):
    s = arm_runs["conventional"]
    assert all(n > 0 for n in s.contact_losses)
    assert all(len(v) > 0 and max(v) > 0 for v in s.response.impact_velocities)


def test_redundant_tracks_and_repeats_better(arm_runs, train_runs):
    for runs in (arm_runs, train_runs):
        c, r = runs["conventional"], runs["redundant"]
        assert np.abs(r.tracking_error).max() < np.abs(c.tracking_error).max()
        assert (r.repeatability < c.repeatability).all()
    # the train with the documented parameters: over an order of magnitude (the experiment's figure)
    c, r = train_runs["conventional"], train_runs["redundant"]
    assert c.repeatability[0] > 10 * r.repeatability[0]
    assert len(c.end_positions) == 2 and c.repeatability[0] < Parameters().backlash


def test_a_preload_below_the_line_torque_undershoot_lets_the_meshes_unload():
    # ξ ≥ ξ_min holds, but the mesh torque ξ − Jφ̈ rings on the line's compliance: a 0.5 rad
    # move in 0.15 s undershoots by more than ξ_min = 0.5 N·m (module docstring), and contact is lost
    fast = bidirectional_moves([0.0], [0.5], cycles=1, move_time=0.15, dwell=0.05)
    assert sum(simulate(TRAIN, "redundant", fast, samples=200).contact_losses) > 0
    strong = simulate(TRAIN, "redundant", fast, parameters=Parameters(preload=2.0), samples=200)
    assert strong.contact_losses == (0, 0) and strong.line_torques.min() > 0


def test_zero_backlash_both_controllers_track_alike():
    t = bidirectional_moves([0.0], [0.4], cycles=1, move_time=0.25, dwell=0.05)
    p = Parameters(backlash=0)
    c, r = (simulate(TRAIN, name, t, parameters=p, samples=300) for name in ("conventional", "redundant"))
    assert c.contact_losses == (0,) and r.contact_losses == (0, 0)
    peak = np.abs(c.tracking_error).max()
    # only the line compliance differs (the train's two lines give the follower twice the
    # stiffness of the conventional joint): the error histories agree to 25 % of their peak
    assert np.abs(c.tracking_error - r.tracking_error).max() < 0.25 * peak
    assert peak < 2e-4 and np.abs(r.tracking_error).max() < 2e-4


def test_energy_is_conserved_on_an_undamped_undriven_train():
    model = line_model(TRAIN, ConstantInertia(0.05), Parameters(damping=0))
    # the follower spins at 1 rad/s with both drive gears at rest inside their dead zones
    y0 = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0])
    r = integrate(model, y0, 0.3, samples=301)
    assert all(len(g) >= 2 for g in r.regains) and all(len(x) >= 2 for x in r.losses)  # many impacts
    e = energy(model, r.states)
    assert np.abs(e - e[0]).max() < 1e-4 * e[0]  # stated tolerance: relative drift below 1e-4


def test_energy_is_conserved_on_the_undamped_undriven_arm():
    # the 2R arm's Coriolis terms must be consistent with M(θ) for this to hold
    model = line_model(EQ16, TwoLinkArm(), Parameters(damping=0))
    r = integrate(model, [0.0, 0.0, 2.0, -3.0] + [0.0] * 6, 0.2, samples=201)
    assert all(len(g) >= 2 for g in r.regains)
    e = energy(model, r.states)
    assert np.abs(e - e[0]).max() < 1e-4 * e[0]  # stated tolerance: relative drift below 1e-4


def test_two_link_arm_matches_lagrange():
    # M and h of the closed form against Lagrange's equations derived by sympy
    q1, q2, w1, w2 = sympy.symbols("q1 q2 w1 w2")
    arm = TwoLinkArm()
    (l1, l2), (m1, m2) = [[R(str(x)) for x in v] for v in (arm.lengths, arm.masses)]
    p1 = sympy.Matrix([l1 / 2 * sympy.cos(q1), l1 / 2 * sympy.sin(q1)])
    p2 = sympy.Matrix([l1 * sympy.cos(q1) + l2 / 2 * sympy.cos(q1 + q2), l1 * sympy.sin(q1) + l2 / 2 * sympy.sin(q1 + q2)])
    q, w = sympy.Matrix([q1, q2]), sympy.Matrix([w1, w2])
    v1, v2 = p1.jacobian(q) * w, p2.jacobian(q) * w
    T = (m1 * v1.dot(v1) + m2 * v2.dot(v2) + m1 * l1**2 / 12 * w1**2 + m2 * l2**2 / 12 * (w1 + w2) ** 2) / 2
    M = sympy.hessian(T, (w1, w2))
    dM = [M.diff(x) for x in (q1, q2)]
    h = (dM[0] * w1 + dM[1] * w2) * w - sympy.Matrix([sympy.diff(T, x) for x in (q1, q2)])  # Ṁθ̇ − ∂T/∂θ
    rng = np.random.default_rng(8)
    for _ in range(5):
        x = rng.uniform(-3, 3, 4)
        values = dict(zip((q1, q2, w1, w2), x))
        M_got, h_got = arm.dynamics(x[:2], x[2:])
        assert np.allclose(M_got, np.array(M.subs(values), dtype=float), atol=1e-12)
        assert np.allclose(h_got, np.array(h.subs(values), dtype=float).ravel(), atol=1e-12)


def test_the_line_compliance_is_the_only_tracking_error():
    # zero backlash: the computed-torque law is exact for the rigid arm, so the error
    # falls in proportion to the line compliance, 1/K (a tenfold stiffness: a tenth, within 20 %)
    t = bidirectional_moves([0.0], [0.4], cycles=1, move_time=0.25, dwell=0.05)
    soft, stiff = (np.abs(simulate(TRAIN, "redundant", t, parameters=Parameters(backlash=0, stiffness=K),
                                   samples=200).tracking_error).max() for K in (2e3, 2e4))
    assert 8 < soft / stiff < 12


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(-500, 500), min_size=2, max_size=2))
def test_float_allocation_matches_exact_least_bias(tau):
    # Eq. 11 with the least λ (statics, exact) against the controller's float allocation
    A = normalize_signs(EQ16).structure_matrix
    p = Parameters(preload=0.5)
    preload = [R(1, 2) / max(abs(x) for x in A.col(j)) for j in range(3)]
    exact = solve_torques(A, tau, preload=preload).drive_torques
    xi = redundant_controller(EQ16, p).allocate([float(x) for x in tau])
    assert np.allclose(xi, [float(x) for x in exact], rtol=1e-12, atol=1e-12)
    assert (xi >= np.array([float(x) for x in preload]) - 1e-12).all()
    assert np.allclose(np.array(A.tolist(), dtype=float) @ xi, tau)


def test_trajectory_reference_is_a_rest_to_rest_quintic():
    t = Trajectory(((0.0, 1.0), (1.0, -1.0)), move_time=2.0, dwell=1.0)
    for time, (q, v, a) in ((0.0, ((0, 1), (0, 0), (0, 0))), (2.5, ((1, -1), (0, 0), (0, 0)))):
        got = t.reference(time)
        assert all(np.allclose(g, w) for g, w in zip(got, (q, v, a)))
    # the velocity is the derivative of the position
    h = 1e-6
    assert np.allclose((t.reference(0.7 + h)[0] - t.reference(0.7 - h)[0]) / (2 * h), t.reference(0.7)[1])
    assert t.arrivals((1.0, -1.0)) == [3.0]


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda: simulate([[1, 1, 1, 1], [0, 1, 1, 2]], "redundant", bidirectional_moves([0, 0], [1, 1])), r"k = n \+ 1"),
        (lambda: simulate([["a", 1]], "redundant", bidirectional_moves([0], [1])), "tooth numbers"),
        (lambda: simulate(TRAIN, "hybrid", bidirectional_moves([0], [1])), "conventional or redundant"),
        (lambda: simulate(TRAIN, "redundant", bidirectional_moves([0, 0], [1, 1])), "coordinates"),
        (lambda: Parameters(backlash=-1), "backlash"),
        (lambda: Parameters(stiffness=0), "positive"),
        (lambda: Trajectory(((0.0,),)), "two or more"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(InputError, match=message):
        call()


def _cli(*argv, A=TRAIN):
    parser = argparse.ArgumentParser()
    add_simulate_arguments(parser)
    return run_simulate(parser.parse_args(list(argv)), A)


SHORT = '{"goal": [0.2], "cycles": 1, "move_time": 0.2, "dwell": 0.05}'


def test_cli_json_is_the_documented_contract_and_deterministic(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert _cli("--trajectory", SHORT, "--format", "json", "--out", str(a)) == 0
    _cli("--trajectory", SHORT, "--format", "json", "--out", str(b))
    assert a.read_bytes() == b.read_bytes()
    data = json.loads(a.read_text())
    assert list(data) == ["structure_matrix", "parameters", "trajectory", "simulations", "repeatability_ratio"]
    assert [s["controller"] for s in data["simulations"]] == ["conventional", "redundant"]
    conventional, redundant = data["simulations"]
    assert redundant["structure_matrix"] == [["-2", "3"]]  # motor senses normalised (Eq. 17)
    assert [line["contact_losses"] for line in redundant["lines"]] == [0, 0]
    assert conventional["lines"][0]["contact_losses"] > 0
    assert len(conventional["end_positions"]) == 2 and data["repeatability_ratio"][0] > 1


def test_cli_text_and_png(tmp_path, capsys):
    _cli("--trajectory", SHORT, "--controller", "redundant")
    text = capsys.readouterr().out
    assert "redundant: max tracking error" in text and "line 2: 0 contact losses" in text
    png = tmp_path / "s.png"
    _cli("--trajectory", SHORT, "--format", "png", "--out", str(png))
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--trajectory", '{"speed": 1}'], "unknown key 'speed'"),
        (["--trajectory", '{"goal": [1, 2]}'], "need 1 joint angles"),
        (["--trajectory", "[1"], "malformed JSON"),
        (["--parameters", '{"backlash": "wide"}'], "must be numbers"),
        (["--trajectory", '{"cycles": 0.5}'], "integer"),
    ],
)
def test_cli_bad_input(argv, message):
    with pytest.raises(InputError, match=message):
        _cli(*argv)
