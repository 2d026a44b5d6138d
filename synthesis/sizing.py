"""Actuator sizing from joint torques (Sec. 5, Eq. 20–25).

For k = n + 1 drives and a sign-normalised A (null vector μ > 0), the
available joint-torque domain has n(n+1) facets (Eq. 23).  The facet that
omits drives i and j has a normal c with c·A_s = 0 for every other drive s;
since A μ = 0 and μ > 0, c·A_i and c·A_j have opposite signs, so each bound
holds exactly one limit and sizing decouples (Eq. 25):

    ξ̂_j ≥ wᵀ τ,  w = c / (c·A_j),

for every required τ and each of the n facets that bound drive j.

For k > n + 1 the bounds couple the drives.  τ lies in the available
domain exactly when it satisfies every facet inequality, and each inequality
is linear in the limits ξ̂, so the least limits solve a linear programme in
ξ̂ alone (one constraint a facet side, taking the largest c·τ over the
required torques): least total Σξ̂_j, or least largest rating max ξ̂_j (then,
among those, least total).  It is solved by
:func:`~synthesis.statics.exact_linprog` and is exact.

Every sizing is verified: each required τ is realised by an exact ξ with
0 ≤ ξ ≤ ξ̂ (:func:`~synthesis.statics.solve_torques`).
"""

from __future__ import annotations

import csv
import io
import itertools
from dataclasses import dataclass
from pathlib import Path

import sympy

from .domain import _cofactor_normal, _primitive, facet_expression, hyperplanes
from .io import InputError, exact_str, parse_matrix, parse_number
from .statics import _as_matrix, _column, _require_controllable, _solver, exact_linprog, null_vector
from .templating import render

__all__ = [
    "DriveBound",
    "facet_normal",
    "drive_bounds",
    "box_vertices",
    "vertex_torques",
    "read_samples",
    "Binding",
    "Sizing",
    "size_actuators",
    "Requirements",
    "requirements_from_table",
]


@dataclass(frozen=True)
class DriveBound:
    """One of the n bounds on drive j of Eq. 25: ξ̂_j ≥ wᵀτ.

    Attributes
    ----------
    drive : int
        The 1-based drive j that the bound sizes.
    other : int
        The 1-based drive i omitted with j from the facet.
    weights : sympy.ImmutableMatrix
        w = c / (c·A_j), an n × 1 column.
    """

    drive: int
    other: int
    weights: sympy.ImmutableMatrix


def facet_normal(A, omitted) -> sympy.ImmutableMatrix:
    """The normal c of the hyperplane spanned by all columns but ``omitted``.

    With A_S the n × (n−1) matrix of the remaining columns, c_r =
    (−1)^(r+1) |A_S without row r| (the cofactors of Eq. 22), so that
    c·A_s = 0 for every remaining column s.

    Parameters
    ----------
    A : matrix-like, n × (n+1)
    omitted : pair of int
        The two 1-based drives left out.

    Examples
    --------
    >>> facet_normal([[40, -40, 0], [5, 0, -24]], (1, 2)).T
    Matrix([[-24, 0]])
    """
    A = sympy.ImmutableMatrix(A)
    k = A.cols
    keep = [s for s in range(k) if s + 1 not in omitted]
    return sympy.ImmutableMatrix([sympy.factor(x) for x in _cofactor_normal(A[:, keep])])


def _simplify(x):
    return sympy.simplify(x) if x.free_symbols else x


def drive_bounds(A) -> list[DriveBound]:
    """The n(n+1) bounds of Eq. 25, n for each drive, in drive order.

    Parameters
    ----------
    A : matrix-like, n × (n+1), sign-normalised (μ > 0)

    Raises
    ------
    InputError
        When A is not n × (n+1), or a facet is degenerate (some n − 1
        columns do not span a hyperplane, so R2 fails for these numbers).

    Examples
    --------
    Eq. 17's matrix gives the bounds of Eq. 19 on drive 1,
    τ₁ ≤ 40.96 ξ̂₁ and τ₂ ≤ 5.12 ξ̂₁:

    >>> from sympy import Rational as R
    >>> A = [[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]]
    >>> [b.weights.T for b in drive_bounds(A) if b.drive == 1]
    [Matrix([[25/1024, 0]]), Matrix([[0, 25/128]])]
    """
    A = sympy.ImmutableMatrix(A)
    n, k = A.shape
    if k != n + 1:
        raise InputError(f"decoupled sizing (Eq. 25) needs k = n + 1 drives; this matrix has n = {n}, k = {k}")
    bounds = []
    for j in range(1, k + 1):
        for i in range(1, k + 1):
            if i == j:
                continue
            c = facet_normal(A, (i, j))
            along = _simplify((c.T * A[:, j - 1])[0])
            if along == 0:
                raise InputError(
                    f"drives other than {i} and {j} do not span a hyperplane: the facet is degenerate"
                )
            bounds.append(DriveBound(j, i, sympy.ImmutableMatrix([_simplify(x / along) for x in c])))
    return bounds


