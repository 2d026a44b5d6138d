"""The exact parallel check (synthesis.exact.parallel) against the former cancel-every-minor form.

Replays the normal pairs that synthesis.domain.hyperplanes and synthesis.boundary.closed_form
compare for a few symbolic structure matrices, checks both forms agree on every pair, and
prints the time of each and their ratio, measured in one run.

    .venv/bin/python benchmarks/parallel_check.py
"""

import time

import sympy

from synthesis import boundary, domain, exact


def cancel_every_minor(a, b) -> bool:
    """The former check: every 2 × 2 minor cancelled, then expanded."""
    return all(sympy.expand(sympy.cancel(a[r] * b[s] - a[s] * b[r])) == 0
               for r in range(len(a)) for s in range(r + 1, len(a)))


def recorded_pairs() -> list:
    """The (a, b) pairs that hyperplanes and closed_form ask about for three symbolic matrices."""
    a, b, c = sympy.symbols("a b c", positive=True)
    matrices = [
        [[1, a, 0, 2 * a], [0, b, 1, 2 * b]],
        [[a, -b, 0, c], [b, 0, -c, a], [0, c, a, -b]],
        [[a + b, -a, 1, 0, 2], [b, 0, -c, a * b, 1], [0, c, a, -b, c + 1]],
    ]
    pairs = []
    original = exact.parallel

    def record(x, y):
        pairs.append((list(x), list(y)))
        return original(x, y)

    domain.parallel = boundary.parallel = record
    try:
        for A in matrices:
            domain.hyperplanes(A)
            boundary.closed_form(A)
    finally:
        domain.parallel = boundary.parallel = original
    return pairs


def timed(check, pairs) -> tuple[list, float]:
    sympy.core.cache.clear_cache()
    start = time.process_time()
    answers = [check(x, y) for x, y in pairs]
    return answers, time.process_time() - start


def main() -> None:
    pairs = recorded_pairs()
    old, t_old = timed(cancel_every_minor, pairs)
    new, t_new = timed(exact.parallel, pairs)
    assert old == new, "the two checks disagree"
    print(f"{len(pairs)} pairs ({sum(new)} parallel): cancel every minor {t_old:.2f} s, "
          f"expand first {t_new:.2f} s, ratio {t_new / t_old:.2f}")


if __name__ == "__main__":
    main()
