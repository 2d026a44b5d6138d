"""Benchmark: the 2-D domain plot (Fig. 9) and its facet labels, against a base commit (issue 26).

Run ``python benchmarks/bench_figures.py [--base 4568cd1] [--repeat 2]``.
The base commit's package is exported (``git archive``) to a temporary
folder; each tree draws the same domain plots (:func:`synthesis.render.figures.plot_domain`,
SVG and PNG through ``figure_bytes``) in a process of its own, after its
imports.  Printed: each tree's CPU seconds for the drawing (best of
``--repeat``), their ratio, and whether every figure's bytes are identical
at both (the placement of the labels must not move a pixel).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

#: (matrix, limits, box): Fig. 9 (Eq. 17 with Eq. 25's limits), the doctest's, the CLI tests', wider ones,
#: and a box at the float range
CASES = [
    ([["1024/25", "-1024/25", 0], ["128/25", 0, -24]], ["625/64", "3125/256", "125/48"], [100, 50]),
    ([[40, -40, 0], [5, 0, -24]], [10, 12, 6], None),
    ([[40.96, 40.96, 0], [5.12, 0, -24]], [10, 13, 3], [100, 50]),
    ([[1, 2, -1, 0], [0, 1, 1, -1]], [1, 2, 3, 4], [1, 1]),
    ([[3, -1, 2, 0, 1], [1, 1, -2, 4, -1]], [5, 1, 2, 7, 3], None),
    ([[40, -40, 0], [5, 0, -24]], [10, 12, 6], [1e300, 1]),
]

CHILD = """
import hashlib, json, sys, time
from sympy import Rational
from synthesis.render.figures import figure_bytes, plot_domain
cases, repeat = json.loads(sys.argv[1]), int(sys.argv[2])
q = lambda x: Rational(x) if isinstance(x, str) else x
digests, best = [], float("inf")
for _ in range(repeat):
    start, digests = time.process_time(), []
    for A, limits, box in cases:
        A = [[q(x) for x in row] for row in A]
        for fmt in ("svg", "png"):
            digests.append(hashlib.sha256(figure_bytes(plot_domain(A, [q(x) for x in limits], box), fmt)).hexdigest())
    best = min(best, time.process_time() - start)
print(json.dumps({"cpu": best, "digests": digests}))
"""


def draw(tree: Path, repeat: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(tree))
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(CASES), str(repeat)], env=env, check=True,
                         capture_output=True, text=True, cwd=tempfile.gettempdir()).stdout
    return json.loads(out.splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="4568cd1", help="the commit to compare with (default 4568cd1)")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", args.base, "synthesis", "templates"],
                                 check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
        base, this = draw(Path(tmp), args.repeat), draw(ROOT, args.repeat)
    same = base["digests"] == this["digests"]
    print(f"{len(CASES)} domain plots, SVG and PNG, best of {args.repeat}: base {args.base} {base['cpu']:.2f} s CPU, "
          f"this tree {this['cpu']:.2f} s CPU, {base['cpu'] / this['cpu']:.1f}x; bytes identical: {same}")
    if not same:
        sys.exit(1)


if __name__ == "__main__":
    main()
