"""Drive ratings over a joint-space grid, in floats (Sec. 6, Eq. 26–44 at every pose).

The sweep evaluates Eq. 13 with the arm's compiled model
(:func:`synthesis.dynamics.numeric_model`) and Eq. 38, 44 and 30 in floats
(:func:`synthesis.ellipsoid.float_facet_terms`) at each pose of a grid over
the joint ranges, and keeps each drive's largest rating over its facets.

References
----------
Chang & Tsai 1993, Sec. 6: Eq. 25–30 (the bounds of a drive), Eq. 38 and
Eq. 44 (their largest terms over the ellipsoids of Eq. 14).

See Also
--------
synthesis.effector : the same ratings at one pose, exact where they can be.
synthesis.dynamics : the compiled model of the arm.
"""

from __future__ import annotations

import io
import os
import itertools
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
import sympy

from .arm import Arm
from .dynamics import numeric_model
from .ellipsoid import MatrixLike, Number, float_facet_terms, magnitude, weight_matrix
from .io import InputError, atomic_write, exact_rows, exact_str
from .sizing import drive_bounds
from .analysis import Analysis, analyze

__all__ = ["flipped_note", "requirements_dict", "WorkspaceRatings", "workspace_ratings", "plot_format", "plot_workspace"]

PLOT_FORMATS = ("png", "pdf", "svg")


def flipped_note(flipped: Sequence[int]) -> str:
    """The drive senses in words: as given, or which were redefined (Eq. 17).

    Examples
    --------
    >>> flipped_note([2])
    'drive sense 2 redefined (Eq. 17)'
    """
    if not flipped:
        return "drive senses as given"
    return f"drive sense{'s' if len(flipped) > 1 else ''} {', '.join(map(str, flipped))} redefined (Eq. 17)"


