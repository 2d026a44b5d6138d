"""Exact identities of rational functions, for the tests: faster than ``sympy.cancel(a - b) == 0``, the same statement."""

from __future__ import annotations

import sympy
from sympy import QQ
from sympy.polys.polyerrors import CoercionFailed


def is_identity(a, b=0) -> bool:
    """Whether a = b as rational functions over QQ in their symbols (sympy's fraction field, exactly).

    Both are put in the field of rational functions in the symbols they hold (numerator and
    denominator polynomials kept in lowest terms), where equality is the identity; the same
    statement as ``sympy.cancel(a - b) == 0``, without sympy's general simplification.

    >>> x, y = sympy.symbols("x y")
    >>> is_identity((x**2 - y**2) / (x - y), x + y), is_identity(x / y, y / x), is_identity(abs(x) * y / y, abs(x))
    (True, False, True)
    """
    a, b = sympy.sympify(a), sympy.sympify(b)
    symbols = sorted(a.free_symbols | b.free_symbols, key=sympy.default_sort_key)
    if not symbols:
        return sympy.cancel(a - b) == 0  # numbers
    field = QQ.frac_field(*symbols)
    try:
        return field.from_sympy(a) == field.from_sympy(b)
    except (ValueError, CoercionFailed):  # not a rational function (Abs, sign): sympy's own cancellation
        return sympy.cancel(a - b) == 0
