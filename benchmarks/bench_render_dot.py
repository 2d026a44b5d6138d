"""Benchmark: a catalog graph's SVG and PDF from one ``dot`` process (issue 26, a faster full suite).

Run ``python benchmarks/bench_render_dot.py [--dof 4] [--graphs M]``.

A catalog build renders every entry's graph to SVG and PDF.  Before, two ``dot`` processes an entry
(:func:`synthesis.render.dot.render_dot` twice); now one (:func:`synthesis.render.dot.render_dot_formats`,
one layout, two ``-T<fmt> -o<file>`` outputs).  Both ways run here in the same run, over the first ``M``
graphs (default all) of the committed n-DOF catalog (``catalogs/<n>dof/graphs/*.dot``), alternating
per graph; the script checks that the bytes are the same, and prints the CPU seconds of the ``dot``
processes (the machine is shared: CPU, not wall, is the steady figure) and the ratio.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from synthesis.render.dot import render_dot, render_dot_formats  # noqa: E402


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, default=4)
    parser.add_argument("--graphs", type=int, default=None)
    args = parser.parse_args()
    dots = sorted((ROOT / "catalogs" / f"{args.dof}dof" / "graphs").glob("*.dot"))[:args.graphs]
    old = new = 0.0
    for path in dots:
        text = path.read_text()
        start = _children_cpu()
        separate = (render_dot(text, "svg"), render_dot(text, "pdf"))
        middle = _children_cpu()
        together = render_dot_formats(text, ("svg", "pdf"))
        old, new = old + middle - start, new + _children_cpu() - middle
        assert together == separate, path.name
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{len(dots)} graphs of the {args.dof}-DOF catalog, SVG + PDF, bytes identical; dot CPU:"
          f" two processes a graph {old:.2f} s, one {new:.2f} s, ratio {old / new:.2f} (load {load})")


if __name__ == "__main__":
    main()
