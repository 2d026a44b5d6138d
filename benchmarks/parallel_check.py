"""synthesis.exact's parallel and known_sign against their former cancel-first forms.

Replays the calls that synthesis.domain.hyperplanes and synthesis.boundary.closed_form make
for a few symbolic structure matrices, checks the old and new forms give the same answer on
every call, and prints the time of each and their ratio, measured in one run.

    .venv/bin/python benchmarks/parallel_check.py
"""

import time

import sympy

from synthesis import boundary, domain, exact


def cancel_every_minor(a, b) -> bool:
    """The former parallel: every 2 × 2 minor cancelled, then expanded."""
    return all(sympy.expand(sympy.cancel(a[r] * b[s] - a[s] * b[r])) == 0
               for r in range(len(a)) for s in range(r + 1, len(a)))


def cancel_first_sign(x) -> int | None:
    """The former known_sign: every x brought to one cancelled fraction first."""
    x = sympy.sympify(x)
    if x.is_zero:
        return 0
    if x.is_positive or x.is_negative:
        return 1 if x.is_positive else -1
    signs = []
    for part in sympy.fraction(sympy.cancel(x)):
        if not all(s.is_positive for s in part.free_symbols):
            return None
        terms = {sympy.sign(t.as_coeff_Mul()[0]) for t in sympy.Add.make_args(sympy.expand(part))}
        if len(terms) != 1:
            return None
        signs.append(int(terms.pop()))
    return signs[0] * signs[1]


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
    for name, old_form, new_form, calls in [
        ("parallel", cancel_every_minor, exact.parallel, pairs),
        ("known_sign", cancel_first_sign, exact.known_sign, [(x,) for x in values]),
    ]:
        old, t_old = timed(old_form, calls)
        new, t_new = timed(new_form, calls)
        assert old == new, f"the two forms of {name} disagree"
        print(f"{name}: {len(calls)} calls, cancel first {t_old:.2f} s, new {t_new:.2f} s, ratio {t_new / t_old:.2f}")


if __name__ == "__main__":
    main()
