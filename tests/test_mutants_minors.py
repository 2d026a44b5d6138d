"""The minor form's naming rules, signs, lengths and lines against hand derivations (issue 26, mutation runs).

Conventions (synthesis/minors.py): for an n × (n + 1) matrix A, D<j> names
|A_j|, the maximal minor without column j; the plane that omits drives i and j
is spanned by the remaining columns S and has the normal c_r = (−1)^r |A^r_S|
(0-based r: the rows without row r), named M<r+1>_<ij> when it is a sum.  For
n = 2 the set S is one column s, so c = (a_2s, −a_1s).  A minor that is a
number or a monomial of degree ≤ 2 stays written out; a sum gets a name.
"""

from __future__ import annotations

import itertools

import sympy

from synthesis.minors import _sum_length, cofactor_forms, minor_form, where_lines

D1, D2, D3, M1_13, M1_23 = sympy.symbols("D1 D2 D3 M1_13 M1_23")


# ---- _sum_length: len(str(sympy.Add(*terms))), counted by hand ----

def test_sum_length_counts_the_printed_sum_by_hand():
    """sympy prints a sum as its terms in lex order joined by " + " / " - " (a leading "-" kept):
    a → 1; -a → 2; b − 2ab → "-2*a*b + b" = 6 + 3 + 1 = 10; a − b + cd → "a - b + c*d" = 1 + 3 + 1 + 3 + 3
    = 11; −a + b − c → "-a + b - c" = 2 + 3 + 1 + 3 + 1 = 10; and [c*d, −a, b] (given out of order) →
    "-a + b + c*d" = 12.  Each count is also sympy's own len(str(sum)).  Catches the joints counted as
    4 characters or subtracted, one joint too many or too few (or 3/(m − 1) for m terms), a minus sign
    counted twice or never, the leading minus read off the second term, and the count always refused."""
    a, b, c, d = sympy.symbols("a b c d")
    cases = [([a], 1), ([-a], 2), ([b, -2 * a * b], 10), ([a, -b, c * d], 11), ([-a, b, -c], 10),
             ([c * d, -a, b], 12)]
    for terms, by_hand in cases:
        assert len(str(sympy.Add(*terms))) == by_hand
        assert _sum_length(terms) == by_hand


def test_sum_length_refuses_terms_that_would_combine_and_takes_no_terms():
    """A number among the terms or two like terms (a and 2a print as 3*a) leave the order of the
    printed sum undecided, so the count is refused (None) and the caller builds the sum; no terms at all
    give None or len("0") = 1, never an error.  Catches the empty list read as a first term."""
    a = sympy.Symbol("a")
    assert _sum_length([a, sympy.Integer(2)]) is None and _sum_length([a, 2 * a]) is None
    assert _sum_length([]) in (None, 1)


# ---- signs: +1 / −1 when every coefficient has that sign for positive symbols ----

def test_signs_of_the_maximal_minors_by_hand():
    """A = [[1, 1, 1], [−a, b, c]] with a, b, c > 0: |A_1| = c − b (either sign: None), |A_2| =
    c + a (> 0: +1), |A_3| = b + a (+1); and A = [[1, 1, 1], [a, −b, −c]]: |A_1| = b − c (None),
    |A_2| = −c − a (−1), |A_3| = −b − a (−1).  Catches the signs dict dropped, every sign None (the
    sign taken of nothing, the symbols' positivity not read or read off the wrong attribute), and the
    positivity test inverted."""
    a, b, c = sympy.symbols("a b c", positive=True)
    plus = minor_form(sympy.Matrix([[1, 1, 1], [-a, b, c]]))
    assert plus.maximal == (D1, D2, D3) and plus.signs == {D1: None, D2: 1, D3: 1}
    assert sympy.expand(plus.definitions[D2] - (a + c)) == 0
    minus = minor_form(sympy.Matrix([[1, 1, 1], [a, -b, -c]]))
    assert minus.signs == {D1: None, D2: -1, D3: -1}


def test_no_sign_without_positive_symbols():
    """The same A in symbols without a sign: |A_2| = c + a is negative for a = c = −1, so no sign
    holds (None for each); with a alone positive, c + a still takes both signs.  Catches the
    positivity read from nothing (every ring counted as positive) and a sign given for unsigned symbols."""
    a, b, c = sympy.symbols("a b c")
    assert set(minor_form(sympy.Matrix([[1, 1, 1], [-a, b, c]])).signs.values()) == {None}
    p = sympy.Symbol("p", positive=True)
    assert set(minor_form(sympy.Matrix([[1, 1, 1], [-p, b, c]])).signs.values()) == {None}


# ---- names for k > n + 1, and the ring of gens ----

def test_names_for_k_above_n_plus_1_are_by_the_kept_columns():
    """A = [[1, 1, 1, 1], [u + v, x, y, z]] (n = 2, k = 4): the plane spanned by column 1 (S = {1})
    has c = (a_21, −a_11) = (u + v, −1), whose sum u + v is named by its kept column, M1_1 (not by the
    omitted drives 2, 3, 4).  The minor of columns i < j is a_2j − a_2i, a sum for every pair, named
    D_ij (D_12 = x − u − v).  Catches the plane's minors labelled by the omitted drives as for k = n + 1."""
    u, v, x, y, z = sympy.symbols("u v x y z")
    form = minor_form(sympy.Matrix([[1, 1, 1, 1], [u + v, x, y, z]]))
    pairs = {f"D_{i}{j}" for i in range(1, 5) for j in range(i + 1, 5)}
    assert {str(s) for s in form.minors} == {"M1_1"} | pairs
    assert sympy.expand(form.expand(sympy.Symbol("D_12")) - (x - u - v)) == 0
    (plane,) = [p for p in form.planes if p.spanning == (1,)]
    assert plane.normal == (sympy.Symbol("M1_1"), -1)
    assert sympy.expand(form.expand(plane.normal[0]) - (u + v)) == 0


