"""Benchmark: the simulation's per-evaluation cost, this tree against an older commit, same run.

Run ``python benchmarks/bench_simulate_speed.py [REVISION]`` (default ``8f12a88``,
the tree before the trajectory's moves were tabulated and the conventional
controller's A = I stopped going through least squares; ``4568cd1`` is the tree
before the drive law's and the dead zone's per-call work was cut).
The revision's ``synthesis/`` is exported with ``git archive`` to a temporary
folder; each case then runs in a fresh interpreter on either tree, twice, one
tree after the other, and the least CPU time of each is kept.  The cases:

1. the simulation guide's default run (``synthesis simulate
   examples/experimental-arm.toml``: both controllers, lumped lines, 8 moves,
   5.6 s simulated);
2. the experimental arm in the per-mesh model (redundant, LSODA, the same moves);
3. the spatial arm (examples/spatial-arm.toml, k = 4, both controllers) about its
   upright pose, as tests/test_simulate.py runs it;
4. a k = n + 2 arm (pattern g3s-2 by columns) losing drive 2 at 1 s (the
   warm-started least-norm allocation, then the n + 1 drives left);
5. the Fig. 1 train with two reductions a line, losing drive 1 at 0.5 s, in the
   lumped and the per-mesh model (a square A left: least squares; many contact
   losses and regains, so many events);
6. the redundant controller alone on the experimental arm (k = n + 1) losing
   drive 1 at 1 s (least squares on the square A left).

For each case: CPU seconds on either tree, their ratio, and whether the two
trees gave the same bits (a SHA-256 over every sample time, state, event time,
impact velocity and the evaluation count): a speed-up must not change a digit.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

CASE = r'''
import hashlib, sys, time
from pathlib import Path
import numpy as np
from synthesis.simulate import bidirectional_moves, simulate, simulate_spec
from synthesis.spec import load_spec, spec_from_text

K4 = """columns = [[1, 2], [1, 2], [1, 1], [2, 2]]
""" + "".join(f"[[line]]\ndrive = {j}\nreductions = 1\n" for j in range(1, 5)) + "[teeth]\n" + "".join(
    f"N{i} = {n}\n" for i, n in enumerate((20, 60, 30, 15, 20, 40, 20, 40, 15, 60, 10, 50), start=1))


TRAIN2 = """pattern = "g2-1"
""" + "".join("[[line]]\ndrive = %d\nreductions = 2\n" % j for j in (1, 2)) + "[teeth]\n" + "".join(
    f"N{i} = {n}\n" for i, n in enumerate((10, 20, 10, 30, 10, 20, 10, 20), start=1))

EXAMPLES = Path(sys.argv[2]) / "examples"


def run(case):
    if case == "guide":
        spec = load_spec(EXAMPLES / "experimental-arm.toml")
        return simulate_spec(spec, bidirectional_moves([0.0, 0.5], [0.5, 1.0])).simulations
    if case == "mesh":
        spec = load_spec(EXAMPLES / "experimental-arm.toml")
        return simulate_spec(spec, bidirectional_moves([0.0, 0.5], [0.5, 1.0]), controllers=("redundant",),
                             backlash_model="mesh").simulations
    if case == "spatial":
        spec = load_spec(EXAMPLES / "spatial-arm.toml")
        t = bidirectional_moves([0, 1.5708, 0], [0.3, 1.2708, 0.3], cycles=1, move_time=0.3, dwell=0.3)
        return simulate_spec(spec, t).simulations
    if case == "train":
        spec, t = spec_from_text(TRAIN2), bidirectional_moves([0.0], [0.5], cycles=1)
        return tuple(simulate_spec(spec, t, controllers=("redundant",), backlash_model=model, lose_drive=(1, 0.5),
                                   samples=500).simulations[0] for model in ("lumped", "mesh"))
    if case == "loss":
        spec = load_spec(EXAMPLES / "experimental-arm.toml")
        return simulate_spec(spec, bidirectional_moves([0.0, 0.5], [0.5, 1.0], cycles=1), controllers=("redundant",),
                             lose_drive=(1, 1.0)).simulations
    A = spec_from_text(K4).numeric_structure_matrix()
    return (simulate(A, "redundant", bidirectional_moves([0.0, 0.0], [0.5, -0.5], cycles=1), lose_drive=(2, 1.0)),)


start = time.process_time()
sims = run(sys.argv[1])
cpu = time.process_time() - start
digest = hashlib.sha256()
for s in sims:
    r = s.response
    for a in (r.times, r.states):
        digest.update(np.ascontiguousarray(a).tobytes())
    digest.update(repr((r.losses, r.regains, r.impact_velocities, r.evaluations)).encode())
print(cpu, digest.hexdigest())
'''


def measure(tree: Path, case: str) -> tuple[float, str]:
    """CPU seconds of one case in a fresh interpreter importing ``synthesis`` from ``tree``, and its digest."""
    out = subprocess.run([sys.executable, "-c", CASE, case, str(ROOT)], cwd=tree,
                         env=dict(os.environ, PYTHONPATH=str(tree)), capture_output=True, text=True,
                         check=True).stdout.split()
    return float(out[0]), out[1]


def main(revision: str = "8f12a88") -> None:
    with tempfile.TemporaryDirectory() as old:
        archive = subprocess.run(["git", "archive", revision, "synthesis"], cwd=ROOT, capture_output=True,
                                 check=True).stdout
        subprocess.run(["tar", "-x", "-C", old], input=archive, check=True)
        print(f"{'case':10s} {revision:>9s} {'this tree':>10s}  ratio  same bits")
        for case in ("guide", "mesh", "spatial", "k4", "train", "loss"):
            runs = {tree: [measure(Path(tree), case) for _ in range(2)] for tree in (old, str(ROOT))}
            (t_old, d_old), (t_new, d_new) = (min(runs[tree]) for tree in (old, str(ROOT)))
            same = len({d for tree in runs for _, d in runs[tree]}) == 1
            print(f"{case:10s} {t_old:8.2f}s {t_new:9.2f}s  {t_old / t_new:5.2f}  {same}")


if __name__ == "__main__":
    main(*sys.argv[1:])
