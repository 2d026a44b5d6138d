"""``synthesis atlas``: the derived mechanisms of a pattern up to isomorphism (:mod:`synthesis.atlas`)."""

from __future__ import annotations

import argparse

from ..limits import ATLAS_COMBINATIONS
from ._common import Progress, claim_folder, emit, to_json

_FILES = {"text": "atlas.txt", "json": "atlas.json", "latex": "atlas.tex"}


def register(commands) -> None:
    p = commands.add_parser(
        "atlas",
        help="list the derived mechanisms of a pattern up to isomorphism, by sign pattern",
        description="Enumerate the derived mechanisms of a pattern (simple and compound idlers and internal meshes "
        "in each step of a line, input reductions at the motors; bevel meshes with --bevel) with at most M added "
        "wheels, one per isomorphism class of the labelled mechanism graph, each with a stable ID, its A in stage "
        "ratios, its sign pattern and whether the null vector is positive as built (Eq. 17). The mechanisms are "
        f"grouped by sign pattern. At most {ATLAS_COMBINATIONS} operation combinations are built (the count grows "
        "exponentially with M); a larger --wheels is refused.",
    )
    p.add_argument("pattern", metavar="PATTERN", help="a pattern name such as g2s-2, or a 0/1 matrix as JSON, e.g. '[[1,1,0],[1,0,1]]'")
    p.add_argument("--wheels", type=int, default=2, metavar="M", help="the most wheels added to the basic mechanism (default 2)")
    p.add_argument("--bevel", action="store_true", help="let a step be a bevel mesh too (spatial arms)")
    p.add_argument("--format", choices=list(_FILES), default="text", help="output format (default text)")
    p.add_argument("--out", metavar="DIR", help=f"write a folder instead: the atlas ({', '.join(_FILES.values())} by "
                   "--format), and for every mechanism sketches/ID.svg, graphs/ID.dot and graphs/ID.svg, and "
                   "specs/ID.toml (a spec that builds it); replaced atomically, only when the tool wrote it")
    p.add_argument("--force", action="store_true", help="replace --out even when the tool did not write it")
    p.set_defaults(func=run_atlas)


def _text(atlas, fmt: str) -> str:
    return atlas.to_latex() if fmt == "latex" else to_json(atlas.to_dict()) if fmt == "json" else atlas.to_text()


def run_atlas(args: argparse.Namespace) -> int:
    from ..atlas import atlas_size, build_atlas, read_pattern  # sympy and networkx only when an atlas runs
    from ..diagrams import to_dot
    from ..io import atomic_directory
    from ..render.dot import render_dot
    from ..sketch import sketch_svg

    pattern = read_pattern(args.pattern)
    total = atlas_size(pattern, args.wheels, bevel=args.bevel)
    folder = claim_folder(args.out, args.force) if args.out else None
    with Progress(f"atlas of {pattern.name}", total) as bar:
        atlas = build_atlas(pattern, wheels=args.wheels, bevel=args.bevel, on_mechanism=bar.step)
    if folder is None:
        emit(_text(atlas, args.format), None)
        return 0
    with folder, atomic_directory(args.out) as tmp, Progress("drawing", len(atlas.mechanisms)) as bar:
        for sub in ("sketches", "graphs", "specs"):
            (tmp / sub).mkdir()
        for m in atlas.mechanisms:
            title = f"{pattern.name} {m.id}"
            dot = to_dot(m.mechanism, name=title)
            (tmp / "graphs" / f"{m.id}.dot").write_text(dot)
            (tmp / "graphs" / f"{m.id}.svg").write_bytes(render_dot(dot, "svg"))
            (tmp / "sketches" / f"{m.id}.svg").write_text(sketch_svg(m.mechanism, title=f"{title}: {m.describe()}"))
            (tmp / "specs" / f"{m.id}.toml").write_text(m.spec_text())
            bar.step()
        (tmp / _FILES[args.format]).write_text(_text(atlas, args.format))
    print(f"{args.out}: {len(atlas.mechanisms)} mechanisms, {len(atlas.groups)} sign patterns")
    return 0
