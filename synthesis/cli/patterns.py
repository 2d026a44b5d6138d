"""``synthesis enumerate`` and ``synthesis check``: the patterns of R1–R4."""

from __future__ import annotations

import argparse

from ..io import InputError, parse_json
from ..patterns import Pattern, admissible_patterns, check_pattern, dump_json
from ..render.templates import render
from ._common import Progress, add_output, emit, output, progress, to_json


def register(commands) -> None:
    p = commands.add_parser(
        "enumerate",
        help="list every admissible structure-matrix pattern",
        description="List the admissible structure-matrix patterns (rules R1-R4) of an n-DOF arm with k drives, "
        "in catalog order (families by actuator counts, patterns by canonical columns).",
    )
    p.add_argument("--dof", type=int, required=True, metavar="N", help="number of joints n >= 1")
    p.add_argument("--drives", type=int, metavar="K", help="number of drives k >= n+1 (default n+1)")
    p.add_argument("--family", metavar="F", help="only this family, e.g. g2s or 3.1.0.1")
    p.add_argument("--count", action="store_true", help="print only the total and the per-family counts")
    add_output(p, ["text", "json", "latex"])
    p.set_defaults(func=run_enumerate)

    c = commands.add_parser(
        "check",
        help="check one pattern against R1-R4 and name it",
        description="Check a 0/1 pattern against rules R1-R3 and give its canonical name (R4). "
        "Exit status 0 when admissible, 1 when a rule fails, 2 on bad input.",
    )
    c.add_argument("--pattern", required=True, metavar="JSON", help="the 0/1 matrix, e.g. '[[1,1,0],[1,0,1]]'")
    add_output(c, ["text", "json"])
    c.set_defaults(func=run_check)


def _collect(args) -> tuple[int, int, dict[str, int], list[Pattern]]:
    n = args.dof
    k = args.drives if args.drives is not None else (n + 1 if isinstance(n, int) else None)
    families: dict[str, int] = {}
    kept: list[Pattern] = []
    stream = admissible_patterns(n, args.drives, args.family)
    for p in progress(stream, f"enumerating {n}-DOF patterns"):
        families[p.family] = families.get(p.family, 0) + 1
        if not args.count:
            kept.append(p)
    return n, k, families, kept


def run_enumerate(args: argparse.Namespace) -> int:
    if args.format == "json" and not args.count:
        with Progress(f"enumerating {args.dof}-DOF patterns") as bar, output(args.out) as fh:
            dump_json(fh, args.dof, args.drives, args.family, on_pattern=lambda _: bar.step())
        return 0
    n, k, families, patterns = _collect(args)
    total = sum(families.values())
    if args.format == "json":
        emit(to_json({"dof": n, "drives": k, "count": total, "families": families}), args.out)
    elif args.format == "latex":
        if args.count:
            raise InputError("--count has no LaTeX form; use --format text or json")
        emit(render("patterns.tex", dof=n, drives=k, patterns=patterns, columns=4), args.out)
    else:
        emit(_text(n, k, families, patterns, args.count), args.out)
    return 0


def _text(n, k, families, patterns, count_only) -> str:
    total = sum(families.values())
    lines = [f"{n}-DOF, {k} drives: {total} admissible pattern{'s' if total != 1 else ''} in {len(families)} famil{'ies' if len(families) != 1 else 'y'}"]
    lines += [f"  {name:<12} {count}" for name, count in families.items()]
    if not count_only:
        for p in patterns:
            lines.append("")
            lines.append(f"{p.name}  (family {p.family}, {p.nonzeros} non-zeros, columns {_columns(p)})")
            lines += ["  " + row for row in p.table().splitlines()]
    return "\n".join(lines) + "\n"


def _columns(p: Pattern) -> str:
    return " ".join(f"[{s},{e}]" for s, e in p.columns)


def run_check(args: argparse.Namespace) -> int:
    matrix = parse_json(args.pattern, "--pattern")
    result = check_pattern(matrix)
    if args.format == "json":
        emit(to_json(result.to_dict()), args.out)
    elif result.admissible:
        emit(f"admissible: {result.pattern.name} (columns {_columns(result.pattern)})\n{result.pattern.table()}\n", args.out)
    else:
        emit(f"not admissible: {result.rule} fails: {result.reason}\n", args.out)
    return 0 if result.admissible else 1
