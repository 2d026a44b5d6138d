"""End-effector sizing of a 2R arm worked out by hand, on both routes and in every output.

The arm: two links of length 1 with a unit point mass at each link end, in a
vertical plane (g = 10), at q = (0, π/2); A is [[40, 40, 0], [5, 0, −24]].

Eq. 13 by hand.  J = [[−1, −1], [1, 0]], J⁻¹ = [[0, 1], [−1, −1]], the mass
matrix M = [[3, 1], [1, 1]], so M J⁻¹ = [[−1, 2], [−1, 0]]: G₁ = (−1, 2),
G₂ = (−1, 0).  Gravity: f₁ = 10 (1 + 1 + cos π/2) = 20, f₂ = 10 cos π/2 = 0.
Velocity: q̇ = J⁻¹v = (v_y, −v_x − v_y), J̇q̇ = (−v_y², −v_x²), the Coriolis
terms (v_y² − v_x², v_y²); −M J⁻¹ J̇q̇ + C = (v_x², 0): P₁ = [[1, 0], [0, 0]], P₂ = 0.

Eq. 17: the null vector of A is (24, −24, 5), so drive 2's sense is flipped,
A = [[40, −40, 0], [5, 0, −24]].  The facet omitting drives i, j is spanned by
the third column A_r, its normal c ⊥ A_r and w = c / (c·A_j) (Eq. 19, 25).

With a_s = 2, v_s = 1/2, W_a = diag(1, 2), W_v = diag(2, 1), Eq. 38, 44 and 30
are a_s √(Fᵀ W_a⁻¹ F), v_s² λ_max(W_v⁻¹ (H + Hᵀ)/2) and g, computed below in
numpy from these hand values alone.
"""

import json
import math

import numpy as np
import pytest
import sympy
from sympy import Rational as R
from sympy import sqrt

from synthesis import InputError
from synthesis.dynamics import Arm, Link, terms_at_pose
from synthesis.effector import end_effector_ratings, rate_drives

ARM = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
A = [[40, 40, 0], [5, 0, -24]]
G = np.array([[-1.0, 2.0], [-1.0, 0.0]])
P = np.array([[[1.0, 0.0], [0.0, 0.0]], np.zeros((2, 2))])
f = np.array([20.0, 0.0])
A_NORM = np.array([[40.0, -40.0, 0.0], [5.0, 0.0, -24.0]])
A_S, V_S, W_A, W_V = 2.0, 0.5, np.diag([1.0, 2.0]), np.diag([2.0, 1.0])
ARGS = dict(W_a=[1, 2], W_v=[2, 1])
# the facets of each drive in the order drive_bounds gives them, with their weights by hand
WEIGHTS = {
    1: [((2, 1), (R(1, 40), 0)), ((3, 1), (0, R(1, 5)))],
    2: [((1, 2), (R(-1, 40), 0)), ((3, 2), (R(-1, 40), R(1, 5)))],
    3: [((1, 3), (0, R(-1, 24))), ((2, 3), (R(1, 192), R(-1, 24)))],
}
# the ratings in closed form (drive 2 never loads: its largest sum is negative)
RATING = {1: sqrt(3) / 20 + R(161, 320), 2: sqrt(51) / 20 - R(1, 2), 3: sqrt(51) / 96 + R(161, 1536)}


def _by_hand(w):
    """F, H, g and the three terms of Eq. 38, 44, 30 for weights w."""
    w = np.array([float(x) for x in w])
    F, H, g = G.T @ w, np.einsum("i,iab->ab", w, P), w @ f
    acc = A_S * math.sqrt(F @ np.linalg.inv(W_A) @ F)
    vel = V_S**2 * max(np.linalg.eigvals(np.linalg.inv(W_V) @ (H + H.T) / 2).real)
    return F, H, g, (acc, vel, g)


def test_the_hand_weights_are_those_of_the_facets():
    # c·A_r = 0 for the drive r on the facet, w·A_j = 1 for the drive bounded
    for j, facets in WEIGHTS.items():
        for omits, w in facets:
            (r,) = {1, 2, 3} - set(omits)
            w = np.array([float(x) for x in w])
            assert w @ A_NORM[:, r - 1] == pytest.approx(0, abs=1e-15) and w @ A_NORM[:, j - 1] == pytest.approx(1)


@pytest.fixture(scope="module", params=["exact", "float"])
def ratings(request):
    pose = [0, "pi/2"] if request.param == "exact" else [0.0, math.pi / 2]
    return end_effector_ratings(A, terms_at_pose(ARM, pose), 2, "1/2", **ARGS)


