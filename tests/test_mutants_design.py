"""synthesis.design against independent sources: LPs built here, hand derivations, brute force (issue 26).

The reference for a float rating is a linear programme of this file's own
over the box corners (Chang & Tsai 1993, Sec. 5): ratings ξ̂ ≥ 0 and, per
corner τ of the box, some 0 ≤ ξ ≤ ξ̂ with A ξ = τ; the least Σξ̂ (or the
least max ξ̂) over the motor senses (drive 1 kept) is what
:func:`synthesis.design.optimum.float_ratings` must return.

Hand derivation for one joint (n = 1): the available torques of drives with
|a_j| are Σ_j a_j ξ_j, 0 ≤ ξ_j ≤ ξ̂_j, so the box |τ| ≤ T needs the drives of
either sense to reach T: Σ_{σ_j = +} |a_j| ξ̂_j ≥ T and Σ_{σ_j = −} |a_j| ξ̂_j ≥ T
(Eq. 25 with c = 1 for k = 2: ξ̂_j = T / |a_j|).  On the speed limit
|a_j| W = V the least total is then 2 T W / V.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from synthesis.design.optimum import (_normal, column_directions, continuous_optimum, float_ratings,
                                      requirement_ratings, sense_choices, sense_values)
from synthesis.design.requirement import requirement_from_text
from synthesis.patterns import admissible_patterns, pattern_from_name

EFFECTOR = Path(__file__).parents[1] / "examples" / "requirement-2dof-effector.toml"


def requirement(box="[100, 50]", speed="[1, 1]", max_speed="50", teeth="10..100", stages=2, head="dof = 2", extra=""):
    return requirement_from_text(f"{head}\n[requirements]\nbox = {box}\njoint_speed = {speed}\n[motor]\n"
                                 f'max_speed = {max_speed}\n[gears]\nteeth = "{teeth}"\nmax_stages = {stages}\n{extra}')


def corner_lp(A: np.ndarray, box, objective: str = "total") -> np.ndarray | None:
    """The least ratings for A's senses as given, by HiGHS over every box corner; None when infeasible.

    Variables ξ̂ (k), ξ per corner (k each) and, for "max", a bound t ≥ ξ̂_j; the
    objective is Σξ̂, or t with a 1e-7 Σξ̂ tie-break.
    """
    n, k = A.shape
    corners = [np.array(s) * np.asarray(box, float) for s in itertools.product((-1.0, 1.0), repeat=n)]
    size = k * (1 + len(corners)) + 1
    A_eq = np.zeros((n * len(corners), size))
    A_ub = np.zeros((k * len(corners) + k, size))
    for v in range(len(corners)):
        A_eq[n * v:n * (v + 1), k * (1 + v):k * (2 + v)] = A
        A_ub[k * v:k * (v + 1), k * (1 + v):k * (2 + v)] = np.eye(k)
        A_ub[k * v:k * (v + 1), :k] = -np.eye(k)
    A_ub[k * len(corners):, :k] = np.eye(k)
    A_ub[k * len(corners):, -1] = -1
    cost = np.zeros(size)
    if objective == "total":
        cost[:k] = 1
    else:
        cost[:k], cost[-1] = 1e-7, 1
    res = linprog(cost, A_ub=A_ub, b_ub=np.zeros(len(A_ub)), A_eq=A_eq, b_eq=np.concatenate(corners),
                  bounds=[(0, None)] * size, method="highs")
    return res.x[:k] if res.status == 0 else None


def reduce(x, objective):
    return float(np.sum(x) if objective == "total" else np.max(x))


def best_over_senses(A, box, objective="total") -> float:
    """min over the senses (drive 1 kept) of the corner LP's objective; inf when no sense is feasible."""
    k = A.shape[1]
    values = [corner_lp(A * np.array((1.0,) + s), box, objective) for s in itertools.product((1.0, -1.0), repeat=k - 1)]
    return min((reduce(x, objective) for x in values if x is not None), default=math.inf)


# --- float_ratings, k = n + 1 (Eq. 25) -----------------------------------------------------------

