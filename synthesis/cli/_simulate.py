"""``synthesis simulate``: backlash simulation of a spec's arm under both controllers.

Not registered here (the leading underscore keeps it from discovery): the
command that reads a mechanism spec calls :func:`add_simulate_arguments` on
its parser and :func:`run_simulate` with the spec's exact structure matrix.

Options
-------
``--controller conventional|redundant|both`` (default both),
``--trajectory JSON`` (keys ``start``, ``goal``, ``cycles``, ``move_time``,
``dwell``; default start 0, goal +0.5, −0.5, … rad, 2 cycles, 0.4 s moves,
0.3 s dwells), ``--parameters JSON`` (any field of
:class:`synthesis.simulate.Parameters`), ``--format text|json|png``,
``--out FILE``.

The JSON output (a contract)
----------------------------
Floats are rounded to 6 significant digits, exact numbers are strings::

    {
      "structure_matrix": [["1024/25", "1024/25", "0"], ...],   # as given
      "parameters": {"backlash": 0.001, ...},                   # arm side, SI
      "trajectory": {"waypoints": [[0.0, 0.0], ...], "move_time": 0.4,
                     "dwell": 0.3, "duration": 5.6},
      "simulations": [                                          # conventional first
        {"controller": "conventional" | "redundant",
         "structure_matrix": [[...]],       # I, or A with motor senses normalised (Eq. 17)
         "max_tracking_error": [rad per joint],
         "rms_tracking_error": [rad per joint],
         "lines": [{"line": 1,              # 1-based drive
                    "contact_losses": int,
                    "max_impact_velocity": rad/s at the arm (0 without impacts),
                    "torque_range": [min, max]}],   # N·m at the arm
         "end_positions": [[rad per joint], ...],   # end of each dwell at the goal
         "repeatability": [rad per joint]}          # max − min of end_positions
      ],
      "repeatability_ratio": [per joint] | null     # conventional / redundant, with both
    }
"""

from __future__ import annotations

import argparse

import numpy as np

from ..io import InputError, exact_rows, parse_json
from ..render.figures import figure_bytes
from ..simulate import Parameters, bidirectional_moves, plot_simulations, simulate
from ._common import add_output, emit, to_json

__all__ = ["add_simulate_arguments", "run_simulate"]

_TRAJECTORY_KEYS = ("start", "goal", "cycles", "move_time", "dwell")


def add_simulate_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``synthesis simulate`` (module docstring) to a parser."""
    parser.add_argument("--controller", choices=["both", "conventional", "redundant"], default="both",
                        help="which controller to simulate (default both)")
    parser.add_argument("--trajectory", metavar="JSON",
                        help='point-to-point moves, e.g. \'{"start": [0, 0], "goal": [0.5, -0.5], "cycles": 2, '
                        '"move_time": 0.4, "dwell": 0.3}\'')
    parser.add_argument("--parameters", metavar="JSON",
                        help='model numbers at the arm side, e.g. \'{"backlash": 0.002, "preload": 1}\'')
    add_output(parser, ["text", "json", "png"])


def _object(text, what, keys):
    value = parse_json(text, what) if text else {}
    if not isinstance(value, dict):
        raise InputError(f"{what} must be a JSON object")
    unknown = sorted(set(value) - set(keys))
    if unknown:
        raise InputError(f"unknown key {unknown[0]!r} in {what}; known: {', '.join(keys)}")
    return value


def _floats(value, what):
    values = value if isinstance(value, list) else [value]
    try:
        return [float(x) for x in values]
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers, got {value!r}") from None


def _trajectory(text, n):
    spec = _object(text, "--trajectory", _TRAJECTORY_KEYS)
    start = _floats(spec.get("start", [0] * n), "trajectory start")
    goal = _floats(spec.get("goal", [0.5 * (-1) ** i for i in range(n)]), "trajectory goal")
    if len(start) != n or len(goal) != n:
        raise InputError(f"trajectory start and goal need {n} joint angles")
    cycles = spec.get("cycles", 2)
    if not isinstance(cycles, int) or isinstance(cycles, bool):
        raise InputError(f"trajectory cycles must be an integer, got {cycles!r}")
    times = {k: _floats(spec[k], f"trajectory {k}")[0] for k in ("move_time", "dwell") if k in spec}
    return bidirectional_moves(start, goal, cycles, **times)


def _parameters(text):
    fields = tuple(Parameters.__dataclass_fields__)
    return Parameters(**{k: _floats(v, f"parameter {k}")[0] for k, v in _object(text, "--parameters", fields).items()})


def _g(x) -> float:
    return float(f"{float(x):.6g}")


def _summary(s) -> dict:
    err = s.tracking_error
    lines = [
        {"line": j, "contact_losses": losses, "max_impact_velocity": _g(max(impacts, default=0.0)),
         "torque_range": [_g(f.min()), _g(f.max())]}
        for j, (losses, impacts, f) in enumerate(
            zip(s.contact_losses, s.response.impact_velocities, s.line_torques), start=1)
    ]
    return {
        "controller": s.controller,
        "structure_matrix": exact_rows(s.structure_matrix),
        "max_tracking_error": [_g(x) for x in np.abs(err).max(1)],
        "rms_tracking_error": [_g(x) for x in np.sqrt((err**2).mean(1))],
        "lines": lines,
        "end_positions": [[_g(x) for x in row] for row in s.end_positions],
        "repeatability": [_g(x) for x in s.repeatability],
    }


def _text(data) -> str:
    out = [f"{len(data['trajectory']['waypoints']) - 1} moves, {data['trajectory']['duration']:g} s"]
    for s in data["simulations"]:
        out.append(f"{s['controller']}: max tracking error {s['max_tracking_error']} rad, "
                   f"repeatability {s['repeatability']} rad")
        for line in s["lines"]:
            out.append(f"  line {line['line']}: {line['contact_losses']} contact losses, "
                       f"max impact velocity {line['max_impact_velocity']:g} rad/s, "
                       f"torque {line['torque_range'][0]:g} .. {line['torque_range'][1]:g} N m")
    if data["repeatability_ratio"]:
        out.append(f"repeatability conventional / redundant: {data['repeatability_ratio']}")
    return "\n".join(out) + "\n"


def run_simulate(args: argparse.Namespace, A) -> int:
    """Simulate the arm of the exact structure matrix A as the options ask; returns 0."""
    n = A.rows
    trajectory = _trajectory(args.trajectory, n)
    parameters = _parameters(args.parameters)
    names = ["conventional", "redundant"] if args.controller == "both" else [args.controller]
    sims = [simulate(A, name, trajectory, parameters=parameters) for name in names]
    if args.format == "png":
        emit(figure_bytes(plot_simulations(sims), "png"), args.out)
        return 0
    ratio = None
    if len(sims) == 2:
        ratio = [_g(c / r) if r > 0 else None for c, r in zip(sims[0].repeatability, sims[1].repeatability)]
    data = {
        "structure_matrix": exact_rows(A),
        "parameters": {k: _g(v) for k, v in vars(parameters).items()},
        "trajectory": {"waypoints": [list(w) for w in trajectory.waypoints], "move_time": trajectory.move_time,
                       "dwell": trajectory.dwell, "duration": _g(trajectory.duration)},
        "simulations": [_summary(s) for s in sims],
        "repeatability_ratio": ratio,
    }
    emit(to_json(data) if args.format == "json" else _text(data), args.out)
    return 0
