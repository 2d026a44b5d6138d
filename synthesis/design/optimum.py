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
up to row flips.  The end-effector form (:mod:`synthesis.design.performance`)
keeps only the column flips of drives 2..k: gravity and the velocity term
are not even in τ_i, and Eq. 17 keeps drive 1's sense, so that A and −A
differ; there drive 1's first entry takes both signs and no row flip is
identified.  Each sign class is optimised over the simplex by
Nelder–Mead from several starts (softmax coordinates).  A component ratio
beyond (largest/smallest tooth)^max_stages is penalised, since no train
reaches it.

Ratings in floats, for the search only: for k = n + 1 the closed form of
Eq. 25 for a box, ξ̂_j = max_{i≠j} Σ_l |c_l| T_l / |c·A_j| with c ⊥ the
columns other than i, j; for k > n + 1 the linear programme of DESIGN.md §5
(scipy HiGHS); for the end-effector form Eq. 26–44 at the pose or over the
grid (:class:`~synthesis.design.performance.FloatRater`).  The scaling
argument holds there too: every term of Eq. 38, 44 and 30 is positively
homogeneous of degree 1 in the facet weights w = c/(c·A_j).  The designs reported are recomputed exactly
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

import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, minimize

from ..patterns import Pattern
from .performance import float_rater
from .requirement import Requirement, speed_span

__all__ = ["Optimum", "float_ratings", "requirement_ratings", "column_directions", "continuous_optimum"]

#: Random points that screen each sign class; the best classes are then searched by Nelder–Mead.
SCREEN = 24
#: Sign classes searched, and Nelder–Mead starts in each (the best screened points).
CLASSES, STARTS = 3, 2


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


@functools.cache
def _pairs(k: int) -> tuple:
    """Per facet pair (i, j): the drives i, j and the other columns, as index arrays."""
    pairs = list(itertools.combinations(range(k), 2))
    others = np.array([[s for s in range(k) if s not in p] for p in pairs], dtype=int).reshape(len(pairs), k - 2)
    return np.array(pairs, dtype=int), others


def _normals(A: np.ndarray, others: np.ndarray) -> np.ndarray:
    """The cofactor normal c ⊥ the columns ``others[p]`` of A, one row per facet pair p."""
    n = A.shape[0]
    if n == 1:
        return np.ones((len(others), 1))
    if n == 2:
        col = A[:, others[:, 0]]
        return np.stack([col[1], -col[0]], axis=1)
    if n == 3:
        (a1, a2, a3), (b1, b2, b3) = A[:, others[:, 0]], A[:, others[:, 1]]
        return np.stack([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1], axis=1)
    return np.array([_normal(A[:, row]) for row in others])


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
        pairs, others = _pairs(k)  # the facet pair omitting drives i and j bounds both
        C = _normals(A, others)
        need = np.abs(C) @ box
        out = np.zeros(k)
        for side in (0, 1):
            along = np.abs(np.einsum("pr,rp->p", C, A[:, pairs[:, side]]))
            ratio = np.where(along > 1e-12 * (1 + need), need / np.maximum(along, 1e-300), math.inf)
            np.maximum.at(out, pairs[:, side], ratio)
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


def requirement_ratings(requirement: Requirement, objective: str = "total"):
    """The float ratings of the requirement as a function of A: the box's (:func:`float_ratings`) or Eq. 26–44's.

    >>> from synthesis.design.requirement import requirement_from_text
    >>> r = requirement_from_text('dof = 2\\n[requirements]\\nbox = [100, 50]\\njoint_speed = [1, 1]\\n'
    ...                           '[motor]\\nmax_speed = 50\\n[gears]\\nteeth = "10..100"\\nmax_stages = 2')
    >>> np.round(requirement_ratings(r)(np.array([[40.96, -40.96, 0], [5.12, 0, -24]])), 6)
    array([ 9.765625, 12.207031,  2.604167])
    """
    if requirement.performance is not None:
        return float_rater(requirement.performance)
    box = np.array([float(t) for t in requirement.box])
    return functools.partial(float_ratings, box=box, objective=objective)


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
    if requirement.performance is not None:  # no row flips; drive 1 both ways (A and −A differ)
        choices[0] += [tuple(-g for g in col) for col in choices[0]]
        return [tuple(signs) for signs in itertools.product(*choices)]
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