@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_closed_form_ratings_are_the_least_total_of_a_corner_lp(n, seed):
    """k = n + 1: Eq. 25's ratings (for A's own senses normalised by Eq. 17) against the corner LP over every sense,
    each drive's rating too (the LP's optimum is unique here: every drive carries a facet).  Catches a wrong
    cofactor normal (a sign or a row of _normals for n = 1..4), the max over facet pairs replaced, and the
    box support |c|·T mistaken."""
    rng = np.random.default_rng(10 * n + seed)
    A = rng.uniform(0.5, 3, (n, n + 1)) * rng.choice([-1.0, 1.0], (n, n + 1))
    box = rng.uniform(1, 20, n)
    got = float_ratings(A, box)
    best = min((x for s in itertools.product((1.0, -1.0), repeat=n)
                if (x := corner_lp(A * np.array((1.0,) + s), box)) is not None), key=np.sum)
    np.testing.assert_allclose(got, best, rtol=1e-6, atol=1e-8)


def test_one_joint_two_drives_by_hand():
    """n = 1, k = 2, A = [4, −2], T = 10: ξ̂ = (T/4, T/2) = (2.5, 5) (module docstring); 1e-12-sized
    thresholds mutated to big ones, or the two sides of a facet pair swapped, give other values."""
    np.testing.assert_allclose(float_ratings(np.array([[4.0, -2.0]]), np.array([10.0])), [2.5, 5.0])


def test_a_zero_in_the_null_vector_leaves_a_drive_unloadable():
    """A = [[1, 2, 0], [0, 0, 1]]: the null vector μ = (2, −1, 0) has a zero, so drive 3 cannot be kept loaded
    and no sense holds the box with every drive unidirectional (the corner LP over every sense is
    infeasible), and Eq. 25's closed form gives inf for the drives with c·A_j = 0 and 5 for drive 3 (by hand
    below).  Catches a zero c·A_j read as a huge finite rating, and k = n + 1 sent to the programme (inf for all)."""
    A = np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 1.0]])
    assert best_over_senses(A, [10.0, 5.0]) == math.inf
    # Eq. 25 by hand, per facet pair {i, j} with c ⊥ the third column and need |c|·T:
    # {1, 2}: c = (1, 0), need 10, c·A = (1, 2) -> 10, 5;  {1, 3}: c = (0, -2), need 10, c·A_1 = 0 -> inf, c·A_3 = -2 -> 5;
    # {2, 3}: c = (0, -1), need 5, c·A_2 = 0 -> inf, c·A_3 = -1 -> 5.  Largest per drive: (inf, inf, 5).
    assert float_ratings(A, np.array([10.0, 5.0])).tolist() == [math.inf, math.inf, 5.0]


@pytest.mark.parametrize("n", [2, 3, 4, 5])
def test_the_cofactor_normal_expands_the_determinant(n):
    """_normal(M)·x = det[x | M] for every x (Laplace expansion along the first column): c is the
    cofactor normal, orthogonal to M's columns.  Catches a lost sign (−1)^r, a wrong row deleted, and the
    n = 2, 3 shortcuts with a sign or component swapped."""
    rng = np.random.default_rng(n)
    M = rng.normal(size=(n, n - 1))
    for x in rng.normal(size=(3, n)):
        assert float(_normal(M) @ x) == pytest.approx(np.linalg.det(np.column_stack([x, M])), rel=1e-9, abs=1e-12)


def test_the_cofactor_normal_of_one_row_is_one():
    """n = 1: the normal of no columns is (1), det[x] = x."""
    assert _normal(np.zeros((1, 0))).tolist() == [1.0]


# --- float_ratings and sense_values, k > n + 1 -----------------------------------------------------

@pytest.mark.parametrize("objective", ["total", "max"])
def test_every_sense_value_is_its_corner_lp(objective):
    """sense_values lists, in the order of itertools.product((1, −1), ...) with drive 1 kept, each sense's least
    Σξ̂ (or max ξ̂) by the corner LP, inf where infeasible.  Catches senses in another order, a vertex
    enumeration that drops a side (b > 0 without a pushing drive), and max read as total."""
    A = np.array([[40.96, -40.96, 0, 10], [5.12, 0, -24, 10]])
    box = [100.0, 50.0]
    got = sense_values(A, np.array(box), objective)
    senses = list(itertools.product((1.0, -1.0), repeat=3))
    assert sense_choices(4).tolist() == [[1.0, *s] for s in senses]
    for value, s in zip(got, senses):
        x = corner_lp(A * np.array((1.0,) + s), box, objective)
        assert (x is None and value == math.inf) or value == pytest.approx(reduce(x, objective), rel=1e-6)


K4 = [[[1.0, -2.0, 1.0, 0.5], [1.0, 0.5, -1.0, -1.5]], [[1.2, -1.2, -2.5, 0.7], [-2.0, 2.3, -1.0, -0.6]]]


