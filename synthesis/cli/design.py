"""``synthesis design REQ.toml``: the best buildable gear train of every admissible pattern for a requirement."""

from __future__ import annotations

import argparse

from ..inputs import InputError
from ._common import Progress, add_jobs, claim_folder, emit, to_json


def register(commands) -> None:
    d = commands.add_parser(
        "design",
        help="search every admissible pattern for the best buildable gear train that meets a requirement",
        description="For every admissible pattern of the requirement's n and k: the continuous optimum of A "
        "(Eq. 25 ratings under the motor speed limit, which it saturates), realised in tooth numbers by the "
        "gear explorer's tolerance search, then recomputed exactly from the spec (A, Eq. 17 senses, Eq. 25 "
        "ratings, motor speeds, fail-safe class). Designs are ranked by the objective, then gears, then moving "
        "actuators; Pareto-optimal ones over (total, gears, moving actuators) are marked. The end-effector form "
        "of [requirements] (pose or workspace = N, accel, vel, optional weights, with an [arm] table) rates the "
        "drives by Eq. 26-44 instead, as 'synthesis size --spec DESIGN.toml --pose ...' does. Exit status 1 when "
        "no pattern gives a design (the reasons are listed).",
    )
    d.add_argument("requirement", metavar="REQ.toml", help="the requirement file (see examples/requirement-2dof.toml and "
                   "examples/requirement-2dof-effector.toml)")
    d.add_argument("--objective", choices=["total", "max", "mass", "wheels"], default="total",
                   help="minimise the total rating, the largest, the gearbox mass or the wheel count (default total)")
    d.add_argument("--top", type=int, default=3, metavar="K", help="designs shown in text and given a spec and report in --out (default 3)")
    add_jobs(d, "worker processes, one pattern at a time each, the costliest first")
    d.add_argument("--format", choices=["text", "json", "md", "latex"], default="text", help="output format (default text)")
    d.add_argument("--out", metavar="DIR", help="write a folder: tables (Markdown, LaTeX, PDF), pareto.svg, top K specs and "
                   "reports (replaced atomically, but only when absent, empty or the tool's own; else --force)")
    d.add_argument("--force", action="store_true", help="replace --out even when the tool did not write it")
    d.add_argument("--no-pdf", dest="pdf", action="store_false",
                   help="with --out: do not compile designs.tex and the reports' report.tex")
    d.set_defaults(func=run_design)


def run_design(args: argparse.Namespace) -> int:
    from ..design import design, read_requirement, write_design_folder

    if args.top < 1:
        raise InputError(f"--top must be at least 1, got {args.top}")
    if args.jobs < 1:
        raise InputError(f"--jobs must be at least 1, got {args.jobs}")
    requirement = read_requirement(args.requirement)
    args.notes += requirement.notes()
    folder = claim_folder(args.out, args.force) if args.out else None
    with Progress("patterns") as bar:
        result = design(requirement, objective=args.objective, jobs=args.jobs, progress=bar.step)
    if args.out:
        with folder:
            write_design_folder(result, args.out, top=args.top, pdf=args.pdf)
        print(f"{args.out}: {len(result.designs)} designs, {len(result.rejected)} patterns rejected")
    else:
        text = {"json": lambda: to_json(result.to_dict()), "md": result.to_markdown, "latex": result.to_latex,
                "text": lambda: result.to_text(args.top)}[args.format]()
        emit(text, None)
    return 0 if result.feasible else 1
