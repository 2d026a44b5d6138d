"""synthesis design: requirement → continuous optimum → realised trains → exact designs (issue 12)."""

import itertools
import json
import re
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog
from sympy import Rational as R

from synthesis.design import continuous_optimum, float_ratings, requirement_from_text
from synthesis.patterns import pattern_from_name
from synthesis.sizing import box_vertices, size_actuators
from synthesis.spec import spec_from_text
from synthesis.statics import normalize_signs
from test_cli_patterns import run_exit as run

EXAMPLE = Path(__file__).parents[1] / "examples" / "requirement-2dof.toml"
EQ16 = sympy.Matrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])


def requirement_text(box="[100, 50]", speed="[1, 1]", max_speed="50", extra_motor="", teeth="10..100", stages=3,
                     head="dof = 2", extra_gears=""):
    return (f"{head}\n[requirements]\nbox = {box}\njoint_speed = {speed}\n[motor]\nmax_speed = {max_speed}\n{extra_motor}"
            f'[gears]\nteeth = "{teeth}"\nmax_stages = {stages}\n{extra_gears}')


@pytest.fixture(scope="module")
def example_json(readme_design):
    """What ``synthesis design EXAMPLE --format json`` prints and returns, from the session's one search of EXAMPLE."""
    return (0 if readme_design.feasible else 1), json.loads(json.dumps(readme_design.to_dict()))


def paper_total():
    """Eq. 16 → Eq. 17 → Eq. 25 for the box [100, 50], and the paper's worst motor speeds at |θ̇| <= 1."""
    limits = size_actuators(normalize_signs(EQ16).structure_matrix, box_vertices([100, 50])).actuator_limits
    speeds = [sum(abs(EQ16[i, j]) for i in range(2)) for j in range(3)]
    return sum(limits), speeds


@pytest.mark.slow
def test_the_paper_train_is_feasible_and_the_best_g2s_2_design_is_strictly_better(example_json):
    status, data = example_json
    total, speeds = paper_total()
    assert total == R(18875, 768) and max(speeds) <= 50  # the paper's train meets the requirement
    assert status == 0
    g2s2 = next(d for d in data["designs"] if d["pattern"] == "g2s-2")
    assert R(g2s2["total"]) < total  # strictly: the limit 50 leaves headroom over 46.08, 40.96, 24
    assert R(g2s2["total"]) < total * R(1, 2)


def test_every_admissible_pattern_is_a_design_or_rejected(example_json):
    _, data = example_json
    names = sorted({d["pattern"] for d in data["designs"]} | {r["pattern"] for r in data["rejected"]})
    assert names == ["g2s-1", "g2s-2", "g3-1", "g3-2"]
    assert not {d["pattern"] for d in data["designs"]} & {r["pattern"] for r in data["rejected"]}
    assert [d["rank"] for d in data["designs"]] == list(range(1, len(data["designs"]) + 1))
    contract = {"pattern", "rank", "spec", "actuator_limits", "total", "motor_speeds", "gears", "largest_gear",
                "moving_actuators", "nonzeros", "pareto"}  # issue 12, and three keys more
    for d in data["designs"]:
        assert set(d) == contract | {"largest", "structure_matrix", "flipped_drives", "backlash_control_after_loss",
                                     "wheels", "gearbox_mass_kg", "reflected_inertia_kgm2", "pattern_front", "gear_table"}
        assert all(isinstance(x, str) for x in d["actuator_limits"] + d["motor_speeds"] + [d["total"]])
    assert set(data) == {"requirement", "designs", "rejected"}