def vertex_torques(rows, n: int, what: str = "vertices") -> list[sympy.ImmutableMatrix]:
    """Required torques given one a row (JSON text or lists), each with n entries.

    >>> [list(t) for t in vertex_torques("[[1, 2.5], [0, -3]]", 2)]
    [[1, 5/2], [0, -3]]
    """
    V = parse_matrix(rows, what)
    if V.cols != n:
        raise InputError(f"{what}: each torque needs {n} entries, got {V.cols}")
    return [V.row(i).T for i in range(V.rows)]


def box_vertices(box) -> list[sympy.ImmutableMatrix]:
    """The 2ⁿ corners of the required box |τ_i| ≤ T_i.

    >>> [list(v) for v in box_vertices([100, 50])]
    [[-100, -50], [-100, 50], [100, -50], [100, 50]]
    """
    T = [parse_number(t, f"box entry {i}") if not isinstance(t, sympy.Basic) else t for i, t in enumerate(box, 1)]
    if not T:
        raise InputError("the box needs one bound per joint")
    for i, t in enumerate(T, start=1):
        if not t.is_number or t.is_negative:
            raise InputError(f"box entry {i} must be a number at least 0, got {t}")
    return [sympy.ImmutableMatrix([s * t for s, t in zip(signs, T)]) for signs in itertools.product((-1, 1), repeat=len(T))]


def read_samples(text: str, n: int | None = None) -> list[sympy.ImmutableMatrix]:
    """Sampled joint torques from CSV, one sample a row (as along a trajectory).

    Entries are read exactly (``12.5`` is 25/2); a first row that is not
    numeric is taken as a header and skipped; blank lines are ignored.

    Parameters
    ----------
    text : str, the CSV text
    n : int, optional
        The number of joints every row must have.

    Examples
    --------
    >>> [list(t) for t in read_samples("tau1,tau2\\n1.5,-2\\n0,3\\n")]
    [[3/2, -2], [0, 3]]
    """
    rows = [r for r in csv.reader(io.StringIO(text)) if any(x.strip() for x in r)]
    if rows:
        try:
            [sympy.Rational(x.strip()) for x in rows[0]]
        except (TypeError, ValueError):
            rows = rows[1:]
    if not rows:
        raise InputError("the samples file holds no torques")
    out = []
    for line, row in enumerate(rows, start=1):
        if n is not None and len(row) != n:
            raise InputError(f"sample {line} has {len(row)} torques, the arm has {n} joints")
        out.append(sympy.ImmutableMatrix([parse_number(x.strip(), f"sample {line}") for x in row]))
    return out


@dataclass(frozen=True)
class Binding:
    """The facet and required torque that fix one drive's least limit.

    Attributes
    ----------
    drive : int
        The 1-based drive.
    normal : sympy.ImmutableMatrix
        The facet normal c (primitive integer for a rational A).
    side : str
        ``"upper"`` (c·τ ≤ …) or ``"lower"`` (… ≤ c·τ).
    torque : sympy.ImmutableMatrix
        The required τ on that facet.
    sample : int
        Its 1-based index among the required torques.
    """

    drive: int
    normal: sympy.ImmutableMatrix
    side: str
    torque: sympy.ImmutableMatrix
    sample: int

    def to_dict(self) -> dict:
        return {
            "drive": self.drive,
            "normal": [exact_str(x) if not x.is_Integer else int(x) for x in self.normal],
            "side": self.side,
            "torque": [exact_str(x) for x in self.torque],
            "sample": self.sample,
        }


@dataclass(frozen=True)
class Sizing:
    """The least drive limits for a required joint-torque domain (Eq. 25).

    Attributes
    ----------
    actuator_limits : tuple of sympy.Expr
        ξ̂, one per drive.
    binding : tuple of Binding or None
        Per drive, what binds it (None when no required torque needs it).
    objective : str
        ``"total"`` or ``"max"`` (k > n + 1); ``"decoupled"`` for k = n + 1.
    drive_torques : tuple of sympy.ImmutableMatrix
        Per required τ, an exact ξ with Aξ = τ and 0 ≤ ξ ≤ ξ̂: the proof
        that every required torque is realisable.
    """

    actuator_limits: tuple
    binding: tuple
    objective: str
    drive_torques: tuple

    def to_dict(self) -> dict:
        return {
            "actuator_limits": [exact_str(x) for x in self.actuator_limits],
            "binding": [None if b is None else b.to_dict() for b in self.binding],
            "objective": self.objective,
            "verified": True,
        }

    def text(self) -> str:
        lines = [f"objective: {self.objective}; every one of {len(self.drive_torques)} required torques verified"]
        for j, (x, b) in enumerate(zip(self.actuator_limits, self.binding), start=1):
            why = "no required torque loads it" if b is None else (
                f"{b.side} facet {sympy.sstr(facet_expression(b.normal))} at sample {b.sample} ({', '.join(exact_str(t) for t in b.torque)})"
            )
            lines.append(f"xi{j} >= {exact_str(x)}  ~ {float(x):.6g}  [{why}]")
        return "\n".join(lines) + "\n"

    def latex(self) -> str:
        rows = [(j, sympy.latex(x), b) for j, (x, b) in enumerate(zip(self.actuator_limits, self.binding), start=1)]
        return render("sizing.tex", rows=rows, facet=lambda c: sympy.latex(facet_expression(c, sympy.symbols(f"tau_1:{len(c) + 1}"))), objective=self.objective)