@dataclass(frozen=True)
class _Layout:
    """The non-zeros of a pattern as index arrays: rows, columns, the logit of each, first entries and steps."""

    rows: np.ndarray
    cols: np.ndarray
    free: np.ndarray
    firsts: np.ndarray
    steps: np.ndarray

    @classmethod
    def of(cls, pattern: Pattern) -> "_Layout":
        rows, cols, free, firsts, steps = [], [], [], [], []
        for j, (s, e) in enumerate(pattern.columns):
            for i in range(s, e + 1):
                (firsts if i == s else free).append(len(rows))
                if i > s:
                    steps.append((len(rows) - 1, len(rows)))
                rows.append(i - 1)
                cols.append(j)
        return cls(np.array(rows), np.array(cols), np.array(free, dtype=int), np.array(firsts, dtype=int),
                   np.array(steps, dtype=int).reshape(-1, 2))


def _matrix(layout: _Layout, shape: tuple, V: float, W: np.ndarray, signs: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A on the speed limits: |a_ij| W_i = V p_i with p = softmax(0, x_1, …) per column (the first logit 0)."""
    logits = np.zeros(len(layout.rows))
    logits[layout.free] = np.clip(x, -60, 60)
    e = np.exp(logits)
    p = e / np.bincount(layout.cols, e)[layout.cols]
    A = np.zeros(shape)
    A[layout.rows, layout.cols] = signs * V * p / W[layout.rows]
    return A


def _penalty(layout: _Layout, A: np.ndarray, span: float) -> float:
    """How far the reductions and step ratios go beyond what the allowed stages reach (in log units)."""
    a = np.abs(A[layout.rows, layout.cols])
    ratios = np.concatenate([a[layout.firsts], a[layout.steps[:, 1]] / a[layout.steps[:, 0]]])
    return float(np.sum(np.maximum(0.0, np.abs(np.log(ratios)) - math.log(span))))


def continuous_optimum(pattern: Pattern, requirement: Requirement, *, objective: str = "total") -> Optimum:
    """The best A of ``pattern`` on the speed limits: sign classes screened, the best searched by Nelder–Mead.

    Every sign class is evaluated at :data:`SCREEN` points of the simplex
    (its centre and random ones, seeded); the :data:`CLASSES` best classes
    are searched by Nelder–Mead from their :data:`STARTS` best points.

    >>> from synthesis.patterns import pattern_from_name
    >>> from synthesis.design.requirement import requirement_from_text
    >>> r = requirement_from_text('dof = 2\\n[requirements]\\nbox = [100, 50]\\njoint_speed = [1, 1]\\n'
    ...                           '[motor]\\nmax_speed = 50\\n[gears]\\nteeth = "10..100"\\nmax_stages = 2')
    >>> best = continuous_optimum(pattern_from_name("g2s-2"), r)
    >>> round(best.value, 3) < 24.577  # the paper's train (Eq. 16) totals 24.577
    True
    """
    rate = requirement_ratings(requirement, objective)
    span = speed_span(requirement)
    dim = sum(e - s for s, e in pattern.columns)
    rng = np.random.default_rng(0)
    reduce = np.sum if objective == "total" else np.max
    layout, shape = _Layout.of(pattern), (pattern.dof, pattern.drives)
    V, W = float(requirement.max_speed), np.array([float(w) for w in requirement.joint_speed])

    def matrix(signs, x):
        return _matrix(layout, shape, V, W, np.array([g for col in signs for g in col], dtype=float), x)

    def cost(x, signs):
        A = matrix(signs, x)
        value = float(reduce(rate(A)))
        return value * (1 + 10 * _penalty(layout, A, span)) if math.isfinite(value) else 1e300

    points = [np.zeros(dim)] + [rng.normal(0, 1.5, dim) for _ in range(SCREEN - 1)] if dim else [np.zeros(0)]
    screened = sorted((cost(x, signs), n, c, signs, x) for c, signs in enumerate(column_directions(pattern, requirement))
                      for n, x in enumerate(points))
    best, classes = [], []
    for value, _, c, signs, x in screened:
        if c not in classes and len(classes) >= CLASSES or sum(1 for b in best if b[1] == c) >= STARTS:
            continue
        classes += [c] if c not in classes else []
        if dim:
            res = minimize(cost, x, args=(signs,), method="Nelder-Mead",
                           options={"xatol": 1e-4, "fatol": 1e-8, "maxiter": 120 * dim})
            x, value = res.x, float(res.fun)
        best.append((value, c, signs, x))
    value, _, signs, x = min(best, key=lambda b: b[0])
    A = matrix(signs, x)
    return Optimum(pattern, tuple(map(tuple, A.tolist())), tuple(rate(A)), value, signs)
