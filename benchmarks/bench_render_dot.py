"""Benchmark: a catalog shard's graphs in SVG and PDF from one ``dot`` process (issue 26, a faster suite).

Run ``python benchmarks/bench_render_dot.py [--dof 4] [--graphs M] [--shard 64]``.

A catalog build renders every entry's graph to SVG and PDF.  Before, two ``dot`` processes an entry
(:func:`synthesis.render.dot.render_dot` twice); now one a shard
(:func:`synthesis.render.dot.render_dots`, what :func:`synthesis.catalog_build.shard_task` calls).  Both
ways run here in the same run over the first ``M`` graphs (default all) of the committed n-DOF catalog
(``catalogs/<n>dof/graphs/*.dot``), in batches of ``--shard`` graphs (a build's
:data:`synthesis.shards.SHARD_SIZE`), alternating per batch; the script checks that the bytes are
the same and prints the CPU seconds of the ``dot`` processes (the machine is shared: CPU, not wall,
is the steady figure) and the ratio.
"""

from __future__ import annotations

import argparse
import os
import resource
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from synthesis.render.dot import render_dot, render_dots  # noqa: E402
from synthesis.shards import SHARD_SIZE  # noqa: E402


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, default=4)
    parser.add_argument("--graphs", type=int, default=None)
    parser.add_argument("--shard", type=int, default=SHARD_SIZE)
    args = parser.parse_args()
    dots = [p.read_text() for p in sorted((ROOT / "catalogs" / f"{args.dof}dof" / "graphs").glob("*.dot"))[:args.graphs]]
    old = new = 0.0
    for first in range(0, len(dots), args.shard):
        batch = dots[first:first + args.shard]
        start = _children_cpu()
        separate = [(render_dot(dot, "svg"), render_dot(dot, "pdf")) for dot in batch]
        middle = _children_cpu()
        together = render_dots(batch, ("svg", "pdf"))
        old, new = old + middle - start, new + _children_cpu() - middle
        assert together == separate, f"graphs {first + 1}..{first + len(batch)} differ"
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{len(dots)} graphs of the {args.dof}-DOF catalog, SVG + PDF, bytes identical; dot CPU: two processes"
          f" a graph {old:.2f} s, one a batch of {args.shard} {new:.2f} s, ratio {old / new:.1f} (load {load})")


if __name__ == "__main__":
    main()