def test_every_design_re_read_from_its_spec_has_its_numbers(example_json, tmp_path, capsys):
    _, data = example_json
    box, W, V = [100, 50], [1, 1], 50
    for d in data["designs"]:
        path = tmp_path / f"{d['pattern']}.toml"
        path.write_text(d["spec"])
        status, out, _ = run(capsys, "mechanism", str(path), "--format", "json")
        assert status == 0
        A = sympy.Matrix([[R(x) for x in row] for row in json.loads(out)["structure_matrix"]["numeric"]])
        assert A == sympy.Matrix([[R(x) for x in row] for row in d["structure_matrix"]])
        assert A == spec_from_text(d["spec"]).numeric_structure_matrix()
        speeds = [sum(abs(A[i, j]) * W[i] for i in range(2)) for j in range(3)]
        assert [str(s) for s in speeds] == d["motor_speeds"] and max(speeds) <= V
        limits = size_actuators(normalize_signs(A).structure_matrix, box_vertices(box)).actuator_limits
        assert [str(x) for x in limits] == d["actuator_limits"] and str(sum(limits)) == d["total"]
        teeth = spec_from_text(d["spec"]).teeth
        assert d["gears"] == len(teeth) and d["largest_gear"] == max(teeth.values())
        assert set(teeth.values()) <= set(range(10, 101))
        assert d["moving_actuators"] == sum(1 for s, _ in pattern_from_name(d["pattern"]).columns if s > 1)


def test_the_ranking_and_the_pareto_marks(example_json):
    _, data = example_json
    keys = [(R(d["total"]), d["gears"], d["moving_actuators"]) for d in data["designs"]]
    assert [k[0] for k in keys] == sorted(k[0] for k in keys)
    for d, mine in zip(data["designs"], keys):
        beaten = any(all(o <= m for o, m in zip(other, mine)) and other != mine for other in keys)
        assert d["pareto"] == (not beaten)


def lp_ratings(A, box):
    """The least total ratings by an LP of our own: per box corner some 0 <= xi <= xi_hat with A xi = tau.

    A (2 x 3) is first sign-normalised: mu = row 1 x row 2, and each column with mu_j < 0 flipped (Eq. 17).
    """
    return corner_lp_total(A * np.sign(np.cross(A[0], A[1])), box)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.2, 5), min_size=4, max_size=4), st.lists(st.sampled_from([-1, 1]), min_size=4, max_size=4))
def test_the_closed_form_ratings_agree_with_a_linear_programme(mags, signs):
    a = [m * s for m, s in zip(mags, signs)]
    A = np.array([[a[0], a[1], 0.0], [a[2], 0.0, a[3]]])  # g2s-2
    box = np.array([100.0, 50.0])
    assert float(np.sum(float_ratings(A, box))) == pytest.approx(lp_ratings(A, box), rel=1e-6)


def cone_misses_a_corner(A):
    """Some hyperplane through n − 1 columns of A has every other column strictly on one side.

    Then {Aξ : ξ >= 0} lies in a closed half-space y·τ >= 0 (or <= 0), and the box corner of the signs opposite
    to y is outside it: no ξ >= 0 reaches that corner (Farkas), so the corner LP is infeasible.
    """
    n, k = A.shape
    for subset in itertools.combinations(range(k), n - 1):
        u, sigma, _ = np.linalg.svd(A[:, list(subset)].reshape(n, n - 1), full_matrices=True)
        if n > 1 and sigma[-1] <= 1e-9 * sigma[0]:
            continue  # the n − 1 columns span no hyperplane
        y = u[:, -1]
        others = [j for j in range(k) if j not in subset]
        side = y @ A[:, others] / np.linalg.norm(A[:, others], axis=0)
        if np.all(side > 1e-9) or np.all(side < -1e-9):
            return True
    return False


