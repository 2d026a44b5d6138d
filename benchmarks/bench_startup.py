"""Benchmark: the command line's start-up, end to end as a process, against a base commit (issue 28).

Run ``python benchmarks/bench_startup.py [--base 68a65f8] [--repeat 3] [--n7]``.
The base commit's package is exported (``git archive``) to a temporary
folder and run with the same interpreter (``python -m synthesis`` with
``PYTHONPATH`` set), beside this tree's, in the same run; each figure is the
best of ``--repeat`` runs, wall and CPU (the child's user + system time from
``resource.getrusage``).  It times

- ``--version`` and ``--help`` (target under 0.3 s);
- ``enumerate --dof 7 --count`` (target under 1 s);
- ``enumerate --dof 6 --format json --out FILE``, and the brute force of
  ``tests/brute_force.py`` for n = 6 in a process of its own (target: 10x);
- ``simulate examples/one-dof.toml --controller redundant`` over one short move,
  JSON to a file: mostly the imports of the simulate stage, which load
  matplotlib only for ``--format png`` since issue 26 (compare with
  ``--base 4568cd1``);
- ``catalog --dof 2 --out DIR`` on a user's folder (refused, exit status 2): since speed3-cli the
  folder is claimed before the build's modules (sympy, networkx, pyarrow) load
  (compare with ``--base d740e34``);
- with ``--n7``, ``enumerate --dof 7 --format json --out FILE`` and
  ``enumerate --dof 7 --format json > FILE`` (target under 20 s; 1.7 GB
  written each time, into the system's temporary folder, deleted after).

On a shared machine the wall clock includes the other users' load: the CPU
time is the figure to compare.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(argv: list[str], env: dict, status: int = 0) -> tuple[float, float]:
    """Wall and CPU seconds of one child process, which must end with ``status``; a last argument ``>FILE``
    sends its standard output there."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    target = argv[-1][1:] if argv[-1].startswith(">") else None
    with open(target or os.devnull, "w") as stdout:
        # run from a neutral folder: a child's sys.path[0] is its working folder, which must not hold a synthesis/
        done = subprocess.run(argv[:-1] if target else argv, env=env, stdout=stdout, stderr=subprocess.PIPE,
                              cwd=tempfile.gettempdir())
    if done.returncode != status:
        raise SystemExit(f"{argv}: exit status {done.returncode}, not {status}: {done.stderr.decode()}")
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def best(argv: list[str], env: dict, repeat: int, status: int = 0) -> tuple[float, float]:
    runs = [run(argv, env, status) for _ in range(repeat)]
    return min(w for w, _ in runs), min(c for _, c in runs)


def export(commit: str, into: Path) -> Path:
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", commit, "synthesis", "templates"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=archive, check=True)
    return into


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="68a65f8", help="the commit to compare with (default 68a65f8, main)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--n7", action="store_true", help="also list n = 7 to a file (1.7 GB, slow)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        (tmp / "base").mkdir()
        base = export(args.base, tmp / "base")
        trees = {"base": base, "this": ROOT}
        out = tmp / "out.json"
        mine = tmp / "mine"  # a user's folder: refused without --force
        mine.mkdir()
        (mine / "notes.txt").write_text("mine\n")
        cases = [
            ("--version", ["--version"], 0.3),
            ("--help", ["--help"], 0.3),
            ("enumerate --dof 7 --count", ["enumerate", "--dof", "7", "--count"], 1.0),
            ("enumerate --dof 6 --format json --out F", ["enumerate", "--dof", "6", "--format", "json", "--out", str(out)], None),
            ("simulate one-dof.toml (short) json --out F",
             ["simulate", str(ROOT / "examples" / "one-dof.toml"), "--controller", "redundant", "--trajectory",
              '{"cycles": 1, "move_time": 0.05, "dwell": 0.02}', "--format", "json", "--out", str(out)], None),
            ("catalog --dof 2 --out MINE (refused)", ["catalog", "--dof", "2", "--no-pdf", "--out", str(mine)], None),
        ]
        if args.n7:
            cases.append(("enumerate --dof 7 --format json --out F",
                          ["enumerate", "--dof", "7", "--format", "json", "--out", str(out)], 20.0))
            cases.append(("enumerate --dof 7 --format json > F", ["enumerate", "--dof", "7", "--format", "json", f">{out}"], 20.0))
        print(f"best of {args.repeat}; wall s / CPU s; base = {args.base}, this = the working tree")
        print(f"{'command':<42} {'base wall':>9} {'base cpu':>9} {'this wall':>9} {'this cpu':>9} {'target':>7}")
        figures = {}
        for label, argv, target in cases:
            row = {}
            for name, tree in trees.items():
                env = dict(os.environ, PYTHONPATH=str(tree))
                repeat = 1 if "--dof 7 --format" in label else args.repeat
                row[name] = best([sys.executable, "-m", "synthesis", *argv], env, repeat, 2 if "refused" in label else 0)
            figures[label] = row
            (bw, bc), (tw, tc) = row["base"], row["this"]
            print(f"{label:<42} {bw:>9.3f} {bc:>9.3f} {tw:>9.3f} {tc:>9.3f} {'< %g s' % target if target else '':>7}",
                  flush=True)
        brute = [sys.executable, "-c", f"import sys; sys.path[:0] = [{str(ROOT / 'tests')!r}, {str(ROOT)!r}]; "
                 "from brute_force import brute_force; assert len(brute_force(6, 7)) == 165476"]
        bw, bc = best(brute, dict(os.environ), 1)
        tw, tc = figures["enumerate --dof 6 --format json --out F"]["this"]
        bw0, bc0 = figures["enumerate --dof 6 --format json --out F"]["base"]
        print(f"brute force n=6 (a process): {bw:.2f} s wall, {bc:.2f} s CPU; enumerate n=6 JSON is "
              f"{bc / tc:.1f}x faster in CPU ({bw / tw:.1f}x wall) here, {bc / bc0:.1f}x ({bw / bw0:.1f}x) at the base "
              "(target 10x)")


if __name__ == "__main__":
    main()
