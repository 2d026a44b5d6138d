"""``synthesis catalog``: a catalog of basic mechanisms for every admissible pattern.

``synthesis catalog --dof N --out DIR`` builds a catalog folder; a first word
names a sub-command on a catalog folder (:data:`SUBCOMMANDS`):
``synthesis catalog query DIR --where ...``.  Adding one is one function that
registers its parser, and one line in :data:`SUBCOMMANDS`.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os

from ..files import checkpoint
from ..inputs import InputError
from ._common import Progress, add_jobs, add_output, claim_folder, emit


def register(commands) -> None:
    p = commands.add_parser(
        "catalog",
        help="build a catalog of the basic mechanisms of every admissible pattern; query one",
        description="Build a catalog folder for every admissible n-DOF pattern: the store (store/*.parquet, one row "
        "an entry, and catalog.duckdb indexing them) and, for n <= 4, catalog.json (with its JSON Schema in the "
        "package), catalog.tex (and catalog.pdf when pdflatex is installed), index.md, the mechanism graphs (DOT, "
        "SVG, PDF) and functional sketches (SVG); for n >= 5 those documents per family with --family. The build "
        "is one task per shard (a family, or a chunk of 64 patterns), run by a local process pool (--jobs) or a "
        "Dask cluster (--scheduler); each finished shard is kept in .DIR.shards/ beside DIR until the folder is "
        "assembled, so an interrupted build goes on with --resume. The folder is replaced atomically, but only when "
        "it is absent, empty or an earlier catalog or report (it holds .synthesis-manifest.json); anything else "
        "needs --force. The bytes do not depend on --jobs or --scheduler. "
        "Sub-commands on a catalog folder: " + ", ".join(f"'catalog {name} DIR'" for name in SUBCOMMANDS) + ".",
    )
    p.add_argument("--dof", type=int, metavar="N", help="number of joints n >= 1 (needed to build)")
    p.add_argument("--drives", type=int, metavar="K", help="number of drives k >= n+1 (default n+1)")
    p.add_argument("--out", metavar="DIR", help="the catalog folder (replaced atomically; needed to build)")
    p.add_argument("--force", action="store_true", help="replace --out even when the tool did not write it")
    add_jobs(p, "worker processes of the local pool")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the tasks on a Dask cluster: a scheduler's address (tcp://HOST:8786), or local:N for a "
                   "LocalCluster of N worker processes on this machine")
    p.add_argument("--resume", action="store_true",
                   help="finish an interrupted build: keep the shards in .DIR.shards/ and compute the missing ones")
    p.add_argument("--only", action="append", metavar="FAMILY", help="build only this family (repeatable)")
    p.add_argument("--family", action="append", default=[], metavar="FAMILY",
                   help="for n >= 5, also write this family's documents into DIR/families/FAMILY/ (repeatable)")
    p.add_argument("--templates", metavar="TDIR", help="a folder of templates overriding catalog.tex and catalog.md")
    p.add_argument("--no-pdf", dest="pdf", action="store_false", help="skip the graph PDFs and catalog.pdf")
    p.add_argument("--no-sketches", dest="sketches", action="store_false", help="skip the functional sketches")
    p.add_argument("--atlas", type=int, metavar="M", help="add each entry's atlas summary: its derived mechanisms "
                   "with at most M added wheels, by sign pattern (synthesis atlas; n <= 3)")
    p.set_defaults(func=run_catalog, parser=p)
    # optional (no sub-command builds a catalog): the brackets say so in the usage line
    sub = p.add_subparsers(title="sub-commands", metavar="[SUBCOMMAND]", dest="subcommand", parser_class=type(p))
    for add in SUBCOMMANDS.values():
        add(sub)


def _entry_done(bar):
    def step(_):
        bar.step()
        checkpoint("catalog-entry")
    return step


def run_catalog(args: argparse.Namespace) -> int:
    from ..shards import shards

    if args.dof is None or args.out is None:
        args.parser.error("the following arguments are required to build a catalog: --dof, --out")
    total = sum(s.stop - s.start for s in shards(args.dof, args.drives, only=args.only))
    # --out is claimed (a user's folder refused, or set aside with --force) before the build's
    # modules (sympy, networkx, pyarrow) are loaded: a refused folder is refused at once
    with claim_folder(args.out, args.force):
        from ..browser import katex_dist
        from ..catalog_build import DOCUMENTS_DOF, build_catalog

        if args.dof <= DOCUMENTS_DOF:
            katex_dist()  # the page needs KaTeX: say so before the build, not after it
        with Progress(f"catalog of {args.dof}-DOF mechanisms", total) as bar:
            build_catalog(args.dof, args.out, drives=args.drives, jobs=args.jobs, scheduler=args.scheduler,
                          resume=args.resume, only=args.only, families=args.family, templates=args.templates,
                          pdf=args.pdf, sketches=args.sketches, on_entry=_entry_done(bar), atlas=args.atlas)
    print(f"{args.out}: {total} entries")
    return 0


def register_query(sub) -> None:
    """``synthesis catalog query DIR``: the rows of a catalog folder's store that satisfy a condition."""
    from ..store import COLUMNS

    p = sub.add_parser(
        "query", help="the entries of a catalog folder that satisfy a condition",
        description="Print the entries of a catalog folder (its store; an older folder's catalog.json) that satisfy "
        "--where, in catalog order. A condition compares columns with literals: = != <> < <= > >=, LIKE 'text%' "
        "for text, IS [NOT] NULL, joined by AND, OR, NOT and parentheses; literals are integers, 'text' and "
        "true/false. Columns: " + ", ".join(name for name, _, _ in COLUMNS) + ". The folder is opened read-only.",
    )
    p.add_argument("folder", metavar="DIR", help="a catalog folder")
    p.add_argument("--where", metavar="CONDITION", help="e.g. \"nonzeros <= 14 AND motors_on_moving_links = 0\"")
    p.add_argument("--columns", metavar="A,B,...",
                   help="the columns to print (default: the typed ones); also the text ones, e.g. boundary, entry")
    add_output(p, ["text", "json", "csv"])
    p.set_defaults(func=run_query)