def corner_lp_total(A, box):
    """min Σξ̂ over box corners (per corner some 0 <= ξ <= ξ̂ with A ξ = τ), by HiGHS; inf when infeasible.

    The LP is not solved where :func:`cone_misses_a_corner` shows it infeasible.
    """
    n, k = A.shape
    if cone_misses_a_corner(A):
        return np.inf
    corners = [np.array(s) * box for s in itertools.product((-1, 1), repeat=n)]
    size = k + k * len(corners)
    A_eq, b_eq, A_ub = [], [], []
    for v, tau in enumerate(corners):
        for r in range(n):
            row = np.zeros(size)
            row[k + k * v:k + k * (v + 1)] = A[r]
            A_eq.append(row)
            b_eq.append(tau[r])
        for j in range(k):
            row = np.zeros(size)
            row[k + k * v + j], row[j] = 1, -1
            A_ub.append(row)
    res = linprog(np.r_[np.ones(k), np.zeros(size - k)], A_ub=A_ub, b_ub=np.zeros(len(A_ub)), A_eq=A_eq, b_eq=b_eq,
                  bounds=[(0, None)] * size, method="highs")
    return res.fun if res.status == 0 else np.inf


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 3), st.lists(st.floats(-5, 5).filter(lambda v: abs(v) > 0.2), min_size=15, max_size=15))
@pytest.mark.slow
def test_k_n_plus_2_float_ratings_agree_with_the_corner_programme_over_every_sense(n, entries):
    """The facet-side vertices (with a shared memo, as the search calls them) against the box-corner LP.

    The LP of 1.001 A is that of A scaled: ξ reaches τ through A exactly when ξ / 1.001 does through 1.001 A, so
    its least total is A's over 1.001 (HiGHS agrees to 2e-14, relative, over 60 random matrices and every sense),
    and the corner programmes are solved for A alone.
    """
    k = n + 2
    A, box = np.array(entries[:n * k]).reshape(n, k), np.array([100.0, 50.0, 20.0][:n])
    best = min(corner_lp_total(A * np.array((1.0,) + s), box) for s in itertools.product((1.0, -1.0), repeat=k - 1))
    memo = {}
    for A_ in (A, A * 1.001, A):  # a memoised basis must not survive when it is no longer optimal
        got = float(np.sum(float_ratings(A_, box, memo=memo)))
        want = best if A_ is A else best / 1.001
        assert got == pytest.approx(want, rel=1e-7) or (np.isinf(got) and np.isinf(want))


def test_the_exact_senses_confirmed_are_the_least_of_every_choice():
    """best_senses (floats pick, exact confirms) against the exact LP over all 8 choices of senses."""
    from synthesis.design.rank import best_senses
    A = sympy.Matrix([[R(1024, 25), R(-1024, 25), 0, 10], [R(128, 25), 0, -24, 10]])
    corners = box_vertices([100, 50])
    _, _, sizing = best_senses(A, corners, "total")
    values = []
    for flips in itertools.product((1, -1), repeat=3):
        try:
            values.append(sum(size_actuators(A * sympy.diag(1, *flips), corners).actuator_limits))
        except Exception:
            continue
    assert sum(sizing.actuator_limits) == min(values)


@pytest.mark.slow
def test_the_continuous_optimum_matches_a_brute_force_grid():
    """g2s-2 on the speed limits: column 1 is (V p / W1, ±V (1 − p) / W2), columns 2, 3 are V / W_i.

    Column 1's signs (g1, g2) and (−g1, −g2) need the same ratings: the two matrices differ by column 1's sense,
    so their sign-normalised forms (:func:`lp_ratings`) are A and −A, and ξ reaches the box corner τ through A
    exactly when it reaches −τ through −A (the box's corners are symmetric).  So the grid takes g1 = 1, both g2.
    """
    requirement = requirement_from_text(requirement_text(speed="[2, 1]", max_speed="60"))
    best = continuous_optimum(pattern_from_name("g2s-2"), requirement)
    box, W, V = np.array([100.0, 50.0]), [2.0, 1.0], 60.0
    grid = min(lp_ratings(np.array([[V * p / W[0], V / W[0], 0], [g2 * V * (1 - p) / W[1], 0, V / W[1]]]), box)
               for p in np.linspace(0.005, 0.995, 199) for g2 in (-1, 1))
    assert best.value <= grid + 1e-9
    assert best.value == pytest.approx(grid, rel=2e-3)
    A = np.array(best.structure_matrix)
    assert [abs(A[:, j]) @ W for j in range(3)] == pytest.approx([V] * 3)  # the optimum saturates every motor