@pytest.mark.parametrize("objective", ["total", "max"])
@pytest.mark.parametrize("rows", K4)
def test_float_ratings_for_k_above_n_plus_1_reach_the_least_over_every_sense(objective, rows):
    """k = 4, n = 2: the ratings' objective is the least over every sense of the corner LP, and the ratings
    carry every corner in some sense (the LP's own feasibility).  Catches the argmin replaced and the
    max objective's programme (HiGHS with the bound t) mutated: for the second A the least max is 25, while
    min Σξ̂ + max ξ̂ (a tie-break weight of 1 instead of 1e-6) gives a largest rating of 32.6."""
    A = np.array(rows)
    box = [10.0, 5.0]
    got = float_ratings(A, np.array(box), objective)
    assert reduce(got, objective) == pytest.approx(best_over_senses(A, box, objective), rel=1e-6)
    corners_held = any(all(linprog(np.zeros(4), A_eq=A * np.array((1.0,) + s), b_eq=np.array(c) * box,
                                   bounds=[(0, r + 1e-7) for r in got], method="highs").status == 0
                           for c in itertools.product((-1.0, 1.0), repeat=2))
                       for s in itertools.product((1.0, -1.0), repeat=3))
    assert corners_held


@pytest.mark.parametrize("scale", [1.0, 0.05])
def test_float_ratings_beyond_the_enumeration_use_highs(scale):
    """n = 3, k = 5: 25 facet-side rows give C(25, 5) > 5000 vertex candidates, so HiGHS solves each sense;
    the least total (and the least max) must still be the corner LP's, for a box whose ratings are all below 1
    too.  Catches the HiGHS programme's rows mutated, its bounds ξ̂ ≥ 0 raised to ξ̂ ≥ 1, and the total
    solved as the max (for this A: Σξ̂ 27.33 instead of 26.01; the least-total ratings' largest, 9.74, exceeds the
    least max, 6.91)."""
    rng = np.random.default_rng(8)
    A = rng.uniform(0.5, 3, (3, 5)) * rng.choice([-1.0, 1.0], (3, 5))
    box = [8.0 * scale, 5.0 * scale, 3.0 * scale]
    total = float_ratings(A, np.array(box))
    assert float(np.sum(total)) == pytest.approx(best_over_senses(A, box), rel=1e-6)
    least_max = float(np.max(float_ratings(A, np.array(box), "max")))
    assert least_max == pytest.approx(best_over_senses(A, box, "max"), rel=1e-6)
    assert float(np.max(total)) > least_max * (1 + 1e-3)


def test_a_zero_column_with_k_above_n_plus_1_is_left_idle():
    """n = 2, k = 4 with drive 3 a zero column: its facet normal c ⊥ 0 is zero, a side with b = 0 that nothing
    needs to push; the other three drives hold the box as the corner LP says, drive 3 rated 0.  Catches a
    side with b = 0 taken as unreachable (inf)."""
    A = np.array([[1.0, -1.0, 0.0, 2.0], [1.0, 2.0, 0.0, -1.0]])
    got = float_ratings(A, np.array([10.0, 5.0]))
    assert float(np.sum(got)) == pytest.approx(best_over_senses(A, [10.0, 5.0]), rel=1e-7) and got[2] == pytest.approx(0)
    assert np.isfinite(best_over_senses(A, [10.0, 5.0]))


def test_the_default_objective_of_sense_values_is_the_total():
    """sense_values(A, box) without an objective lists each sense's least total (corner LP), not its least max."""
    A = np.array(K4[1])
    for value, s in zip(sense_values(A, np.array([10.0, 5.0])), itertools.product((1.0, -1.0), repeat=3)):
        x = corner_lp(A * np.array((1.0,) + s), [10.0, 5.0])
        assert (x is None and value == math.inf) or value == pytest.approx(float(np.sum(x)), rel=1e-7)


@pytest.mark.parametrize("scale", [1e-4, 1e4])
def test_scaling_a_matrix_divides_its_ratings(scale):
    """Scaling A by t maps the available domain {Aξ : 0 ≤ ξ ≤ ξ̂} onto the one with ξ̂ / t (module docstring), so the
    least ratings of tA are those of A divided by t, for tiny and huge entries alike (k = 4, vertex enumeration).
    Catches a singularity screen with an absolute floor (1e-10 whatever the rows' scale): for t = 1e-4 every
    basis with two facet rows (~1e-8 each) would be refused."""
    A = np.array(K4[1])
    box = np.array([10.0, 5.0])
    want = float_ratings(A, box) / scale
    for got in (float_ratings(A * scale, box), float_ratings(A * scale, box, memo={})):
        np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-9 * np.max(want))


