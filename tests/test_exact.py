"""The exact kernel (synthesis.exact), cross-checked against sympy's plain Matrix methods."""

import math

import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R

from synthesis.exact import (
    as_matrix,
    cofactor_normal,
    det,
    exact,
    is_zero,
    primitive_vector,
    rank,
    signed_minors,
    tidy,
)

fractions = st.fractions(-30, 30, max_denominator=9).map(lambda x: R(x.numerator, x.denominator))


def test_decimals_are_read_as_they_print():
    assert exact(sympy.Float(40.96)) == R(1024, 25)
    assert as_matrix([[40.96, 40.96, 0], [5.12, 0, -24]])[1, 0] == R(128, 25)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.lists(st.lists(fractions, min_size=n, max_size=n), min_size=n, max_size=n)))
def test_det_and_rank_agree_with_sympy_matrix(rows):
    M = sympy.Matrix(rows)
    assert det(M) == M.det(method="bareiss")
    assert rank(M) == M.rank()


@settings(max_examples=80, deadline=None)
@given(st.lists(fractions, min_size=1, max_size=5))
def test_primitive_vector_is_the_primitive_integer_multiple(v):
    out = primitive_vector(v)
    if all(x == 0 for x in v):
        assert out == [0] * len(v)
        return
    assert all(x.is_Integer for x in out) and math.gcd(*[int(x) for x in out]) == 1
    first = next(x for x in out if x != 0)
    assert first > 0
    # parallel to v: every 2 × 2 minor of [v; out] vanishes
    assert all(v[i] * out[j] == v[j] * out[i] for i in range(len(v)) for j in range(len(v)))


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 4).flatmap(lambda n: st.lists(st.lists(fractions, min_size=n + 1, max_size=n + 1), min_size=n, max_size=n)))
def test_signed_minors_and_cofactor_normals_are_orthogonal(rows):
    A = sympy.Matrix(rows)
    n = A.rows
    assert A * sympy.Matrix(signed_minors(A)) == sympy.zeros(n, 1)
    c = sympy.Matrix(cofactor_normal(A[:, : n - 1]))
    assert (c.T * A[:, : n - 1]) == sympy.zeros(1, n - 1)
    # and c·a is ± det[A_S | a] for a further column (Eq. 22)
    a = A[:, n - 1]
    assert (c.T * a)[0] == (-1) ** (n + 1) * A[:, :n].det()


def test_tidy_is_one_fraction_with_the_factors_out():
    N1, N2, N3 = sympy.symbols("N1 N2 N3", positive=True)
    x = tidy(N1 * N2 / (N2 * N3) + N1 / N3)
    assert x == 2 * N1 / N3 and tidy(R(3, 4)) == R(3, 4)
    assert is_zero(N1 / (N1 + 1) - 1 + 1 / (N1 + 1)) and not is_zero(N1)


# ---- mutation-testing additions (issue 15): the kernel's linear programme against a vertex brute force ----

import itertools  # noqa: E402
from fractions import Fraction  # noqa: E402

import pytest  # noqa: E402

from synthesis import InputError  # noqa: E402
from synthesis.exact import broadcast, column, exact_linprog  # noqa: E402


def _solve_fractions(M, b):
    """The unique solution of the square system M x = b in fractions (Gauss–Jordan), or None."""
    m = len(M)
    rows = [[Fraction(v) for v in row] + [Fraction(r)] for row, r in zip(M, b)]
    for col in range(m):
        pivot = next((i for i in range(col, m) if rows[i][col] != 0), None)
        if pivot is None:
            return None
        rows[col], rows[pivot] = rows[pivot], rows[col]
        for i in range(m):
            if i != col and rows[i][col] != 0:
                f = rows[i][col] / rows[col][col]
                rows[i] = [a - f * c for a, c in zip(rows[i], rows[col])]
    return [rows[i][m] / rows[i][i] for i in range(m)]


def _brute_force_lp(cost, rows, rhs, eq_rows, eq_rhs):
    """min cost·x over {rows x ≤ rhs, eq_rows x = eq_rhs}: every vertex solved exactly, the best kept."""
    m = len(cost)
    best = None
    for active in itertools.combinations(range(len(rows)), m - len(eq_rows)):
        x = _solve_fractions([rows[i] for i in active] + eq_rows, [rhs[i] for i in active] + eq_rhs)
        if x is not None and all(sum(r[j] * x[j] for j in range(m)) <= b for r, b in zip(rows, rhs)):
            value = sum(c * x[j] for j, c in enumerate(cost))
            best = value if best is None or value < best else best
    return best


@settings(max_examples=25, deadline=None)
@given(st.lists(st.lists(st.integers(-5, 5), min_size=3, max_size=3), min_size=1, max_size=3),
       st.lists(st.integers(1, 6), min_size=3, max_size=3), st.lists(st.integers(0, 4), min_size=3, max_size=3),
       st.booleans())