def test_k_greater_than_n_plus_1_uses_the_linear_programme(capsys, tmp_path):
    path = tmp_path / "req.toml"
    path.write_text(requirement_text(box="[10]", speed="[1]", max_speed="20", head="dof = 1\ndrives = 3", stages=2))
    status, out, _ = run(capsys, "design", str(path), "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["designs"]
    for d in data["designs"]:
        A = spec_from_text(d["spec"]).numeric_structure_matrix()
        senses = sympy.diag(*[-1 if j in d["flipped_drives"] else 1 for j in range(1, 4)])
        limits = size_actuators(A * senses, box_vertices([10])).actuator_limits
        assert [str(x) for x in limits] == d["actuator_limits"]
        assert all(abs(a) <= 20 for a in A)
        # no other choice of senses needs less in total (drive 1 kept)
        for flips in itertools.product((1, -1), repeat=2):
            try:
                other = size_actuators(A * sympy.diag(1, *flips), box_vertices([10])).actuator_limits
            except Exception:
                continue
            assert sum(other) >= sum(limits)


@pytest.mark.slow
def test_an_infeasible_requirement_is_status_1_with_reasons(capsys, tmp_path):
    path = tmp_path / "req.toml"
    path.write_text(requirement_text(extra_motor="max_torque = 1\n"))
    status, out, _ = run(capsys, "design", str(path), "--format", "json")
    data = json.loads(out)
    assert status == 1 and data["designs"] == []
    assert sorted(r["pattern"] for r in data["rejected"]) == ["g2s-1", "g2s-2", "g3-1", "g3-2"]
    assert all("motor speed limit leaves no torque margin" in r["reason"] for r in data["rejected"])



@pytest.mark.slow
def test_a_motor_reduction_beyond_the_stages_reach_is_capped_not_rejected(capsys, tmp_path):
    """Teeth 10..12 in one stage reach 6/5 at most, far below the 50 rad/s limit: the columns are capped there.

    The continuous optimum used to saturate the speed limit (reductions of
    about 25) and every pattern was rejected ("no train within 1 stages"),
    though trains of reduction ≤ 6/5 meet every limit (found by
    tests/test_properties_design.py).  Each design's motor reductions are
    reachable in one stage and its motors stay under the limit.
    """
    path = tmp_path / "req.toml"
    path.write_text(requirement_text(teeth="10..12", stages=1))
    status, out, _ = run(capsys, "design", str(path), "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["rejected"] == [] and data["designs"]
    for d in data["designs"]:
        A = spec_from_text(d["spec"]).numeric_structure_matrix()
        firsts = [next(x for x in A.col(j) if x != 0) for j in range(A.cols)]
        assert all(sympy.Rational(5, 6) <= abs(x) <= sympy.Rational(6, 5) for x in firsts), (d["pattern"], firsts)
        assert all(sympy.Rational(v) <= 50 for v in d["motor_speeds"])


@pytest.mark.parametrize("text, words", [
    (requirement_text() + "colour = 1\n", "unknown key gears.colour"),
    (requirement_text().replace("dof = 2", "dof = 2\nspeed = 3"), "unknown key speed"),
    (requirement_text().replace("max_speed = 50", ""), "motor.max_speed is required"),
    (requirement_text(box="[100]"), "requirements.box must be a list of 2 numbers"),
    (requirement_text(box="[100, nan]"), "finite"),
    (requirement_text(teeth="50..10"), "is empty"),
    (requirement_text().replace("box = [100, 50]", 'box = [100, 50]\npose = ["pi/6", "pi/2"]'), "end-effector form"),
    (requirement_text(extra_gears="module = 1\n"), "module and gears.offsets go together"),
    (requirement_text(head="dof = 2\ndrives = 2"), "drives must be an integer >= 3"),
    ("dof = [", "malformed TOML"),
])
def test_a_bad_requirement_is_one_line_and_status_2(capsys, tmp_path, text, words):
    path = tmp_path / "req.toml"
    path.write_text(text)
    status, out, err = run(capsys, "design", str(path))
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err and "Traceback" not in err


def test_a_missing_requirement_file_is_status_2(capsys, tmp_path):
    status, _, err = run(capsys, "design", str(tmp_path / "none.toml"))
    assert status == 2 and "cannot read requirement" in err


@pytest.mark.slow
def test_the_out_folder_and_jobs(capsys, tmp_path, example_json):
    out = tmp_path / "designs"
    status, _, _ = run(capsys, "design", str(EXAMPLE), "--out", str(out), "--top", "1", "--jobs", "2")
    assert status == 0
    names = sorted(p.name for p in out.iterdir())
    first = example_json[1]["designs"][0]
    stem = f"01-{first['pattern']}"
    assert {"designs.md", "designs.tex", "designs.pdf", "pareto.svg", "design.json", f"{stem}.toml", f"{stem}-report"} <= set(names)
    assert json.loads((out / "design.json").read_text()) == example_json[1]  # --jobs 2 gives the same answer
    spec = spec_from_text((out / f"{stem}.toml").read_text())
    assert spec.requirements == {"box": [100, 50]}
    assert first["pattern"] in (out / f"{stem}-report" / "report.md").read_text()
    svg = (out / "pareto.svg").read_text()
    root = ElementTree.fromstring(svg)  # a well-formed SVG with the plot's axis labels (text drawn as paths,
    assert root.tag == "{http://www.w3.org/2000/svg}svg"  # each named in a comment)
    labels = set(re.findall(r"<!-- (.*?) -->", svg))
    assert {"wheels (number of gears)", r"total rating $\sum_j \hat\xi_j$ [N m]"} <= labels  # units (issue 27)
    assert first["pattern"] in (out / "designs.md").read_text()


# --- the end-effector form (Eq. 13, 26-44) ---------------------------------------------------------------------

EFFECTOR = Path(__file__).parents[1] / "examples" / "requirement-2dof-effector.toml"
PAPER_SPEC = Path(__file__).parents[1] / "examples" / "experimental-arm.toml"


def main_json(*args):
    from synthesis.cli import main
    import contextlib
    import io
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = main([str(a) for a in args])
    return status, json.loads(buf.getvalue())


def effector_text(need):
    """The example's end-effector requirement with its [requirements] pose/accel/vel lines replaced by ``need``."""
    text = EFFECTOR.read_text()
    start, end = text.index("pose = "), text.index("joint_speed")
    return text[:start] + need + "\n" + text[end:]


@pytest.fixture(scope="module")
def effector_json():
    return main_json("design", EFFECTOR, "--format", "json")


@pytest.mark.slow
def test_every_end_effector_design_has_the_ratings_synthesis_size_gives_on_its_own_spec(effector_json, tmp_path):
    status, data = effector_json
    assert status == 0
    assert sorted({d["pattern"] for d in data["designs"]} | {r["pattern"] for r in data["rejected"]}) == \
        ["g2s-1", "g2s-2", "g3-1", "g3-2"]
    arguments = data["requirement"]["end_effector"]["size_arguments"]
    assert arguments == ["--pose", '["pi/6", "pi/2"]', "--accel", "2", "--vel", "1/2"]
    for d in data["designs"]:
        path = tmp_path / f"{d['pattern']}.toml"
        path.write_text(d["spec"])
        status, sized = main_json("size", "--spec", path, *arguments, "--format", "json")
        assert status == 0
        assert [x["limit"]["exact"] for x in sized["drives"]] == d["actuator_limits"]  # the exact route
        assert [x["limit"]["float"] for x in sized["drives"]] == d["end_effector"]["limits_float"]
        assert sympy.sympify(d["total"]).equals(sum(sympy.sympify(x) for x in d["actuator_limits"]))
        assert sized["flipped_drives"] == d["flipped_drives"]
        A = spec_from_text(d["spec"]).numeric_structure_matrix()
        assert [sum(abs(A[i, j]) for i in range(2)) for j in range(3)] == [R(x) for x in d["motor_speeds"]]
        assert max(R(x) for x in d["motor_speeds"]) <= 50
    totals = [float(sympy.sympify(d["total"])) for d in data["designs"]]
    assert totals == sorted(totals)


@pytest.mark.slow
def test_the_paper_train_is_no_better_than_the_best_g2s_2_end_effector_design(effector_json, tmp_path,
                                                                             vertical_example):
    _, data = effector_json
    arguments = data["requirement"]["end_effector"]["size_arguments"]
    # the paper's train on the requirement's arm (link 1 0.30 m, its centre of mass at 0.12 m, in a vertical plane),
    # not the spec's (0.05 m, in a horizontal plane)
    text = Path(vertical_example).read_text()
    for old, new in (("length = 0.05 ", "length = 0.30 "), ("com = 0.025 ", "com = 0.12 ")):
        assert old in text
        text = text.replace(old, new, 1)
    spec = tmp_path / "paper-on-the-requirement-arm.toml"
    spec.write_text(text)
    status, paper = main_json("size", "--spec", spec, *arguments, "--format", "json")
    assert status == 0
    speeds = [sum(abs(EQ16[i, j]) for i in range(2)) for j in range(3)]
    assert max(speeds) <= 50  # the paper's train is feasible under the same speed limit
    paper_total = sum(x["limit"]["float"] for x in paper["drives"])
    assert paper_total == pytest.approx(0.100681, abs=1e-6)
    g2s2 = next(d for d in data["designs"] if d["pattern"] == "g2s-2")
    assert sum(g2s2["end_effector"]["limits_float"]) < paper_total  # strictly: the limit 50 leaves headroom


def sampled_ratings(A, G, P, f, a_s, v_s, Wa, Wv, samples=40000):
    """Eq. 25 with Eq. 13 by sampling: per facet max over the ellipsoids of w.tau, tau = G alpha + v'Pv + f.

    A (2 x 3) is sign-normalised first (mu = row 1 x row 2, the columns with mu_j mu_1 < 0 flipped); the ellipsoid
    alpha'W_a alpha = a_s^2 is sampled on its boundary (the alpha term is linear), v'W_v v = v_s^2 likewise (the v term
    is a quadratic form, largest on the boundary).  4000 points fell short by 1.2e-5 (relative) of drive 3's
    rating at mags 1, signs (−1, −1, 1, −1), q = (−1, 0.4375), where P has entries up to 52; 40000 points agree
    with 400000 there to the 8 digits printed.
    """
    mu = np.cross(A[0], A[1])
    A = A * np.where(mu * np.sign(mu[0]) < 0, -1.0, 1.0)
    t = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    circle = np.stack([np.cos(t), np.sin(t)])
    alphas = a_s * np.linalg.solve(np.linalg.cholesky(Wa).T, circle)
    vs = v_s * np.linalg.solve(np.linalg.cholesky(Wv).T, circle)
    out = np.full(3, -np.inf)
    for j in range(3):
        for i in range(3):
            if i != j:
                other = [s for s in range(3) if s not in (i, j)][0]
                c = np.array([A[1, other], -A[0, other]])
                w = c / (c @ A[:, j])
                acc = np.max(w @ G @ alphas)
                vel = np.max(np.einsum("i,iab,am,bm->m", w, P, vs, vs))
                out[j] = max(out[j], acc + vel + w @ f)
    return np.maximum(out, 0)


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(0.2, 5), min_size=4, max_size=4), st.lists(st.sampled_from([-1, 1]), min_size=4, max_size=4),
       st.floats(-1.2, 1.2), st.floats(0.4, 2.6))
