"""Backlash simulation: the redundant drives keep every mesh loaded, the conventional ones do not."""

import json
from pathlib import Path

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize
from sympy import Rational as R

from synthesis.cli import main
from synthesis.dynamics import Arm, Link
from synthesis.io import InputError
from synthesis.simulate import (
    MeshParameters,
    Parameters,
    Trajectory,
    bidirectional_moves,
    compare,
    constant_inertia,
    default_arm,
    energy,
    integrate,
    least_norm_allocation,
    line_model,
    mesh_energy,
    mesh_model,
    mesh_train,
    motor_senses,
    numeric_model,
    plot_simulations,
    redundant_controller,
    simulate,
    simulate_spec,
)
from synthesis.spec import load_spec, spec_from_text
from synthesis.statics import normalize_signs, solve_torques

EXAMPLES = Path(__file__).parents[1] / "examples"
EQ16 = sympy.ImmutableMatrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])
TRAIN = sympy.ImmutableMatrix([[-2, -3]])  # Fig. 1 with N_F/N_1 = 2, N_F/N_2 = 3 (Eq. 2)
TRAIN_SPEC = """pattern = "g2-1"
[[line]]
drive = 1
reductions = 1
[[line]]
drive = 2
reductions = 1
[teeth]
N1 = 10
N2 = 20
N3 = 10
N4 = 30
"""
# a k = n + 2 arm given by its columns (pattern g3s-2): A = [[-3, -2, -4, 0], [3/2, 4, 0, -5]]
K4_SPEC = """columns = [[1, 2], [1, 2], [1, 1], [2, 2]]
[[line]]
drive = 1
reductions = 1
[[line]]
drive = 2
reductions = 1
[[line]]
drive = 3
reductions = 1
[[line]]
drive = 4
reductions = 1
[teeth]
N1 = 20
N2 = 60
N3 = 30
N4 = 15
N5 = 20
N6 = 40
N7 = 20
N8 = 40
N9 = 15
N10 = 60
N11 = 10
N12 = 50
"""


def run_cli(capsys, *argv):
    status = main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture(scope="module")
def arm_runs():
    """The Eq. 16 arm through four 0.3-rad moves (every move reverses the joint torques)."""
    t = bidirectional_moves([0.0, 0.0], [0.3, -0.3], cycles=1, move_time=0.25, dwell=0.05)
    return {c: simulate(EQ16, c, t, samples=400) for c in ("conventional", "redundant")}


@pytest.fixture(scope="module")
def train_runs():
    t = bidirectional_moves([0.0], [0.4], cycles=1, move_time=0.25, dwell=0.15)
    return {c: simulate(TRAIN, c, t, samples=400) for c in ("conventional", "redundant")}


@pytest.mark.slow
def test_the_trajectory_reverses_the_joint_torques(arm_runs):
    # the conventional drives deliver τ itself: both signs on each joint
    f = arm_runs["conventional"].line_torques
    assert (f.min(1) < -0.1).all() and (f.max(1) > 0.1).all()


@pytest.mark.slow
def test_redundant_drives_never_lose_contact(arm_runs):
    s = arm_runs["redundant"]
    assert s.contact_losses == (0, 0, 0)
    assert s.line_torques.min() > 0  # every line torque stays positive at every sample
    _, delta = s.model.line_torques(s.response.states)
    assert (delta > s.model.backlash[:, None] / 2).all()  # every mesh stays on its loaded flank


@pytest.mark.slow
def test_conventional_drives_lose_contact_and_impact(arm_runs):
    s = arm_runs["conventional"]
    assert all(n > 0 for n in s.contact_losses)
    assert all(len(v) > 0 and max(v) > 0 for v in s.response.impact_velocities)


@pytest.mark.slow
def test_redundant_tracks_and_repeats_better(arm_runs, train_runs):
    for runs in (arm_runs, train_runs):
        c, r = runs["conventional"], runs["redundant"]
        assert np.abs(r.tracking_error).max() < np.abs(c.tracking_error).max()
        assert (r.repeatability < c.repeatability).all()
    # the train with the documented parameters: over an order of magnitude (the experiment's figure)
    c, r = train_runs["conventional"], train_runs["redundant"]
    assert c.repeatability[0] > 10 * r.repeatability[0]
    assert len(c.end_positions) == 2 and c.repeatability[0] < Parameters().backlash


@pytest.mark.slow
def test_the_2r_arm_repeats_better_at_the_tip_too(arm_runs):
    c, r = arm_runs["conventional"], arm_runs["redundant"]
    assert c.tip_end_positions.shape == (2, 2)
    # the tip of the default 2R arm (0.3 m, 0.25 m) at the end positions, by hand
    q = r.end_positions[0]
    tip = [0.3 * np.cos(q[0]) + 0.25 * np.cos(q[0] + q[1]), 0.3 * np.sin(q[0]) + 0.25 * np.sin(q[0] + q[1])]
    assert np.allclose(r.tip_end_positions[0], tip, atol=1e-12)
    assert (r.tip_repeatability < c.tip_repeatability).all()