def test_exact_linprog_matches_a_vertex_brute_force(G, cost, caps, with_eq):
    # 0 ≤ x ≤ caps keeps the programme bounded; x = (1, 1, 1) meets G x ≤ h, the caps may not
    h = [sum(abs(g) for g in row) for row in G]
    eq = ([[1, 1, 1]], [2]) if with_eq else None
    x = exact_linprog(cost, ub=(G, h), eq=eq, bounds=[(0, c) for c in caps])
    rows = [list(r) for r in G] + [[-1 if i == j else 0 for i in range(3)] for j in range(3)] \
        + [[1 if i == j else 0 for i in range(3)] for j in range(3)]
    rhs = h + [0, 0, 0] + list(caps)
    best = _brute_force_lp(cost, rows, rhs, [[1, 1, 1]] if with_eq else [], [2] if with_eq else [])
    if best is None:
        assert x is None
    else:
        assert x is not None and all(v.is_Rational for v in x)
        assert sum(c * v for c, v in zip(cost, x)) == best  # exact, not to a tolerance
        assert all(sum(g * v for g, v in zip(row, x)) <= b for row, b in zip(G, h))
        assert all(0 <= v <= c for v, c in zip(x, caps)) and (not with_eq or sum(x) == 2)


def test_exact_linprog_small_cases_by_hand():
    # x + 2y ≥ 2, 3x + y ≥ 3: the corner (4/5, 3/5), cost 7/5
    assert list(exact_linprog([1, 1], ub=([[-1, -2], [-3, -1]], [-2, -3]))) == [R(4, 5), R(3, 5)]
    # x + y = 1/3 with x ≥ 1/7: least x + 2y puts y at 0
    assert list(exact_linprog([1, 2], eq=([[1, 1]], [R(1, 3)]), bounds=[(R(1, 7), None), (0, None)])) == [R(1, 3), 0]
    # maximise x (cost −1) under x ≤ 5/3: the upper bound is active
    assert list(exact_linprog([-1], bounds=[(0, R(5, 3))])) == [R(5, 3)]
    assert exact_linprog([1, 1], eq=([[1, 1]], [-1])) is None  # x, y ≥ 0 cannot sum to −1
    with pytest.raises(InputError, match="^the linear programme failed"):
        exact_linprog([-1, 0], ub=([[0, 1]], [1]))  # x unbounded above


def test_degenerate_optimum_is_still_exact():
    # three constraints meet at (1, 1): x ≤ 1, y ≤ 1, x + y ≤ 2; maximise x + y
    x = exact_linprog([-1, -1], ub=([[1, 0], [0, 1], [1, 1]], [1, 1, 2]))
    assert list(x) == [1, 1]
    # a whole edge is optimal (cost ∥ x + y ≤ 2): any exact point of it, feasible
    y = exact_linprog([-1, -1], ub=([[1, 1]], [2]), bounds=[(0, R(3, 2)), (0, R(3, 2))])
    assert sum(y) == 2 and all(0 <= v <= R(3, 2) for v in y)


def test_columns_broadcasts_and_matrices_name_the_problem():
    assert list(column([[1], [R(1, 2)]], 2, "x")) == [1, R(1, 2)] and column([1, 2], 2, "x").shape == (2, 1)
    with pytest.raises(InputError, match="^the torque needs 2 entries, got 3"):
        column([1, 2, 3], 2, "the torque")
    assert list(broadcast(0.5, 3, "p")) == [R(1, 2)] * 3 and list(broadcast((1, 2), 2, "p")) == [1, 2]
    with pytest.raises(InputError, match="^the preload needs 3 entries, got 2"):
        broadcast([1, 2], 3, "the preload")
    with pytest.raises(InputError, match="^a structure matrix with 2 joints needs at least 3 drives \\(columns\\), got 2"):
        as_matrix([[1, 0], [0, 1]])
    assert as_matrix([[1, 0], [0, 1]], square=True).shape == (2, 2)
    with pytest.raises(InputError, match="^a structure matrix with 2 joints needs at least 3 drives \\(columns\\), got 1$"):
        as_matrix([[1], [1]], square=True)
    with pytest.raises(InputError, match="^the structure matrix has rank below 2"):
        as_matrix([[1, 1, 1], [2, 2, 2]])