def size_actuators(A, torques, objective: str = "total") -> Sizing:
    """The least drive limits ξ̂ whose domain holds every required torque (Eq. 25).

    Parameters
    ----------
    A : matrix-like, n × k, numeric; sign-normalised (μ > 0) when k = n + 1
    torques : sequence of n-vectors
        The required torques: a box's corners (:func:`box_vertices`), a
        polytope's vertices, or samples (:func:`read_samples`).
    objective : ``"total"`` or ``"max"``
        For k > n + 1: least Σξ̂_j, or least max ξ̂_j then least total.
        For k = n + 1 the least limits are unique and it is ignored.

    Raises
    ------
    InputError
        Wrong lengths, a symbolic A, a null vector with a negative entry
        (k = n + 1: flip those motors first, Eq. 17), or a drive that no bias
        can load.

    Examples
    --------
    Eq. 17's arm and the box |τ₁| ≤ 100, |τ₂| ≤ 50:

    >>> from sympy import Rational as R
    >>> A = [[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]]
    >>> [str(x) for x in size_actuators(A, box_vertices([100, 50])).actuator_limits]
    ['625/64', '3125/256', '125/48']
    """
    A = _as_matrix(A)
    n, k = A.shape
    if A.free_symbols:
        raise InputError("sizing needs a numeric structure matrix; substitute the tooth numbers")
    if objective not in ("total", "max"):
        raise InputError(f"the objective is 'total' or 'max', got {objective!r}")
    taus = [_column(t, n, f"required torque {s}") for s, t in enumerate(torques, start=1)]
    if not taus:
        raise InputError("no required torques given")
    if k == n + 1:
        for j, m in enumerate(null_vector(A), start=1):
            if m < 0:
                raise InputError(f"null vector entry {j} is negative: redefine motor {j}'s sense first (Eq. 17)")
        limits, binding = _decoupled(A, taus)
        objective = "decoupled"
    else:
        _require_controllable(A)
        limits, binding = _programme(A, taus, objective)
    solve = _solver(A)
    realised = []
    for s, tau in enumerate(taus, start=1):
        sol = solve(tau, preload=0, limits=list(limits))
        if sol is None:
            raise InputError(f"internal check failed: required torque {s} is not realisable")
        realised.append(sol.drive_torques)
    return Sizing(tuple(limits), tuple(binding), objective, tuple(realised))


def _side(A, c, j) -> tuple[sympy.ImmutableMatrix, str]:
    c = sympy.ImmutableMatrix(_primitive(list(c)))
    return c, "upper" if (c.T * A[:, j - 1])[0] > 0 else "lower"


def _decoupled(A, taus):
    """Eq. 25: ξ̂_j = max(0, max over facets of j and torques of wᵀτ)."""
    k = A.cols
    best = [(sympy.Integer(0), None)] * k
    for b in drive_bounds(A):
        for s, tau in enumerate(taus, start=1):
            value = (b.weights.T * tau)[0]
            if value > best[b.drive - 1][0]:
                best[b.drive - 1] = (value, (b.weights, s))
    limits = [v for v, _ in best]
    binding = [
        None if why is None else Binding(j, *_side(A, why[0], j), taus[why[1] - 1], why[1])
        for j, (_, why) in enumerate(best, start=1)
    ]
    return limits, binding