def requirements_dict(
    *, accel: Number, vel: Number, W_a: sympy.Matrix, W_v: sympy.Matrix, A: sympy.Matrix, flipped: Sequence[int]
) -> dict:
    """The JSON keys shared by a pose and a sweep: a_s, v_s, the weights of Eq. 14, A and its flips."""
    return {
        "accel": exact_str(accel),
        "vel": exact_str(vel),
        "weights": {"accel": exact_rows(W_a), "vel": exact_rows(W_v)},
        "structure_matrix": exact_rows(A),
        "flipped_drives": list(flipped),
    }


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
    accel, vel, accel_weights, vel_weights, structure_matrix, flipped_drives
        As in :class:`Ratings` (None when not given).
    """

    axes: tuple
    ratings: np.ndarray
    skipped: int
    accel: sympy.Expr | None = None
    vel: sympy.Expr | None = None
    accel_weights: sympy.ImmutableMatrix | None = None
    vel_weights: sympy.ImmutableMatrix | None = None
    structure_matrix: sympy.ImmutableMatrix | None = None
    flipped_drives: tuple = ()

    def largest(self) -> list[tuple[int, float, tuple]]:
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

    def to_dict(self) -> dict:
        """The sweep as JSON data (floats).

        The layout::

            {"points": N, "axes": [[...], ...], "accel": "...", "vel": "...", "weights": {...},
             "structure_matrix": [...], "flipped_drives": [...], "skipped": 0,
             "drives": [{"drive": 1, "rating": 0.61, "pose": [0.1, 1.9]}, ...]}
        """
        return {
            "points": len(self.axes[0]),
            "axes": [[float(x) for x in ax] for ax in self.axes],
            **requirements_dict(accel=self.accel, vel=self.vel, W_a=self.accel_weights, W_v=self.vel_weights,
                              A=self.structure_matrix, flipped=self.flipped_drives),
            "skipped": self.skipped,
            "drives": [{"drive": j, "rating": value, "pose": list(pose)} for j, value, pose in self.largest()],
        }

    def to_text(self) -> str:
        """The largest rating per drive and its pose."""
        lines = [
            f"{len(self.axes[0])} points per joint; a_s = {exact_str(self.accel)}, v_s = {exact_str(self.vel)}; "
            f"{flipped_note(self.flipped_drives)}; {self.skipped} singular poses skipped",
            f"{'drive':<6} {'largest rating':>15}  at pose (rad)",
        ]
        for j, value, pose in self.largest():
            lines.append(f"{j:<6} {value:>15.6g}  ({', '.join(f'{x:.6g}' for x in pose)})")
        return "\n".join(lines) + "\n"

    def to_latex(self, templates: str | None = None) -> str:
        """No LaTeX form: raises :class:`InputError` (the derivation is per pose)."""
        raise InputError("a workspace sweep has no LaTeX form; use --format text or json (the derivation is per pose)")


def workspace_ratings(
    A: Analysis | MatrixLike, arm: Arm, *, accel: Number, vel: Number, points: int, W_a: MatrixLike | None = None,
    W_v: MatrixLike | None = None, on_pose: Callable[[], None] | None = None,
) -> WorkspaceRatings:
    """The rating of every drive at each pose of a grid over the joint ranges.

    Floats throughout (the arm's compiled :func:`~synthesis.dynamics.numeric_model`,
    numpy).  Each joint's range (``Link.limits``) is cut into ``points``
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
    W_a, W_v : optional (default None: the identity)
        As in :func:`end_effector_ratings`.
    on_pose : callable, optional
        Called once per pose (for a progress counter).

    Returns
    -------
    WorkspaceRatings

    Examples
    --------
    >>> from synthesis.dynamics import Link
    >>> link = Link(1, 1, 1, (0,), (0.5, 2.5))
    >>> ws = workspace_ratings([[40, 40, 0], [5, 0, -24]], Arm("planar", (link, link), (0, -10)),
    ...                        accel=1, vel=1, points=4)
    >>> ws.ratings.shape, ws.skipped
    ((3, 4, 4), 0)
    """
    if not isinstance(points, int) or points < 1:
        raise InputError(f"the number of grid points must be a positive integer, got {points!r}")
    given = analyze(A)
    A = given.sign_normalized().structure_matrix
    n = arm.dof
    if A.rows != n:
        raise InputError(f"the structure matrix has {A.rows} joints but the arm has {n}")
    a_s, v_s = magnitude(accel, "the acceleration a_s"), magnitude(vel, "the velocity v_s")
    W_a, W_v = weight_matrix(W_a, n, "W_a"), weight_matrix(W_v, n, "W_v")
    Wa_inv, Wv = np.linalg.inv(np.array(W_a, dtype=float)), np.array(W_v, dtype=float)
    facets = [(b.drive, np.array(b.weights, dtype=float).reshape(-1)) for b in drive_bounds(A)]
    model = numeric_model(arm)
    axes = tuple(
        float(lo) + (np.arange(points) + 0.5) * (float(hi) - float(lo)) / points for lo, hi in (l.limits for l in arm.links)
    )
    ratings = np.full((A.cols,) + (points,) * n, -np.inf)
    skipped = 0
    for index in itertools.product(range(points), repeat=n):
        if on_pose:
            on_pose()
        try:
            G, P, f = model.effector_terms([ax[i] for ax, i in zip(axes, index)])
        except InputError:
            ratings[(slice(None),) + index] = np.nan
            skipped += 1
            continue
        for drive, w in facets:
            key = (drive - 1,) + index
            ratings[key] = max(ratings[key], sum(float_facet_terms(w, G, P, f, a_s=float(a_s), v_s=float(v_s), Wa_inv=Wa_inv, Wv=Wv)))
    return WorkspaceRatings(axes, ratings, skipped, a_s, v_s, W_a, W_v, A, given.flipped_drives)


def plot_format(path: str | os.PathLike, fmt: str | None = None) -> str:
    """The format of a workspace plot: ``fmt``, or the suffix of ``path``; png, pdf or svg.

    Raises
    ------
    InputError
        Any other format (a path without a suffix, ``ratings.dat``).

    Examples
    --------
    >>> plot_format("ratings.SVG"), plot_format("out", "png")
    ('svg', 'png')
    """
    fmt = fmt or str(path).rsplit(".", 1)[-1].lower()
    if fmt not in PLOT_FORMATS:
        raise InputError(f"a plot is written as png, pdf or svg (the file's suffix), got {fmt!r} for {str(path)!r}")
    return fmt


def plot_workspace(ws: WorkspaceRatings, path: str | os.PathLike, fmt: str | None = None) -> None:
    """Plot each drive's rating over the workspace, one panel per drive.

    The axes are the last two joints (for n = 3 the rating shown is the
    largest over joint 1).  Written atomically; the format follows the file
    suffix (png, pdf, svg; :func:`plot_format`), with fixed metadata so that
    the file is the same on every run.

    Raises
    ------
    InputError
        A format other than png, pdf and svg (checked before drawing).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> ws = WorkspaceRatings((np.arange(3.0), np.arange(2.0)), np.arange(12.0).reshape(2, 3, 2), 0)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "ratings.svg"
    >>> plot_workspace(ws, path); path.read_text().startswith("<?xml")
    True
    """
    fmt = plot_format(path, fmt)
    from .render.figures import plt  # matplotlib with its backend chosen once, there

    k, n = ws.ratings.shape[0], ws.ratings.ndim - 1
    shown = ws.ratings if n == 2 else np.nanmax(ws.ratings, axis=1)
    x, y = ws.axes[-2], ws.axes[-1]
    with plt.rc_context({"svg.hashsalt": "synthesis", "svg.fonttype": "none"}):
        fig, axs = plt.subplots(1, k, figsize=(3.2 * k, 3), squeeze=False, constrained_layout=True)
        for j, ax in enumerate(axs[0]):
            mesh = ax.pcolormesh(x, y, shown[j].T, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=rf"$\hat{{\xi}}_{{{j + 1}}}$ (N m)")
            ax.set_title(f"drive {j + 1}")
            ax.set_xlabel(f"$\\theta_{n - 1}$ (rad)")
            ax.set_ylabel(f"$\\theta_{n}$ (rad)")
        buffer = io.BytesIO()
        metadata = {"png": {"Software": None}, "svg": {"Date": None}, "pdf": {"CreationDate": None}}.get(fmt, {})
        fig.savefig(buffer, format=fmt, metadata=metadata)
        plt.close(fig)
    atomic_write(path, buffer.getvalue())
