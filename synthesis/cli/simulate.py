"""``synthesis simulate SPEC``: the backlash simulation of a spec's arm (issue 8).

A thin layer: the spec gives the exact structure matrix, and
:mod:`synthesis.cli._simulate` holds the options, the run and the JSON
contract.
"""

from __future__ import annotations

import argparse

from ..io import InputError
from ..spec import load_spec
from ._simulate import add_simulate_arguments, run_simulate


def register(commands) -> None:
    p = commands.add_parser(
        "simulate",
        help="simulate a spec's arm with backlash under conventional and redundant control",
        description="Time-domain simulation of the spec's arm with a backlash dead zone in every line: the "
        "conventional controller (one bidirectional drive per joint) against the redundant one (xi = A+ tau + "
        "lambda mu with every drive at the preload or above). Reports tracking error, contact losses per line, "
        "impact velocities and the repeatability of point-to-point moves.",
    )
    p.add_argument("spec", metavar="SPEC", help="a mechanism spec (TOML) with its tooth numbers")
    add_simulate_arguments(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    A = load_spec(args.spec).numeric_structure_matrix()
    try:
        return run_simulate(args, A)
    except RuntimeError as err:  # the integrator gave up: say so in one line
        raise InputError(f"{err}; try other --parameters") from None
