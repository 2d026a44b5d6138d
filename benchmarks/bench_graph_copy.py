"""Benchmark: the construction module's graph copy against ``networkx.MultiGraph.copy``, in one run (issue 26).

Run ``python benchmarks/bench_graph_copy.py [--pattern g4-1] [--wheels 2] [--bevel]``.
Every mechanism the tests' brute force builds (tests/atlas_brute_force.py: every
operation sequence within the budget) is copied both ways; the copies must be
identical in every iteration order (nodes with data, each node's neighbours,
edges with keys and data) and share each pair's key dict between its two
directions, as networkx's do (exit status 1 if any differs).  It prints the
CPU of each way (``time.process_time``) and their ratio.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from atlas_brute_force import brute_force  # noqa: E402

from synthesis.construction import _copy  # noqa: E402
from synthesis.patterns import pattern_from_name  # noqa: E402


def layout(g) -> tuple:
    """Everything an iteration of ``g`` can see, in order, and which key dicts are shared."""
    shared = all(g._adj[u][v] is g._adj[v][u] for u in g._adj for v in g._adj[u])
    return (list(g.nodes(data=True)), [(u, list(nbrs)) for u, nbrs in g.adj.items()],
            [(u, v, k, list(d.items())) for u, v, k, d in g.edges(keys=True, data=True)], g.graph, shared)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pattern", default="g4-1")
    parser.add_argument("--wheels", type=int, default=2)
    parser.add_argument("--bevel", action="store_true")
    args = parser.parse_args()
    found = brute_force(pattern_from_name(args.pattern), args.wheels, args.bevel)
    graphs = [m.graph for members in found.members for m in members]
    same = all(layout(g.copy()) == layout(_copy(g)) for g in graphs)
    times = []
    for copy in (lambda g: g.copy(), _copy):
        t = time.process_time()
        for _ in range(5):
            for g in graphs:
                copy(g)
        times.append(time.process_time() - t)
    print(f"{len(graphs)} graphs of {args.pattern} (m = {args.wheels}), 5 copies each: networkx copy {times[0]:.2f} s "
          f"CPU, construction._copy {times[1]:.2f} s CPU, ratio {times[0] / times[1]:.2f}")
    print(f"every copy identical (orders, data, shared key dicts): {'yes' if same else 'NO'}")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