def test_minors_are_computed_in_the_ring_of_the_given_generators():
    """With gens = (b, u, v, z), a superset of A's symbols, the minors are polynomials of ZZ[b, u, v, z]
    (as the parameter says), with the same names, planes and values as without gens; an entry outside
    that ring (A/2 has halves) falls back to sympy's ring for A.  Catches gens ignored."""
    b, u, v, z = gens = sympy.symbols("b u v z")
    A = sympy.Matrix([[b, 0, b], [1, 1 - u - v, u + v]])
    given, own = minor_form(A, gens=gens), minor_form(A)
    assert all(m.ring.symbols == gens for m in given.minors.values())
    assert given.planes == own.planes and given.maximal == own.maximal and given.signs == own.signs
    assert {s: m.as_expr() for s, m in given.minors.items()} == {s: m.as_expr() for s, m in own.minors.items()}
    assert minor_form(A / 2, gens=gens).ring.symbols != gens


# ---- cofactor_forms: the named |A_j| by their shortest cofactor expansion ----

def test_a_written_out_maximal_minor_does_not_stop_the_cofactor_forms():
    """A = [[1, 1, 0], [ux + vy, w, s]]: |A_1| = |A_2| = s (written out), |A_3| = w − ux − vy
    (named D3, 14 characters "-u*x - v*y + w").  The plane omitting 2 and 3 keeps column 1:
    c = (ux + vy, −1), named M1_23 = ux + vy; the plane omitting 1 and 3 keeps column 2: c = (w, −1).
    Along row 1 of A, |A_3| = 1·w − 1·M1_23 = "-M1_23 + w" (10 characters, the shortest of the four
    forms; column 1 and row 2 give the expanded 14), so D3's cofactor form is w − M1_23.  Catches the
    loop stopped at the first maximal minor that has no name."""
    u, v, w, s, x, y = sympy.symbols("u v w s x y")
    A = sympy.Matrix([[1, 1, 0], [u * x + v * y, w, s]])
    form = minor_form(A)
    assert form.maximal == (s, s, D3)
    assert sympy.expand(form.expand(M1_23) - (u * x + v * y)) == 0
    assert cofactor_forms(form, A) == {D3: w - M1_23}


def test_cofactor_forms_of_minors_in_a_ring_with_a_function_generator():
    """The same A with x·cos t for ux: the minors are polynomials in cos t (a generator that is no
    symbol), whose definition D3 = "-v*y + w - x*cos(t)" has 19 characters, so w − M1_23 (10) is
    still D3's form.  Catches the length of such a definition taken as len("None") = 4 (no form
    shorter), looked up by no name, or printed by the polynomial printer that knows symbols only."""
    t, v, w, s, x, y = sympy.symbols("t v w s x y")
    A = sympy.Matrix([[1, 1, 0], [sympy.cos(t) * x + v * y, w, s]])
    form = minor_form(A)
    assert len(str(form.definitions[D3])) == 19
    assert cofactor_forms(form, A) == {D3: w - M1_23}


def test_a_shared_name_takes_the_cofactor_form_of_its_own_minor():
    """A = [[b, 0, b], [1, 1 − u − v, u + v]]: |A_1| = |A_2| = b(u + v − 1) (both D1, 13 characters
    "b*(u + v - 1)"), |A_3| = −D1.  For |A_1| (columns 2, 3): the plane omitting 1 and 3 keeps column 2,
    c = (1 − u − v, 0) = (M1_13, 0); along row 1 (or column 3), |A_1| = −b·M1_13 = "-M1_13*b" (8),
    the shortest of its four forms.  |A_2|'s own best is M1_12·b − b (11); D1 is |A_1|, so its form
    is −M1_13·b.  Catches D1 rewritten by the expansion of the other maximal minor sharing its name."""
    b, u, v = sympy.symbols("b u v")
    A = sympy.Matrix([[b, 0, b], [1, 1 - u - v, u + v]])
    form = minor_form(A)
    assert form.maximal == (D1, D1, -D1)
    assert sympy.expand(form.expand(M1_13) - (1 - u - v)) == 0
    assert cofactor_forms(form, A) == {D1: -b * M1_13}


# ---- where_lines ----

def test_where_lines_breaks_a_long_product_at_the_default_width():
    """x·(sum of the 45 products of two of the letters a … j): 1 + 45 · 2 letters, 44 plus signs and
    two parentheses = 137 visible characters (blanks do not show), more than LINE_WIDTH = 56, so it
    breaks into lines of at most 56 characters that show, each line after the first starting with
    "+ ", and the lines joined by blanks give the one-line form back (its \\left( \\right) as plain
    parentheses).  Catches the default width not passed on."""
    letters = sympy.symbols("a:j")
    x = sympy.Symbol("x")
    expr = x * sympy.Add(*[p * q for p, q in itertools.combinations(letters, 2)])
    (whole,) = where_lines(expr, width=10**6)
    assert len(whole.replace(r"\left(", "(").replace(r"\right)", ")").replace(" ", "")) == 137
    lines = where_lines(expr)
    assert len(lines) >= 3 and all(len(line.replace(" ", "")) <= 56 for line in lines)
    assert all(line.startswith("+ ") for line in lines[1:])
    assert " ".join(lines) == whole.replace(r"\left(", "(").replace(r"\right)", ")")
