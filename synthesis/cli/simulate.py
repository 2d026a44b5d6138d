"""``synthesis simulate SPEC``: the backlash simulation of a spec's arm under both controllers.

A thin layer: parse the options, call :func:`synthesis.simulate.simulate_spec`,
write its :class:`~synthesis.simulate.Comparison` (or its figure).

Options
-------
``--controller conventional|redundant|both`` (default both),
``--trajectory JSON`` (keys ``start``, ``goal``, ``cycles``, ``move_time``,
``dwell``; default start 0, goal +0.5, −0.5, … rad, 2 cycles, 0.4 s moves,
0.3 s dwells), ``--parameters JSON`` (any field of
:class:`synthesis.simulate.Parameters`), ``--lose-drive J@T`` (the redundant
drive J delivers nothing from T seconds on), ``--backlash-model lumped|mesh``
(default lumped; mesh: the redundant drives act through every mesh of the
spec's mechanism graph, each with its own dead zone, and ``--parameters``
also takes ``mesh_backlash``, ``mesh_stiffness``, ``mesh_damping``, each a
number for every mesh or ``{"N5-N6": number, ...}`` per mesh, arm side, and
``gear_inertia``; :mod:`synthesis.simulate.meshes`), ``--format text|json|png``,
``--out FILE``.  The arm is the spec's ``[arm]`` table, or the default arm
of its n (1: the Fig. 1 follower, 2: a horizontal 2R arm).

The JSON output (a contract; it grows by keys only)
---------------------------------------------------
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
         "repeatability": [rad per joint],          # max − min of end_positions
         "tip_end_positions": [[m ...], ...] | null,  # the arm's tip there
         "tip_repeatability": [m per coordinate] | null,
         "lost_drive": null | {"drive": J, "time": T,
                               "contact_losses_after": [per line],
                               "redefined_senses": [drives],          # pushing the other way after T
                               "backlash_control_kept": bool,         # simulated
                               "failsafe_backlash_control": bool}}    # the fail-safe table
      ],
      "repeatability_ratio": [per joint] | null,    # conventional / redundant, with both
      "repeatability_in_backlash": {"conventional": [per joint], ...},  # repeatability / backlash
      "kept_loaded": [lines] | null,                # conventional lines that never lost contact
      "repeatability_ratio_where_unloaded": [per joint, null where kept loaded] | null
    }

A conventional line that never lost contact was kept on one flank (by
gravity, on the default moves of a vertical arm): its backlash was never
crossed, both repeatabilities there are integration noise, and the text says
"kept loaded by gravity: nothing to remove" in place of a ratio.

With ``--backlash-model mesh`` the keys ``"backlash_model": "mesh"`` and
``"mesh_parameters": {"gear_inertia": kg m^2}`` are added at the top, a
line's ``contact_losses`` counts its meshes' losses together (its
``max_impact_velocity`` the largest of theirs, its ``torque_range`` its last
mesh's), and each per-mesh simulation (the redundant one) gets::

    "contact_losses_per_mesh": [{"mesh": "N1-N2", "line": 1, "bodies": ["M1.2", "M1.1"],
                                 "backlash": rad, "stiffness": N m/rad, "damping": N m s/rad,  # arm side
                                 "contact_losses": int, "max_impact_velocity": rad/s,
                                 "torque_range": [min, max]}, ...]              # N m at the arm
"""

from __future__ import annotations

import argparse

from ..inputs import InputError, parse_json
from ..messages import unknown_key
from ._common import Progress, add_output, emit, to_json

_TRAJECTORY_KEYS = ("start", "goal", "cycles", "move_time", "dwell")
_MESH_KEYS = ("mesh_backlash", "mesh_stiffness", "mesh_damping", "gear_inertia")


def register(commands) -> None:
    p = commands.add_parser(
        "simulate",
        help="simulate a spec's arm with backlash under conventional and redundant control",
        description="Time-domain simulation of the spec's arm with a backlash dead zone in every line: the "
        "conventional controller (one bidirectional drive per joint) against the redundant one (xi = A+ tau + "
        "N y with every drive at the preload or above). Reports tracking error, contact losses per line, "
        "impact velocities and the repeatability of point-to-point moves, in joint space and at the tip.",
    )
    p.add_argument("spec", metavar="SPEC", help="a mechanism spec (TOML) with its tooth numbers")
    p.add_argument("--controller", choices=["both", "conventional", "redundant"], default="both",
                   help="which controller to simulate (default both)")
    p.add_argument("--trajectory", metavar="JSON",
                   help='point-to-point moves, e.g. \'{"start": [0, 0], "goal": [0.5, -0.5], "cycles": 2, '
                   '"move_time": 0.4, "dwell": 0.3}\'')
    p.add_argument("--parameters", metavar="JSON",
                   help='model numbers at the arm side, e.g. \'{"backlash": 0.002, "preload": 1}\'')
    p.add_argument("--backlash-model", choices=["lumped", "mesh"], default="lumped",
                   help="one dead zone per line reflected to its motor (default), or one per mesh of the "
                   "mechanism graph for the redundant drives; --parameters then also takes mesh_backlash, "
                   "mesh_stiffness, mesh_damping (a number, or {\"N5-N6\": number, ...}) and gear_inertia")
    p.add_argument("--lose-drive", metavar="J@T",
                   help="the redundant drive J (1-based) delivers nothing from time T (s) on, e.g. 2@1.5")
    add_output(p, ["text", "json", "png"])
    p.set_defaults(func=run)


