"""End-effector sizing for ``synthesis size`` (Eq. 26–44): arguments and their run.

Not a command of its own (the leading underscore keeps it from being
discovered): ``synthesis size`` adds :func:`add_end_effector_arguments` to its
parser and calls :func:`run_end_effector` with the structure matrix and the
:class:`~synthesis.dynamics.Arm` of the spec.  The parser must also carry
``--format text|json|latex`` and ``--out`` (``_common.add_output``).

JSON at one pose (every exact value a sympy string, ``null`` when there is
no exact form, beside its float)::

    {"pose": {"exact": ["0", "pi/2"], "float": [0.0, 1.5708]},
     "accel": "1", "vel": "1", "weights": {"accel": [["1", "0"], ...], "vel": [...]},
     "structure_matrix": [["1024/25", "-1024/25", "0"], ...], "flipped_drives": [2],
     "drives": [{"drive": 1,
                 "acceleration": {"exact": "...", "float": 0.05}, "velocity": {...},
                 "gravity": {...}, "total": {...},
                 "binding_facet": {"omits": [2, 1], "weights": ["25/1024", "0"]},
                 "facets": [{"omits": [2, 1], "weights": [...], "F": [...], "H": [[...]], "g": "...",
                             "acceleration": {...}, "velocity": {...}, "gravity": {...}, "total": {...}},
                            ...]},
                ...]}

The drive-level terms are those of the binding facet, ``total`` is the
rating ξ̂_j.  Over a workspace (``--over-workspace N``, floats)::

    {"points": N, "axes": [[...], ...], "accel": "...", "vel": "...", "weights": {...},
     "structure_matrix": [...], "flipped_drives": [...], "skipped": 0,
     "drives": [{"drive": 1, "rating": 0.61, "pose": [0.1, 1.9]}, ...]}
"""

from __future__ import annotations

import argparse

from ..dynamics import Arm, effector_terms, equations_of_motion
from ..effector import (
    Ratings,
    Term,
    WorkspaceRatings,
    derivation_latex,
    end_effector_ratings,
    plot_workspace,
    weight_matrix,
    workspace_ratings,
)
from ..io import InputError, exact_rows, exact_str, parse_json, parse_number
from ..statics import normalize_signs
from ._common import Progress, emit, to_json

__all__ = ["add_end_effector_arguments", "run_end_effector"]