@pytest.mark.parametrize("seed", range(3))
def test_a_large_box_keeps_its_optimal_vertex(seed):
    """Box (2e7, 1e7) on A's of awkward decimals: the vertex test's tolerance grows with b (1e-9 (1 + |b|)), so
    the rounding of a tight row (~1e-16 of b) does not reject the optimal vertex; the least total is the
    corner LP's.  Catches a tolerance that shrinks with b (the optimal vertex rejected: a worse one, or inf)."""
    rng = np.random.default_rng(40 + seed)
    A = rng.uniform(0.3, 3, (2, 4)) * rng.choice([-1.0, 1.0], (2, 4)) / 7
    box = [2e7 / 3, 1e7 / 3]
    memo = {}
    for A_ in (A, A * 1.01):
        assert float(np.sum(float_ratings(A_, np.array(box), memo=memo))) == pytest.approx(best_over_senses(A_, box), rel=1e-7)


def test_an_infeasible_sense_everywhere_gives_inf():
    """n = 1, k = 3, A = [1, 0, 0]: drive 1 alone cannot push both ±T unidirectionally, so every sense is
    infeasible (the corner LP) and every rating inf.  Catches the feasibility screen of the vertex
    enumeration (a side with b > 0 and no pushing drive) mutated into a finite answer."""
    A = np.array([[1.0, 0.0, 0.0]])
    assert best_over_senses(A, [10.0]) == math.inf
    assert np.isinf(float_ratings(A, np.array([10.0]))).all()
    assert np.isinf(sense_values(A, np.array([10.0]))).all()


def test_a_memo_along_a_random_walk_gives_each_step_its_least_total():
    """The Nelder–Mead search's pattern: A drifts by a few per cent a step, the memo kept; each step's least total
    is the corner LP's.  A memoised basis still primal feasible but no longer optimal must be refused by its
    certificate Bᵀy = 1, y ≥ 0.  Catches the certificate solved for B y = 1 (no transpose)."""
    rng = np.random.default_rng(5)
    A, box, memo = rng.uniform(0.3, 3, (2, 4)) * rng.choice([-1.0, 1.0], (2, 4)), [10.0, 5.0], {}
    for _ in range(25):
        A = A * np.exp(rng.normal(0, 0.15, A.shape))
        got = float(np.sum(float_ratings(A, np.array(box), memo=memo)))
        want = best_over_senses(A, box)
        assert got == pytest.approx(want, rel=1e-7) or (math.isinf(got) and math.isinf(want))


@pytest.mark.parametrize("seed", range(2))
def test_a_shared_memo_never_keeps_a_basis_that_is_no_longer_optimal(seed):
    """The search calls float_ratings on nearby and far A with one memo; each answer must be the corner LP's
    least.  Catches a memoised basis kept without its optimality certificate (y ≥ 0) or primal feasibility,
    and the newest basis not tried first."""
    rng = np.random.default_rng(100 + seed)
    box = [10.0, 5.0]
    memo = {}
    for _ in range(4):
        A = rng.uniform(0.3, 3, (2, 4)) * rng.choice([-1.0, 1.0], (2, 4))
        for A_ in (A, A * [[1.0, 1.3, 0.7, 1.0], [1.0, 0.8, 1.0, 1.4]], A):
            got = float(np.sum(float_ratings(A_, np.array(box), memo=memo)))
            want = best_over_senses(A_, box)
            assert got == pytest.approx(want, rel=1e-7) or (math.isinf(got) and math.isinf(want))


# --- requirement_ratings ---------------------------------------------------------------------------

def test_requirement_ratings_reads_the_box_and_the_objective():
    """The rater of a box requirement is float_ratings with its box and objective: for k = 4 the max
    objective's largest rating is the corner LP's least max, the total's the least total.  Catches the
    objective dropped (total always) and the box read from the wrong key."""
    r = requirement(box="[10, 5]", head="dof = 2\ndrives = 4")
    A = np.array([[1.0, -2.0, 1.0, 0.5], [1.0, 0.5, -1.0, -1.5]])
    assert float(np.max(requirement_ratings(r, "max")(A))) == pytest.approx(best_over_senses(A, [10, 5], "max"), rel=1e-6)
    assert float(np.sum(requirement_ratings(r)(A))) == pytest.approx(best_over_senses(A, [10, 5]), rel=1e-6)


