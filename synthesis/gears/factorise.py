"""Stage ratios: an exact rational split into stage ratios of allowed tooth numbers.

A ratio p/q is split into f stage ratios a_i/b_i with every a_i, b_i an
allowed tooth number, so Π a_i = p·g and Π b_i = q·g.  The factorisations
are enumerated by their largest tooth, smallest first: each level M adds the
tooth multisets whose largest tooth is M and looks their products up, so the
first level with a match is the optimum.  A prime factor of p or q that no
allowed tooth number holds makes the ratio impossible, and that is the
reason given.  With a tolerance the ratio is an interval [lo, hi] and every
product inside it counts.

The search is bounded by a budget: the tooth multisets built and the
candidate pairs looked at.  A search that reaches it stops at the largest
tooth reached (:class:`BudgetExceeded`), and :func:`stage_ratios` says so.

References
----------
.. [1] Chang, S.-L., Tsai, L.-W., "On the redundant-drive backlash-free
   robotic mechanisms", ASME J. Mech. Design 115(2), 1993: Eq. 15 (A(N) as
   products of tooth ratios) and Eq. 16 (the experimental train's ratios
   40.96 = 1024/25, 5.12 and 24).

See Also
--------
synthesis.gears.search : realises a whole structure matrix line by line from these factorisations.
synthesis.gears.sweep : the forward exploration of a spec's tooth numbers.
"""

from __future__ import annotations

import bisect
import itertools
import math
from fractions import Fraction

import sympy

from ..io import InputError

__all__ = ["BUDGET", "MAX_TEETH", "parse_teeth", "describe_teeth", "stage_ratios", "BudgetExceeded",
           "TeethTable", "levels", "prime_reason", "pairing", "pair_key", "interval"]

#: Default bound on the tooth multisets and candidate pairs of one component.
BUDGET = 400_000
#: Most allowed tooth numbers (a range or a set).
MAX_TEETH = 1000


def parse_teeth(text: str) -> tuple[int, ...]:
    """The allowed tooth numbers: a range ``"10..120"`` or a set ``"12,15,20"``.

    >>> parse_teeth("10..13"), parse_teeth("20, 12,15")
    ((10, 11, 12, 13), (12, 15, 20))
    >>> parse_teeth("50..10")
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: teeth range 50..10 is empty: write LOW..HIGH with LOW <= HIGH
    """
    text = str(text).strip()
    try:
        numbers = [int(x) for x in (text.split("..") if ".." in text else text.split(","))]
    except ValueError:
        raise InputError(f"teeth must be a range LOW..HIGH or a list A,B,C of integers, got {text!r}") from None
    if ".." in text:
        if len(numbers) != 2 or numbers[0] > numbers[1]:
            raise InputError(f"teeth range {text} is empty: write LOW..HIGH with LOW <= HIGH")
        if numbers[1] - numbers[0] >= MAX_TEETH:
            raise InputError(f"at most {MAX_TEETH} allowed tooth numbers, got {numbers[1] - numbers[0] + 1}")
        teeth = tuple(range(numbers[0], numbers[1] + 1))
    else:
        teeth = tuple(sorted(set(numbers)))
    if teeth[0] < 1:
        raise InputError(f"tooth numbers must be positive integers, got {teeth[0]}")
    if len(teeth) > MAX_TEETH:
        raise InputError(f"at most {MAX_TEETH} allowed tooth numbers, got {len(teeth)}")
    return teeth


def describe_teeth(teeth: tuple[int, ...]) -> str:
    if len(teeth) > 2 and teeth == tuple(range(teeth[0], teeth[-1] + 1)):
        return f"{teeth[0]}..{teeth[-1]}"
    return "{" + ", ".join(map(str, teeth)) + "}"


class BudgetExceeded(Exception):
    """The search budget of a component ran out."""


class TeethTable:
    """The f-multisets of the allowed teeth, level by level (largest tooth ascending), grown on demand.

    Shared by every search of one :func:`realise` call: ``index`` maps a
    product to its multisets, ``products`` are the distinct products,
    sorted; ``counts[pos]`` is the number of multisets up to level pos.
    """

    def __init__(self, size: int, teeth: tuple[int, ...]):
        self.size, self.teeth = size, teeth
        self.levels: list[list[tuple]] = []
        self.index: dict[int, list[tuple]] = {}
        self.products: list[int] = []
        self.counts: list[int] = []

    def level(self, pos: int) -> list[tuple]:
        while len(self.levels) <= pos:
            at, top = len(self.levels), self.teeth[len(self.levels)]
            new = [low + (top,) * c for c in range(1, self.size + 1)
                   for low in itertools.combinations_with_replacement(self.teeth[:at], self.size - c)]
            fresh = sorted({math.prod(x) for x in new} - self.index.keys())
            for x in new:
                self.index.setdefault(math.prod(x), []).append(x)
            self.products += fresh
            self.products.sort()
            self.levels.append(new)
            self.counts.append((self.counts[-1] if self.counts else 0) + len(new))
        return self.levels[pos]