def add_end_effector_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--pose``, ``--accel``, ``--vel``, ``--weights``, ``--over-workspace`` and ``--plot``."""
    group = parser.add_argument_group("end-effector performance (Eq. 26-44)")
    group.add_argument("--pose", metavar="JSON", help="joint angles in radians, e.g. '[0.5, \"pi/3\"]' (exact)")
    group.add_argument("--accel", metavar="A_S", help="end-effector acceleration magnitude a_s (Eq. 14)")
    group.add_argument("--vel", metavar="V_S", help="end-effector velocity magnitude v_s (Eq. 14)")
    group.add_argument(
        "--weights", nargs=2, metavar=("W_A", "W_V"),
        help="weight matrices of Eq. 14 as JSON, a matrix or a diagonal list each (default identity)",
    )
    group.add_argument(
        "--over-workspace", type=int, metavar="N",
        help="instead of one pose, the largest rating per drive over N grid points per joint range",
    )
    group.add_argument("--plot", metavar="FILE", help="with --over-workspace: plot the ratings (png, pdf or svg)")


def _term(t: Term) -> dict:
    return {"exact": None if t.exact is None else exact_str(t.exact), "float": t.value}


def _common_dict(accel, vel, W_a, W_v, A, flipped) -> dict:
    return {
        "accel": exact_str(accel),
        "vel": exact_str(vel),
        "weights": {"accel": exact_rows(W_a), "vel": exact_rows(W_v)},
        "structure_matrix": exact_rows(A),
        "flipped_drives": list(flipped),
    }


def ratings_dict(r: Ratings) -> dict:
    """The JSON layout of the module docstring for one pose."""
    drives = []
    for d in r.drives:
        b = d.binding
        facets = [
            {
                "omits": [f.other, f.drive],
                "weights": [exact_str(x) for x in f.weights],
                "F": [exact_str(x) for x in f.F],
                "H": exact_rows(f.H),
                "g": exact_str(f.g),
                "acceleration": _term(f.acceleration),
                "velocity": _term(f.velocity),
                "gravity": _term(f.gravity),
                "total": _term(f.total),
            }
            for f in d.facets
        ]
        drives.append(
            {
                "drive": d.drive,
                "acceleration": _term(b.acceleration),
                "velocity": _term(b.velocity),
                "gravity": _term(b.gravity),
                "total": _term(b.total),
                "binding_facet": {"omits": [b.other, b.drive], "weights": [exact_str(x) for x in b.weights]},
                "facets": facets,
            }
        )
    pose = r.terms.pose
    return {
        "pose": {"exact": [exact_str(x) for x in pose], "float": [float(x) for x in pose]},
        **_common_dict(r.accel, r.vel, r.accel_weights, r.vel_weights, r.structure_matrix, r.flipped_drives),
        "drives": drives,
    }


def _flipped_note(flipped) -> str:
    if not flipped:
        return "drive senses as given"
    return f"drive sense{'s' if len(flipped) > 1 else ''} {', '.join(map(str, flipped))} redefined (Eq. 17)"


def ratings_text(r: Ratings) -> str:
    """A table per drive: the three terms of the binding facet, the rating, the facet; exact ratings below."""
    pose = ", ".join(exact_str(x) for x in r.terms.pose)
    lines = [
        f"pose ({pose}) rad; a_s = {exact_str(r.accel)}, v_s = {exact_str(r.vel)}; {_flipped_note(r.flipped_drives)}",
        f"{'drive':<6} {'Eq. 38':>12} {'Eq. 44':>12} {'Eq. 30':>12} {'rating':>12}  binding facet",
    ]
    for d in r.drives:
        b = d.binding
        terms = " ".join(f"{t.value:>12.6g}" for t in (b.acceleration, b.velocity, b.gravity, b.total))
        lines.append(f"{d.drive:<6} {terms}  omits drives {b.other}, {b.drive}")
    lines.append("")
    for d in r.drives:
        exact = "no exact form" if d.rating.exact is None else exact_str(d.rating.exact)
        lines.append(f"xi_hat_{d.drive} = {exact}")
    return "\n".join(lines) + "\n"


def workspace_dict(ws: WorkspaceRatings, points, accel, vel, W_a, W_v, A, flipped) -> dict:
    """The JSON layout of the module docstring over a workspace."""
    return {
        "points": points,
        "axes": [[float(x) for x in ax] for ax in ws.axes],
        **_common_dict(accel, vel, W_a, W_v, A, flipped),
        "skipped": ws.skipped,
        "drives": [{"drive": j, "rating": value, "pose": list(pose)} for j, value, pose in ws.largest()],
    }


def _workspace_text(data: dict) -> str:
    lines = [
        f"{data['points']} points per joint; a_s = {data['accel']}, v_s = {data['vel']}; "
        f"{_flipped_note(data['flipped_drives'])}; {data['skipped']} singular poses skipped",
        f"{'drive':<6} {'largest rating':>15}  at pose (rad)",
    ]
    for d in data["drives"]:
        lines.append(f"{d['drive']:<6} {d['rating']:>15.6g}  ({', '.join(f'{x:.6g}' for x in d['pose'])})")
    return "\n".join(lines) + "\n"


def _weights(args):
    if not args.weights:
        return None, None
    return tuple(parse_json(text, name) for text, name in zip(args.weights, ("W_A", "W_V")))


def run_end_effector(args: argparse.Namespace, A, arm: Arm) -> int:
    """Rate the drives of structure matrix ``A`` on ``arm`` from the parsed arguments.

    Writes text, JSON or LaTeX (one pose only) to ``args.out`` or stdout;
    ``--plot`` (with ``--over-workspace``) writes the plot.  Returns 0; bad
    input raises :class:`InputError`.
    """
    if args.accel is None or args.vel is None:
        raise InputError("end-effector sizing needs both --accel A_S and --vel V_S")
    accel, vel = parse_number(args.accel, "--accel"), parse_number(args.vel, "--vel")
    W_a, W_v = _weights(args)
    fmt, out = getattr(args, "format", "text"), getattr(args, "out", None)
    if args.over_workspace is None:
        if args.pose is None:
            raise InputError("give a --pose or --over-workspace N")
        if args.plot:
            raise InputError("--plot needs --over-workspace N")
        terms = effector_terms(equations_of_motion(arm), parse_json(args.pose, "--pose"))
        r = end_effector_ratings(A, terms, accel, vel, W_a, W_v)
        text = {"json": lambda: to_json(ratings_dict(r)), "latex": lambda: derivation_latex(r)}.get(fmt, lambda: ratings_text(r))()
        emit(text, out)
        return 0
    if args.pose is not None:
        raise InputError("--pose and --over-workspace exclude each other")
    if fmt == "latex":
        raise InputError("a workspace sweep has no LaTeX form; use --format text or json (the derivation is per pose)")
    points = args.over_workspace
    norm = normalize_signs(A)
    with Progress("sweeping poses", total=max(points, 0) ** arm.dof) as bar:
        ws = workspace_ratings(A, arm, accel, vel, points, W_a, W_v, on_pose=bar.step)
    data = workspace_dict(
        ws, points, accel, vel, weight_matrix(W_a, arm.dof, "W_a"), weight_matrix(W_v, arm.dof, "W_v"),
        norm.structure_matrix, norm.flipped_drives,
    )
    if args.plot:
        plot_workspace(ws, args.plot)
    emit(to_json(data) if fmt == "json" else _workspace_text(data), out)
    return 0
