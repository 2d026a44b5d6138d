"""``synthesis report SPEC --out DIR``: the paper's derivation for one design."""

from __future__ import annotations

import argparse

from ._common import claim_folder


def register(commands) -> None:
    p = commands.add_parser(
        "report",
        help="the derivation for one mechanism spec: Eq. 15-17, domain, sizing, fail-safe",
        description="Write a report folder for one mechanism spec: its graph and sketch, the structure matrix "
        "in tooth numbers (Eq. 15), with the teeth (Eq. 16) and sign-normalised (Eq. 17), the available "
        "joint-torque domain (Eq. 19/23) with plots, the sizing for the spec's [requirements] (Eq. 25), the "
        "end-effector sizing when the spec has an [arm] and a pose (Eq. 26-44), and the fail-safe table. "
        "Markdown and LaTeX (PDF when pdflatex is installed); the folder is replaced atomically, but only when "
        "it is absent, empty or an earlier report or catalog (it holds .synthesis-manifest.json); anything else "
        "needs --force.",
    )
    p.add_argument("spec", metavar="SPEC", help="the mechanism spec (TOML)")
    p.add_argument("--out", required=True, metavar="DIR", help="the report folder (replaced atomically)")
    p.add_argument("--force", action="store_true", help="replace --out even when the tool did not write it")
    p.add_argument("--templates", metavar="TDIR", help="a folder of templates overriding report.md and report.tex")
    p.add_argument("--no-pdf", dest="pdf", action="store_false", help="do not compile report.tex")
    p.set_defaults(func=run_report)


def run_report(args: argparse.Namespace) -> int:
    with claim_folder(args.out, args.force):
        from ..report import build_report  # loaded once --out is claimed: a refused folder is refused at once

        out = build_report(args.spec, args.out, templates=args.templates, pdf=args.pdf)
    print(f"{out}: report.md, report.tex, report.json" + (", report.pdf" if (out / "report.pdf").exists() else ""))
    return 0