@pytest.mark.slow
def test_the_fast_move_keeps_every_mesh_loaded_at_preload_half_a_newton_metre():
    # the simulation guide's fast move, 0.5 rad in 0.15 s, at ξ_min = 0.5 N·m: the first round lost contact
    # 4 times here (benchmarks/bench_simulate.py); feedforward through the motor and line dynamics
    # with active line damping keeps every line torque above 0.4 N·m
    fast = bidirectional_moves([0.0], [0.5], cycles=1, move_time=0.15, dwell=0.05)
    s = simulate(TRAIN, "redundant", fast, samples=2000)
    assert Parameters().preload == 0.5
    assert s.contact_losses == (0, 0) and s.line_torques.min() > 0.4
    # without the line damping the feedforward alone still keeps contact, with less margin
    plain = simulate(TRAIN, "redundant", fast, parameters=Parameters(line_damping=0), samples=2000)
    assert plain.contact_losses == (0, 0) and 0 < plain.line_torques.min() < s.line_torques.min()


RIGID_MOVES = bidirectional_moves([0.0], [0.4], cycles=1, move_time=0.25, dwell=0.05)


@pytest.fixture(scope="module")
def rigid_runs():
    """The train with zero backlash and no line damping, both controllers (the default stiffness K = 2000)."""
    return {name: simulate(TRAIN, name, RIGID_MOVES, parameters=Parameters(backlash=0, line_damping=0), samples=300)
            for name in ("conventional", "redundant")}


@pytest.mark.slow
def test_zero_backlash_both_controllers_track_alike(rigid_runs):
    c, r = rigid_runs["conventional"], rigid_runs["redundant"]
    assert c.contact_losses == (0,) and r.contact_losses == (0, 0)
    peak = np.abs(c.tracking_error).max()
    # only the line compliance differs (the train's two lines give the follower twice the
    # stiffness of the conventional joint): the error histories agree to 25 % of their peak
    assert np.abs(c.tracking_error - r.tracking_error).max() < 0.25 * peak
    assert peak < 2e-4 and np.abs(r.tracking_error).max() < 2e-4


def _impact_model(damping):
    """One line (A = [1]) between a follower of 0.05 kg·m² and a motor of 0.01 kg·m², 2 mrad of play."""
    return line_model([[1]], constant_inertia(0.05),
                      Parameters(backlash=2e-3, stiffness=2000, damping=damping, motor_inertia=0.01))


@pytest.mark.parametrize("damping", [0.0, 2.0])
def test_an_impact_in_the_play_has_the_closed_form_duration_and_restitution(damping):
    # the follower at v = 1 rad/s, the motor at rest, the mesh in mid-play: free flight over b/2,
    # a Kelvin–Voigt contact of the reduced inertia m = I J/(I + J) on K, C (duration π/ω_d,
    # restitution e = exp(−ζπ/√(1 − ζ²))), free flight over b at e·v, the next impact at e·v
    model, v, b = _impact_model(damping), 1.0, 2e-3
    m = 0.05 * 0.01 / 0.06
    wn, zeta = np.sqrt(2000 / m), damping / (2 * np.sqrt(2000 * m))
    wd, e = wn * np.sqrt(1 - zeta**2), np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    r = integrate(model, [0.0, v, 0.0, 0.0], 0.02, samples=5)
    (gained,), (lost,), (impacts,) = r.regains, r.losses, r.impact_velocities
    assert gained[0] == pytest.approx(b / 2 / v, rel=1e-6)
    assert impacts[0] == pytest.approx(v, rel=1e-6)
    assert lost[0] - gained[0] == pytest.approx(np.pi / wd, rel=1e-4)
    assert gained[1] - lost[0] == pytest.approx(b / (e * v), rel=1e-4)
    assert impacts[1] == pytest.approx(e * v, rel=1e-4)


def test_energy_is_conserved_on_an_undamped_undriven_train():
    model = line_model(TRAIN, constant_inertia(0.05), Parameters(damping=0))
    # the follower spins at 1 rad/s with both drive gears at rest inside their dead zones
    r = integrate(model, np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0]), 0.3, samples=301)
    assert all(len(g) >= 2 for g in r.regains) and all(len(x) >= 2 for x in r.losses)  # many impacts
    e = energy(model, r.states)
    assert np.abs(e - e[0]).max() < 1e-4 * e[0]  # stated tolerance: relative drift below 1e-4


SPATIAL_NO_GRAVITY = Arm("spatial", (Link("0.3", 3, "0.15", ("0.02", "0.03", "0.03")),
                                     Link("0.35", "1.5", "0.15", ("0.002", "0.016", "0.016")),
                                     Link("0.3", "0.8", "0.15", ("0.001", "0.006", "0.006"))), (0, 0, 0))
PLANAR_3R = Arm("planar", tuple(Link(length, 1, length / 2, (length**2 / 12,)) for length in (R(3, 10), R(1, 4), R(1, 5))),
                (0, 0))