def test_the_float_end_effector_ratings_agree_with_sampling_the_ellipsoids(mags, signs, q1, q2):
    from synthesis.design.performance import Performance, float_rater
    from synthesis.dynamics import numeric_model
    from synthesis.spec import load_spec
    arm = load_spec(PAPER_SPEC).arm_model
    Wa, Wv = np.diag([1.0, 2.0]), np.array([[2.0, 0.5], [0.5, 1.0]])
    p = Performance(arm, R(2), R(1, 2), pose=(R(q1), R(q2)), accel_weights=sympy.ImmutableMatrix([[1, 0], [0, 2]]),
                    vel_weights=sympy.ImmutableMatrix([[2, R(1, 2)], [R(1, 2), 1]]))
    a = [m * s for m, s in zip(mags, signs)]
    A = np.array([[a[0], a[1], 0.0], [a[2], 0.0, a[3]]])  # g2s-2
    G, P, f = numeric_model(arm).effector_terms([float(R(q1)), float(R(q2))])
    expected = sampled_ratings(A, G, P, f, 2.0, 0.5, Wa, Wv)
    got = float_rater(p)(A)
    assert np.all(got >= expected - 1e-12)  # sampling can only fall short of the largest value
    assert got == pytest.approx(expected, rel=1e-5, abs=1e-12)


