"""Plots of torque domains (matplotlib, Agg backend; the paper's Fig. 8 and 9).

Floats appear here only for drawing; the geometry comes exact from
:mod:`synthesis.domain`.  Output is deterministic: SVG with a fixed
``svg.hashsalt`` and no date, PNG without the software stamp, so the same
input gives byte-identical files.  This is the one module of the package
that selects matplotlib's backend (``Agg``, at import).

References
----------
Chang & Tsai (1993): Fig. 8, the actuator domain D_a (0 <= xi <= xi_hat), the
null vector mu and the projection D_p of D_a along mu onto the particular
solution hyperplane; Fig. 9 and Eq. 19/23, the available joint-torque domain.

See Also
--------
synthesis.domain : the exact domains drawn here.
synthesis.render.latex : the documents that include these figures.
"""

from __future__ import annotations

import io
import itertools
from collections.abc import Sequence
import warnings

import matplotlib
import numpy

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402
import sympy  # noqa: E402

from ..domain import torque_domain  # noqa: E402
from ..io import InputError, latex  # noqa: E402
from ..exact import as_matrix  # noqa: E402
from ..statics import null_vector  # noqa: E402

__all__ = ["plot_domain", "plot_actuator_box", "figure_bytes", "facet_polygons", "projected_domain"]


def _edge_label(q, side: str) -> str:
    bound = q.upper if side == "upper" else q.lower
    names = {x: rf"\hat{{\xi}}_{{{str(x)[2:]}}}" for x in bound.free_symbols}
    op = r"\leq" if side == "upper" else r"\geq"
    tau = sympy.symbols(f"tau_1:{len(q.normal) + 1}")
    return f"${latex(q.expression(tau))} {op} {latex(bound, symbol_names=names)}$"


def plot_domain(A, limits: Sequence, box: Sequence | None = None) -> Figure:
    """The available joint-torque domain for n = 2 (Fig. 9) or n = 3 (a 3-D view).

    For n = 2 each edge is labelled with its facet inequality in the limits
    ξ̂_j, and an optional required box |τ_i| ≤ T_i is drawn inside.

    Parameters
    ----------
    A : matrix-like, n × k, numeric
    limits : sequence of k numbers, ξ̂
    box : sequence of n numbers, optional

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = plot_domain([[40, -40, 0], [5, 0, -24]], [10, 12, 6], box=[100, 50])
    >>> len(fig.axes[0].texts)
    6
    """
    A = as_matrix(A)
    n = A.rows
    if n not in (2, 3):
        raise InputError(f"the domain plot is for n = 2 or 3 joints, this matrix has {n}")
    numeric = torque_domain(A, limits)
    if n == 3:
        return _plot_3d(numeric, box)
    symbolic = torque_domain(A)
    fig, ax = plt.subplots(figsize=(6, 5))
    pts = [[float(x) for x in v] for v in numeric.vertices]
    ax.fill(*zip(*pts), facecolor="#dbe8f5", edgecolor="#1f4e79", linewidth=1.5, label="available domain")
    for a, b in zip(pts, pts[1:] + pts[:1]):
        va, vb = sympy.Matrix(a), sympy.Matrix(b)
        for q, qs in zip(numeric.inequalities, symbolic.inequalities):
            for side in ("upper", "lower"):
                bound = float(q.upper if side == "upper" else q.lower)
                value = [float((q.normal.T * v)[0]) for v in (va, vb)]
                if all(abs(x - bound) <= 1e-9 * max(1.0, abs(bound)) for x in value):
                    ax.annotate(_edge_label(qs, side), ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), fontsize=8, ha="center")
    if box is not None:
        t1, t2 = _drawable(box)
        ax.add_patch(plt.Rectangle((-t1, -t2), 2 * t1, 2 * t2, fill=False, linestyle="--", edgecolor="#c0392b", label="required"))
    ax.axhline(0, color="grey", linewidth=0.5)
    ax.axvline(0, color="grey", linewidth=0.5)
    ax.set_xlabel(r"$\tau_1$")
    ax.set_ylabel(r"$\tau_2$")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("Available joint-torque domain")
    return fig