# --- column_directions -----------------------------------------------------------------------------

def orbits(pattern, row_flips: bool):
    """Brute force: every sign assignment of the non-zeros, grouped under column flips (of every column; drive 1
    too only with row flips) and row flips; returns the set of orbits (frozensets)."""
    cells = [(i, j) for j, (s, e) in enumerate(pattern.columns) for i in range(s, e + 1)]
    out = set()
    for signs in itertools.product((1, -1), repeat=len(cells)):
        orbit = set()
        for cflip in itertools.product((1, -1), repeat=pattern.drives):
            if not row_flips and cflip[0] < 0:
                continue
            for rflip in itertools.product((1, -1), repeat=pattern.dof if row_flips else 0):
                orbit.add(tuple(g * cflip[j] * (rflip[i - 1] if row_flips else 1) for g, (i, j) in zip(signs, cells)))
        out.add(frozenset(orbit))
    return out


def flat(signs):
    return tuple(g for col in signs for g in col)


@pytest.mark.parametrize("dof, name", [(2, "g2s-2"), (2, "g2s-1"), (2, "g3-1"), (2, "g3-2"), (3, "g2s2-8"), (3, "g2se-6")])
@pytest.mark.parametrize("stages", [1, 2])
def test_one_sign_class_per_orbit_with_the_first_entries_signed_by_the_stages(dof, name, stages):
    """Box form: one representative per orbit of the row and column flips (brute force), every column's first
    entry −1 for an odd max_stages and +1 for an even one; for three joints too, where columns start on
    different rows.  Catches a lost class, a duplicate, row flips applied to the wrong rows, and the parity of
    the first sign inverted."""
    (pattern,) = [p for p in admissible_patterns(dof, dof + 1) if p.name == name]
    ones = "[" + ", ".join(["1"] * dof) + "]"
    got = column_directions(pattern, requirement(box=ones, speed=ones, head=f"dof = {dof}", stages=stages))
    want = orbits(pattern, row_flips=True)
    assert len(got) == len(want)
    assert {next(o for o in want if flat(s) in o) for s in got} == want
    assert all(col[0] == (-1 if stages % 2 else 1) for s in got for col in s)


@pytest.mark.parametrize("name", ["g2s-2", "g3-2"])
def test_end_effector_sign_classes_keep_drive_1_both_ways(name):
    """End-effector form: no row flips, column flips of drives 2..k only, and drive 1 in both senses (A and −A
    differ there): one representative per orbit of that smaller group (brute force).  Catches drive 1's
    negated signs left out and row flips applied."""
    text = EFFECTOR.read_text()
    start, end = text.index("pose = "), text.index("joint_speed")
    r = requirement_from_text(text[:start] + "pose = [0.5, 1.2]\naccel = 2\nvel = 1\n" + text[end:])
    pattern = pattern_from_name(name)
    got = column_directions(pattern, r)
    want = orbits(pattern, row_flips=False)
    assert len(got) == len(want)
    assert {next(o for o in want if flat(s) in o) for s in got} == want


# --- continuous_optimum -----------------------------------------------------------------------------

@pytest.mark.parametrize("stages, sign", [(2, 1), (3, -1)])
def test_one_joint_optimum_by_hand(stages, sign):
    """n = 1, k = 2 (g2-1), T = 10, W = 2, V = 20: both drives on the speed limit, |a| = V/W = 10, ratings
    T/|a| = 1 each, total 2 T W / V = 2 (module docstring); the entries' sign is that of the first entry
    (+ for even stages, − for odd).  Catches the speed limit unsaturated and the softmax or V/W mutated."""
    r = requirement(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=stages)
    (pattern,) = admissible_patterns(1, 2)
    best = continuous_optimum(pattern, r)
    assert np.array(best.structure_matrix) == pytest.approx(np.array([[10.0 * sign, 10.0 * sign]]))
    assert best.ratings == pytest.approx((1.0, 1.0)) and best.value == pytest.approx(2.0)