@pytest.mark.parametrize("arm", [
    default_arm(2),
    pytest.param(PLANAR_3R, marks=pytest.mark.slow),
    pytest.param(SPATIAL_NO_GRAVITY, marks=pytest.mark.slow),
], ids=["2R", "3R", "spatial"])
def test_energy_is_conserved_on_the_undamped_undriven_arms(arm):
    # the lambdified Lagrange equations: the velocity terms must be consistent with M(θ)
    A = EQ16 if arm.dof == 2 else load_spec(EXAMPLES / "spatial-arm.toml").numeric_structure_matrix()
    model = line_model(A, numeric_model(arm), Parameters(damping=0))
    y0 = [0.0] * arm.dof + [2.0, -3.0, 1.5][:arm.dof] + [0.0] * (2 * A.cols)
    r = integrate(model, y0, 0.2, samples=201)
    assert all(len(g) >= 2 for g in r.regains)
    e = energy(model, r.states)
    assert np.abs(e - e[0]).max() < 1e-4 * e[0]  # stated tolerance: relative drift below 1e-4


def test_the_default_arm_matches_the_textbook_2r_closed_form():
    # the lambdified Lagrange equations of the dynamics stage against the textbook 2R form:
    # a = I₁ + I₂ + m₁c₁² + m₂(l₁² + c₂²), β = m₂l₁c₂, d = I₂ + m₂c₂²,
    # M = [[a + 2β cos θ₂, d + β cos θ₂], [d + β cos θ₂, d]], h = β sin θ₂ [−(2θ̇₁θ̇₂ + θ̇₂²), θ̇₁²]
    (l1, l2), (m1, m2) = (0.3, 0.25), (1.5, 1.0)
    c1, c2 = l1 / 2, l2 / 2
    d = m2 * l2**2 / 12 + m2 * c2**2
    a = m1 * l1**2 / 12 + m1 * c1**2 + d + m2 * l1**2
    beta = m2 * l1 * c2
    arm = numeric_model(default_arm(2))
    rng = np.random.default_rng(8)
    for _ in range(5):
        q, w = rng.uniform(-3, 3, 2), rng.uniform(-3, 3, 2)
        cos, sin = np.cos(q[1]), np.sin(q[1])
        M = np.array([[a + 2 * beta * cos, d + beta * cos], [d + beta * cos, d]])
        h = beta * sin * np.array([-(2 * w[0] * w[1] + w[1] ** 2), w[0] ** 2])
        assert np.allclose(arm.mass_matrix(q), M, atol=1e-12)
        assert np.allclose(arm.bias(q, w), h, atol=1e-12)


@pytest.mark.slow
def test_the_line_compliance_is_the_only_tracking_error(rigid_runs):
    # zero backlash: the computed-torque law is exact for the rigid arm, so the error
    # falls in proportion to the line compliance, 1/K (a tenfold stiffness: a tenth, within 20 %);
    # the soft run is the fixture's redundant one (K = 2000, the default), the stiff one the same at 10 K
    assert Parameters().stiffness == 2e3
    stiff = simulate(TRAIN, "redundant", RIGID_MOVES, parameters=Parameters(backlash=0, stiffness=2e4, line_damping=0),
                     samples=300)
    soft, stiff = (np.abs(run.tracking_error).max() for run in (rigid_runs["redundant"], stiff))
    assert 8 < soft / stiff < 12


@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(-500, 500), min_size=2, max_size=2))
def test_float_allocation_matches_exact_least_bias(tau):
    # Eq. 11 with the least λ (statics, exact) against the controller's float allocation
    A = normalize_signs(EQ16).structure_matrix
    preload = [R(1, 2) / max(abs(x) for x in A.col(j)) for j in range(3)]
    exact = solve_torques(A, tau, preload=preload).drive_torques
    xi = redundant_controller(EQ16, Parameters(preload=0.5)).allocate([float(x) for x in tau])
    assert np.allclose(xi, [float(x) for x in exact], rtol=1e-12, atol=1e-12)
    assert (xi >= np.array([float(x) for x in preload]) - 1e-12).all()
    assert np.allclose(np.array(A.tolist(), dtype=float) @ xi, tau)