def register_browse(sub) -> None:
    """``synthesis catalog browse DIR``: the catalog browser page of a folder."""
    p = sub.add_parser("browse", help="write the catalog browser (index.html) into a catalog folder",
                       description="Write index.html and its browser/ folder (KaTeX, data chunks, one JSON "
                       "row and one LaTeX section per entry) into an existing catalog folder: a static page "
                       "that works from file:// with no network. The same folder gives the same bytes.")
    p.add_argument("dir", metavar="DIR", help="a catalog folder (it holds catalog.json)")
    p.set_defaults(func=run_browse)


def run_browse(args: argparse.Namespace) -> int:
    from ..browser import write_browser

    print(write_browser(args.dir))
    return 0


#: The sub-commands on a catalog folder, each the function that registers its parser.
SUBCOMMANDS = {"query": register_query, "browse": register_browse}


def run_query(args: argparse.Namespace) -> int:
    from ..store import query

    if not os.path.isdir(args.folder):
        raise InputError(f"{args.folder}: no such catalog folder")
    columns = [c.strip() for c in args.columns.split(",")] if args.columns else None
    rows = query(args.folder, args.where, columns=columns)
    emit(_format(rows, args.format, columns), args.out)
    return 0


def _format(rows: list[dict], fmt: str, columns) -> str:
    if fmt == "json":
        return json.dumps(rows, indent=2, ensure_ascii=False) + "\n"
    names = list(rows[0]) if rows else (columns or [])
    if fmt == "csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(names)
        writer.writerows([_cell(r[c]) for c in names] for r in rows)
        return buffer.getvalue()
    table = [names] + [[_cell(r[c]) for c in names] for r in rows]
    widths = [max(len(line[i]) for line in table) for i in range(len(names))]
    lines = ["  ".join(x.ljust(w) for x, w in zip(line, widths)).rstrip() for line in table]
    return "\n".join(lines + [f"({len(rows)} row{'s' if len(rows) != 1 else ''})"]) + "\n"


def _cell(x) -> str:
    """A value as text: true/false, empty for null."""
    return "" if x is None else ("true" if x else "false") if isinstance(x, bool) else str(x)