def test_every_facet_matches_the_hand_computation(ratings):
    assert [d.drive for d in ratings.drives] == [1, 2, 3]
    for d in ratings.drives:
        assert [(f.other, f.drive) for f in d.facets] == [omits for omits, _ in WEIGHTS[d.drive]]
        for facet, (_, w) in zip(d.facets, WEIGHTS[d.drive]):
            F, H, g, terms = _by_hand(w)
            assert list(facet.weights) == list(w)
            assert np.allclose(np.array(facet.F, dtype=float).reshape(-1), F, rtol=1e-12, atol=1e-15)
            assert np.allclose(np.array(facet.H, dtype=float), H, rtol=1e-12, atol=1e-15)
            assert float(facet.g) == pytest.approx(g, rel=1e-12, abs=1e-15)
            got = (facet.acceleration, facet.velocity, facet.gravity)
            assert [t.value for t in got] == pytest.approx(terms, rel=1e-12, abs=1e-15)
            assert facet.total.value == pytest.approx(sum(terms), rel=1e-12, abs=1e-15)
            for t in (*got, facet.total):
                if ratings.exact:
                    assert complex(sympy.N(t.exact, 30)).imag == 0 and float(t.exact) == pytest.approx(t.value, rel=1e-12, abs=1e-15)
                else:
                    assert t.exact is None
        value = float(RATING[d.drive])
        assert d.rating.value == pytest.approx(value, rel=1e-12)
        assert d.loads == (value > 0) and d.limit.value == pytest.approx(max(value, 0), abs=1e-15)
        if ratings.exact:
            assert sympy.simplify(d.rating.exact - RATING[d.drive]) == 0
            assert d.limit.exact == (RATING[d.drive] if value > 0 else 0)


def test_the_json_carries_the_hand_values(ratings):
    data = json.loads(json.dumps(ratings.to_dict()))
    assert data["pose"]["float"] == [0.0, pytest.approx(math.pi / 2, rel=1e-15)]
    assert data["pose"]["exact"] == (["0", "pi/2"] if ratings.exact else ["0", "7853981633974483/5000000000000000"])
    assert data["accel"] == "2" and data["vel"] == "1/2"
    assert data["weights"] == {"accel": [["1", "0"], ["0", "2"]], "vel": [["2", "0"], ["0", "1"]]}
    assert data["structure_matrix"] == [["40", "-40", "0"], ["5", "0", "-24"]] and data["flipped_drives"] == [2]
    value = float if not ratings.exact else (lambda x: float(sympy.sympify(x)))
    for d in data["drives"]:
        j = d["drive"]
        binding = max(range(2), key=lambda i: sum(_by_hand(WEIGHTS[j][i][1])[3]))
        omits, w = WEIGHTS[j][binding]
        assert d["binding_facet"] == {"omits": list(omits), "weights": [str(x) for x in w]}
        assert d["total"]["float"] == pytest.approx(float(RATING[j]), rel=1e-12)
        for key, hand in zip(("acceleration", "velocity", "gravity"), _by_hand(w)[3]):
            assert d[key]["float"] == pytest.approx(hand, rel=1e-12, abs=1e-15)
        for facet, (omits, w) in zip(d["facets"], WEIGHTS[j]):
            F, H, g, terms = _by_hand(w)
            assert facet["omits"] == list(omits) and facet["weights"] == [str(x) for x in w]
            assert [value(x) for x in facet["F"]] == pytest.approx(list(F), abs=1e-15)
            assert np.allclose([[value(x) for x in row] for row in facet["H"]], H, rtol=0, atol=1e-15)
            assert value(facet["g"]) == pytest.approx(g, abs=1e-15)
            for key, hand in zip(("acceleration", "velocity", "gravity", "total"), (*terms, sum(terms))):
                assert facet[key]["float"] == pytest.approx(hand, rel=1e-12, abs=1e-15)
                assert (facet[key]["exact"] is None) != ratings.exact


def test_the_text_table_carries_the_hand_values(ratings):
    text = ratings.to_text()
    assert text.endswith("\n") and not text.endswith("\n\n")
    lines = text.splitlines()
    pose = "0, pi/2" if ratings.exact else "0, 7853981633974483/5000000000000000"
    route = "" if ratings.exact else " (numeric)"
    assert lines[0] == f"pose ({pose}) rad{route}; a_s = 2, v_s = 1/2; drive sense 2 redefined (Eq. 17)"
    assert lines[5] == ""
    for j, line in zip((1, 2, 3), lines[2:5]):
        words = line.split()
        binding = max(range(2), key=lambda i: sum(_by_hand(WEIGHTS[j][i][1])[3]))
        omits, w = WEIGHTS[j][binding]
        terms = _by_hand(w)[3]
        assert int(words[0]) == j
        assert [float(x) for x in words[1:5]] == pytest.approx([*terms, max(sum(terms), 0)], rel=1e-5, abs=1e-12)
        tail = f"omits drives {min(omits)}, {max(omits)}"
        if j == 2:
            tail += f"; never loads (largest sum {float(RATING[2]):.6g})"
        assert line.endswith(tail)
    for j, line in zip((1, 2, 3), lines[6:9]):
        head, _, value = line.partition(" = ")
        assert head == f"xi_hat_{j}"
        if j == 2:
            value, _, rest = value.partition(": ")
            assert value == "0" and rest.startswith("the drive never loads (the largest Eq. 27 sum is ")
            value = rest.removeprefix("the drive never loads (the largest Eq. 27 sum is ").removesuffix(")")
        if ratings.exact:
            assert sympy.simplify(sympy.sympify(value) - RATING[j]) == 0
        else:
            assert float(value) == pytest.approx(float(RATING[j]), rel=1e-11)
    assert len(lines) == 9


