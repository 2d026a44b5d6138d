"""Benchmark: the 2-DOF joint-torque domain plot (Fig. 9) with its facet labels placed (issue 26).

Run ``python benchmarks/bench_domain_plot.py [--baseline REV] [--seeds S]``.

:func:`synthesis.render.figures.plot_domain` places each facet label beside its edge and grows the
limits until every label is in the frame, reading the labels' boxes from the renderer.  The script
draws the same figures with the code at ``REV`` (default 4568cd1, before issue 26's speed work) and
with this checkout, each in a fresh process (``PYTHONPATH``), in the same run: Eq. 17 with Eq. 25's
limits and the required box (the report's Fig. 9), every 2-DOF catalog pattern at random teeth and
three random 2 x 4 matrices for each of ``S`` seeds (default 3; what tests/test_pictures.py draws).
It stops unless both give the same PNG and SVG bytes (:func:`synthesis.render.figures.figure_bytes`),
and prints the CPU seconds of each (the machine is shared: CPU, not wall) and the ratio.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_catalog import checkout  # noqa: E402 - the sibling benchmark's checkout of a revision

ROOT = Path(__file__).resolve().parents[1]

#: Run in each revision's process: the figures' bytes (sha256) and the CPU seconds of drawing them.
DRAW = r"""
import hashlib, json, random, sys, time
import sympy
from synthesis.render.figures import figure_bytes, plot_domain

def cases(seeds):
    R = sympy.Rational
    yield [[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]], [R(625, 64), R(3125, 256), R(125, 48)], [100, 50]
    entries = json.loads(open(sys.argv[2]).read())["entries"]
    for seed in range(seeds):
        rng = random.Random(seed)
        for entry in entries:
            A = sympy.Matrix([[sympy.sympify(x) for x in row] for row in entry["structure_matrix"]])
            yield A.subs({s: rng.randint(12, 96) for s in sorted(A.free_symbols, key=str)}), [1, 2, 3], [0.2, 0.1]
        for _ in range(3):
            A = sympy.Matrix(2, 4, lambda i, j: rng.choice([-3, -2, -1, 1, 2, 3, R(1, 2)]))
            if A.rank() == 2:
                yield A, [rng.randint(1, 9) for _ in range(4)], None

digests, cpu = [], 0.0
for A, limits, box in cases(int(sys.argv[1])):
    start = time.process_time()
    fig = plot_domain(A, limits, box=box)
    png = figure_bytes(fig, "png")
    cpu += time.process_time() - start
    fig = plot_domain(A, limits, box=box)
    digests.append(hashlib.sha256(png + figure_bytes(fig, "svg")).hexdigest())
print(json.dumps({"cpu": cpu, "digests": digests}))
"""


def run(code: Path, seeds: int) -> dict:
    """The digests and drawing CPU of one revision's package, in a fresh process."""
    env = dict(os.environ, PYTHONPATH=str(code), MPLBACKEND="Agg")
    done = subprocess.run([sys.executable, "-c", DRAW, str(seeds), str(ROOT / "catalogs/2dof/catalog.json")],
                          env=env, cwd=code, capture_output=True, text=True, check=True)
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", metavar="REV", default="4568cd1")
    parser.add_argument("--seeds", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        old = run(checkout(args.baseline, Path(tmp)), args.seeds)
        new = run(ROOT, args.seeds)
    assert old["digests"] == new["digests"], "the figures differ from the baseline's"
    load = " ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"{len(new['digests'])} domain plots (plot_domain + PNG), bytes identical (PNG and SVG) to {args.baseline}:"
          f" {old['cpu']:.2f} s CPU at {args.baseline}, {new['cpu']:.2f} s now, ratio {old['cpu'] / new['cpu']:.2f}"
          f" (load {load})")


if __name__ == "__main__":
    main()