def levels(lo: Fraction, hi: Fraction, stages: int, teeth: tuple[int, ...], *, budget: int, tables: dict | None = None):
    """Per largest tooth M (ascending), the pairs (driven, driving) of f-multisets with ratio in [lo, hi].

    Integer arithmetic only: a driven product N needs a driving product D
    with lo·D <= N <= hi·D (one dictionary look-up when lo = hi).
    ``tables`` holds the :class:`TeethTable` of each size, shared between
    searches.  Raises BudgetExceeded, after the levels already yielded, when the
    multisets built and the pairs found exceed ``budget``.
    """
    tables = {} if tables is None else tables
    table = tables.setdefault((stages, teeth), TeethTable(stages, teeth))
    bounds = (lo.numerator, lo.denominator, hi.numerator, hi.denominator)
    inverse = (hi.denominator, hi.numerator, lo.denominator, lo.numerator)
    used = 0
    for pos, top in enumerate(teeth):
        found = []
        for z in table.level(pos):  # z driven: D in [N/hi, N/lo], driving largest <= M;
            # z driving: N in [lo·D, hi·D], driven largest < M
            found += [(z, y) for d in _partners(math.prod(z), inverse, table) for y in table.index[d] if y[-1] <= top]
            found += [(x, z) for n in _partners(math.prod(z), bounds, table) for x in table.index[n] if x[-1] < top]
        used += len(found)
        if table.counts[pos] + used > budget:
            raise BudgetExceeded(top)
        yield top, found


def _partners(m: int, bounds: tuple, table: TeethTable) -> list[int]:
    """The products p of ``table`` with m·a/b <= p <= m·c/d, ``bounds = (a, b, c, d)`` (d = 0: unbounded)."""
    a, b, c, d = bounds
    if a * d == b * c:
        p, r = divmod(m * a, b)
        return [p] if not r and p in table.index else []
    start = bisect.bisect_left(table.products, -(-m * a // b))
    stop = bisect.bisect_right(table.products, m * c // d) if d else len(table.products)
    return table.products[start:stop]


def prime_reason(ratio: Fraction, teeth: tuple[int, ...]) -> str | None:
    for p in sorted(sympy.primefactors(ratio.numerator * ratio.denominator)):
        if not any(t % p == 0 for t in teeth):
            return f"the ratio {ratio} has the prime factor {p}, which no tooth number in {describe_teeth(teeth)} holds"
    return None


def stage_ratios(ratio, stages: int, teeth, *, limit: int = 5, tolerance=0, budget: int = BUDGET) -> tuple[list[tuple], str | None]:
    """Split a ratio into ``stages`` stage ratios of tooth numbers, least largest tooth first.

    Parameters
    ----------
    ratio : positive number (exact rational, or any real with ``tolerance``)
    stages : int
        f >= 1 stage ratios a_i/b_i, each a pair ``(driven, driving)``.
    teeth : sequence of int
        The allowed tooth numbers.
    limit : int
        Stop after the level (largest tooth) at which ``limit`` are found.
    tolerance : number
        Allowed |Π a_i/b_i − ratio|; 0 for an exact factorisation.
    budget : int
        Bound on the tooth multisets built and the pairs looked at.

    Returns
    -------
    trains : list of tuple of (int, int)
        Ranked by the largest tooth, then the sum of teeth; largest driven
        wheel paired with the largest driving one.
    reason : str or None
        None when ``trains`` is complete (the best ``limit``, or all there
        are); else why it may not be: the budget ran out, and ``trains``
        holds only the best below the largest tooth reached.

    Examples
    --------
    Eq. 16's reduction 40.96 = 1024/25 in two stages of 10..120 teeth:

    >>> stage_ratios(sympy.Rational(1024, 25), 2, range(10, 121), limit=2)
    ([((64, 10), (64, 10)), ((96, 15), (64, 10))], None)

    A budget too small for three says so:

    >>> stage_ratios(sympy.Rational(1024, 25), 2, range(10, 121), limit=3, budget=2000)
    ([((64, 10), (64, 10))], 'the search budget of 2000 ran out at largest tooth 72')
    """
    teeth = tuple(sorted(set(teeth)))
    lo, hi = interval(sympy.sympify(ratio), sympy.sympify(tolerance))
    found, reason = [], None
    try:
        for _, pairs in levels(lo, hi, stages, teeth, budget=budget):
            found += [pairing(x, y) for x, y in sorted(pairs, key=pair_key)[:limit]]
            if len(found) >= limit:
                break
    except BudgetExceeded as stop:
        reason = f"the search budget of {budget} ran out at largest tooth {stop.args[0]}"
    return sorted(set(found), key=lambda s: (max(max(p) for p in s), sum(map(sum, s)), s))[:limit], reason


def pair_key(pair: tuple) -> tuple:
    """A (driven, driving) pair of multisets ranked within one level: the least sum of teeth first."""
    return (sum(pair[0]) + sum(pair[1]), pair)


def pairing(driven: tuple, driving: tuple) -> tuple:
    """The balanced stages: the largest driven wheel with the largest driving one.

    >>> pairing((64, 80), (10, 16))
    ((80, 16), (64, 10))
    """
    return tuple(sorted(zip(sorted(driven, reverse=True), sorted(driving, reverse=True)), reverse=True))


_DIGITS = 10**30


def interval(x: sympy.Expr, tolerance: sympy.Expr) -> tuple[Fraction, Fraction]:
    """Rational bounds [lo, hi] ⊇ [|x| − tol, |x| + tol] ∩ [0, ∞), exact when both are rational."""
    low, high = abs(x) - tolerance, abs(x) + tolerance
    if not (low.is_Rational and high.is_Rational):  # irrational: widen outward by 10^-30
        low, high = sympy.floor(low * _DIGITS) / _DIGITS, sympy.ceiling(high * _DIGITS) / _DIGITS
    return max(Fraction(int(low.p), int(low.q)), Fraction(0)), Fraction(int(high.p), int(high.q))
