"""``synthesis statics``, ``synthesis domain`` and ``synthesis size`` (Sec. 4–5, 7)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import sympy

from ..domain import closed_form, facet_expression, torque_domain
from ..failsafe import failsafe
from ..io import InputError, exact_rows, exact_str, parse_json, parse_matrix, parse_number
from ..plots import figure_bytes, plot_actuator_box, plot_domain
from ..dynamics import arm_from_table
from ..sizing import (
    Requirements,
    box_vertices,
    read_samples,
    requirements_from_table,
    size_actuators,
    vertex_torques,
)
from ..spec import MechanismSpec, load_spec
from ..statics import (
    normalize_signs,
    null_space,
    pseudo_inverse,
    solve_torques,
    unidirectional_controllability,
)
from ..templating import render
from ._common import add_output, emit, to_json
from ._dynamics import add_end_effector_arguments, run_end_effector


def register(commands) -> None:
    s = commands.add_parser(
        "statics",
        help="null space, pseudo-inverse, bias and fail-safe analysis of a structure matrix",
        description="Statics of tau = A xi: the null space, the sign normalisation (Eq. 16 -> 17), the "
        "pseudo-inverse, and for a required torque the drive torques xi = A+ tau + lambda mu (Eq. 11-12) "
        "with the least bias keeping every drive at the preload; then each drive's loss (Sec. 7). "
        "svg/png draw the actuator box 0 <= xi <= xi_hat with the null vector (Fig. 8; k = 3, needs --limits).",
    )
    _add_matrix(s)
    s.add_argument("--torque", metavar="JSON", help="a required joint torque, e.g. '[100, 50]'")
    s.add_argument("--preload", metavar="P", default="0", help="least drive torque xi_min, a number or a JSON list (default 0)")
    s.add_argument("--limits", metavar="JSON", help="drive limits xi_hat, one per drive")
    add_output(s, ["text", "json", "latex", "svg", "png"])
    s.set_defaults(func=run_statics)

    d = commands.add_parser(
        "domain",
        help="the available joint-torque domain: facets and vertices (Eq. 19, 23)",
        description="The available joint-torque domain {A xi : 0 <= xi <= xi_hat}: its inequalities, symbolic "
        "in xi1..xik or numeric with --limits, and its vertices. svg/png draw it (n = 2 or 3; needs --limits).",
    )
    _add_matrix(d)
    d.add_argument("--limits", metavar="JSON", help="drive limits xi_hat, one per drive")
    d.add_argument("--box", metavar="JSON", help="a required box |tau_i| <= T_i to draw inside the plot")
    add_output(d, ["text", "json", "latex", "svg", "png"])
    d.set_defaults(func=run_domain)

    z = commands.add_parser(
        "size",
        help="the least actuator limits for a required joint-torque domain (Eq. 25)",
        description="Actuator sizing (Eq. 25): the least drive limits whose available domain holds every "
        "required joint torque, with the facet that binds each; a linear programme for k > n+1.",
    )
    add_size_options(z)
    add_output(z, ["text", "json", "latex"])
    z.set_defaults(func=run_size)


def _add_matrix(parser) -> None:
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument(
        "--matrix", metavar="JSON",
        help="the structure matrix A (n x k) as JSON rows; entries numbers or strings like \"1024/25\"",
    )
    source.add_argument(
        "--spec", metavar="SPEC.toml",
        help="a mechanism spec: its structure matrix (exact with its tooth numbers, else A(N))",
    )


def read_matrix(args) -> sympy.ImmutableMatrix:
    """The structure matrix of ``--matrix`` (JSON) or ``--spec`` (the one place it is read)."""
    if args.matrix is not None:
        return parse_matrix(args.matrix, "--matrix")
    return spec_matrix(load_spec(args.spec))


def spec_matrix(spec: MechanismSpec) -> sympy.ImmutableMatrix:
    """A spec's structure matrix in the motor senses of Eq. 17.

    With all tooth numbers known, the exact numeric matrix, its columns
    flipped so that the null vector is positive (k = n+1; the flipped drives
    are named on stderr); else A(N) as the mechanism gives it.
    """
    symbolic, A = spec.known_structure_matrix()
    if A is None:
        return symbolic
    if A.cols != A.rows + 1:
        return A
    normalized = normalize_signs(A)
    if normalized.flipped_drives:
        drives = ", ".join(map(str, normalized.flipped_drives))
        print(f"{spec.source}: motor senses redefined so that the null vector is positive (Eq. 17): drive {drives}",
              file=sys.stderr)
    return normalized.structure_matrix


def _vector(value: str | None, what: str, length: int | None = None):
    """A JSON list of exact numbers (or a single number), or None."""
    if value is None:
        return None
    data = parse_json(value, what)
    if not isinstance(data, list):
        data = [data]
    if length is not None and len(data) != length:
        raise InputError(f"{what} needs {length} entries, got {len(data)}")
    return [parse_number(x, f"{what} entry {i}") for i, x in enumerate(data, start=1)]


def _limits(value: str | None, k: int):
    limits = _vector(value, "--limits", k)
    for j, x in enumerate(limits or [], start=1):
        if not x.is_number or x.is_negative:
            raise InputError(f"--limits entry {j} must be a number at least 0, got {x}")
    return limits


def _flat(M) -> list[str]:
    return [exact_str(x) for x in M]


# -- statics -----------------------------------------------------------------


def statics_report(A, torque=None, preload=0, limits=None) -> dict:
    """The data of ``synthesis statics`` as plain JSON values."""
    n, k = A.shape
    control = unidirectional_controllability(A)
    report = {"shape": [n, k], "structure_matrix": exact_rows(A), "null_space": exact_rows(null_space(A).T)}
    report["controllable"] = control.controllable
    report["dead_drives"] = list(control.dead_drives)
    work = A
    if k == n + 1 and control.controllable and all(m.is_positive or m.is_negative for m in null_space(A)):
        norm = normalize_signs(A)
        work = norm.structure_matrix
        report["flipped_drives"] = list(norm.flipped_drives)
        report["normalized_matrix"] = exact_rows(work)
        report["normalized_null_vector"] = _flat(norm.null_vector)
    report["pseudo_inverse"] = exact_rows(pseudo_inverse(work))
    if torque is not None:
        if not control.controllable:
            raise InputError(f"not unidirectionally controllable: drive {control.dead_drives[0]} cannot be biased")
        if work.free_symbols:
            raise InputError("the bias needs a numeric structure matrix; substitute the tooth numbers")
        sol = solve_torques(work, torque, preload, limits)
        report["torque"] = [exact_str(x) for x in torque]
        report["feasible"] = sol is not None
        if sol is not None:
            report["particular"] = _flat(sol.particular)
            report["homogeneous"] = _flat(sol.homogeneous)
            report["orthogonality"] = exact_str((sol.particular.T * sol.homogeneous)[0])
            report["bias"] = [exact_str(x) for x in sol.bias]
            report["drive_torques"] = _flat(sol.drive_torques)
    report["failsafe"] = [{key: v for key, v in x.to_dict().items() if key != "domain"} for x in failsafe(A)]
    return report


def _statics_text(r: dict) -> str:
    mat = lambda rows: "\n".join("  [" + ", ".join(row) + "]" for row in rows)  # noqa: E731
    lines = [f"structure matrix ({r['shape'][0]} x {r['shape'][1]}):", mat(r["structure_matrix"])]
    lines.append("null space (one vector a row):")
    lines.append(mat(r["null_space"]))
    if r["controllable"]:
        lines.append("unidirectionally controllable: yes")
    else:
        lines.append(f"unidirectionally controllable: no; every null vector is zero on drive {', '.join(map(str, r['dead_drives']))}")
    if "flipped_drives" in r:
        flipped = ", ".join(map(str, r["flipped_drives"])) or "none"
        lines.append(f"motor senses redefined (Eq. 17): {flipped}; normalised null vector [{', '.join(r['normalized_null_vector'])}]")
        lines.append("normalised matrix:")
        lines.append(mat(r["normalized_matrix"]))
    lines.append("pseudo-inverse A+ = A^T (A A^T)^-1" + (" (of the normalised matrix):" if "flipped_drives" in r else ":"))
    lines.append(mat(r["pseudo_inverse"]))
    if "torque" in r:
        lines.append(f"torque: [{', '.join(r['torque'])}]")
        if not r["feasible"]:
            lines.append("no drive torques within the limits produce it")
        else:
            lines.append(f"particular A+ tau: [{', '.join(r['particular'])}]")
            lines.append(f"homogeneous: [{', '.join(r['homogeneous'])}]  (bias {', '.join(r['bias'])})")
            lines.append(f"particular . homogeneous = {r['orthogonality']} (Eq. 12)")
            lines.append(f"drive torques: [{', '.join(r['drive_torques'])}]")
    lines.append("fail-safe (Sec. 7):")
    for x in r["failsafe"]:
        reach = "every torque reachable in both senses" if x["every_torque_reachable"] else "rank drops: some torques lost"
        lines.append(f"  drive {x['drive']} lost: {reach}; backlash control {'kept' if x['backlash_control'] else 'lost'}")
    return "\n".join(lines) + "\n"


def run_statics(args: argparse.Namespace) -> int:
    A = read_matrix(args)
    n, k = A.shape
    torque = _vector(args.torque, "--torque", n)
    preload = _vector(args.preload, "--preload")
    preload = preload[0] if len(preload) == 1 else preload
    limits = _limits(args.limits, k)
    if args.format in ("svg", "png"):
        if limits is None:
            raise InputError("a plot needs numeric --limits")
        work = normalize_signs(A).structure_matrix if k == n + 1 else A
        emit(figure_bytes(plot_actuator_box(work, limits), args.format), args.out)
        return 0
    r = statics_report(A, torque, preload, limits)
    if args.format == "json":
        emit(to_json(r), args.out)
    elif args.format == "latex":
        emit(_statics_latex(A, r), args.out)
    else:
        emit(_statics_text(r), args.out)
    return 0


def _statics_latex(A, r: dict) -> str:
    mat = lambda rows: sympy.latex(sympy.Matrix([[sympy.sympify(x) for x in row] for row in rows]))  # noqa: E731
    col = lambda xs: sympy.latex(sympy.Matrix([sympy.sympify(x) for x in xs]))  # noqa: E731
    return render(
        "statics.tex",
        A=sympy.latex(A),
        null_space=mat(r["null_space"]),
        normalized=mat(r["normalized_matrix"]) if "normalized_matrix" in r else None,
        pinv=mat(r["pseudo_inverse"]),
        r=r,
        col=col,
    )


# -- domain ------------------------------------------------------------------


def run_domain(args: argparse.Namespace) -> int:
    A = read_matrix(args)
    n, k = A.shape
    limits = _limits(args.limits, k)
    box = _box(args.box, n) if args.box else None
    if args.format in ("svg", "png"):
        if limits is None:
            raise InputError("a plot needs numeric --limits")
        emit(figure_bytes(plot_domain(A, limits, box), args.format), args.out)
        return 0
    domain = torque_domain(A, limits)
    planes = closed_form(A) if A.free_symbols and k == n + 1 and limits is None else ()
    if args.format == "json":
        data = domain.to_dict() | ({"closed_form": [p.to_dict() for p in planes]} if planes else {})
        emit(to_json(data), args.out)
    elif args.format == "latex":
        closed = render("closed_form.tex", rows=[p.latex() for p in planes]) if planes else ""
        emit(domain.latex() + closed, args.out)
    else:
        lines = [f"omitting drives {p.omitted}: {sympy.sstr(facet_expression(p.normal))} between "
                 f"{sympy.sstr(p.bounds()[0])} and {sympy.sstr(p.bounds()[1])}" for p in planes]
        emit(domain.text() + ("closed form (Eq. 23):\n" + "\n".join(lines) + "\n" if planes else ""), args.out)
    return 0


def _box(value: str, n: int):
    T = _vector(value, "--box", n)
    for i, t in enumerate(T, start=1):
        if not t.is_number or t.is_negative:
            raise InputError(f"--box entry {i} must be a number at least 0, got {t}")
    return T


# -- size --------------------------------------------------------------------


def add_size_options(parser) -> None:
    """The options of ``synthesis size``: the matrix, and the required joint torques
    or the end-effector performance (Eq. 26–44, with a spec that has an ``[arm]``)."""
    _add_matrix(parser)
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--box", metavar="JSON", help="the required box |tau_i| <= T_i, e.g. '[100, 50]'")
    mode.add_argument("--vertices", metavar="JSON", help="the required polytope by its vertices, a JSON list of torques")
    mode.add_argument("--samples", metavar="FILE.csv", help="sampled required torques, one row a sample (a header row is skipped)")
    parser.add_argument("--objective", choices=["total", "max"],
                        help="for k > n+1: least total or least largest rating (default total, or the spec's)")
    add_end_effector_arguments(parser)


def required_torques(args, n: int, requirements: Requirements | None = None) -> list:
    """The required joint torques of the chosen mode, else the spec's ``[requirements]``."""
    if args.box is not None:
        return box_vertices(_box(args.box, n))
    if args.vertices is not None:
        return vertex_torques(args.vertices, n, "--vertices")
    if args.samples is not None:
        path = Path(args.samples)
        if not path.is_file():
            raise InputError(f"--samples: no such file: {args.samples}")
        return read_samples(path.read_text(), n)
    if requirements is None or not requirements.torques:
        raise InputError("give --box, --vertices or --samples (or a --spec whose [requirements] has one)")
    return list(requirements.torques)


def _requirements(spec: MechanismSpec | None, n: int) -> Requirements | None:
    if spec is None:
        return None
    return requirements_from_table(spec.requirements, n, spec.source, Path(spec.source).parent)


def run_size(args: argparse.Namespace) -> int:
    spec = load_spec(args.spec) if args.spec is not None else None
    A = parse_matrix(args.matrix, "--matrix") if spec is None else spec_matrix(spec)
    if any(v is not None for v in (args.pose, args.accel, args.vel, args.over_workspace)):
        if spec is None or not spec.arm:
            raise InputError("end-effector sizing needs --spec with an [arm] table")
        return run_end_effector(args, A, arm_from_table(spec.arm, spec.source))
    requirements = _requirements(spec, A.rows)
    objective = args.objective or (requirements.objective if requirements else "total")
    sizing = size_actuators(A, required_torques(args, A.rows, requirements), objective)
    if args.format == "json":
        emit(to_json(sizing.to_dict()), args.out)
    elif args.format == "latex":
        emit(sizing.latex(), args.out)
    else:
        emit(sizing.text(), args.out)
    return 0
