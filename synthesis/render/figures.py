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

__all__ = ["TORQUE_UNIT", "plot_domain", "plot_actuator_box", "figure_bytes", "facet_polygons", "projected_domain"]


#: The unit of the joint torques τ and the drive torques ξ on every axis.
TORQUE_UNIT = "N m"


def _number(x) -> str:
    """An exact value as a short decimal for a label: 400, 12.21, 1.5e+06."""
    return f"{float(x):.4g}"


def _edge_label(q, side: str, value) -> str:
    """The facet inequality in the limits ξ̂_j (Eq. 19), and its value at the plotted limits."""
    bound = q.upper if side == "upper" else q.lower
    names = {x: rf"\hat{{\xi}}_{{{str(x)[2:]}}}" for x in bound.free_symbols}
    op = r"\leq" if side == "upper" else r"\geq"
    tau = sympy.symbols(f"tau_1:{len(q.normal) + 1}")
    text = latex(bound, symbol_names=names, fold_short_frac=True)
    number = _number(value)
    tail = "" if text == number or not bound.free_symbols else f" = {number}"
    return f"${latex(q.expression(tau))} {op} {text}{tail}$"


def _outward(edge, centre) -> numpy.ndarray:
    """The unit normal of a polygon edge (two points) pointing away from the centre, in display pixels."""
    (a, b), c = numpy.asarray(edge, dtype=float), numpy.asarray(centre, dtype=float)
    normal = numpy.array([b[1] - a[1], a[0] - b[0]])
    normal /= numpy.linalg.norm(normal)
    return normal if normal @ ((a + b) / 2 - c) >= 0 else -normal


#: The gap between a facet label and its edge, in points.
GAP = 5


