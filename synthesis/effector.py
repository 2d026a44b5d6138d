"""Actuator sizing from end-effector performance (Sec. 6, Eq. 26–44).

Eq. 13 in Eq. 25 gives, for each of the n bounds of drive j (the facet that
omits drives i and j, weights w = c/(c·A_j)):

    ξ̂_j ≥ Fᵀα + vᵀHv + g,   F = Σ w_i G_i,  H = Σ w_i P_i,  g = Σ w_i f_i   (Eq. 27–30)

and over the ellipsoids αᵀW_aα = a_s², vᵀW_v v = v_s² (Eq. 14) the three terms
are largest at (DESIGN.md §6)

    a_s √(Fᵀ W_a⁻¹ F)                (Eq. 38)
    v_s² λ_max(W_v⁻¹ (H + Hᵀ)/2)     (Eq. 44)
    g                                 (Eq. 30)

The rating of drive j is the largest sum over its n facets; the facet that
gives it *binds*.  A negative largest sum means that the drive never loads at
the least bias (its torque stays at ξ_min = 0), so its limit is 0.

Two routes, chosen by the pose (:func:`synthesis.dynamics.terms_at_pose`):

exact
    at an algebraic pose (multiples of π) the terms are exact (sympy) with a
    float beside them; an irrational square root or eigenvalue is kept as its
    exact expression (a radical or a ``CRootOf``).  A 3 × 3 eigenvalue problem
    whose entries are not rational numbers has no exact form here and carries
    only its float.
numeric
    at any other pose (0.5 rad) Eq. 13 is evaluated in floats by the arm's
    compiled model and Eq. 38 and 44 in floats too (the square root directly,
    the largest eigenvalue by ``scipy.linalg.eigh``); every exact value is ``None``.

References
----------
Chang & Tsai 1993, Sec. 6: Eq. 13 (end-effector dynamics), Eq. 14 (the
ellipsoids), Eq. 25–30 (the bounds of a drive), Eq. 38 and Eq. 44 (their
largest terms).

See Also
--------
synthesis.dynamics : Eq. 13 at a pose (the previous stage).
synthesis.sizing : Eq. 25, the bounds of each drive (``drive_bounds``).
synthesis.statics : the sign normalisation of Eq. 17.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import sympy

from .dynamics import Arm, EffectorTerms, terms_at_pose
from .ellipsoid import (
    MatrixLike,
    Number,
    Term,
    acceleration_term,
    exact_term,
    float_facet_terms,
    magnitude,
    tidy,
    velocity_term,
    weight_matrix,
)
from .io import InputError, exact_rows, exact_str, latex
from .sizing import DriveBound, drive_bounds
from .analysis import Analysis, analyze
from .render.templates import render
from .workspace import WorkspaceRatings, flipped_note, requirements_dict, workspace_ratings

__all__ = [
    "Term",
    "FacetRating",
    "DriveRating",
    "Ratings",
    "weight_matrix",
    "acceleration_term",
    "velocity_term",
    "end_effector_ratings",
    "workspace_ratings",
    "rate_drives",
    "derivation_latex",
]


def _data(x: object) -> object:
    """A facet's F, H or g for JSON: exact strings, or floats on the numeric route."""
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (float, np.floating)):
        return float(x)
    if isinstance(x, sympy.MatrixBase):
        return exact_rows(x) if x.cols > 1 else [exact_str(e) for e in x]
    return exact_str(x)


def _latex_value(x: object) -> str:
    """LaTeX of an exact value or matrix, or of floats to 6 digits."""
    if isinstance(x, np.ndarray):
        x = sympy.Matrix(x if x.ndim > 1 else x.reshape(-1, 1))
        return latex(x.applyfunc(lambda e: sympy.Float(e, 6)))
    if isinstance(x, (float, np.floating)):
        return f"{x:.6g}"
    return latex(x)


