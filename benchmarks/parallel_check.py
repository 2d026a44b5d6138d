"""synthesis.exact's parallel and known_sign against their former cancel-first forms (852ad10's, from git).

Replays the calls that synthesis.domain.hyperplanes and synthesis.boundary.closed_form make
for a few symbolic structure matrices, checks the old and new forms give the same answer on
every call, and prints the time of each and their ratio, measured in one run.

    .venv/bin/python benchmarks/parallel_check.py
"""

import subprocess
import time
import types
from pathlib import Path

import sympy

from synthesis import boundary, domain, exact

ROOT = Path(__file__).resolve().parents[1]


FORMER = "852ad10"  # the last commit with the cancel-first forms


def former_exact(revision: str = FORMER):
    """synthesis/exact.py as it was at ``revision`` (git show), loaded as a module of the package."""
    source = subprocess.run(["git", "show", f"{revision}:synthesis/exact.py"], cwd=ROOT, capture_output=True,
                            text=True, check=True).stdout
    module = types.ModuleType("synthesis._former_exact")
    module.__package__ = "synthesis"  # its relative imports resolve in this tree's package
    exec(compile(source, f"{revision}:synthesis/exact.py", "exec"), module.__dict__)
    return module


def recorded_calls() -> tuple[list, list]:
    """The (a, b) pairs given to parallel and the x given to known_sign, for three symbolic matrices."""
    a, b, c = sympy.symbols("a b c", positive=True)
    N1, N2, N3 = sympy.symbols("N1 N2 N3", positive=True)
    matrices = [
        [[1, a, 0, 2 * a], [0, b, 1, 2 * b]],
        [[a, -b, 0, c], [b, 0, -c, a], [0, c, a, -b]],
        [[a + b, -a, 1, 0, 2], [b, 0, -c, a * b, 1], [0, c, a, -b, c + 1]],
        [[N2 / N1, -N3 / N1, 1], [0, N3 / N2, -1]],
    ]
    pairs, values = [], []
    parallel, known_sign = exact.parallel, exact.known_sign

    def record_pair(x, y):
        pairs.append((list(x), list(y)))
        return parallel(x, y)

    def record_value(x):
        values.append(x)
        return known_sign(x)

    domain.parallel = boundary.parallel = record_pair
    boundary.known_sign = record_value
    try:
        for A in matrices:
            domain.hyperplanes(A)
            boundary.closed_form(A)
    finally:
        domain.parallel = boundary.parallel = parallel
        boundary.known_sign = known_sign
    return pairs, values


def timed(check, calls) -> tuple[list, float]:
    sympy.core.cache.clear_cache()
    start = time.process_time()
    answers = [check(*call) for call in calls]
    return answers, time.process_time() - start


def main() -> None:
    pairs, values = recorded_calls()
    former = former_exact()
    for name, old_form, new_form, calls in [
        ("parallel", former.parallel, exact.parallel, pairs),
        ("known_sign", former.known_sign, exact.known_sign, [(x,) for x in values]),
    ]:
        old, t_old = timed(old_form, calls)
        new, t_new = timed(new_form, calls)
        assert old == new, f"the two forms of {name} disagree"
        print(f"{name}: {len(calls)} calls, cancel first {t_old:.2f} s, new {t_new:.2f} s, ratio {t_new / t_old:.2f}")


if __name__ == "__main__":
    main()