def test_one_joint_optimum_capped_by_the_reachable_reduction():
    """teeth 10..20, one stage: no reduction beyond 2, so |a| = 2 instead of V/W = 10, ratings T/2 = 5 each, and
    the motors run at 2 W = 4 < V.  Catches the cap (min(1, span/a)) dropped or inverted."""
    r = requirement(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=1, teeth="10..20")
    (pattern,) = admissible_patterns(1, 2)
    best = continuous_optimum(pattern, r)
    assert np.abs(best.structure_matrix) == pytest.approx(np.array([[2.0, 2.0]]))
    assert best.value == pytest.approx(10.0)


def test_one_joint_three_drives_optimum_by_hand():
    """n = 1, k = 3: each sense must reach T (module docstring), so with |a| = V/W = 10 and T = 10 the least total
    is 2 T / |a| = 2: one drive of one sense at 1, the rest 1 in total."""
    r = requirement(box="[10]", speed="[2]", max_speed="20", head="dof = 1\ndrives = 3", stages=2)
    (pattern,) = admissible_patterns(1, 3)
    best = continuous_optimum(pattern, r)
    assert np.abs(best.structure_matrix) == pytest.approx(np.full((1, 3), 10.0))
    assert best.value == pytest.approx(2.0) and sum(best.ratings) == pytest.approx(2.0)


def grid_optimum(W, V, box, objective, points=25):
    """g2s-2 on the speed limits: column 1 is (σ1 V p / W1, σ2 V (1 − p) / W2), columns 2, 3 are ±V / W_i; the
    least objective over a grid of p and all signs (corner LP), refined by a finer grid about the best."""
    def value(p, g):
        A = np.array([[V * p / W[0], g[0] * V / W[0], 0], [g[1] * V * (1 - p) / W[1], 0, g[2] * V / W[1]]])
        return _value(A, box, objective)
    signs = list(itertools.product((1, -1), repeat=3))
    grid = [(value(p, g), p, g) for p in np.linspace(0.01, 0.99, points) for g in signs]
    _, p0, g0 = min(grid)
    step = 0.98 / (points - 1)
    return min(value(p, g0) for p in np.linspace(max(0.001, p0 - step), min(0.999, p0 + step), 31))


def _value(A, box, objective):
    """k = n + 1: the senses are those of Eq. 17 (μ > 0), so the corner LP for the normalised A."""
    mu = np.array([np.linalg.det(np.delete(A, j, axis=1)) * (-1) ** j for j in range(3)])
    if np.any(np.abs(mu) < 1e-12):
        return math.inf
    x = corner_lp(A * np.sign(mu), box, objective)
    return math.inf if x is None else reduce(x, objective)


@pytest.mark.parametrize("objective", ["total", "max"])
def test_g2s_2_optimum_against_a_grid_of_lps(objective):
    """g2s-2, W = (2, 1), V = 60, box (100, 50): the optimum is no worse than a grid of corner LPs over the split p
    of column 1 and every sign, and within 0.5 % of it; every motor runs at V; value = Σ (or max) of the
    ratings.  Catches the search stopped early (fewer classes or starts), the objective's reduction mutated,
    and a worse point returned than the best found."""
    r = requirement(speed="[2, 1]", max_speed="60", stages=3)
    best = continuous_optimum(pattern_from_name("g2s-2"), r, objective=objective)
    grid = grid_optimum([2.0, 1.0], 60.0, [100.0, 50.0], objective)
    assert best.value <= grid * (1 + 1e-6)
    assert best.value == pytest.approx(grid, rel=5e-3)
    assert best.value == pytest.approx(reduce(best.ratings, objective))
    A = np.array(best.structure_matrix)
    assert np.abs(A).T @ [2.0, 1.0] == pytest.approx([60.0] * 3)


def test_the_optimum_keeps_every_ratio_within_the_stages_reach():
    """teeth 10..20, one stage (span 2), g2s-2 with W = V = 1, box (100, 1): column 1 is (p, ±(1 − p)); its motor
    reduction p and its step (1 − p)/p must lie in [1/2, 2], i.e. 1/2 ≤ p ≤ 2/3 (the penalty), columns 2, 3 are
    1.  The optimum is within reach and no grid point of that range beats it (ratings by float_ratings).
    Catches _penalty's log bound and the cap mutated, and the step compared with another column's entry
    (a_21 / a_23 ≥ 1/2 would force p = 1/2)."""
    r = requirement(box="[100, 1]", speed="[1, 1]", max_speed="1", stages=1, teeth="10..20")
    best = continuous_optimum(pattern_from_name("g2s-2"), r)
    A = np.abs(np.array(best.structure_matrix))
    assert A.max() <= 2 + 1e-9
    assert 0.5 - 1e-3 <= A[1, 0] / A[0, 0] <= 2 + 1e-3
    box = np.array([100.0, 1.0])
    grid = min(float(np.sum(float_ratings(np.array([[p, 1, 0], [s * (1 - p), 0, 1]]), box)))
               for p in np.linspace(0.5, 2 / 3, 101) for s in (1, -1))
    assert best.value <= grid * (1 + 1e-9) and best.value == pytest.approx(grid, rel=2e-3)
    assert best.value == pytest.approx(sum(best.ratings))