K4 = np.array([[3.0, -2, -4, 0], [-1.5, 4, 0, -5]])  # K4_SPEC's A with its senses redefined


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(-50, 50), min_size=2, max_size=2), st.floats(0.1, 2))
def test_least_norm_allocation_matches_a_general_solver(tau, preload):
    # k = n + 2: the active-set closed form against scipy's SLSQP on min ½‖ξ‖², Aξ = τ, ξ ≥ ξ_min
    tau, low = np.array(tau), np.full(4, preload)
    xi, active = least_norm_allocation(K4, tau, low)
    ref = minimize(lambda x: 0.5 * x @ x, np.full(4, 10.0), jac=lambda x: x, method="SLSQP",
                   constraints=[{"type": "eq", "fun": lambda x: K4 @ x - tau, "jac": lambda x: K4}],
                   bounds=[(preload, None)] * 4, options={"ftol": 1e-14, "maxiter": 500})
    assert np.allclose(K4 @ xi, tau) and (xi >= low - 1e-9).all()
    feasible = np.allclose(K4 @ ref.x, tau, atol=1e-7) and (ref.x >= low - 1e-7).all()
    assert feasible or not ref.success
    if feasible:  # ours is at least as short as any feasible point the general solver found ...
        assert xi @ xi <= ref.x @ ref.x + 1e-7
    if ref.success:  # ... and the same point when it converged (the programme is strictly convex)
        assert np.allclose(xi, ref.x, atol=1e-5 * (1 + np.abs(ref.x).max()))
    assert all(abs(xi[j] - preload) < 1e-9 for j in active)


def test_the_motor_senses_of_a_wide_matrix_give_a_positive_null_vector():
    A, flipped = motor_senses(spec_from_text(K4_SPEC).numeric_structure_matrix())
    assert np.array(A.tolist(), dtype=float).tolist() == K4.tolist() and flipped == (1,)
    # a positive null vector of the flipped A, by hand: 3·2 − 2·1 − 4·1 = 0, −1.5·2 + 4·1 − 5/5 = 0
    assert list(A * sympy.Matrix([2, 1, 1, R(1, 5)])) == [0, 0]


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
        (lambda: simulate([[1, 1, 1], [0, 1, 1], [1, 0, 1]], "redundant", bidirectional_moves([0] * 3, [1] * 3)), r"k >= n \+ 1"),
        (lambda: simulate([["a", 1]], "redundant", bidirectional_moves([0], [1])), "tooth numbers"),
        (lambda: simulate(TRAIN, "hybrid", bidirectional_moves([0], [1])), "conventional or redundant"),
        (lambda: simulate(TRAIN, "redundant", bidirectional_moves([0, 0], [1, 1])), "coordinates"),
        (lambda: simulate(TRAIN, "redundant", bidirectional_moves([0], [1]), lose_drive=(3, 0.1)), "not one of 1..2"),
        (lambda: simulate(TRAIN, "conventional", bidirectional_moves([0], [1]), lose_drive=(1, 0.1)), "redundant"),
        (lambda: Parameters(backlash=-1), "backlash"),
        (lambda: Parameters(stiffness=0), "positive"),
        (lambda: Trajectory(((0.0,),)), "two or more"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(InputError, match=message):
        call()


SHORT = '{"goal": [0.2], "cycles": 1, "move_time": 0.2, "dwell": 0.05}'


@pytest.fixture
def train_spec(tmp_path):
    path = tmp_path / "train.toml"
    path.write_text(TRAIN_SPEC)
    return str(path)


@pytest.mark.slow
def test_cli_json_is_the_documented_contract_and_deterministic(tmp_path, capsys, train_spec):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    for out in (a, b):
        assert run_cli(capsys, "simulate", train_spec, "--trajectory", SHORT, "--format", "json", "--out", str(out)) \
            == (0, "", "")
    assert a.read_bytes() == b.read_bytes()
    data = json.loads(a.read_text())
    assert list(data) == ["structure_matrix", "parameters", "trajectory", "simulations", "repeatability_ratio",
                          "repeatability_in_backlash", "kept_loaded", "repeatability_ratio_where_unloaded"]
    b = data["parameters"]["backlash"]
    for sim in data["simulations"]:  # the backlash units are the radians over the backlash
        assert data["repeatability_in_backlash"][sim["controller"]] == pytest.approx(
            [x / b for x in sim["repeatability"]], rel=1e-5)
    conventional = data["simulations"][0]["lines"]
    assert data["kept_loaded"] == [line["line"] for line in conventional if line["contact_losses"] == 0]
    assert [r is None for r in data["repeatability_ratio_where_unloaded"]] == [
        line["contact_losses"] == 0 for line in conventional]
    assert data["structure_matrix"] == [["-2", "-3"]]
    assert [s["controller"] for s in data["simulations"]] == ["conventional", "redundant"]
    conventional, redundant = data["simulations"]
    assert redundant["structure_matrix"] == [["-2", "3"]]  # motor senses normalised (Eq. 17)
    assert [line["contact_losses"] for line in redundant["lines"]] == [0, 0]
    assert conventional["lines"][0]["contact_losses"] > 0
    assert len(conventional["end_positions"]) == 2 and data["repeatability_ratio"][0] > 1
    # the new keys: no tip on the Fig. 1 follower, no lost drive
    assert redundant["tip_repeatability"] is None and redundant["lost_drive"] is None
    assert data["parameters"]["line_damping"] == 0.7


@pytest.mark.slow
def test_cli_text_and_png(tmp_path, capsys, train_spec):
    status, text, err = run_cli(capsys, "simulate", train_spec, "--trajectory", SHORT, "--controller", "redundant")
    assert status == 0 and err == ""
    assert "redundant: max tracking error" in text and "line 2: 0 contact losses" in text
    assert "conventional" not in text
    png = tmp_path / "s.png"
    assert run_cli(capsys, "simulate", train_spec, "--trajectory", SHORT, "--format", "png", "--out", str(png))[0] == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # 900 × 600 pixels (9 × 6 in at 100 dpi): the IHDR chunk's width and height
    assert int.from_bytes(png.read_bytes()[16:20], "big") == 900 and int.from_bytes(png.read_bytes()[20:24], "big") == 600


@pytest.fixture(scope="module")
def short_train_comparison():
    """Both controllers on the train through one 0.2-rad move and back (compare), every progress call recorded."""
    t = bidirectional_moves([0.0], [0.2], cycles=1, move_time=0.2, dwell=0.1)
    seen = []
    comparison = compare([[-2, -3]], t, samples=50, progress=lambda name, time: seen.append((name, time)))
    return t, comparison, seen


@pytest.mark.slow
def test_the_plot_legends_sit_beside_the_curves_and_theta_d_is_a_subscript(short_train_comparison):
    _, comparison, _ = short_train_comparison
    assert [s.controller for s in comparison.simulations] == ["conventional", "redundant"]
    fig = plot_simulations(list(comparison.simulations))
    fig.canvas.draw()
    for ax in fig.axes:
        legend, box = ax.get_legend().get_window_extent(), ax.get_window_extent()
        assert legend.x0 >= box.x1  # right of the axes: it covers no curve
    top = fig.axes[0]
    assert top.get_ylabel() == r"max $|\theta_d - \theta|$ (rad)"  # mathtext: d is a subscript
    assert [line.get_label() for line in fig.axes[1].get_lines()][:3] == \
        ["conventional, line 1", "redundant, line 1", "redundant, line 2"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--trajectory", '{"speed": 1}'], "unknown key speed"),
        (["--trajectory", '{"goal": [1, 2]}'], "need 1 joint angles"),
        (["--trajectory", "[1"], "is not JSON"),
        (["--parameters", '{"backlash": "wide"}'], "must be numbers"),
        (["--trajectory", '{"cycles": 0.5}'], "integer"),
        (["--lose-drive", "2"], "J@T"),
        (["--lose-drive", "x@1"], "J@T"),
        (["--lose-drive", "5@1"], "not one of 1..2"),
        (["--lose-drive", "1@nan"], "finite time"),
        (["--trajectory", '{"goal": [NaN]}'], "finite number"),
        (["--trajectory", '{"move_time": Infinity}'], "not a finite number"),
        (["--parameters", '{"preload": Infinity}'], "finite number"),
    ],
)
def test_cli_bad_input(capsys, train_spec, argv, message):
    status, out, err = run_cli(capsys, "simulate", train_spec, *argv)
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1 and message in err, err