@dataclass(frozen=True)
class FacetRating:
    """One bound of drive j (Eq. 27): the facet omitting drives ``other`` and ``drive``.

    ``F``, ``H``, ``g`` are Eq. 28–30 (exact, or floats on the numeric
    route); ``acceleration``, ``velocity`` and ``gravity`` the largest terms
    of Eq. 38, 44 and 30; ``total`` their sum.
    """

    drive: int
    other: int
    weights: sympy.ImmutableMatrix
    F: sympy.ImmutableMatrix | np.ndarray
    H: sympy.ImmutableMatrix | np.ndarray
    g: sympy.Expr | float
    acceleration: Term
    velocity: Term
    gravity: Term
    total: Term

    def to_dict(self) -> dict:
        """The facet's JSON entry (layout in :meth:`Ratings.to_dict`)."""
        return {
            "omits": [self.other, self.drive],
            "weights": [exact_str(x) for x in self.weights],
            "F": _data(self.F),
            "H": _data(self.H),
            "g": _data(self.g),
            "acceleration": self.acceleration.to_dict(),
            "velocity": self.velocity.to_dict(),
            "gravity": self.gravity.to_dict(),
            "total": self.total.to_dict(),
        }


@dataclass(frozen=True)
class DriveRating:
    """The rating ξ̂_j of one drive: the largest total over its facets."""

    drive: int
    facets: tuple

    @property
    def binding(self) -> FacetRating:
        """The facet with the largest total (the first of equals)."""
        return max(self.facets, key=lambda f: f.total.value)

    @property
    def rating(self) -> Term:
        """The largest Eq. 27 sum over the facets, as computed (it may be negative)."""
        return self.binding.total

    @property
    def loads(self) -> bool:
        """Whether the drive is ever loaded: the largest sum is positive."""
        return self.rating.value > 0

    @property
    def limit(self) -> Term:
        """The actuator limit to install: the rating, or 0 (the least bias) when the drive never loads."""
        if self.loads:
            return self.rating
        return Term(None if self.rating.exact is None else sympy.Integer(0), 0.0)

    def to_dict(self) -> dict:
        """The drive's JSON entry (layout in :meth:`Ratings.to_dict`)."""
        b = self.binding
        return {
            "drive": self.drive,
            "acceleration": b.acceleration.to_dict(),
            "velocity": b.velocity.to_dict(),
            "gravity": b.gravity.to_dict(),
            "total": b.total.to_dict(),
            "binding_facet": {"omits": [b.other, b.drive], "weights": [exact_str(x) for x in b.weights]},
            "facets": [f.to_dict() for f in self.facets],
            "limit": self.limit.to_dict(),
            "loads": self.loads,
        }