def test_the_end_effector_optimum_matches_a_brute_force_grid():
    """g2s-2 on the speed limits, every sign: column 1 (s1 V p / W1, s2 V (1 - p) / W2), columns 2, 3 -V / W_i."""
    from synthesis.design.optimum import requirement_ratings
    requirement = requirement_from_text(effector_text('pose = [0.5, 1.2]\naccel = 2\nvel = 1'))
    best = continuous_optimum(pattern_from_name("g2s-2"), requirement)
    rate, V = requirement_ratings(requirement), 50.0
    grid = min(float(np.sum(rate(np.array([[s1 * V * p, -V, 0], [s2 * V * (1 - p), 0, -V]]))))
               for p in np.linspace(0.0025, 0.9975, 399) for s1 in (-1, 1) for s2 in (-1, 1))
    assert best.value <= grid + 1e-9
    assert best.value == pytest.approx(grid, rel=2e-3)
    A = np.array(best.structure_matrix)
    assert [np.abs(A[:, j]).sum() for j in range(3)] == pytest.approx([V] * 3)  # the optimum saturates every motor


@pytest.mark.slow
@pytest.mark.parametrize("need, arguments", [
    ("pose = [0.5, 1.2]\naccel = 2\nvel = 1", ["--pose", '["1/2", "6/5"]', "--accel", "2", "--vel", "1"]),
    ("workspace = 3\naccel = 2\nvel = 0.5\nweights = { vel = [1, 4] }",
     ["--over-workspace", "3", "--accel", "2", "--vel", "1/2", "--weights", '[["1", "0"], ["0", "1"]]',
      '[["1", "0"], ["0", "4"]]']),
])
def test_the_numeric_and_workspace_routes_give_the_ratings_synthesis_size_gives(tmp_path, need, arguments):
    path = tmp_path / "req.toml"
    path.write_text(effector_text(need))
    status, data = main_json("design", path, "--format", "json", "--jobs", "2")
    assert status == 0 and data["designs"]
    assert data["requirement"]["end_effector"]["size_arguments"] == arguments
    for d in data["designs"]:
        spec = tmp_path / f"{d['pattern']}.toml"
        spec.write_text(d["spec"])
        status, sized = main_json("size", "--spec", spec, *arguments, "--format", "json")
        assert status == 0
        if "--pose" in arguments:
            assert [x["limit"]["float"] for x in sized["drives"]] == d["actuator_limits"]
        else:
            assert [max(0.0, x["rating"]) for x in sized["drives"]] == d["actuator_limits"]
            assert [x["pose"] for x in sized["drives"]] == d["end_effector"]["poses"]
        assert d["total"] == pytest.approx(sum(d["actuator_limits"]), rel=1e-12)