@pytest.mark.slow
def test_losing_a_drive_of_the_train_loses_backlash_control(capsys, train_spec):
    # k = n + 1: the one drive left must push both ways, so its mesh unloads at each reversal,
    # as the fail-safe table says
    status, out, _ = run_cli(capsys, "simulate", train_spec, "--controller", "redundant", "--format", "json",
                             "--trajectory", SHORT, "--lose-drive", "2@0.1")
    (sim,) = json.loads(out)["simulations"]
    lost = sim["lost_drive"]
    assert status == 0 and lost["drive"] == 2 and lost["time"] == 0.1
    assert lost["failsafe_backlash_control"] is False and lost["backlash_control_kept"] is False
    assert lost["contact_losses_after"][0] > 1


@pytest.fixture(scope="module")
def k4_runs(tmp_path_factory):
    path = tmp_path_factory.mktemp("k4") / "k4.toml"
    path.write_text(K4_SPEC)
    A = load_spec(path).numeric_structure_matrix()
    t = bidirectional_moves([0.0, 0.0], [0.5, -0.5], cycles=1)
    return path, A, t


@pytest.mark.slow
@pytest.mark.parametrize("drive", [None, 1, 2, 3, 4])
def test_a_k_n_plus_2_arm_by_columns_keeps_every_mesh_loaded_also_after_losing_a_drive(k4_runs, drive):
    # one simulation a case, so that the workers share them
    _, A, t = k4_runs
    if drive is None:
        intact = simulate(A, "redundant", t)
        assert intact.contact_losses == (0, 0, 0, 0) and intact.line_torques.min() > 0
        return
    s = simulate(A, "redundant", t, lose_drive=(drive, 1.0))
    assert s.failsafe_backlash_control is True and s.backlash_control_kept is True, (drive, s.losses_after(1.0))
    # no remaining line lost contact before the loss either, and the lost one did not matter before it
    assert all(c == 0 for c in np.subtract(s.contact_losses, s.losses_after(1.0)))