def _place_edge_labels(fig: Figure, ax, labels: list) -> None:
    """Set each label beside its edge, outside the domain, clear of the line.

    ``labels`` holds (text, edge in data coordinates, domain centre).  The
    text is anchored at the edge's midpoint, its alignment chosen by the
    outward normal, and pushed along that normal until every corner of its
    box lies at least :data:`GAP` points beyond the edge's line (boxes from
    the renderer).  Then the axes limits grow until every label is inside the
    frame.
    """
    texts = []
    for text, edge, centre in labels:
        mid = [(edge[0][0] + edge[1][0]) / 2, (edge[0][1] + edge[1][1]) / 2]
        t = ax.annotate(text, mid, xytext=(0, 0), textcoords="offset points", fontsize=8)
        texts.append((t, edge, centre))
    before = numpy.inf
    ax.get_xlim()  # the pending autoscale applied (as a draw would): the loop reads boxes from the renderer alone
    for _ in range(24):  # the limits change the pixel geometry: place, grow, place again
        over = _overflow(fig, ax, texts)
        if not any(over):
            return
        width, height = fig.get_size_inches()
        if sum(over) > 0.6 * before and max(width, height) < MAX_INCHES:
            # growing the limits no longer helps (the labels are as wide as the frame): a larger figure
            grow_x, grow_y = (1.15 if over[0] or over[1] else 1.0), (1.15 if over[2] or over[3] else 1.0)
            fig.set_size_inches(min(MAX_INCHES, grow_x * width), min(MAX_INCHES, grow_y * height))
        else:
            frame = ax.get_window_extent(fig.canvas.get_renderer())
            (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
            sx, sy = (x1 - x0) / frame.width, (y1 - y0) / frame.height
            ax.set_xlim(x0 - 1.1 * over[0] * sx, x1 + 1.1 * over[1] * sx)
            ax.set_ylim(y0 - 1.1 * over[2] * sy, y1 + 1.1 * over[3] * sy)
        before = sum(over)


#: The largest side a domain plot grows to, so that long labels fit beside the domain.
MAX_INCHES = 14


def _overflow(fig: Figure, ax, texts: list) -> list[float]:
    """Place the labels beside their edges; how far (pixels) they stand out of the frame: left, right, bottom, top.

    The boxes come from the renderer (text layout), without drawing the figure: the transforms follow
    the limits and the figure's size as they are set.
    """
    renderer = fig.canvas.get_renderer()
    scale = fig.dpi / 72
    for t, edge, centre in texts:
        pix = ax.transData.transform(numpy.asarray(edge, dtype=float))
        n = _outward(pix, ax.transData.transform(centre))
        t.set_ha("left" if n[0] > 0.2 else "right" if n[0] < -0.2 else "center")
        t.set_va("bottom" if n[1] > 0.2 else "top" if n[1] < -0.2 else "center")
        box = t.get_window_extent(renderer)
        w, h = box.width, box.height
        x0 = {"left": 0, "right": -w, "center": -w / 2}[t.get_ha()]
        y0 = {"bottom": 0, "top": -h, "center": -h / 2}[t.get_va()]
        corners = [numpy.array([x0 + dx, y0 + dy]) for dx in (0, w) for dy in (0, h)]
        push = GAP * scale + max(0.0, max(-(n @ c) for c in corners))
        t.set_position(tuple(n * push / scale))
    frame = ax.get_window_extent(renderer)
    boxes = [t.get_window_extent(renderer) for t, _, _ in texts]
    return [max(0.0, frame.x0 + 4 - min(b.x0 for b in boxes)), max(0.0, max(b.x1 for b in boxes) - frame.x1 + 4),
            max(0.0, frame.y0 + 4 - min(b.y0 for b in boxes)), max(0.0, max(b.y1 for b in boxes) - frame.y1 + 4)]


def plot_domain(A, limits: Sequence, box: Sequence | None = None) -> Figure:
    """The available joint-torque domain for n = 2 (Fig. 9) or n = 3 (a 3-D view).

    For n = 2 each edge is labelled with its facet inequality in the limits
    ξ̂_j and its value at the given limits (``τ₁ ≤ 1024ξ̂₁/25 = 400``),
    set outside the domain clear of its line and inside the frame; the
    legend stands outside the axes, and an optional required box
    |τ_i| ≤ T_i is drawn inside.  Torques are in N m.

    Parameters
    ----------
    A : matrix-like, n × k, numeric
    limits : sequence of k numbers, ξ̂ (N m)
    box : sequence of n numbers, optional (N m)

    Returns
    -------
    matplotlib.figure.Figure

    Examples
    --------
    >>> fig = plot_domain([[40, -40, 0], [5, 0, -24]], [10, 12, 6], box=[100, 50])
    >>> len(fig.axes[0].texts), fig.axes[0].get_xlabel()
    (6, '$\\\\tau_1$ (N m)')
    """
    A = as_matrix(A)
    n = A.rows
    if n not in (2, 3):
        raise InputError(f"the domain plot is for n = 2 or 3 joints, this matrix has {n}")
    numeric = torque_domain(A, limits)
    if n == 3:
        return _plot_3d(numeric, box)
    symbolic = torque_domain(A)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    pts = [[float(x) for x in v] for v in numeric.vertices]
    ax.fill(*zip(*pts), facecolor="#dbe8f5", edgecolor="#1f4e79", linewidth=1.5, label="available domain")
    centre = [sum(c) / len(pts) for c in zip(*pts)]
    labels = []
    for a, b in zip(pts, pts[1:] + pts[:1]):
        va, vb = sympy.Matrix(a), sympy.Matrix(b)
        for q, qs in zip(numeric.inequalities, symbolic.inequalities):
            for side in ("upper", "lower"):
                bound = q.upper if side == "upper" else q.lower
                value = [float((q.normal.T * v)[0]) for v in (va, vb)]
                if all(abs(x - float(bound)) <= 1e-9 * max(1.0, abs(float(bound))) for x in value):
                    labels.append((_edge_label(qs, side, bound), (a, b), centre))
    if box is not None:
        t1, t2 = _drawable(box)
        ax.add_patch(plt.Rectangle((-t1, -t2), 2 * t1, 2 * t2, fill=False, linestyle="--", edgecolor="#c0392b", label="required"))
    ax.axhline(0, color="grey", linewidth=0.5)
    ax.axvline(0, color="grey", linewidth=0.5)
    ax.set_xlabel(rf"$\tau_1$ ({TORQUE_UNIT})")
    ax.set_ylabel(rf"$\tau_2$ ({TORQUE_UNIT})")
    ax.set_title("Available joint-torque domain")
    fig.subplots_adjust(left=0.12, right=0.74, bottom=0.11, top=0.92)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
    with warnings.catch_warnings(), numpy.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        _place_edge_labels(fig, ax, labels)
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
    for axis, name in zip("xyz", [rf"$\tau_{i}$ ({TORQUE_UNIT})" for i in (1, 2, 3)]):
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
    ax.set_xlabel(rf"$\xi_1$ ({TORQUE_UNIT})")
    ax.set_ylabel(rf"$\xi_2$ ({TORQUE_UNIT})")
    ax.set_zlabel(rf"$\xi_3$ ({TORQUE_UNIT})")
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