def facet_polygons(points: Sequence[Sequence[float]]) -> list[list[list[float]]]:
    """The facets of a 3-D convex hull as polygons, each in cyclic order.

    scipy's hull is triangulated; the triangles of one facet (equal
    equations) are merged and their corners ordered by angle about the
    facet's centre, so a drawing shows no triangulation diagonals.

    >>> cube = [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]
    >>> sorted(len(f) for f in facet_polygons(cube))
    [4, 4, 4, 4, 4, 4]
    """
    import numpy as np

    pts = np.asarray(points, dtype=float)
    hull = _hull(pts)
    scale = max(1.0, float(np.abs(pts).max()))
    groups: dict[tuple, set[int]] = {}
    for simplex, eq in zip(hull.simplices, hull.equations):
        key = tuple(np.round(eq / np.array([1, 1, 1, scale]), 6))
        groups.setdefault(key, set()).update(int(i) for i in simplex)
    polygons = []
    for key, corners in sorted(groups.items()):
        normal = np.array(key[:3])
        idx = sorted(corners)
        centre = pts[idx].mean(axis=0)
        u = pts[idx[0]] - centre
        u /= np.linalg.norm(u)
        v = np.cross(normal, u)
        order = sorted(idx, key=lambda i: float(np.arctan2((pts[i] - centre) @ v, (pts[i] - centre) @ u)))
        polygons.append([[float(c) for c in pts[i]] for i in order])
    return polygons


#: The largest box entry drawn: matplotlib's margins and tick locator need headroom
#: below the float range (at 8e307 its tick arange overflows).
LARGEST_DRAWN = 1e300