@pytest.mark.slow
def test_the_spatial_arm_redundant_against_conventional(capsys):
    # about the upright pose, where gravity does not preload joints 2 and 3: the conventional
    # drives rattle on every joint, the redundant ones never lose contact
    traj = json.dumps({"start": [0, 1.5708, 0], "goal": [0.3, 1.2708, 0.3], "cycles": 1, "move_time": 0.3,
                       "dwell": 0.3})
    status, out, _ = run_cli(capsys, "simulate", str(EXAMPLES / "spatial-arm.toml"), "--format", "json",
                             "--trajectory", traj)
    data = json.loads(out)
    conventional, redundant = data["simulations"]
    assert status == 0
    assert [line["contact_losses"] for line in redundant["lines"]] == [0, 0, 0, 0]
    assert all(line["contact_losses"] >= 4 for line in conventional["lines"])
    assert all(c > r for c, r in zip(conventional["repeatability"], redundant["repeatability"]))
    assert all(ratio > 1 for ratio in data["repeatability_ratio"])
    assert len(redundant["tip_repeatability"]) == 3


# ---- per-mesh backlash (issue 13 item 3): synthesis.simulate.meshes ----

# Fig. 1's train with two reductions per drive: gear bodies M1.1, M2.1 between motor and follower, A = [3, 3]
TRAIN2_SPEC = """pattern = "g2-1"
[[line]]
drive = 1
reductions = 2
[[line]]
drive = 2
reductions = 2
[teeth]
N1 = 10
N2 = 20
N3 = 10
N4 = 15
N5 = 10
N6 = 30
N7 = 10
N8 = 10
"""
EXPERIMENTAL = load_spec(EXAMPLES / "experimental-arm.toml")


@pytest.mark.parametrize("name", ["experimental-arm", "spatial-arm", "one-dof"])
def test_the_rigid_meshes_give_back_the_structure_matrix(name):
    # −D_g⁻¹ D_θ (one matrix inverse) against the circuits solved one at a time (synthesis.kinematics)
    spec = load_spec(EXAMPLES / f"{name}.toml")
    train = mesh_train(spec.mechanism, spec.teeth)
    assert train.structure_matrix() == spec.numeric_structure_matrix()
    assert len(train.names) == len(spec.mechanism.meshes()) == len(train.gears)


def _experimental_model(**meshes):
    A, _ = motor_senses(EXPERIMENTAL.numeric_structure_matrix())
    train = mesh_train(EXPERIMENTAL.mechanism, EXPERIMENTAL.teeth)
    return mesh_model(train, A, numeric_model(EXPERIMENTAL.arm_model), meshes=MeshParameters(**meshes))


def test_a_line_deflects_by_the_sum_of_its_mesh_deflections():
    # Eq. (1) of synthesis.simulate.meshes on random states: φ_j − (Aᵀθ)_j = r_j Σ_m δ_m
    model = _experimental_model()
    n, k = model.A.shape
    y = np.random.default_rng(1).normal(size=(len(model.deflection_matrix[0]), 20))
    _, delta = model.contact_torques(y)
    direct = y[2 * n:2 * n + k] - model.A.T @ y[:n]
    lines = np.array(model.train.lines)
    summed = np.stack([delta[lines == j].sum(0) for j in range(k)]) * model.ratio_floats()[:, None]
    assert np.allclose(direct, summed, rtol=1e-12, atol=1e-12)
    assert sorted(set(model.train.lines)) == [0, 1, 2] and list(np.bincount(lines)) == [4, 2, 3]


def test_at_rest_the_meshes_of_a_line_lump_in_series():
    # holding the arm against gravity: no acceleration anywhere, and each line deflected as the lumped
    # model's line with b_j = Σ b_m and 1/K_j = Σ 1/K_m (the default split gives back Parameters())
    model = _experimental_model()
    control = redundant_controller(model.structure_matrix)
    theta = np.array([0.3, 1.0])
    xi = control.allocate(model.arm.bias(theta, np.zeros(2)))
    y = model.rest_state(theta, xi)
    # rad/s² on gear bodies of 1e-6 kg m² under 5 N m: round-off only
    assert np.abs(model.derivative(y, xi, model.arm.mass_matrix(theta), model.arm.bias(theta, np.zeros(2)))).max() < 1e-6
    lumped = line_model(model.structure_matrix, model.arm)
    n, k = model.A.shape
    assert np.allclose(y[2 * n:2 * n + k] - model.A.T @ theta,
                       lumped.rest_state(theta, xi)[2 * n:2 * n + k] - lumped.A.T @ theta, rtol=1e-12)
    assert np.allclose(model.stiffness, lumped.stiffness) and np.allclose(model.backlash, lumped.backlash)


