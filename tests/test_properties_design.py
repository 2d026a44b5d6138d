"""Hypothesis properties of the design search against an exhaustive grid written here (issue 26 part 3).

1 DOF, two drives (pattern g2-1): each drive's line is a reduction |a_j| made
of at most ``max_stages`` stages z_out/z_in with teeth in the requirement's
range.  By hand (n = 1, k = 2, drives of opposite senses after Eq. 17) the
domain is −|a_2| ξ̂_2 ≤ τ ≤ |a_1| ξ̂_1, so the least ratings for |τ| ≤ T are
ξ̂_j = T / |a_j|, and the motor speed is |a_j| W ≤ V.  The grid enumerates
every reachable reduction; its best train uses r* = the largest reachable
r with r W ≤ V on both drives.

The search realises the continuous optimum scaled by 1 − δ within the
absolute tolerance δV/W (synthesis.design.rank), so no train the grid finds
may beat a reported one by more than that margin: each reported rating is
at most T / ((1 − δ) r* − δ V / W).  2 DOF, three drives: the continuous
optimum is compared with a grid over the speed-limit simplex rated by an LP
written here (box corners inside {Aξ : 0 ≤ ξ ≤ ξ̂} for some motor senses).
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import linprog

from synthesis.design import continuous_optimum, requirement_from_text, search_designs
from synthesis.design.rank import DELTA, OBJECTIVES, Rejection
from synthesis.patterns import pattern_from_name

KEYS = {"total": lambda d: float(d.total), "max": lambda d: float(d.largest),
        "mass": lambda d: d.gearbox_mass, "wheels": lambda d: d.gears}


def one_dof(T: int, W: int, V: int, top: int, stages: int):
    return requirement_from_text(f'dof = 1\n[requirements]\nbox = [{T}]\njoint_speed = [{W}]\n[motor]\n'
                                 f'max_speed = {V}\n[gears]\nteeth = "10..{top}"\nmax_stages = {stages}')


def reachable(top: int, stages: int) -> set[Fraction]:
    """Every |reduction| of 1 .. ``stages`` stages z_out / z_in with teeth in 10..top (the grid)."""
    one = {Fraction(b, a) for a in range(10, top + 1) for b in range(10, top + 1)}
    out = set(one)
    for _ in range(stages - 1):
        out |= {x * y for x in out for y in one}
    return out


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(T=st.integers(1, 100), W=st.integers(1, 3), V=st.integers(4, 60), top=st.integers(15, 40),
       stages=st.integers(1, 2), objective=st.sampled_from(OBJECTIVES))
@pytest.mark.slow
def test_no_grid_train_beats_the_reported_one(T, W, V, top, stages, objective):
    """1 DOF: the reported designs are buildable, exact, and within the search's margin of the grid's best.

    Would catch: ratings that are not T/|a_j| (a wrong exact recomputation),
    a reduction no train of the allowed stages gives, a motor over its speed
    limit, a search that reports a train far from the best one (or rejects
    the pattern although the grid finds a buildable train), and a final
    ranking that ignores the objective (the ``--objective max`` survivor of
    issue 26): the first design must be least in its objective.
    """
    grid = reachable(top, stages)
    best = max((r for r in grid if r * W <= V), default=None)
    designs, rejected = search_designs(one_dof(T, W, V, top, stages), objective=objective)
    bound = (1 - DELTA) * sympy.Rational(best.numerator, best.denominator) - DELTA * sympy.Rational(V, W) if best else 0
    if not designs:
        assert rejected and isinstance(rejected[0], Rejection)
        assert bound <= 0 or "no train" not in rejected[0].reason, \
            f"rejected, yet the grid builds |a| = {best} (motor at {best * W} of {V} rad/s): {rejected[0].reason}"
        return
    for d in designs:
        a = [abs(x) for x in d.structure_matrix]
        assert all(Fraction(int(x.p), int(x.q)) in grid for x in a), a
        assert list(d.actuator_limits) == [sympy.Rational(T) / x for x in a]
        assert all(x * W <= V for x in a) and list(d.motor_speeds) == [x * W for x in a]
        if bound > 0:
            assert all(x <= T / bound for x in d.actuator_limits), (d.actuator_limits, best)
    key = KEYS[objective]
    assert key(designs[0]) == min(key(d) for d in designs)


# --------------------------------------------------------------------------
# 2 DOF: the continuous optimum against a grid rated by an LP written here


def lp_ratings(A: np.ndarray, box: np.ndarray, objective: str) -> float:
    """The least Σ ξ̂ (or max ξ̂) such that every box corner is Aσξ with 0 ≤ ξ ≤ ξ̂, over the senses σ (σ_1 = 1).

    The zonotope is convex, so holding the corners is holding the box.
    Variables: ξ̂ (k), then ξ^(v) (k per corner), then t (the max objective).
    For k = n + 1 the senses whose null vector has entries of both strict
    signs are not solved: by Gordan's theorem no ξ > 0 has Aσξ = 0, so
    {Aσξ : ξ ≥ 0} is not all of R^n and misses some corner (the LP is infeasible).
    """
    n, k = A.shape
    corners = list(itertools.product(*[(-t, t) for t in box]))
    m = len(corners)
    best = np.inf
    for flips in itertools.product((1, -1), repeat=k - 1):
        As = A * np.array((1,) + flips)
        if k == n + 1 and _null_vector_changes_sign(As):
            continue
        size = k + m * k + 1
        eq = np.zeros((m * n, size))
        ub = []
        for v in range(m):
            eq[v * n:(v + 1) * n, k + v * k:k + (v + 1) * k] = As
            for j in range(k):  # ξ^(v)_j ≤ ξ̂_j
                row = np.zeros(size)
                row[k + v * k + j], row[j] = 1, -1
                ub.append(row)
        for j in range(k):  # ξ̂_j ≤ t
            row = np.zeros(size)
            row[j], row[-1] = 1, -1
            ub.append(row)
        cost = np.r_[np.ones(k), np.zeros(m * k), 0.0] if objective == "total" else np.r_[np.zeros(size - 1), 1.0]
        res = linprog(cost, A_ub=np.array(ub), b_ub=np.zeros(len(ub)), A_eq=eq,
                      b_eq=np.concatenate([np.array(c) for c in corners]), bounds=[(0, None)] * size, method="highs")
        if res.status == 0:
            best = min(best, res.fun)
    return best


def _null_vector_changes_sign(A: np.ndarray) -> bool:
    """An n × (n + 1) A's null vector μ_j = (−1)^j det(A without column j) has a clearly positive and a clearly negative entry."""
    k = A.shape[1]
    mu = np.array([(-1) ** j * np.linalg.det(np.delete(A, j, axis=1)) for j in range(k)])
    tol = 1e-9 * np.max(np.abs(mu))
    return bool(mu.max() > tol and mu.min() < -tol)