def test_the_derivation_shows_the_hand_values(ratings):
    tex = ratings.to_latex()
    bm = r"\left[\begin{{matrix}}{}\end{{matrix}}\right]".format
    assert r"A = " + bm(r"40 & -40 & 0\\5 & 0 & -24") in tex
    assert r"$a_s = 2$, $v_s = \frac{1}{2}$" in tex
    assert r"$W_a = " + bm(r"1 & 0\\0 & 2") + r"$, $W_v = " + bm(r"2 & 0\\0 & 1") + "$" in tex
    assert r"the sense of drive 2 redefined" in tex
    assert "None" not in tex
    if ratings.exact:
        assert r"\theta = " + bm(r"0 & \frac{\pi}{2}") in tex
        assert r"G_{1} &= " + bm(r"-1\\2") + r", & P_{1} &= " + bm(r"1 & 0\\0 & 0") + r", & f_{1} &= 20" in tex
        assert r"G_{2} &= " + bm(r"-1\\0") + r", & P_{2} &= " + bm(r"0 & 0\\0 & 0") + r", & f_{2} &= 0" in tex
        # drive 3's facet omitting drives 2, 3: w = (1/192, −1/24), F = (7/192, 1/96), H = diag(1/192, 0), g = 5/48
        assert (r"w &= " + bm(r"\frac{1}{192} & - \frac{1}{24}") + r", & F_{3} &= " + bm(r"\frac{7}{192}\\\frac{1}{96}")
                + r", \\" + "\n" + r"  H_{3} &= " + bm(r"\frac{1}{192} & 0\\0 & 0") + r", & g_{3} &= \frac{5}{48}") in tex
        assert r"\hat\xi_{1} = \frac{\sqrt{3}}{20} + \frac{161}{320}" in tex
    else:
        assert r"\theta = " + bm(r"0 & \frac{7853981633974483}{5000000000000000}") in tex
        assert r"G_{1} &= " + bm(r"-1.0\\2.0") in tex and r"f_{1} &= 20" in tex
        # the same facet in floats to 6 digits: 7/192 = 0.0364583…, 1/96 = 0.0104166…
        assert r"F_{3} &= " + bm(r"0.0364583\\0.0104167") in tex
        assert r"g_{3} &= 0.104167" in tex
        assert r"H_{3} &= \left[\begin{matrix}0.00520833 & " in tex


def test_rate_drives_passes_the_weights_on():
    out = rate_drives(A, ARM, accel=2, vel="1/2", pose=[0.0, math.pi / 2], **ARGS)
    assert [d.rating.value for d in out.drives] == pytest.approx([float(x) for x in RATING.values()], rel=1e-12)


def test_rate_drives_over_a_one_point_workspace_is_the_pose_at_its_centre():
    # one cell per joint: the midpoints of (−1/2, 1/2) and (π/2 − 1, π/2 + 1) are the pose (0, π/2)
    arm = Arm("planar", (Link(1, 1, 1, (0,), (R(-1, 2), R(1, 2))), Link(1, 1, 1, (0,), (sympy.pi / 2 - 1, sympy.pi / 2 + 1))),
              (0, -10))
    calls = []
    out = rate_drives(A, arm, accel=2, vel="1/2", points=1, on_pose=lambda: calls.append(1), **ARGS)
    assert out.ratings.shape == (3, 1, 1) and out.skipped == 0 and len(calls) == 1
    assert out.ratings[:, 0, 0] == pytest.approx([float(x) for x in RATING.values()], rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(), "give a --pose or --over-workspace N"),
        (dict(pose=[0, 0], points=2), "--pose and --over-workspace exclude each other"),
        (dict(pose=[0, "pi/2"], vel=-1), "the velocity v_s must be a number >= 0, got -1"),
        (dict(pose=[0, "pi/2"], accel="x"), "the acceleration a_s must be a number >= 0, got 'x'"),
    ],
)
def test_rate_drives_refuses_with_a_reason(kwargs, message):
    args = dict(accel=2, vel=1) | kwargs
    with pytest.raises(InputError) as err:
        rate_drives(A, ARM, **args)
    assert str(err.value) == message


def test_a_users_derivation_template_gets_each_facets_gravity_term(tmp_path):
    # the shipped derivation.tex writes g_j; a user's template may take the gravity term (Eq. 30) itself
    (tmp_path / "derivation.tex").write_text(
        "<% for d in drives %><% for f in d.facets %><< f.gravity >>;<% endfor %><% endfor %>")
    out = end_effector_ratings(A, terms_at_pose(ARM, [0, "pi/2"]), 2, "1/2", **ARGS)
    # g = w·f = 20 w_1 for each facet's hand weights
    expected = [sympy.latex(20 * w[0]) for j in (1, 2, 3) for _, w in WEIGHTS[j]]
    assert out.to_latex(str(tmp_path)).split(";")[:-1] == expected == [
        r"\frac{1}{2}", "0", r"- \frac{1}{2}", r"- \frac{1}{2}", "0", r"\frac{5}{48}"]
