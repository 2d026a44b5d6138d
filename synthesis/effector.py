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
gives it *binds*.  Terms are exact (sympy) with a float beside them; an
irrational square root or eigenvalue is kept as its exact expression (a
radical or a ``CRootOf``).  The exception: a 3 × 3 eigenvalue problem whose
entries are not rational numbers (a pose such as 0.5 rad) has no exact form
here and carries only its float.
"""

from __future__ import annotations

import io
import itertools
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import sympy

from .dynamics import Arm, EffectorTerms, equations_of_motion, numeric_effector_terms
from .io import InputError, atomic_write, parse_number
from .sizing import drive_bounds
from .statics import normalize_signs
from .render.templates import render

__all__ = [
    "Term",
    "FacetRating",
    "DriveRating",
    "Ratings",
    "weight_matrix",
    "acceleration_term",
    "velocity_term",
    "end_effector_ratings",
    "WorkspaceRatings",
    "workspace_ratings",
    "plot_workspace",
    "derivation_latex",
]


@dataclass(frozen=True)
class Term:
    """An exact value (``None`` when no exact form is available) and its float."""

    exact: sympy.Expr | None
    value: float


def _term(exact) -> Term:
    return Term(exact, float(sympy.re(sympy.N(exact, 30))))


def _tidy(e):
    """Tidy an algebraic number (expand, rationalise, denest); leave one with sin/cos of a pose as it is."""
    return e if e.has(sympy.sin, sympy.cos) else sympy.sqrtdenest(sympy.radsimp(sympy.expand(e)))


@dataclass(frozen=True)
class FacetRating:
    """One bound of drive j (Eq. 27): the facet omitting drives ``other`` and ``drive``.

    ``F``, ``H``, ``g`` are Eq. 28–30; ``acceleration``, ``velocity`` and
    ``gravity`` the largest terms of Eq. 38, 44 and 30; ``total`` their sum.
    """

    drive: int
    other: int
    weights: sympy.ImmutableMatrix
    F: sympy.ImmutableMatrix
    H: sympy.ImmutableMatrix
    g: sympy.Expr
    acceleration: Term
    velocity: Term
    gravity: Term
    total: Term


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
        """ξ̂_j."""
        return self.binding.total


@dataclass(frozen=True)
class Ratings:
    """The end-effector sizing of Eq. 26–44 at one pose.

    ``structure_matrix`` is the sign-normalised A (Eq. 17) whose drive senses
    the ratings refer to; ``flipped_drives`` the drives whose sense was
    redefined.
    """

    structure_matrix: sympy.ImmutableMatrix
    flipped_drives: tuple
    terms: EffectorTerms
    accel: sympy.Expr
    vel: sympy.Expr
    accel_weights: sympy.ImmutableMatrix
    vel_weights: sympy.ImmutableMatrix
    drives: tuple


def weight_matrix(value, n: int, what: str = "weights") -> sympy.ImmutableMatrix:
    """An exact symmetric positive definite n × n weight matrix.

    ``None`` is the identity; a flat list is a diagonal.

    Examples
    --------
    >>> weight_matrix([1, 4], 2)
    Matrix([
    [1, 0],
    [0, 4]])
    >>> weight_matrix([[1, 2], [2, 1]], 2)
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: weights must be positive definite
    """
    if value is None:
        return sympy.ImmutableMatrix(sympy.eye(n))
    if isinstance(value, (list, tuple)) and value and not isinstance(value[0], (list, tuple, sympy.MatrixBase)):
        W = sympy.diag(*[parse_number(x, f"{what} entry {i}") for i, x in enumerate(value, 1)])
    else:
        W = sympy.Matrix(value).applyfunc(lambda x: parse_number(x, f"{what} entry"))
    if W.shape != (n, n):
        raise InputError(f"{what} must be {n} × {n}, got {W.shape[0]} × {W.shape[1]}")
    if W != W.T:
        raise InputError(f"{what} must be symmetric")
    if W.free_symbols or not all(W[:k, :k].det() > 0 for k in range(1, n + 1)):
        raise InputError(f"{what} must be positive definite")
    return sympy.ImmutableMatrix(W)


def acceleration_term(F, a_s, W_a=None) -> Term:
    """The largest Fᵀα over αᵀ W_a α = a_s²: a_s √(Fᵀ W_a⁻¹ F) (Eq. 38).

    Examples
    --------
    >>> acceleration_term(sympy.Matrix([3, 4]), 2)
    Term(exact=10, value=10.0)
    >>> acceleration_term(sympy.Matrix([1, 1]), 1).exact
    sqrt(2)
    """
    F = sympy.Matrix(F)
    W = weight_matrix(W_a, F.rows, "W_a")
    return _term(sympy.sqrt(_tidy((F.T * W.inv() * F)[0])) * a_s)


def _largest_eigenvalue(S, W) -> Term:
    """The largest λ with det(S − λW) = 0 (S symmetric, W positive definite).

    Rational S: the largest real root of the characteristic polynomial
    (rational, a radical or a ``CRootOf``).  2 × 2: the quadratic formula.
    Otherwise only the float (no exact form).
    """
    value = float(scipy.linalg.eigh(np.array(S, dtype=float), np.array(W, dtype=float), eigvals_only=True)[-1])
    if all(x.is_rational for x in S):
        lam = sympy.Dummy("lambda")
        return _term(sympy.Poly((S - lam * W).det(), lam).real_roots()[-1])
    if S.rows == 2:
        a = W.det()
        b = -(S[0, 0] * W[1, 1] + S[1, 1] * W[0, 0] - 2 * S[0, 1] * W[0, 1])
        c = S[0, 0] * S[1, 1] - S[0, 1] ** 2
        return Term((-b + sympy.sqrt(b**2 - 4 * a * c)) / (2 * a), value)
    return Term(None, value)


def velocity_term(H, v_s, W_v=None) -> Term:
    """The largest vᵀHv over vᵀ W_v v = v_s²: v_s² λ_max(W_v⁻¹ (H + Hᵀ)/2) (Eq. 44).

    Examples
    --------
    >>> velocity_term(sympy.Matrix([[1, 1], [1, 1]]), 3)
    Term(exact=18, value=18.0)
    >>> velocity_term(sympy.Matrix([[1, 1], [0, 0]]), 1).exact
    1/2 + sqrt(2)/2
    """
    H = sympy.Matrix(H)
    W = weight_matrix(W_v, H.rows, "W_v")
    eig = _largest_eigenvalue((H + H.T) / 2, W)
    scale = sympy.sympify(v_s) ** 2
    return Term(None if eig.exact is None else _tidy(scale * eig.exact), float(scale) * eig.value)


def _magnitude(value, what: str) -> sympy.Expr:
    x = parse_number(value, what)
    if x.free_symbols or not x.is_real or x.is_negative:
        raise InputError(f"{what} must be a number >= 0, got {value!r}")
    return x


def _facet(bound, terms: EffectorTerms, a_s, v_s, W_a, W_v) -> FacetRating:
    w = bound.weights
    n = len(w)
    F = sympy.ImmutableMatrix(sum((w[i] * terms.G[i] for i in range(n)), sympy.zeros(n, 1)).applyfunc(_tidy))
    H = sympy.ImmutableMatrix(sum((w[i] * terms.P[i] for i in range(n)), sympy.zeros(n, n)).applyfunc(_tidy))
    g = _tidy((w.T * terms.f)[0])
    acc, vel, grav = acceleration_term(F, a_s, W_a), velocity_term(H, v_s, W_v), _term(g)
    parts = (acc, vel, grav)
    exact = None if any(t.exact is None for t in parts) else _tidy(sum(t.exact for t in parts))
    return FacetRating(bound.drive, bound.other, w, F, H, g, acc, vel, grav, Term(exact, sum(t.value for t in parts)))


def end_effector_ratings(A, terms: EffectorTerms, accel, vel, W_a=None, W_v=None) -> Ratings:
    """Per drive the three largest terms, their sum and the binding facet (Eq. 26–44).

    Parameters
    ----------
    A : matrix-like, n × (n+1)
        The structure matrix; its signs are normalised first (Eq. 16 → 17).
    terms : EffectorTerms
        Eq. 13 at the pose, from :func:`synthesis.dynamics.effector_terms`.
    accel, vel : number
        a_s and v_s of Eq. 14.
    W_a, W_v : matrix-like or list, optional
        Weights of Eq. 14 (a list is a diagonal); the identity by default.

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
    """
    terms_n = len(terms.G)
    norm = normalize_signs(A)
    A = norm.structure_matrix
    if A.rows != terms_n:
        raise InputError(f"the structure matrix has {A.rows} joints but the arm has {terms_n}")
    free = set().union(*(m.free_symbols for m in (*terms.G, *terms.P, terms.f)))
    if free:
        raise InputError(f"ratings need numeric arm parameters and pose; free symbols: {sorted(map(str, free))}")
    a_s, v_s = _magnitude(accel, "the acceleration a_s"), _magnitude(vel, "the velocity v_s")
    W_a, W_v = weight_matrix(W_a, terms_n, "W_a"), weight_matrix(W_v, terms_n, "W_v")
    bounds = drive_bounds(A)
    drives = tuple(
        DriveRating(j, tuple(_facet(b, terms, a_s, v_s, W_a, W_v) for b in bounds if b.drive == j))
        for j in range(1, A.cols + 1)
    )
    return Ratings(A, norm.flipped_drives, terms, a_s, v_s, W_a, W_v, drives)


@dataclass(frozen=True)
class WorkspaceRatings:
    """Ratings over a grid of poses, in floats.

    Attributes
    ----------
    axes : tuple of numpy.ndarray
        The grid values of each joint (midpoints of ``points`` equal cells
        of the joint's range).
    ratings : numpy.ndarray
        Shape (k, points, ..., points): drive j's rating at each pose; NaN
        where the Jacobian is singular.
    skipped : int
        The number of singular poses left out.
    """

    axes: tuple
    ratings: np.ndarray
    skipped: int

    def largest(self):
        """Per drive (1-based) its largest rating and the pose where it occurs.

        Examples
        --------
        >>> ws = WorkspaceRatings((np.array([0.0, 1.0]),), np.array([[1.0, 3.0], [2.0, np.nan]]), 1)
        >>> ws.largest()
        [(1, 3.0, (1.0,)), (2, 2.0, (0.0,))]
        """
        out = []
        for j, r in enumerate(self.ratings, 1):
            at = np.unravel_index(np.nanargmax(r), r.shape)
            out.append((j, float(r[at]), tuple(float(ax[i]) for ax, i in zip(self.axes, at))))
        return out


def _numeric_facets(A):
    bounds = drive_bounds(A)
    return [(b.drive, np.array(b.weights, dtype=float).reshape(-1)) for b in bounds]


def workspace_ratings(A, arm: Arm, accel, vel, points: int, W_a=None, W_v=None, on_pose=None) -> WorkspaceRatings:
    """The rating of every drive at each pose of a grid over the joint ranges.

    Floats throughout (numpy; the generalised symmetric eigenproblem by
    scipy).  Each joint's range (``Link.limits``) is cut into ``points``
    equal cells and the midpoints are taken, so a range's ends (often a
    singular or repeated pose) are never used.  Poses where J is singular
    are skipped; ratings grow without bound near a singularity, so choose
    the ranges to keep clear of one.

    Parameters
    ----------
    A : matrix-like, n × (n+1)
    arm : Arm
    accel, vel : number
        a_s and v_s.
    points : int
        Grid points per joint (>= 1).
    W_a, W_v : optional
        As in :func:`end_effector_ratings`.
    on_pose : callable, optional
        Called once per pose (for a progress counter).

    Examples
    --------
    >>> from synthesis.dynamics import Link
    >>> link = Link(1, 1, 1, (0,), (0.5, 2.5))
    >>> ws = workspace_ratings([[40, 40, 0], [5, 0, -24]], Arm("planar", (link, link), (0, -10)), 1, 1, 4)
    >>> ws.ratings.shape, ws.skipped
    ((3, 4, 4), 0)
    """
    if not isinstance(points, int) or points < 1:
        raise InputError(f"the number of grid points must be a positive integer, got {points!r}")
    A = normalize_signs(A).structure_matrix
    n = arm.dof
    if A.rows != n:
        raise InputError(f"the structure matrix has {A.rows} joints but the arm has {n}")
    a_s, v_s = float(_magnitude(accel, "the acceleration a_s")), float(_magnitude(vel, "the velocity v_s"))
    Wa = np.array(weight_matrix(W_a, n, "W_a"), dtype=float)
    Wv = np.array(weight_matrix(W_v, n, "W_v"), dtype=float)
    Wa_inv = np.linalg.inv(Wa)
    facets = _numeric_facets(A)
    terms = numeric_effector_terms(equations_of_motion(arm))
    axes = tuple(
        float(lo) + (np.arange(points) + 0.5) * (float(hi) - float(lo)) / points for lo, hi in (l.limits for l in arm.links)
    )
    ratings = np.full((A.cols,) + (points,) * n, -np.inf)
    skipped = 0
    for index in itertools.product(range(points), repeat=n):
        if on_pose:
            on_pose()
        try:
            G, P, f = terms([ax[i] for ax, i in zip(axes, index)])
        except InputError:
            ratings[(slice(None),) + index] = np.nan
            skipped += 1
            continue
        for drive, w in facets:
            F, H = G.T @ w, np.einsum("i,iab->ab", w, P)
            total = (
                a_s * np.sqrt(F @ Wa_inv @ F)
                + v_s**2 * scipy.linalg.eigh((H + H.T) / 2, Wv, eigvals_only=True)[-1]
                + w @ f
            )
            key = (drive - 1,) + index
            ratings[key] = max(ratings[key], total)
    return WorkspaceRatings(axes, ratings, skipped)


def plot_workspace(ws: WorkspaceRatings, path, fmt: str | None = None) -> None:
    """Plot each drive's rating over the workspace, one panel per drive.

    The axes are the last two joints (for n = 3 the rating shown is the
    largest over joint 1).  Written atomically; the format follows the file
    suffix (png, pdf, svg), with fixed metadata so that the file is the same
    on every run.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> ws = WorkspaceRatings((np.arange(3.0), np.arange(2.0)), np.arange(12.0).reshape(2, 3, 2), 0)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "ratings.svg"
    >>> plot_workspace(ws, path); path.read_text().startswith("<?xml")
    True
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fmt = fmt or str(path).rsplit(".", 1)[-1].lower()
    k, n = ws.ratings.shape[0], ws.ratings.ndim - 1
    shown = ws.ratings if n == 2 else np.nanmax(ws.ratings, axis=1)
    x, y = ws.axes[-2], ws.axes[-1]
    with plt.rc_context({"svg.hashsalt": "synthesis", "svg.fonttype": "none"}):
        fig, axs = plt.subplots(1, k, figsize=(3.2 * k, 3), squeeze=False, constrained_layout=True)
        for j, ax in enumerate(axs[0]):
            mesh = ax.pcolormesh(x, y, shown[j].T, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax)
            ax.set_title(f"drive {j + 1}")
            ax.set_xlabel(f"$\\theta_{n - 1}$ (rad)")
            ax.set_ylabel(f"$\\theta_{n}$ (rad)")
        buffer = io.BytesIO()
        metadata = {"png": {"Software": None}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}.get(fmt, {})
        fig.savefig(buffer, format=fmt, metadata=metadata)
        plt.close(fig)
    atomic_write(path, buffer.getvalue())