@dataclass(frozen=True)
class Ratings:
    """The end-effector sizing of Eq. 26–44 at one pose.

    ``structure_matrix`` is the sign-normalised A (Eq. 17) whose drive senses
    the ratings refer to; ``flipped_drives`` the drives whose sense was
    redefined from the A given.
    """

    structure_matrix: sympy.ImmutableMatrix
    flipped_drives: tuple
    terms: EffectorTerms
    accel: sympy.Expr
    vel: sympy.Expr
    accel_weights: sympy.ImmutableMatrix
    vel_weights: sympy.ImmutableMatrix
    drives: tuple

    @property
    def exact(self) -> bool:
        """True on the exact route, False on the numeric one (every exact value ``None``)."""
        return self.terms.exact

    def to_dict(self) -> dict:
        """The ratings as JSON data.

        Every exact value is a sympy string beside its float, ``null`` when
        there is no exact form (always on the numeric route, which is how the
        route shows)::

            {"pose": {"exact": ["0", "pi/2"], "float": [0.0, 1.5708]},
             "accel": "1", "vel": "1", "weights": {"accel": [["1", "0"], ...], "vel": [...]},
             "structure_matrix": [["1024/25", "-1024/25", "0"], ...], "flipped_drives": [2],
             "drives": [{"drive": 1,
                         "acceleration": {"exact": "...", "float": 0.05}, "velocity": {...},
                         "gravity": {...}, "total": {...},
                         "binding_facet": {"omits": [2, 1], "weights": ["25/1024", "0"]},
                         "facets": [{"omits": [2, 1], "weights": [...], "F": [...], "H": [[...]], "g": "...",
                                     "acceleration": {...}, "velocity": {...}, "gravity": {...},
                                     "total": {...}}, ...],
                         "limit": {...}, "loads": true},
                        ...]}

        The drive-level terms are those of the binding facet and ``total`` is
        their sum, the rating as computed; ``limit`` is the actuator limit to
        install, equal to ``total`` when ``loads``, else 0 (the drive never
        loads at the least bias).  On the numeric route ``F``, ``H`` and ``g``
        are JSON numbers.
        """
        pose = self.terms.pose
        return {
            "pose": {"exact": [exact_str(x) for x in pose], "float": [float(x) for x in pose]},
            **requirements_dict(accel=self.accel, vel=self.vel, W_a=self.accel_weights, W_v=self.vel_weights,
                              A=self.structure_matrix, flipped=self.flipped_drives),
            "drives": [d.to_dict() for d in self.drives],
        }

    def to_text(self) -> str:
        """A table per drive: the three terms of the binding facet, the limit, the facet; exact limits below."""
        pose = ", ".join(exact_str(x) for x in self.terms.pose)
        route = "" if self.exact else " (numeric)"
        lines = [
            f"pose ({pose}) rad{route}; a_s = {exact_str(self.accel)}, v_s = {exact_str(self.vel)}; "
            f"{flipped_note(self.flipped_drives)}",
            f"{'drive':<6} {'Eq. 38':>12} {'Eq. 44':>12} {'Eq. 30':>12} {'rating':>12}  binding facet",
        ]
        for d in self.drives:
            b = d.binding
            terms = " ".join(f"{t.value:>12.6g}" for t in (b.acceleration, b.velocity, b.gravity, d.limit))
            note = "" if d.loads else f"; never loads (largest sum {d.rating.value:.6g})"
            lines.append(f"{d.drive:<6} {terms}  omits drives {min(b.other, b.drive)}, {max(b.other, b.drive)}{note}")
        lines.append("")
        for d in self.drives:
            value = f"{d.rating.value:.12g}" if d.rating.exact is None else exact_str(d.rating.exact)
            if d.loads:
                lines.append(f"xi_hat_{d.drive} = {value}")
            else:
                lines.append(f"xi_hat_{d.drive} = 0: the drive never loads (the largest Eq. 27 sum is {value})")
        return "\n".join(lines) + "\n"

    def to_latex(self, templates: str | None = None) -> str:
        """The derivation as LaTeX: :func:`derivation_latex`."""
        return derivation_latex(self, templates)


def _exact_facet(bound: DriveBound, terms: EffectorTerms, a_s: Number, v_s: Number, W_a: sympy.Matrix, W_v: sympy.Matrix) -> FacetRating:
    w = bound.weights
    n = len(w)
    F = sympy.ImmutableMatrix(sum((w[i] * terms.G[i] for i in range(n)), sympy.zeros(n, 1)).applyfunc(tidy))
    H = sympy.ImmutableMatrix(sum((w[i] * terms.P[i] for i in range(n)), sympy.zeros(n, n)).applyfunc(tidy))
    g = tidy((w.T * terms.f)[0])
    acc, vel, grav = acceleration_term(F, a_s, W_a), velocity_term(H, v_s, W_v), exact_term(g)
    parts = (acc, vel, grav)
    exact = None if any(t.exact is None for t in parts) else tidy(sum(t.exact for t in parts))
    return FacetRating(bound.drive, bound.other, w, F, H, g, acc, vel, grav, Term(exact, sum(t.value for t in parts)))


def _float_facet(bound: DriveBound, terms: EffectorTerms, a_s: Number, v_s: Number, W_a: sympy.Matrix, W_v: sympy.Matrix) -> FacetRating:
    w = np.array(bound.weights, dtype=float).reshape(-1)
    G, P = np.array(terms.G), np.array(terms.P)
    values = float_facet_terms(
        w, G, P, terms.f, a_s=float(a_s), v_s=float(v_s), Wa_inv=np.linalg.inv(np.array(W_a, dtype=float)),
        Wv=np.array(W_v, dtype=float),
    )
    acc, vel, grav = (Term(None, x) for x in values)
    F, H = G.T @ w, np.einsum("i,iab->ab", w, P)
    return FacetRating(bound.drive, bound.other, bound.weights, F, H, grav.value, acc, vel, grav, Term(None, sum(values)))