# --- continuous_optimum: more patterns, the reach of the stages ---------------------------------------

def test_g2s_1_optimum_against_a_grid_of_the_simplex():
    """g2s-1 (columns [1, 2], [1, 2], [2, 2]), W = (2, 1), V = 60, box (100, 50): on the speed limits columns 1, 2 are
    (V p_j / W1, ±V (1 − p_j) / W2) and column 3 is V / W2; a 39 × 39 grid (step 1/40) of (p1, p2) and both relative signs
    (the ratings by float_ratings, checked against the LP above) bounds the optimum, which lies within 1 % of
    the grid's best.  Catches the layout's rows shifted (g2s-1 read upside down is g3-2, another optimum) and
    the free logits misplaced."""
    r = requirement(speed="[2, 1]", max_speed="60", stages=3)
    best = continuous_optimum(pattern_from_name("g2s-1"), r)
    V, W, box = 60.0, (2.0, 1.0), np.array([100.0, 50.0])
    grid = math.inf
    ps = np.linspace(0, 1, 41)[1:-1]
    for s1, s2 in itertools.product((1, -1), repeat=2):
        for p1, p2 in itertools.product(ps, ps):
            A = np.array([[V * p1 / W[0], V * p2 / W[0], 0], [s1 * V * (1 - p1) / W[1], s2 * V * (1 - p2) / W[1], V / W[1]]])
            grid = min(grid, float(np.sum(float_ratings(A, box))))
    assert best.value <= grid * (1 + 1e-6) and best.value == pytest.approx(grid, rel=1e-2)
    assert best.value == pytest.approx(sum(best.ratings))
    A = np.array(best.structure_matrix)
    assert A[0, 2] == 0 and np.abs(A).T @ W == pytest.approx([V] * 3)


def test_diagonal_pattern_with_two_drives_a_joint_by_hand():
    """g2s2-3 (drives 1, 2 on joint 1, drives 3, 4 on joint 2; no free ratio): each joint is the one-joint case, so
    on the speed limits |a| = V / W_i = (5, 5, 10, 10) for W = (2, 1), V = 10, and the least total is
    2 T1 / 5 + 2 T2 / 10 = 4 + 1 = 5 for the box (10, 5) (module docstring).  Catches the rows of the layout
    shifted and a k > n + 1 rater that does not reach the least total."""
    r = requirement(box="[10, 5]", speed="[2, 1]", max_speed="10", head="dof = 2\ndrives = 4")
    (pattern,) = [p for p in admissible_patterns(2, 4) if p.columns == ((1, 1), (1, 1), (2, 2), (2, 2))]
    best = continuous_optimum(pattern, r)
    assert np.abs(best.structure_matrix) == pytest.approx(np.array([[5.0, 5, 0, 0], [0, 0, 10, 10]]))
    assert best.value == pytest.approx(5.0) and sum(best.ratings) == pytest.approx(5.0)


def test_k_above_n_plus_1_optimum_ratings_are_the_least_at_its_matrix(objective="total"):
    """g2s2-2 (k = 4): the optimum's ratings at its own A reach the corner LP's least total over every sense, and its
    value is their sum.  Catches the search rating with another objective than the one asked, where they differ
    at A.  (The max objective takes 3 s here, its HiGHS programme per sense and step: left to the slow tests.)"""
    r = requirement(box="[10, 5]", speed="[1, 3]", max_speed="10", head="dof = 2\ndrives = 4")
    (pattern,) = [p for p in admissible_patterns(2, 4) if p.columns == ((1, 2), (1, 1), (2, 2), (2, 2))]
    best = continuous_optimum(pattern, r, objective=objective)
    A = np.array(best.structure_matrix)
    assert reduce(best.ratings, objective) == pytest.approx(best_over_senses(A, [10.0, 5.0], objective), rel=1e-6)
    assert best.value == pytest.approx(reduce(best.ratings, objective))