def speed_limited(pattern, V: float, W: np.ndarray, shares, signs) -> np.ndarray:
    """A with column j on its speed limit: |a_ij| W_i = V p_ij, p the column's shares, signs per entry."""
    A = np.zeros((pattern.dof, pattern.drives))
    for j, ((s, e), p, g) in enumerate(zip(pattern.columns, shares, signs)):
        for i, pi, gi in zip(range(s - 1, e), p, g):
            A[i, j] = gi * V * pi / W[i]
    return A


def column_grid(rows: int, steps: int):
    """The shares of a column meeting ``rows`` joints on a grid of the simplex (steps per unit), all positive."""
    if rows == 1:
        return [(1.0,)]
    return [tuple(c / steps for c in combo) for combo in itertools.product(range(1, steps), repeat=rows)
            if sum(combo) == steps]


@pytest.mark.slow
@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(name=st.sampled_from(["g3-2", "g2s-1", "g2s-2"]), box=st.tuples(st.integers(10, 100), st.integers(10, 100)),
       W=st.tuples(st.integers(1, 3), st.integers(1, 3)), objective=st.sampled_from(["total", "max"]))
def test_continuous_optimum_is_no_worse_than_a_grid(name, box, W, objective):
    """2 DOF: no A on the speed limits that a grid of shares × signs finds rates better than the continuous optimum.

    Rated by the corner LP above (no facet formula shared with the code).
    Would catch: a search stuck in a worse sign class, a rating formula
    that is too optimistic at the optimum (the LP then rates the optimum's
    own A higher than reported), and a search that ignores the objective.
    """
    pattern = pattern_from_name(name)
    text = (f'dof = 2\n[requirements]\nbox = [{box[0]}, {box[1]}]\njoint_speed = [{W[0]}, {W[1]}]\n'
            '[motor]\nmax_speed = 50\n[gears]\nteeth = "10..100"\nmax_stages = 2')
    optimum = continuous_optimum(pattern, requirement_from_text(text), objective=objective)
    Wf, boxf = np.array(W, dtype=float), np.array(box, dtype=float)
    assert lp_ratings(np.array(optimum.structure_matrix), boxf, objective) == pytest.approx(optimum.value, rel=1e-6)
    grids = [column_grid(e - s + 1, 8) for s, e in pattern.columns]
    signs = [[(1,) + g for g in itertools.product((1, -1), repeat=e - s)] for s, e in pattern.columns]
    grid_best = min(lp_ratings(speed_limited(pattern, 50.0, Wf, shares, sg), boxf, objective)
                    for shares in itertools.product(*grids) for sg in itertools.product(*signs))
    assert optimum.value <= grid_best * (1 + 1e-6), (optimum.value, grid_best)


def test_an_unreachable_reduction_names_the_reachable_range():
    """The tolerance search's reason states the range of one stage as 2/3 to 3/2 (it printed "1/3/2")."""
    from synthesis.gears import parse_teeth, realise

    found = realise(pattern_from_name("g2-1"), [[sympy.Rational(-98, 25), sympy.Rational(98, 25)]],
                    parse_teeth("10..15"), max_stages=1, tolerance=sympy.Rational(1, 10), limit=2)
    assert not found.solutions and "ratios from 2/3 to 3/2 only" in found.reason, found.reason