def end_effector_ratings(
    A: Analysis | MatrixLike, terms: EffectorTerms, accel: Number, vel: Number, *, W_a: MatrixLike | None = None,
    W_v: MatrixLike | None = None,
) -> Ratings:
    """Per drive the three largest terms, their sum and the binding facet (Eq. 26–44).

    Exact when ``terms`` are (:func:`synthesis.dynamics.effector_terms`), in
    floats when they come from the numeric route.

    Parameters
    ----------
    A : matrix-like, n × (n+1)
        The structure matrix; its signs are normalised first (Eq. 16 → 17).
    terms : EffectorTerms
        Eq. 13 at the pose, from :func:`synthesis.dynamics.terms_at_pose`.
    accel, vel : number
        a_s and v_s of Eq. 14.
    W_a, W_v : matrix-like or list, optional (default None: the identity)
        Weights of Eq. 14 (a list is a diagonal).

    Returns
    -------
    Ratings

    Raises
    ------
    InputError
        A of the wrong shape or with a zero in its null vector, a dimension
        that does not match the arm, numbers that are not magnitudes, or
        weights that are not symmetric positive definite.

    Examples
    --------
    Eq. 16's matrix and a 2R arm of unit point masses at the link ends, at
    q = (0, π/2) in a vertical plane (g = 10):

    >>> from sympy import Rational as R
    >>> from synthesis.dynamics import Arm, Link, equations_of_motion, effector_terms
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> terms = effector_terms(equations_of_motion(arm), [0, "pi/2"])
    >>> out = end_effector_ratings([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]], terms, 1, 1)
    >>> [(d.drive, d.binding.other, d.rating.exact) for d in out.drives]
    [(1, 2, 25*sqrt(5)/1024 + 525/1024), (2, 3, -125/256 + 25*sqrt(53)/1024), (3, 2, sqrt(53)/192 + 7/64)]
    >>> [d.limit.exact for d in out.drives][1], out.drives[1].loads
    (0, False)
    """
    terms_n = len(terms.G)
    given = analyze(A)
    A = given.sign_normalized().structure_matrix
    if A.rows != terms_n:
        raise InputError(f"the structure matrix has {A.rows} joints but the arm has {terms_n}")
    if terms.exact:
        free = set().union(*(m.free_symbols for m in (*terms.G, *terms.P, terms.f)))
        if free:
            raise InputError(f"ratings need numeric arm parameters and pose; free symbols: {sorted(map(str, free))}")
    a_s, v_s = magnitude(accel, "the acceleration a_s"), magnitude(vel, "the velocity v_s")
    W_a, W_v = weight_matrix(W_a, terms_n, "W_a"), weight_matrix(W_v, terms_n, "W_v")
    facet = _exact_facet if terms.exact else _float_facet
    bounds = drive_bounds(A)
    drives = tuple(
        DriveRating(j, tuple(facet(b, terms, a_s, v_s, W_a, W_v) for b in bounds if b.drive == j))
        for j in range(1, A.cols + 1)
    )
    return Ratings(A, given.flipped_drives, terms, a_s, v_s, W_a, W_v, drives)