def _least_total_over_column_1(speeds, others, reach, ps):
    """The least float total rating (box [100, 50]) of g2s-2 over a grid of its column 1 = (V1 p, ±V2 (1 − p)),
    columns 2 and 3 fixed at ``others``, keeping the points whose two entries and their step lie in
    [1/reach, reach] (what one stage of the teeth range reaches)."""
    box, least = np.array([100.0, 50.0]), math.inf
    for p in ps:
        a, b = speeds[0] * p, speeds[1] * (1 - p)
        if all(1 / reach <= x <= reach for x in (a, b, b / a)):
            for s in (1, -1):
                A = np.array([[a, others[0], 0], [s * b, 0, others[1]]])
                least = min(least, float(np.sum(float_ratings(A, box))))
    return least


def test_a_split_column_within_reach_is_not_penalised():
    """teeth 10..20, one stage (every ratio within [1/2, 2]); g2s-2 with W = (1, 1), V = 3: columns 2, 3 are capped at
    the reduction 2, column 1 is (3p, ±3(1 − p)).  A grid over p of the columns within reach (both entries and
    their ratio in [1/2, 2], ratings by float_ratings) bounds the optimum, whose value is its ratings' sum (no
    penalty).  Catches the step ratio taken as a product (1.5 · 1.5 > 2 would be penalised) and penalties on
    pairs of entries of different columns."""
    r = requirement(box="[100, 50]", speed="[1, 1]", max_speed="3", stages=1, teeth="10..20")
    best = continuous_optimum(pattern_from_name("g2s-2"), r)
    grid = _least_total_over_column_1((3, 3), (2, 2), 2, np.linspace(0.01, 0.99, 197))
    assert best.value <= grid * (1 + 1e-9) and best.value == pytest.approx(grid, rel=2e-3)
    assert best.value == pytest.approx(sum(best.ratings))


@pytest.mark.parametrize("logit", [800.0, -800.0])
def test_far_logits_keep_the_matrix_on_the_speed_limit(logit):
    """Nelder–Mead may wander to huge logits: A must stay finite, on the speed limits Σ_i |a_ij| W_i = V, with every
    non-zero of the pattern non-zero (the softmax saturated, not overflowed to nan nor underflowed to 0).
    Catches the clipping of the logits dropped on either side."""
    from synthesis.design.optimum import _Layout, _matrix
    pattern = pattern_from_name("g2s-2")
    W = np.array([2.0, 1.0])
    A = _matrix(_Layout.of(pattern), (2, 3), 60.0, W, np.ones(4), np.array([logit]))
    assert np.isfinite(A).all() and np.abs(A).T @ W == pytest.approx([60.0] * 3)
    assert (A != 0).sum() == pattern.nonzeros


def test_the_search_emits_no_warnings_and_returns_its_own_pattern_and_signs():
    """continuous_optimum raises no warning (an unknown Nelder–Mead option would print an OptimizeWarning to every
    user), and the Optimum names the pattern searched and, per column, the signs of its A's entries.  Catches
    the options' keys misspelt and the pattern or signs left out."""
    import warnings
    pattern = pattern_from_name("g2s-2")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        best = continuous_optimum(pattern, requirement(speed="[2, 1]", max_speed="60", stages=3))
    A = np.array(best.structure_matrix)
    assert best.pattern == pattern
    assert best.signs == tuple(tuple(int(np.sign(A[i - 1, j])) for i in range(s, e + 1)) for j, (s, e) in enumerate(pattern.columns))


def test_entries_of_different_columns_are_not_compared():
    """teeth 10..40, one stage (ratios within [1/4, 4]); g2s-2 with W = (1, 5), V = 2: column 2 is V / W1 = 2 and
    column 3 is V / W2 = 0.4, both reachable although 0.4 / 2 = 1/5 is not a reachable ratio — they are not
    stages of one train.  The optimum's value is its ratings' sum (no penalty) and no grid point of column 1
    within reach (entries and their step in [1/4, 4]) beats it.  Catches steps paired across columns."""
    r = requirement(box="[100, 50]", speed="[1, 5]", max_speed="2", stages=1, teeth="10..40")
    best = continuous_optimum(pattern_from_name("g2s-2"), r)
    grid = _least_total_over_column_1((2, 0.4), (2, 0.4), 4, np.linspace(0.005, 0.995, 199))
    assert best.value == pytest.approx(sum(best.ratings))
    assert best.value <= grid * (1 + 1e-9) and best.value == pytest.approx(grid, rel=2e-3)