def _hull(points):
    """scipy's convex hull of float points; one line when they are degenerate in floats
    (limits of very different sizes, e.g. 1e20 beside 12, flatten a box to a line)."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        return ConvexHull(points)
    except QhullError:
        raise InputError("the picture cannot be drawn in floating point: its points are degenerate at this scale "
                         "(limits or vertices of very different sizes)") from None


def _drawable(box: Sequence) -> list[float]:
    """The box |τ_i| ≤ T_i in floats, refused when an entry is beyond :data:`LARGEST_DRAWN`."""
    T = [float(t) for t in box]
    if not all(abs(t) <= LARGEST_DRAWN for t in T):  # also refuses inf and nan
        raise InputError(f"the required box ({', '.join(f'{t:.3g}' for t in T)}) is too large to draw "
                         f"(an entry above {LARGEST_DRAWN:.0e})")
    return T


def _plot_3d(domain, box: Sequence | None) -> Figure:

    pts = [[float(x) for x in v] for v in domain.vertices]
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    faces = facet_polygons(pts)
    ax.add_collection3d(Poly3DCollection(faces, facecolor="#dbe8f5", edgecolor="#1f4e79", linewidth=0.3, alpha=0.5))
    ax.scatter(*zip(*pts), color="#1f4e79", s=6)
    if box is not None:
        T = _drawable(box)
        corners = list(itertools.product(*[(-t, t) for t in T]))
        for a, b in itertools.combinations(corners, 2):
            if sum(x != y for x, y in zip(a, b)) == 1:
                ax.plot(*zip(a, b), color="#c0392b", linestyle="--", linewidth=0.8)
    for axis, name in zip("xyz", (r"$\tau_1$", r"$\tau_2$", r"$\tau_3$")):
        getattr(ax, f"set_{axis}label")(name)
        getattr(ax, f"set_{axis}lim")(min(p["xyz".index(axis)] for p in pts), max(p["xyz".index(axis)] for p in pts))
    ax.set_title("Available joint-torque domain")
    return fig


def projected_domain(corners: Sequence[Sequence[float]], mu: Sequence[float]) -> list[list[float]]:
    """The projection D_p of a box along μ onto the plane μ·ξ = 0 (Fig. 8).

    Six of the box's twelve edges bound it, so for a box in general position
    it is a hexagon; its corners come in cyclic order.

    >>> hexagon = projected_domain([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], [1, 1, 1])
    >>> len(hexagon), all(abs(sum(p)) < 1e-12 for p in hexagon)
    (6, True)
    """
    import numpy as np

    m = np.asarray(mu, dtype=float)
    m /= np.linalg.norm(m)
    u = np.cross(m, [1.0, 0.0, 0.0] if abs(m[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(m, u)
    flat = np.array([[p @ u, p @ v] for p in np.asarray(corners, dtype=float)])
    hull = _hull(flat)
    return [[float(c) for c in flat[i, 0] * u + flat[i, 1] * v] for i in hull.vertices]


def plot_actuator_box(A, limits: Sequence) -> Figure:
    """The actuator domain 0 ≤ ξ ≤ ξ̂, the null vector μ and D_p for k = 3 (Fig. 8).

    D_p is the box projected along μ onto the particular-solution plane
    μ·ξ = 0 (:func:`projected_domain`), the hexagon of the paper's Fig. 8.

    Examples
    --------
    >>> fig = plot_actuator_box([[40, -40, 0], [5, 0, -24]], [10, 12, 6])
    >>> fig.axes[0].get_title()
    'Actuator torque domain and null vector'
    """
    A = as_matrix(A)
    if A.cols != 3:
        raise InputError(f"the actuator box is drawn for k = 3 drives, this matrix has {A.cols}")
    mu = [float(x) for x in null_vector(A)]
    L = [float(x) for x in limits]
    fig = plt.figure(figsize=(6, 6))
    ax = fig.add_subplot(projection="3d")
    corners = list(itertools.product(*[(0.0, x) for x in L]))
    for a, b in itertools.combinations(corners, 2):
        if sum(x != y for x, y in zip(a, b)) == 1:
            ax.plot(*zip(a, b), color="#1f4e79", linewidth=1)
    hexagon = projected_domain(corners, mu)
    ax.add_collection3d(Poly3DCollection([hexagon], facecolor="#f5d9a8", edgecolor="#b9770e", linewidth=1.2, alpha=0.6))
    ax.text(*[sum(c) / len(hexagon) for c in zip(*hexagon)], r"$D_p$", color="#7e5109", ha="center", va="center")
    scale = min(x / m for x, m in zip(L, mu) if m > 0) if any(m > 0 for m in mu) else 1.0
    tip = [m * scale for m in mu]
    ax.quiver(0, 0, 0, *tip, color="#c0392b", arrow_length_ratio=0.08)
    # the label stands beyond the arrowhead, not on it
    ax.text(*[1.12 * t for t in tip], r"$\mu$", color="#c0392b", ha="left", va="bottom")
    ax.set_xlabel(r"$\xi_1$")
    ax.set_ylabel(r"$\xi_2$")
    ax.set_zlabel(r"$\xi_3$")
    ax.view_init(elev=22, azim=10)  # D_p seen obliquely, not edge-on
    ax.set_title("Actuator torque domain and null vector")
    return fig


def figure_bytes(fig: Figure, fmt: str) -> bytes:
    """The figure as SVG or PNG bytes, deterministic; the figure is closed.

    >>> fig = plot_domain([[40, -40, 0], [5, 0, -24]], [10, 12, 6])
    >>> figure_bytes(fig, "svg")[:5]
    b'<?xml'
    """
    if fmt not in ("svg", "png"):
        raise InputError(f"plots are svg or png, not {fmt!r}")
    buf = io.BytesIO()
    # a box or limits near the float range (1e300) overflow matplotlib's
    # transforms and tick locator: the picture is drawn as it comes, without
    # numpy's warnings on stderr (the command's output is one line at most)
    with warnings.catch_warnings(), numpy.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        if fmt == "svg":
            with matplotlib.rc_context({"svg.hashsalt": "synthesis"}):
                fig.savefig(buf, format="svg", metadata={"Date": None})
        else:
            fig.savefig(buf, format="png", metadata={"Software": None}, dpi=100)
    plt.close(fig)
    return buf.getvalue()