def test_energy_is_conserved_on_the_undamped_undriven_mesh_train():
    # the experimental mechanism on the horizontal default 2R arm (no gravity), nine meshes, no damping
    A, _ = motor_senses(EXPERIMENTAL.numeric_structure_matrix())
    model = mesh_model(mesh_train(EXPERIMENTAL.mechanism, EXPERIMENTAL.teeth), A, numeric_model(default_arm(2)),
                       Parameters(damping=0), MeshParameters(gear_inertia=1e-3))
    y0 = np.zeros(len(model.deflection_matrix[0]))
    y0[2:4] = [2.0, -3.0]  # the joints spin, every gear body at rest inside its dead zones
    r = integrate(model, y0, 0.05, samples=101, method="RK45")  # BDF damps numerically: RK45 here
    assert sum(len(g) >= 1 for g in r.regains) >= 6  # most meshes are struck
    e = mesh_energy(model, r.states)
    assert np.abs(e - e[0]).max() < 1e-4 * e[0]  # stated tolerance: relative drift below 1e-4


@pytest.mark.slow
def test_per_mesh_agrees_with_lumped_when_one_mesh_dominates():
    # each line's output mesh has all the play (1 mrad) and the lumped stiffness, damping; its other meshes
    # none and 100× the stiffness. Losing drive 1 of a k = n + 1 train unloads the lines many times.
    spec = spec_from_text(TRAIN2_SPEC)
    train = mesh_train(spec.mechanism, spec.teeth)
    dominant = {train.names[max(i for i, j in enumerate(train.lines) if j == line)] for line in (0, 1)}
    meshes = MeshParameters(backlash={m: 1e-3 if m in dominant else 0.0 for m in train.names},
                            stiffness={m: 2000.0 if m in dominant else 2e5 for m in train.names},
                            damping={m: 2.0 if m in dominant else 200.0 for m in train.names})
    t = bidirectional_moves([0.0], [0.5], cycles=1)
    lumped, mesh = (simulate_spec(spec, t, controllers=("redundant",), backlash_model=model, mesh_parameters=meshes,
                                  lose_drive=(1, 0.5), samples=500).simulations[0] for model in ("lumped", "mesh"))
    assert lumped.contact_losses == mesh.contact_losses and min(lumped.contact_losses) >= 5
    assert mesh.mesh_contact_losses == (0, lumped.contact_losses[0], 0, lumped.contact_losses[1])
    # stated tolerance: tracking error (largest and rms) within 2 %, repeatability within 5 %
    for measure in (lambda s: np.abs(s.tracking_error).max(), lambda s: np.sqrt((s.tracking_error**2).mean())):
        assert abs(measure(mesh) - measure(lumped)) < 0.02 * measure(lumped)
    assert abs(mesh.repeatability[0] - lumped.repeatability[0]) < 0.05 * lumped.repeatability[0]


@pytest.mark.slow
def test_redundant_drives_keep_every_mesh_loaded_in_the_per_mesh_model():
    # the experimental arm on the default moves (2 cycles, 5.6 s), default per-mesh parameters
    t = bidirectional_moves([0.0, 0.5], [0.5, 1.0])
    (s,) = simulate_spec(EXPERIMENTAL, t, controllers=("redundant",), backlash_model="mesh").simulations
    assert s.mesh_contact_losses == (0,) * 9 and s.contact_losses == (0, 0, 0)
    f, delta = s.model.contact_torques(s.response.states)
    assert f.min() > 0.3  # every mesh torque stays positive at every sample (N m at the arm)
    assert (delta > s.model.mesh_backlash[:, None] / 2).all()  # every mesh on its loaded flank


@pytest.mark.slow
def test_cli_per_mesh_json_grows_by_keys(capsys, train_spec):
    status, out, err = run_cli(capsys, "simulate", train_spec, "--trajectory", SHORT, "--format", "json",
                               "--backlash-model", "mesh", "--parameters", '{"mesh_backlash": {"N1-N2": 0.002}}')
    assert status == 0 and err == ""
    data = json.loads(out)
    assert list(data)[:5] == ["structure_matrix", "parameters", "trajectory", "simulations", "repeatability_ratio"]
    assert data["backlash_model"] == "mesh" and data["mesh_parameters"] == {"gear_inertia": 0.0001}
    conventional, redundant = data["simulations"]
    assert "contact_losses_per_mesh" not in conventional  # A = I has no graph: lumped
    meshes = redundant["contact_losses_per_mesh"]
    assert [(m["mesh"], m["line"], m["bodies"], m["backlash"]) for m in meshes] == [
        ("N1-N2", 1, ["M1.1", "L1"], 0.002), ("N3-N4", 2, ["M2.1", "L1"], 0.001)]
    assert [m["contact_losses"] for m in meshes] == [line["contact_losses"] for line in redundant["lines"]] == [0, 0]
    status, text, _ = run_cli(capsys, "simulate", train_spec, "--trajectory", SHORT, "--backlash-model", "mesh",
                              "--controller", "redundant")
    assert "mesh N1-N2 (line 1, M1.1-L1): 0 contact losses" in text and "backlash in every mesh" in text