def rate_drives(
    A: Analysis | MatrixLike, arm: Arm, *, accel: Number, vel: Number, pose: Sequence | None = None, points: int | None = None,
    W_a: MatrixLike | None = None, W_v: MatrixLike | None = None, on_pose: Callable[[], None] | None = None,
) -> Ratings | WorkspaceRatings:
    """End-effector sizing of the drives of A on an arm: at one pose, or over the workspace.

    The one call behind ``synthesis size --spec … --pose`` / ``--over-workspace``.
    At a pose, Eq. 13 takes the route the pose calls for
    (:func:`synthesis.dynamics.terms_at_pose`: exact at multiples of π,
    floats otherwise) and :func:`end_effector_ratings` follows it.

    Parameters
    ----------
    A : matrix-like, n × (n+1)
        As written (its senses are normalised here, Eq. 17, and the flipped
        drives reported).
    arm : Arm
    accel, vel : number
        a_s and v_s of Eq. 14.
    pose : sequence, optional
        The joint angles; exactly one of ``pose`` and ``points``.
    points : int, optional
        Grid points per joint range for :func:`workspace_ratings`.
    W_a, W_v : optional (default None: the identity)
        Weights of Eq. 14.
    on_pose : callable, optional
        Progress callback of the sweep.

    Returns
    -------
    Ratings or WorkspaceRatings

    Raises
    ------
    InputError
        Neither or both of ``pose`` and ``points``, and the errors of the
        functions called.

    Examples
    --------
    >>> from synthesis.dynamics import Link
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> A = [[40, 40, 0], [5, 0, -24]]
    >>> [round(d.limit.value, 6) for d in rate_drives(A, arm, accel=1, vel=1, pose=[0, "pi/2"]).drives]
    [0.580902, 0.0, 0.147292]
    >>> out = rate_drives(A, arm, accel=1, vel=1, pose=[0.5, 1.5])
    >>> out.exact, [round(d.limit.value, 6) for d in out.drives]
    (False, [0.416668, 0.0, 0.285948])
    """
    if (pose is None) == (points is None):
        raise InputError("give a --pose or --over-workspace N" if pose is None else "--pose and --over-workspace exclude each other")
    if points is not None:
        return workspace_ratings(A, arm, accel=accel, vel=vel, points=points, W_a=W_a, W_v=W_v, on_pose=on_pose)
    return end_effector_ratings(A, terms_at_pose(arm, pose), accel, vel, W_a=W_a, W_v=W_v)


def derivation_latex(ratings: Ratings, templates: str | None = None) -> str:
    r"""The derivation at one pose as LaTeX (``derivation.tex``; needs amsmath).

    G_i, P_i, f_i (Eq. 13), then per drive and facet w, F_j, H_j, g_j
    (Eq. 28–30), the three terms (Eq. 38, 44, 30) and their sum, and the
    binding facet.  Exact where an exact form exists; floats to 6 digits on
    the numeric route.

    Examples
    --------
    >>> from synthesis.dynamics import Arm, Link, equations_of_motion, effector_terms
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> out = end_effector_ratings([[40, 40, 0], [5, 0, -24]], effector_terms(equations_of_motion(arm), [0, "pi/2"]), 1, 1)
    >>> tex = derivation_latex(out)
    >>> tex.count(r"\paragraph{Drive"), r"\hat\xi_{1} = \frac{\sqrt{5}}{40} + \frac{21}{40}" in tex
    (3, True)
    """
    L = _latex_value
    drives = [
        {
            "drive": d.drive,
            "binding": d.binding.other,
            "rating": d.rating.to_latex(),
            "value": f"{d.rating.value:.6g}",
            "loads": d.loads,
            "facets": [
                {
                    "other": f.other,
                    "weights": L(f.weights.T),
                    "F": L(f.F),
                    "H": L(f.H),
                    "g": L(f.g),
                    "acceleration": f.acceleration.to_latex(),
                    "velocity": f.velocity.to_latex(),
                    "gravity": f.gravity.to_latex(),
                    "total": f.total.to_latex(),
                    "value": f"{f.total.value:.6g}",
                }
                for f in d.facets
            ],
        }
        for d in ratings.drives
    ]
    t = ratings.terms
    return render(
        "derivation.tex",
        templates,
        pose=L(sympy.Matrix(t.pose).T),
        structure_matrix=L(ratings.structure_matrix),
        flipped=list(ratings.flipped_drives),
        accel=L(ratings.accel),
        vel=L(ratings.vel),
        accel_weights=L(ratings.accel_weights),
        vel_weights=L(ratings.vel_weights),
        G=[L(g) for g in t.G],
        P=[L(p) for p in t.P],
        f=[L(x) for x in t.f],
        drives=drives,
    )