def _programme(A, taus, objective):
    """The linear programme in ξ̂ over the facet sides (module docstring)."""
    n, k = A.shape
    planes = hyperplanes(A)
    C = sympy.Matrix.hstack(*[c for c, _ in planes]).T
    along, at = C * A, C * sympy.Matrix.hstack(*taus)  # c·A_j and c·τ, a row a facet
    rows, rhs, facets = [], [], []
    for p, (c, _) in enumerate(planes):
        d = list(along.row(p))
        for sign, side in ((1, "upper"), (-1, "lower")):
            values = [sign * x for x in at.row(p)]
            need = max(values)
            if need > 0:
                rows.append([-max(0, sign * x) for x in d])
                rhs.append(-need)
                facets.append((c, side, values.index(need) + 1))
    if not rows:
        return [sympy.Integer(0)] * k, [None] * k
    G, h = sympy.Matrix(rows), sympy.Matrix(rhs)
    bounds = [(0, None)] * k
    if objective == "max":
        Gt = sympy.Matrix.hstack(G, sympy.zeros(G.rows, 1)).col_join(sympy.Matrix.hstack(sympy.eye(k), -sympy.ones(k, 1)))
        ht = h.col_join(sympy.zeros(k, 1))
        top = exact_linprog([0] * k + [1], ub=(Gt, ht), bounds=bounds + [(0, None)])[k]
        bounds = [(0, top)] * k
    x = exact_linprog([1] * k, ub=(G, h), bounds=bounds)
    binding = []
    for j in range(k):
        tight = [f for i, f in enumerate(facets) if G[i, j] != 0 and (G.row(i) * x)[0] == h[i]]
        if x[j] == 0 or not tight:
            binding.append(None)
        else:
            c, side, s = tight[0]
            binding.append(Binding(j + 1, c, side, taus[s - 1], s))
    return list(x), binding


@dataclass(frozen=True)
class Requirements:
    """What a designer asks of the arm, from a spec's ``[requirements]`` table.

    Attributes
    ----------
    torques : tuple of sympy.ImmutableMatrix
        The required joint torques (a box's vertices, given vertices, or
        samples); empty when the table gives none.
    objective : str
        ``total`` or ``max``, for k > n + 1.
    pose, accel, vel : optional
        End-effector requirements at a pose (Eq. 14): joint angles and the
        magnitudes a_s and v_s; ``None`` when not given.
    """

    torques: tuple[sympy.ImmutableMatrix, ...] = ()
    objective: str = "total"
    pose: tuple | None = None
    accel: sympy.Expr | None = None
    vel: sympy.Expr | None = None


_REQUIREMENTS = {"box", "vertices", "samples", "objective", "pose", "accel", "vel"}


def requirements_from_table(table: dict, n: int, source: str = "<spec>", folder: Path | None = None) -> Requirements:
    """Read a spec's ``[requirements]`` table strictly.

    Keys: one of ``box = [T1, ..., Tn]`` (|τ_i| ≤ T_i), ``vertices = [[...],
    ...]`` or ``samples = "file.csv"`` (relative to the spec's folder), an
    optional ``objective = "total" | "max"``, and for end-effector sizing
    ``pose = [q1, ...]``, ``accel = a_s``, ``vel = v_s``.  Decimal numbers
    are read exactly (the TOML float 40.96 is 1024/25).

    Examples
    --------
    >>> r = requirements_from_table({"box": [100, 50]}, 2)
    >>> [list(t) for t in r.torques][:2]
    [[-100, -50], [-100, 50]]
    """
    unknown = sorted(set(table) - _REQUIREMENTS)
    if unknown:
        raise InputError(f"{source}: unknown key [requirements].{unknown[0]} (known: {', '.join(sorted(_REQUIREMENTS))})")
    given = [key for key in ("box", "vertices", "samples") if key in table]
    if len(given) > 1:
        raise InputError(f"{source}: [requirements] takes one of box, vertices, samples, not {' and '.join(given)}")

    def numbers(value, what):
        if not isinstance(value, list):
            raise InputError(f"{source}: [requirements].{what} must be a list")
        return [parse_number(x, f"{source}: [requirements].{what}") for x in value]

    torques: list = []
    if "box" in table:
        box = numbers(table["box"], "box")
        if len(box) != n:
            raise InputError(f"{source}: [requirements].box needs {n} numbers at least 0")
        try:
            torques = box_vertices(box)  # which checks every bound is a number at least 0
        except InputError as err:
            raise InputError(f"{source}: [requirements].{err}") from None
    elif "vertices" in table:
        torques = vertex_torques(table["vertices"], n, f"{source}: [requirements].vertices")
    elif "samples" in table:
        path = (folder or Path(".")) / str(table["samples"])
        if not path.is_file():
            raise InputError(f"{source}: [requirements].samples: no such file: {path}")
        torques = read_samples(path.read_text(), n)
    objective = table.get("objective", "total")
    if objective not in ("total", "max"):
        raise InputError(f"{source}: [requirements].objective must be total or max, got {objective!r}")
    pose = tuple(numbers(table["pose"], "pose")) if "pose" in table else None
    accel, vel = (parse_number(table[k], f"{source}: [requirements].{k}") if k in table else None for k in ("accel", "vel"))
    return Requirements(tuple(torques), objective, pose, accel, vel)
