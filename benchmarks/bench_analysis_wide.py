"""Benchmark: :func:`synthesis.analysis.analyze` of a wide A, this tree against ``--base`` (default 8f12a88).

Run ``python benchmarks/bench_analysis_wide.py [--base COMMIT] [--repeat 2]``.  The
base's ``synthesis/analysis.py`` and ``synthesis/exact.py`` (``git show``) are loaded as
second modules beside the current ones, so both run in one process on the same matrices: the 2 x 300 A
of tests/test_cli_process.py (1 + 299 null vectors, two drives flipped), a 3 x 40
one, the paper's 2 x 3 A, a k = n + 2 one and two symbolic ones.  For each it checks
that both give the same Analysis (every field, the Eq. 17 one's too, compared as
``srepr``) and prints the best CPU time of each and their ratio.
"""

from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import time
from pathlib import Path

import sympy

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import synthesis.analysis as new  # noqa: E402


def base_module(commit: str, name: str, source_map=()):
    """The base commit's ``synthesis/NAME.py`` as the module ``synthesis._NAME_base``."""
    source = subprocess.run(["git", "show", f"{commit}:synthesis/{name}.py"], cwd=ROOT, check=True,
                            capture_output=True, text=True).stdout
    for a, b in source_map:
        source = source.replace(a, b)
    spec = importlib.util.spec_from_loader(f"synthesis._{name}_base", loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "synthesis"
    sys.modules[spec.name] = module
    exec(compile(source, f"{commit}:synthesis/{name}.py", "exec"), module.__dict__)
    return module


def fields(a) -> list:
    """Every value an Analysis carries and hands on, as srepr strings (the Eq. 17 analysis too)."""
    out = [a.structure_matrix, a.null_space, a.dead_drives, a.flipped_drives, a.normalized_matrix, a.why_not,
           a.positive, a.redefined, a.senses]
    if a.why_not is None:
        s = a.sign_normalized()
        out += [s.structure_matrix, s.null_space, s.normalized_matrix, s.positive, s.redefined, s.senses]
    return [sympy.srepr(x) if isinstance(x, sympy.Basic) else repr(x) for x in out]


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.process_time()
        fn()
        times.append(time.process_time() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", default="8f12a88")
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    base_module(args.base, "exact")  # the base's exact kernel under the base's analysis
    old = base_module(args.base, "analysis", [("from .exact import", "from ._exact_base import")])
    N1, N2, N3 = sympy.symbols("N1 N2 N3")
    cases = {
        "2 x 300 (test_cli_process)": [[1, 2] * 150, [3, -1] * 150],
        "3 x 40": [[(i * j) % 7 - 3 for j in range(40)] for i in range(1, 4)],
        "paper 2 x 3 (Eq. 16)": [[40.96, 40.96, 0], [5.12, 0, -24]],
        "k = n + 2": [[1, 1, 0, 0], [0, 0, 1, 1]],
        "symbolic A(N)": [[1, 1, 0], [-N2 / N1, 0, N3 / N1]],
        "symbolic k = n + 2": [[1, N1, 0, 1], [0, 1, N2, 1]],
    }
    for label, rows in cases.items():
        A = sympy.ImmutableMatrix(rows)
        assert fields(new.analyze(A)) == fields(old.analyze(A)), label
        before = best(lambda: old.analyze(A).in_stated_senses(), args.repeat)
        after = best(lambda: new.analyze(A).in_stated_senses(), args.repeat)
        print(f"{label:<28} base {before:7.3f} s   now {after:7.3f} s   ratio {before / after:5.2f}   identical")


if __name__ == "__main__":
    main()
