"""End-effector sizing for ``synthesis size`` (Eq. 26–44): its arguments and the one call.

Not a command of its own (the leading underscore keeps it from being
discovered): ``synthesis size`` adds :func:`add_end_effector_arguments` to its
parser and calls :func:`run_end_effector` with the structure matrix and the
:class:`~synthesis.arm.Arm` of the spec.  The parser must also carry
``--format text|json|latex`` and ``--out`` (``_common.add_output``).

The work is :func:`synthesis.effector.rate_drives`; the JSON layouts are
those of :meth:`synthesis.effector.Ratings.to_dict` (one pose) and
:meth:`synthesis.workspace.WorkspaceRatings.to_dict` (``--over-workspace``).
A pose of multiples of π is rated exactly, any other in floats (every
``"exact"`` is then ``null``).

References
----------
Chang & Tsai 1993, Sec. 6, Eq. 13-44 (through :mod:`synthesis.effector`).

See Also
--------
synthesis.cli.statics : the ``size`` command that carries these arguments.
synthesis.effector : ``rate_drives`` and the result objects written here.
"""

from __future__ import annotations

import argparse
import contextlib
from typing import TYPE_CHECKING

from ..inputs import InputError, parse_json
from ._common import Progress, emit, to_json

if TYPE_CHECKING:
    from ..arm import Arm

__all__ = ["add_end_effector_arguments", "run_end_effector"]


def add_end_effector_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--pose``, ``--accel``, ``--vel``, ``--weights``, ``--over-workspace`` and ``--plot``."""
    group = parser.add_argument_group("end-effector performance (Eq. 26-44)")
    group.add_argument("--pose", metavar="JSON",
                       help="joint angles in radians, e.g. '[0.5, \"pi/3\"]': multiples of pi are rated exactly, "
                            "any other pose in floats")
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


def run_end_effector(args: argparse.Namespace, A, arm: Arm) -> int:
    """Rate the drives of structure matrix ``A`` on ``arm`` from the parsed arguments.

    With ``args.spec`` the spec's own A(N) is rated (``A`` may already be
    sign-normalised by the caller), so that the drives reported as flipped
    are those flipped from the spec.  Writes text, JSON or LaTeX (one pose
    only) to ``args.out`` or stdout; ``--plot`` (with ``--over-workspace``)
    writes the plot.  Returns 0; bad input raises :class:`InputError`.
    """
    # the dynamics (sympy.physics, numpy) load only when a size run rates the end effector
    from ..analysis import analyze
    from ..effector import rate_drives
    from ..io import parse_number
    from ..spec import load_spec
    from ..workspace import plot_format, plot_workspace

    if args.accel is None or args.vel is None:
        raise InputError("end-effector sizing needs both --accel A_S and --vel V_S")
    if args.plot and args.over_workspace is None:
        raise InputError("--plot needs --over-workspace N")
    if args.plot:
        plot_format(args.plot)  # a file matplotlib cannot write is refused before the sweep
    fmt = getattr(args, "format", "text")
    if fmt == "latex" and args.over_workspace is not None:
        raise InputError("a workspace sweep has no LaTeX form; use --format text or json (the derivation is per pose)")
    if getattr(args, "spec", None):
        as_written = load_spec(args.spec).known_structure_matrix()[1]
        A = A if as_written is None else as_written
    W_a, W_v = (parse_json(text, name) for text, name in zip(args.weights, ("W_A", "W_V"))) if args.weights else (None, None)
    pose = None if args.pose is None else parse_json(args.pose, "--pose")
    bar = Progress("sweeping poses", total=max(args.over_workspace, 0) ** arm.dof) if args.over_workspace else None
    with bar or contextlib.nullcontext():
        result = rate_drives(A, arm, accel=parse_number(args.accel, "--accel"), vel=parse_number(args.vel, "--vel"),
                             pose=pose, points=args.over_workspace, W_a=W_a, W_v=W_v, on_pose=bar and bar.step)
    if args.plot:
        plot_workspace(result, args.plot)
    work = analyze(A).in_stated_senses()  # the senses rate_drives rates in, stated as every command does
    text = {"json": lambda: to_json(result.to_dict() | {"senses": work.senses, "redefined_drives": list(work.redefined)}),
            "latex": lambda: "".join(f"% {line}\n" for line in work.statement()) + result.to_latex()}
    emit(text.get(fmt, lambda: "".join(f"{line}\n" for line in work.statement()) + result.to_text())(), getattr(args, "out", None))
    return 0