def _object(text, what, keys):
    value = parse_json(text, what) if text else {}
    if not isinstance(value, dict):
        raise InputError(f"{what} must be a JSON object")
    unknown = sorted(set(value) - set(keys))
    if unknown:
        raise InputError(f"{what}: {unknown_key(unknown[0], keys)}")
    return value


def _floats(value, what):
    values = value if isinstance(value, list) else [value]
    try:
        return [float(x) for x in values]
    except (TypeError, ValueError):
        raise InputError(f"{what} must be numbers, got {value!r}") from None


def _float(value, what):
    """One number: ``value``, or the first of a list of numbers; an empty list is refused."""
    values = _floats(value, what)
    if not values:
        raise InputError(f"{what} must be a number, got {value!r}")
    return values[0]


def trajectory_option(text, n):
    """The --trajectory JSON as bidirectional moves for n joints."""
    from ..simulate import bidirectional_moves

    spec = _object(text, "--trajectory", _TRAJECTORY_KEYS)
    start = _floats(spec.get("start", [0] * n), "trajectory start")
    goal = _floats(spec.get("goal", [0.5 * (-1) ** i for i in range(n)]), "trajectory goal")
    if len(start) != n or len(goal) != n:
        raise InputError(f"trajectory start and goal need {n} joint angles")
    cycles = spec.get("cycles", 2)
    if not isinstance(cycles, int) or isinstance(cycles, bool):
        raise InputError(f"trajectory cycles must be an integer, got {cycles!r}")
    times = {k: _float(spec[k], f"trajectory {k}") for k in ("move_time", "dwell") if k in spec}
    return bidirectional_moves(start, goal, cycles, **times)


def parameters_option(text, mesh: bool = False):
    """The --parameters JSON as Parameters and MeshParameters (the mesh keys only with ``mesh``)."""
    from ..simulate import MeshParameters, Parameters

    fields = tuple(Parameters.__dataclass_fields__)
    value = _object(text, "--parameters", fields + (_MESH_KEYS if mesh else ()))
    meshes = {}
    for key in _MESH_KEYS:
        if key in value:
            given = value.pop(key)
            if isinstance(given, dict) and key != "gear_inertia":
                meshes[key.removeprefix("mesh_")] = {m: _float(x, f"parameter {key}.{m}") for m, x in given.items()}
            else:
                meshes[key.removeprefix("mesh_")] = _float(given, f"parameter {key}")
    return Parameters(**{k: _float(v, f"parameter {k}") for k, v in value.items()}), MeshParameters(**meshes)


def lose_drive_option(text):
    """``J@T`` as (J, T), or None."""
    if text is None:
        return None
    drive, at, time = text.partition("@")
    try:
        lost = int(drive), float(time)
    except ValueError:
        raise InputError(f"--lose-drive must be J@T (a drive number and a time in s), got {text!r}") from None
    if not at or not lost[1] >= 0 or lost[1] == float("inf"):
        raise InputError(f"--lose-drive must be J@T with a finite time T >= 0, got {text!r}")
    return lost


def run(args: argparse.Namespace) -> int:
    from ..simulate import simulate_spec
    from ..spec import load_spec

    spec = load_spec(args.spec)
    trajectory = trajectory_option(args.trajectory, spec.pattern.dof)
    controllers = ("conventional", "redundant") if args.controller == "both" else (args.controller,)
    parameters, meshes = parameters_option(args.parameters, args.backlash_model == "mesh")
    lost = lose_drive_option(args.lose_drive)
    steps = round(1000 * trajectory.duration)  # progress in ms of simulated motion, controller after controller
    try:
        with Progress("simulated ms", steps * len(controllers)) as bar:
            def reached(controller, t):
                bar.count = controllers.index(controller) * steps + min(steps, max(0, round(1000 * t)))
                bar.step(0)

            result = simulate_spec(spec, trajectory, controllers=controllers, parameters=parameters,
                                   lose_drive=lost, backlash_model=args.backlash_model, mesh_parameters=meshes,
                                   progress=reached)
    except RuntimeError as err:  # the integrator gave up: say so in one line
        raise InputError(f"{err}; try other --parameters") from None
    if args.format == "png":
        from ..render.figures import figure_bytes
        from ..simulate import plot_simulations

        emit(figure_bytes(plot_simulations(result.simulations), "png"), args.out)
    else:
        emit(to_json(result.to_dict()) if args.format == "json" else result.to_text(), args.out)
    return 0