@pytest.mark.parametrize("text, words", [
    (effector_text('pose = ["pi/6", "pi/2"]\naccel = 2\nvel = 0.5\nbox = [1, 1]'), "not both"),
    (effector_text('pose = ["pi/6", "pi/2"]\naccel = 2'), "needs requirements.vel"),
    (effector_text('accel = 2\nvel = 1'), "needs requirements.pose or requirements.workspace"),
    (effector_text('pose = ["pi/6"]\naccel = 2\nvel = 1'), "requirements.pose must be a list of 2"),
    (effector_text('workspace = 0\naccel = 2\nvel = 1'), "requirements.workspace must be a positive integer"),
    (effector_text('pose = [0, 1]\nworkspace = 3\naccel = 2\nvel = 1'), "exclude each other"),
    (effector_text('pose = [0, 1]\naccel = 2\nvel = 1\nweights = { vel = [[1, 2], [2, 1]] }'), "positive definite"),
    (effector_text('pose = [0, 1]\naccel = 2\nvel = 1').replace("dof = 2", "dof = 2\ndrives = 4"), "drives = dof + 1"),
    (effector_text('pose = [0, 1]\naccel = 2\nvel = 1').split("\n[arm]\n")[0], "needs an [arm] table"),
    (effector_text('pose = [0, 1]\naccel = -2\nvel = 1'), "requirements.accel"),
    (requirement_text() + '[arm]\ntype = "planar"\n', "[arm] belongs to the end-effector form"),
], ids=lambda x: x[:24] if len(x) < 60 else "")
def test_a_bad_end_effector_requirement_is_one_line_and_status_2(capsys, tmp_path, text, words):
    path = tmp_path / "req.toml"
    path.write_text(text)
    status, out, err = run(capsys, "design", str(path))
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err and "Traceback" not in err
