"""Benchmark: tests/test_atlas.py's circuit check and kinematics' A(ρ), old against new, in one run (issue 26).

Run ``python benchmarks/bench_atlas_circuits.py [--old 14427fc] [--atlas g3s-1:2 ...]``.
The old tree is ``git archive`` of the revision given (default: main before
the back-substitution solver), unpacked in a temporary folder; each tree runs
in a subprocess of this Python with itself first on the path, one after the
other, so both see the same load.

Each tree builds the atlases given (``NAME:M``, ``NAME:M:bevel``; not timed),
then times (CPU of the process, ``time.process_time``)
:func:`synthesis.kinematics.structure_matrix_ratios` on every entry's graph
and its own ``check_circuits`` (tests/test_atlas.py) on every entry, and
prints a digest of the ``srepr`` of the circuit equations,
``structure_matrix`` and ``structure_matrix_ratios`` of every entry: the
digests must be equal (exit status 1 if not).  In this tree it also solves
every entry's circuit equations both by the tests' ``solve_circuits`` and by
``sympy.linsolve`` and checks the values equal (``expand`` of the difference
is 0), counting the systems ``solve_circuits`` handed to linsolve.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from bench_atlas_codes import old_tree, run  # the old tree from git archive; one JSON line from a tree's run

ROOT = Path(__file__).resolve().parents[1]

_TIMES = """
import hashlib, json, sys, time
sys.path.insert(0, "tests")
import sympy
from test_atlas import atlas_of, check_circuits
from synthesis.kinematics import circuit_equations, structure_matrix, structure_matrix_ratios
entries = [m for a in json.loads(sys.argv[1]) for m in atlas_of(*a)]
graphs = [m.mechanism for m in entries]
t = time.process_time()
for g in graphs:
    structure_matrix_ratios(g)
ratios = time.process_time() - t
t = time.process_time()
for m in entries:
    check_circuits(m)
check = time.process_time() - t
text = "".join(sympy.srepr((circuit_equations(g), structure_matrix(g), structure_matrix_ratios(g))) for g in graphs)
print(json.dumps({"entries": len(entries), "ratios": ratios, "check": check,
                  "digest": hashlib.sha256(text.encode()).hexdigest()}))
"""

_SAME = """
import json, sys
sys.path.insert(0, "tests")
import sympy
import test_atlas
from synthesis.kinematics import circuit_equations
linsolve, handed = sympy.linsolve, []
def counted(*args):
    handed.append(1)
    return linsolve(*args)
differ = 0
for a in json.loads(sys.argv[1]):
    for m in test_atlas.atlas_of(*a):
        eqs = circuit_equations(m.mechanism)
        unknowns = sorted({s for e in eqs for s in e.free_symbols if s.name.startswith("r_")}, key=str)
        sympy.linsolve = counted
        new = test_atlas.solve_circuits(eqs, unknowns)
        sympy.linsolve = linsolve
        (old,) = linsolve(eqs, unknowns)
        differ += set(new) != set(unknowns) or any(sympy.expand(new[u] - x) != 0 for u, x in zip(unknowns, old))
print(json.dumps({"differ": differ, "handed": len(handed)}))
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old", default="14427fc", help="the revision to compare with (default 14427fc)")
    parser.add_argument("--atlas", nargs="+", type=atlas_arg, metavar="NAME:M[:bevel]",
                        default=[atlas_arg(a) for a in ("g3s-1:2", "g4-2:2", "g3e-1:2", "g2s-2:3:bevel",
                                                        "g3-1:3:bevel")])
    args = parser.parse_args()
    atlases = json.dumps(args.atlas)
    with tempfile.TemporaryDirectory() as folder:
        old = old_tree(args.old, Path(folder))
        before, after = (run(tree, _TIMES, atlases) for tree in (old, ROOT))
    same = run(ROOT, _SAME, atlases)
    print(f"{after['entries']} entries of {', '.join(':'.join(map(str, a)) for a in args.atlas)}")
    for key, what in (("ratios", "structure_matrix_ratios"), ("check", "check_circuits")):
        print(f"{what}: {args.old} {before[key]:.2f} s CPU, this tree {after[key]:.2f} s CPU, "
              f"ratio {before[key] / after[key]:.2f}")
    print(f"srepr of circuit_equations, structure_matrix, structure_matrix_ratios: "
          f"{'identical' if before['digest'] == after['digest'] else 'DIFFERENT'}")
    print(f"solve_circuits against linsolve: {same['differ']} entries differ; "
          f"{same['handed']} systems handed to linsolve")
    if before["digest"] != after["digest"] or same["differ"]:
        sys.exit(1)


if __name__ == "__main__":
    main()