def test_small_kernel_rules_by_hand():
    a, b = sympy.symbols("a b")
    assert exact(3) == 3 and exact(R(1, 3)) == R(1, 3) and exact(sympy.Float(0.1)) == R(1, 10)
    assert is_zero(0) and not is_zero(R(1, 10**9)) and not is_zero(a - b)
    assert tidy(R(6, 4)) == R(3, 2) and tidy(2 * a + 2 * a * b) == 2 * a * (b + 1)
    assert primitive_vector([-2, 4, 0], orient=False) == [-1, 2, 0] and primitive_vector([0, -2, 4]) == [0, 1, -2]
    assert primitive_vector([0, 0]) == [0, 0]
    assert primitive_vector([-a, b]) == [a, -b] and primitive_vector([-a, b], orient=False) == [-a, b]
    assert cofactor_normal(sympy.Matrix(1, 0, [])) == [1]  # n = 1: any c spans the (empty) hyperplane
    assert signed_minors([[a, b]]) == [b, -a]  # a·b + b·(−a) = 0
    assert rank([[1, 2], [2, 4]]) == 1 and det([[2, 0], [0, R(1, 2)]]) == 1


@settings(max_examples=150, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.integers(n + 1, n + 3).flatmap(lambda k: st.lists(
    st.lists(st.sampled_from([0, 0, 1, -1, 2, -3, 5, R(-7, 2)]), min_size=k, max_size=k), min_size=n, max_size=n))))
def test_a_positive_null_vector_is_decided_as_the_linear_programme_finds(rows):
    # the exact phase 1 against HiGHS (exact_linprog, whose answer is checked exactly): A x = 0, x ≥ 1
    from synthesis.exact import has_positive_null_vector

    k = len(rows[0])
    x = exact_linprog([1] * k, eq=(rows, [0] * len(rows)), bounds=[(1, None)] * k)
    assert has_positive_null_vector(rows) == (x is not None)
    if x is not None:
        assert all(v >= 1 for v in x) and sympy.Matrix(rows) * x == sympy.zeros(len(rows), 1)


def test_positive_null_vectors_by_hand():
    from synthesis.exact import has_positive_null_vector

    assert has_positive_null_vector([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]]) is False  # Eq. 16: μ = (75, −75, 16)
    assert has_positive_null_vector([[R(1024, 25), -R(1024, 25), 0], [R(128, 25), 0, -24]]) is True  # Eq. 17
    assert has_positive_null_vector([[1, 1, 0, 0], [0, 0, 1, 1]]) is False  # issue 17: drives 1 and 3 redefined
    assert has_positive_null_vector([[1, -1, 0, 0], [0, 1, -1, 0], [0, 0, 1, -1]]) is True
    assert has_positive_null_vector([[1, 0, -1, 0], [0, 1, 0, 0]]) is False  # drive 2 is dead


# ---- mutation-testing additions (issue 15): degenerate programmes, by hand ----

FREE = [(None, None)] * 2


def test_a_programme_with_no_active_constraint_is_the_origin():
    # min 0 over the whole plane: nothing is tight, so the float point is rationalised (0, 0)
    assert exact_linprog([0, 0], bounds=FREE) == sympy.Matrix([0, 0])


def test_an_optimal_face_gives_an_exact_point_on_it():
    # min x1 + x2 with x1 + x2 >= 1/3: one active row cannot fix two unknowns (a degenerate optimum);
    # the rationalised point lies exactly on the face x1 + x2 = 1/3
    point = exact_linprog([1, 1], ub=([[-1, -1]], [R(-1, 3)]), bounds=FREE)
    assert all(x.is_Rational for x in point) and point[0] + point[1] == R(1, 3)
    point = exact_linprog([1, 0], bounds=[(R(1, 3), None), (None, None)])
    assert point[0] == R(1, 3) and point[1].is_Rational


@pytest.mark.parametrize(
    "ub, bounds",
    [
        # 1/3 + 10⁻¹² rationalises to 1/3 (tolerance 10⁻⁹), which violates the row and the bound by 10⁻¹²
        (([[-1, -1]], [-(R(1, 3) + R(1, 10**12))]), FREE),
        (None, [(R(1, 3) + R(1, 10**12), None), (None, None)]),
    ],
)
def test_a_face_with_no_simple_exact_point_is_refused(ub, bounds):
    with pytest.raises(InputError) as err:
        exact_linprog([1, 1] if ub else [1, 0], ub=ub, bounds=bounds)
    assert str(err.value) == "the linear programme's optimum could not be made exact"


def test_a_square_matrix_is_not_a_column():
    with pytest.raises(InputError) as err:
        column([[1, 2], [3, 4]], 2, "the torque")
    assert str(err.value) == "the torque needs 2 entries, got 4"
    assert column([[1, 2]], 2, "the torque") == sympy.Matrix([1, 2])


def test_tidy_returns_a_number_unchanged():
    x = sympy.sqrt(5) / 40 + R(21, 40)
    assert tidy(x) is x and str(tidy(x)) == "sqrt(5)/40 + 21/40"


def test_orientation_keeps_a_first_entry_known_to_be_positive():
    x = sympy.Symbol("x", negative=True)
    assert primitive_vector([-x, 1]) == [-x, 1]  # −x > 0
    assert primitive_vector([x, 1]) == [-x, -1]
