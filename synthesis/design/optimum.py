"""The continuous optimum: the magnitudes and signs of A's non-zero entries for a requirement.

For a joint-torque box |τ_i| ≤ T_i, joint speeds |θ̇_i| ≤ W_i and a motor
speed limit V, choose A (the pattern's non-zeros) to minimise the total (or
the largest) Eq. 25 rating subject to the worst motor speed
Σ_i |a_ij| W_i ≤ V for every drive j (φ̇ = Aᵀθ̇, Eq. 4–5).

**The optimum saturates every speed limit.**  Scaling column j by t > 0
maps the available domain {Aξ : 0 ≤ ξ ≤ ξ̂} onto the one with ξ̂_j / t, so
the least ratings for the scaled A are those of A with ξ̂_j divided by t,
and the others unchanged.  (For k = n + 1 this is visible in Eq. 25: the
normal c of a facet of drive j is orthogonal to other columns only, and
w = c / (c·A_j).)  Both objectives grow with each ξ̂_j, so every column is
scaled up to Σ_i |a_ij| W_i = V, and only the *direction* of each column
is left to choose: a point of the simplex p (|a_ij| W_i = V p_i) and the
relative signs of its entries.

Two symmetries of a box requirement reduce the signs: flipping a motor's
sense (a column, Eq. 17) and flipping a joint's sense (a row) leave every
rating unchanged.  So each column's first entry gets the sign a motor
reduction of the allowed stages reaches most easily (positive for an even
``max_stages``, negative for an odd one), and the relative signs are taken
up to row flips.  Each sign class is optimised over the simplex by
Nelder–Mead from several starts (softmax coordinates).  A component ratio
beyond (largest/smallest tooth)^max_stages is penalised, since no train
reaches it.

Ratings in floats, for the search only: for k = n + 1 the closed form of
Eq. 25 for a box, ξ̂_j = max_{i≠j} Σ_l |c_l| T_l / |c·A_j| with c ⊥ the
columns other than i, j; for k > n + 1 the linear programme of DESIGN.md §5
(scipy HiGHS).  The designs reported are recomputed exactly
(:mod:`synthesis.design.rank`).

References
----------
.. [1] Chang & Tsai 1993: Eq. 4–5 (φ = Bθ, A = Bᵀ), Eq. 17 (motor senses),
   Eq. 23–25 (facets and the decoupled sizing).

See Also
--------
synthesis.design.rank : realises the optimum and recomputes it exactly.
synthesis.sizing.size_actuators : the exact Eq. 25 and its linear programme.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, minimize

from ..patterns import Pattern
from .requirement import Requirement, speed_span

__all__ = ["Optimum", "float_ratings", "column_directions", "continuous_optimum"]

#: Starts of the Nelder–Mead search per sign class (the first is the simplex centre).
STARTS = 3


@dataclass(frozen=True)
class Optimum:
    """The continuous optimum of one pattern: A in floats, its ratings and objective value.

    ``signs`` holds, per column, the signs of its entries (rows s..e).
    """

    pattern: Pattern
    structure_matrix: tuple
    ratings: tuple
    value: float
    signs: tuple


def _normal(M: np.ndarray) -> np.ndarray:
    """The cofactor normal of the n × (n−1) matrix M: c_r = (−1)^r det(M without row r)."""
    n = M.shape[0]
    if n == 1:
        return np.ones(1)
    if n == 2:
        return np.array([M[1, 0], -M[0, 0]])
    if n == 3:
        return np.cross(M[:, 0], M[:, 1])
    return np.array([(-1) ** r * np.linalg.det(np.delete(M, r, axis=0)) for r in range(n)])


def float_ratings(A: np.ndarray, box: np.ndarray, objective: str = "total") -> np.ndarray:
    """The least ratings ξ̂ for the box in floats (Eq. 25 for k = n + 1, else the LP); inf when none load.

    For k = n + 1 the motor senses are those of Eq. 17 (the closed form does
    not depend on column signs); for k > n + 1 the LP is solved for every
    choice of senses (drive 1 kept) and the best is taken.

    >>> A = np.array([[40.96, -40.96, 0], [5.12, 0, -24]])
    >>> np.round(float_ratings(A, np.array([100.0, 50.0])), 6)
    array([ 9.765625, 12.207031,  2.604167])
    """
    n, k = A.shape
    if k == n + 1:
        out = np.zeros(k)
        for i, j in itertools.combinations(range(k), 2):  # the facet pair omitting drives i and j bounds both
            c = _normal(A[:, [s for s in range(k) if s not in (i, j)]])
            need = abs(c) @ box
            for d in (i, j):
                along = abs(c @ A[:, d])
                out[d] = max(out[d], math.inf if along < 1e-12 * (1 + need) else need / along)
        return out
    reduce = np.sum if objective == "total" else np.max
    tries = [_programme(A * np.array((1.0,) + senses), box, objective)
             for senses in itertools.product((1.0, -1.0), repeat=k - 1)]  # the motor senses (Eq. 17 for k > n + 1)
    return min(tries, key=lambda r: float(reduce(r)))


def _programme(A: np.ndarray, box: np.ndarray, objective: str) -> np.ndarray:
    """min Σξ̂ (or max ξ̂) with, per box corner τ_v, some 0 ≤ ξ_v ≤ ξ̂ and A ξ_v = τ_v."""
    n, k = A.shape
    corners = [np.array(s) * box for s in itertools.product((-1.0, 1.0), repeat=n)]
    size = k * (1 + len(corners)) + 1  # ξ̂, ξ_v for each corner, t (the largest)
    eq_rows, eq_rhs, ub_rows = [], [], []
    for v, tau in enumerate(corners):
        base = k * (1 + v)
        for r in range(n):
            row = np.zeros(size)
            row[base:base + k] = A[r]
            eq_rows.append(row)
            eq_rhs.append(tau[r])
        for j in range(k):
            row = np.zeros(size)
            row[base + j], row[j] = 1.0, -1.0
            ub_rows.append(row)
    for j in range(k):
        row = np.zeros(size)
        row[j], row[-1] = 1.0, -1.0
        ub_rows.append(row)
    cost = np.zeros(size)
    cost[:k] = 1.0 if objective == "total" else 1e-6
    cost[-1] = 0.0 if objective == "total" else 1.0
    res = linprog(cost, A_ub=np.array(ub_rows), b_ub=np.zeros(len(ub_rows)), A_eq=np.array(eq_rows),
                  b_eq=np.array(eq_rhs), bounds=[(0, None)] * size, method="highs")
    return res.x[:k] if res.status == 0 else np.full(k, math.inf)


def _first_sign(requirement: Requirement) -> int:
    return -1 if requirement.max_stages % 2 else 1


def column_directions(pattern: Pattern, requirement: Requirement) -> list[tuple]:
    """The sign classes: per column the signs of its entries, one representative per row-flip orbit.

    >>> from synthesis.patterns import pattern_from_name
    >>> from synthesis.design.requirement import requirement_from_text
    >>> r = requirement_from_text('dof = 2\\n[requirements]\\nbox = [1, 1]\\njoint_speed = [1, 1]\\n'
    ...                           '[motor]\\nmax_speed = 10\\n[gears]\\nteeth = "10..100"\\nmax_stages = 2')
    >>> column_directions(pattern_from_name("g2s-2"), r)
    [((1, -1), (1,), (1,))]
    """
    first = _first_sign(requirement)
    choices = [[(first,) + rest for rest in itertools.product((-1, 1), repeat=e - s)] for s, e in pattern.columns]
    seen, out = set(), []
    for signs in itertools.product(*choices):
        orbit = set()
        for flips in itertools.product((-1, 1), repeat=pattern.dof):
            flipped = [[flips[i - 1] * g for i, g in zip(range(s, e + 1), col)] for (s, e), col in zip(pattern.columns, signs)]
            orbit.add(tuple(tuple(first * col[0] * g for g in col) for col in flipped))
        if not orbit & seen:
            seen |= orbit
            out.append(min(orbit))
    return out


def _matrix(pattern: Pattern, requirement: Requirement, signs: tuple, x: np.ndarray) -> np.ndarray:
    """A on the speed limits: |a_ij| W_i = V p_i with p = softmax(0, x_1, …) per column."""
    n, k = pattern.dof, pattern.drives
    A = np.zeros((n, k))
    V = float(requirement.max_speed)
    W = [float(w) for w in requirement.joint_speed]
    at = 0
    for j, ((s, e), col) in enumerate(zip(pattern.columns, signs)):
        logits = np.concatenate(([0.0], x[at:at + e - s]))
        at += e - s
        p = np.exp(logits - logits.max())
        p /= p.sum()
        for i, g, share in zip(range(s, e + 1), col, p):
            A[i - 1, j] = g * V * share / W[i - 1]
    return A


def _penalty(pattern: Pattern, A: np.ndarray, span: float) -> float:
    """How far the reductions and step ratios go beyond what the allowed stages reach (in log units)."""
    out = 0.0
    for j, (s, e) in enumerate(pattern.columns):
        ratios = [abs(A[s - 1, j])] + [abs(A[m, j] / A[m - 1, j]) for m in range(s, e)]
        out += sum(max(0.0, abs(math.log(r)) - math.log(span)) for r in ratios)
    return out


def continuous_optimum(pattern: Pattern, requirement: Requirement, *, objective: str = "total") -> Optimum:
    """The best A of ``pattern`` on the speed limits, over every sign class and several starts.

    >>> from synthesis.patterns import pattern_from_name
    >>> from synthesis.design.requirement import requirement_from_text
    >>> r = requirement_from_text('dof = 2\\n[requirements]\\nbox = [100, 50]\\njoint_speed = [1, 1]\\n'
    ...                           '[motor]\\nmax_speed = 50\\n[gears]\\nteeth = "10..100"\\nmax_stages = 2')
    >>> best = continuous_optimum(pattern_from_name("g2s-2"), r)
    >>> round(best.value, 3) < 24.577  # the paper's train (Eq. 16) totals 24.577
    True
    """
    box = np.array([float(t) for t in requirement.box])
    span = speed_span(requirement)
    dim = sum(e - s for s, e in pattern.columns)
    rng = np.random.default_rng(0)
    reduce = np.sum if objective == "total" else np.max

    def cost(x, signs):
        A = _matrix(pattern, requirement, signs, x)
        value = float(reduce(float_ratings(A, box, objective)))
        return value * (1 + 10 * _penalty(pattern, A, span)) if math.isfinite(value) else 1e300

    best = None
    for signs in column_directions(pattern, requirement):
        starts = [np.zeros(dim)] + [rng.normal(0, 1.5, dim) for _ in range(STARTS - 1)] if dim else [np.zeros(0)]
        for x0 in starts:
            if dim:
                res = minimize(cost, x0, args=(signs,), method="Nelder-Mead",
                               options={"xatol": 1e-5, "fatol": 1e-8, "maxiter": 300 * dim})
                x, value = res.x, float(res.fun)
            else:
                x, value = x0, cost(x0, signs)
            if best is None or value < best[0]:
                best = (value, signs, x)
    value, signs, x = best
    A = _matrix(pattern, requirement, signs, x)
    return Optimum(pattern, tuple(map(tuple, A.tolist())), tuple(float_ratings(A, box, objective)), value, signs)