@pytest.mark.parametrize("argv, message", [
    (["--parameters", '{"mesh_backlash": 0.001}'], "unknown key mesh_backlash"),
    (["--backlash-model", "mesh", "--parameters", '{"mesh_backlash": {"N9-N10": 0.001}}'], "no mesh 'N9-N10'"),
    (["--backlash-model", "mesh", "--parameters", '{"mesh_stiffness": -1}'], "finite numbers >= 0"),
    (["--backlash-model", "mesh", "--parameters", '{"gear_inertia": 0}'], "massless"),
])
def test_cli_per_mesh_bad_input(capsys, train_spec, argv, message):
    status, out, err = run_cli(capsys, "simulate", train_spec, *argv)
    assert status == 2 and out == "" and len(err.strip().splitlines()) == 1 and message in err, err


def test_per_mesh_needs_a_mesh_in_every_line(capsys, tmp_path):
    path = tmp_path / "direct.toml"
    path.write_text('pattern = "g2s-2"\n[teeth]\nN1 = 64\nN2 = 16\n')  # drive 2 turns link 1 directly
    status, out, err = run_cli(capsys, "simulate", str(path), "--backlash-model", "mesh")
    assert status == 2 and len(err.strip().splitlines()) == 1 and "line 2's motor turns L1 directly" in err, err


@pytest.mark.slow
def test_progress_is_told_the_simulated_time_of_each_controller(short_train_comparison):
    """A run reports how far each controller's integration has come, ending at the motion's duration.

    Catches a progress hook that is never called, called for the wrong controller, or that stops short."""
    t, _, seen = short_train_comparison
    names = [name for name, _ in seen]
    assert names == sorted(names) and set(names) == {"conventional", "redundant"}  # one controller after the other
    for name in ("conventional", "redundant"):
        times = [time for n, time in seen if n == name]
        assert len(times) >= 2 and times[-1] == t.duration and 0 < times[0] < t.duration


@pytest.mark.slow
def test_the_cli_shows_simulation_progress_on_a_terminal_only(tmp_path):
    """On a terminal (a pty) simulate draws a progress line on stderr ending in ' done'; on a pipe nothing."""
    import os
    import pty
    import subprocess
    import sys

    argv = [sys.executable, "-m", "synthesis", "simulate", str(EXAMPLES / "experimental-arm.toml"), "--trajectory",
            '{"cycles": 1, "move_time": 0.2, "dwell": 0}', "--controller", "redundant"]
    piped = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert piped.returncode == 0 and piped.stderr == ""
    leader, follower = pty.openpty()
    child = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=follower)
    os.close(follower)  # the child holds the only other end: reading ends (EIO) when it exits
    shown = b""
    while True:  # read as it writes, so that a full terminal buffer never blocks it
        try:
            chunk = os.read(leader, 65536)
        except OSError:
            break
        if not chunk:
            break
        shown += chunk
    os.close(leader)
    assert child.wait(timeout=600) == 0
    total = round(1000 * bidirectional_moves([0.0, 0.5], [0.5, 1.0], 1, move_time=0.2, dwell=0).duration)
    assert f"simulated ms: {total}/{total} (100%)".encode() in shown and b" done" in shown


def test_a_joint_inertia_slows_the_plant_by_exactly_its_share():
    """The experimental arm's lumped plant with joint_inertia J (the term on M's diagonal): at any state its θ̈
    solves (M0 + diag J) θ̈ = A f − h with M0, h of the arm without the term (the dynamics' model) and f the
    line torques; from rest with the motor torques ξ held (undamped lines), the joint rates after 0.05 ms are
    θ̈(0)·t (the lines barely move, to 0.1 %), and the power τ·θ̇ is smaller with J (τᵀ(M0 + J)⁻¹τ < τᵀM0⁻¹τ)."""
    from synthesis.simulate import spec_arm

    J = np.array([0.02, 0.005])
    A = EXPERIMENTAL.numeric_structure_matrix()
    plain, loaded = spec_arm(EXPERIMENTAL), spec_arm(EXPERIMENTAL, joint_inertia=J.tolist())
    y = np.array([0.3, 1.2, -0.5, 0.8, 12.3, 12.1, -28.0, 3.0, -2.0, 1.0])
    model = line_model(A, loaded)
    q, qd = y[:2], y[2:4]
    qdd = model.derivative(y, np.zeros(3), loaded.mass_matrix(q), loaded.bias(q, qd))[2:4]
    f, _ = model.line_torques(y)
    assert (plain.mass_matrix(q) + np.diag(J)) @ qdd == pytest.approx(model.A @ f - plain.bias(q, qd), rel=1e-10)
    xi = np.array([1.0, 1.0, 0.5])
    tau, t = model.A @ xi, 5e-5
    rates = {}
    for name, arm in (("plain", plain), ("loaded", loaded)):
        m = line_model(A, arm, Parameters(damping=0))  # undamped: no C δ̇ that grows with t
        response = integrate(m, m.rest_state([0.3, 1.2], xi), t, lambda *_: xi, samples=2)
        expected = np.linalg.solve(arm.mass_matrix([0.3, 1.2]), tau) * t
        rates[name] = response.states[2:4, -1]
        assert rates[name] == pytest.approx(expected, rel=1e-3)
    assert tau @ rates["loaded"] < tau @ rates["plain"]