def _latex(term: Term) -> str:
    return sympy.latex(term.exact) if term.exact is not None else f"{term.value:.12g}"


def derivation_latex(ratings: Ratings, templates=None) -> str:
    r"""The derivation at one pose as LaTeX (``derivation.tex``; needs amsmath).

    G_i, P_i, f_i (Eq. 13), then per drive and facet w, F_j, H_j, g_j
    (Eq. 28–30), the three terms (Eq. 38, 44, 30) and their sum, and the
    binding facet.  Exact where an exact form exists.

    Examples
    --------
    >>> from synthesis.dynamics import Arm, Link, equations_of_motion, effector_terms
    >>> arm = Arm("planar", (Link(1, 1, 1, (0,)), Link(1, 1, 1, (0,))), (0, -10))
    >>> out = end_effector_ratings([[40, 40, 0], [5, 0, -24]], effector_terms(equations_of_motion(arm), [0, "pi/2"]), 1, 1)
    >>> tex = derivation_latex(out)
    >>> tex.count(r"\paragraph{Drive"), r"\hat\xi_{1} = \frac{\sqrt{5}}{40} + \frac{21}{40}" in tex
    (3, True)
    """
    L = sympy.latex
    drives = [
        {
            "drive": d.drive,
            "binding": d.binding.other,
            "rating": _latex(d.rating),
            "value": f"{d.rating.value:.6g}",
            "facets": [
                {
                    "other": f.other,
                    "weights": L(f.weights.T),
                    "F": L(f.F),
                    "H": L(f.H),
                    "g": L(f.g),
                    "acceleration": _latex(f.acceleration),
                    "velocity": _latex(f.velocity),
                    "gravity": _latex(f.gravity),
                    "total": _latex(f.total),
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
