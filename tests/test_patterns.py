"""Enumeration of admissible structure matrices (R1–R4, DESIGN.md §2)."""

import functools
import gc
import io
import itertools
import json
from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from brute_force import brute_force, brute_force_by_hall
from synthesis import InputError, admissible_patterns, check_pattern, count_patterns, pattern_from_name
from synthesis.counting import count_by_family, count_family, family_vectors, number_of_families
from synthesis.enumeration import write_enumeration
from synthesis.patterns import canonical_columns, family_name, parse_family


@functools.lru_cache(maxsize=None)
def brute_force_cached(n, k):
    """A brute force of tests/brute_force.py, once a size: the augmenting paths up to n = 4, Hall's
    condition over every multiset at once for n = 5 (the two agree for n <= 4:
    test_the_two_brute_forces_agree)."""
    return frozenset(brute_force(n, k) if n <= 4 else brute_force_by_hall(n, k))


@pytest.mark.parametrize("dof", [1, 2, 3, 4])
def test_the_two_brute_forces_agree(dof):
    """Kuhn's augmenting paths and Hall's condition (tests/brute_force.py) find the same patterns for every
    k = n+1..n+3: two independent readings of R1-R2, so the faster one can stand in for n = 5."""
    for drives in range(dof + 1, dof + 4):
        assert brute_force_by_hall(dof, drives) == brute_force_cached(dof, drives)


def test_two_dof_table_1():
    patterns = list(admissible_patterns(2))
    assert [p.name for p in patterns] == ["g3-1", "g3-2", "g2s-1", "g2s-2"]
    eq15 = patterns[3]
    assert eq15.columns == ((1, 2), (1, 1), (2, 2))
    assert eq15.rows == ((1, 1, 0), (1, 0, 1))
    assert eq15.nonzeros == 4 and eq15.counts == (2, 1)


def test_three_dof_families_of_table_2():
    counts = count_patterns(3)
    assert list(counts) == ["g4", "g3s", "g3e", "g2s2", "g2se"]
    assert sum(counts.values()) == 34
    assert counts == {"g4": 5, "g3s": 8, "g3e": 5, "g2s2": 8, "g2se": 8}


def test_g2se_6_is_the_basic_mechanism_of_fig_4():
    # One line from the ground to joint 3 and one direct drive on each axis.
    assert pattern_from_name("g2se-6").columns == ((1, 3), (1, 1), (2, 2), (3, 3))


def test_counts_for_n_up_to_6():
    # The sequence quoted in the foundation issue's closing note.
    assert [len(list(admissible_patterns(n))) for n in range(1, 6)] == [1, 4, 34, 442, 7670]


@pytest.mark.parametrize("dof", [1, 2, 3, 4, pytest.param(5, marks=pytest.mark.slow)])
@pytest.mark.parametrize("extra", [1, 2])
def test_fast_search_agrees_with_brute_force(dof, extra):
    drives = dof + extra
    fast = [p.columns for p in admissible_patterns(dof, drives)]
    assert len(fast) == len(set(fast))
    assert set(fast) == brute_force_cached(dof, drives)


@pytest.mark.parametrize("dof,drives", [(3, 4), (3, 5), (4, 5)])
def test_catalog_order(dof, drives):
    patterns = list(admissible_patterns(dof, drives))
    families = list(dict.fromkeys(p.counts for p in patterns))
    assert families == sorted(families, reverse=True)
    for counts, group in itertools.groupby(patterns, key=lambda p: p.counts):
        group = list(group)
        keys = [[(s, -e) for s, e in p.columns] for p in group]
        assert keys == sorted(keys)
        assert [p.index for p in group] == list(range(1, len(group) + 1))


def test_names_round_trip():
    for dof, drives in [(2, 3), (3, 4), (3, 5), (4, 5)]:
        for p in admissible_patterns(dof, drives):
            assert pattern_from_name(p.name, dof=dof) == p
            assert check_pattern([list(r) for r in p.rows]).pattern == p


def test_family_filter_and_names():
    assert [p.name for p in admissible_patterns(3, family="g3e")] == [f"g3e-{i}" for i in range(1, 6)]
    assert family_name((3, 1, 0, 1)) == "3.1.0.1" and parse_family("3.1.0.1") == (3, 1, 0, 1)
    assert parse_family("g2se") == (2, 1, 1) and parse_family("g3", dof=3) == (3, 0, 0)
    assert [p.family for p in admissible_patterns(4, family="2.1.1.1")][:1] == ["2.1.1.1"]


@pytest.mark.parametrize(
    "matrix,rule,words",
    [
        ([[1, 0, 0], [1, 1, 1]], "R1", "row 1 has 1 non-zero"),
        ([[1, 1, 0, 0], [1, 0, 1, 1], [1, 1, 0, 1]], "R3", "column 2 has non-consecutive non-zeros (rows 1, 3)"),
        ([[1, 1, 0, 0], [0, 0, 1, 1], [1, 1, 0, 0]], "R3", "column 1"),
        ([[1, 1, 1, 1, 0], [0, 0, 0, 1, 1], [0, 0, 0, 1, 1]], "R2", "deleting column 4"),
        ([[1, 1, 0, 0], [1, 1, 1, 1], [1, 1, 0, 0]], "R2", "deleting column 1"),
        ([[1, 1, 1], [1, 1, 0]], None, "g3-2"),
        ([[1, 1, 0], [0, 1, 1]], None, "g2s-2"),
    ],
)
def test_check_names_the_broken_rule(matrix, rule, words):
    result = check_pattern(matrix)
    assert result.rule == rule and result.admissible is (rule is None)
    assert words in result.reason


def test_r2_needs_every_row_set_not_only_intervals():
    # Rows 1 and 3 are both served by the same two long columns only.
    result = check_pattern([[1, 1, 0, 0], [1, 1, 1, 1], [1, 1, 0, 0]])
    assert result.rule == "R2"


@pytest.mark.parametrize(
    "bad",
    [[[1, 2, 0], [1, 0, 1]], [[1, 1, 0], [1, 0]], [[1, 1], [1, 1]], [], [[True, 1, 0], [1, 0, 1]]],
)
def test_check_rejects_bad_input(bad):
    with pytest.raises(InputError):
        check_pattern(bad)


@pytest.mark.parametrize("dof,drives", [(0, None), (2, 2), (2.5, None), (3, 1)])
def test_enumeration_rejects_bad_sizes(dof, drives):
    with pytest.raises(InputError):
        next(admissible_patterns(dof, drives))


def test_unknown_names():
    for name in ["g2s-3", "g2s", "x3-1", "g2s-0"]:
        with pytest.raises(InputError):
            pattern_from_name(name)


# --------------------------------------------------------------------------
# Properties

SMALL = [(n, k) for n in range(1, 5) for k in (n + 1, n + 2) if (n, k) != (4, 6)]
CATALOG = {(n, k): list(admissible_patterns(n, k)) for n, k in SMALL}


@st.composite
def emitted(draw):
    n, k = draw(st.sampled_from(SMALL))
    return draw(st.sampled_from(CATALOG[n, k]))


@settings(max_examples=150, deadline=None)
@given(emitted(), st.randoms(use_true_random=False))
def test_canonical_form_is_invariant_under_column_shuffles(pattern, rnd):
    columns = list(pattern.columns)
    rnd.shuffle(columns)
    assert canonical_columns(columns) == pattern.columns
    matrix = [[int(s <= i <= e) for s, e in columns] for i in range(1, pattern.dof + 1)]
    result = check_pattern(matrix)
    assert result.admissible and result.pattern == pattern


@settings(max_examples=150, deadline=None)
@given(emitted())
def test_every_emitted_pattern_passes_the_check(pattern):
    assert check_pattern([list(r) for r in pattern.rows]).pattern.name == pattern.name


def test_no_two_emitted_patterns_are_isomorphic():
    for patterns in CATALOG.values():
        forms = {frozenset(itertools.permutations(p.columns)) for p in patterns}
        assert len(forms) == len(patterns)
        multisets = {tuple(sorted(p.columns)) for p in patterns}
        assert len(multisets) == len(patterns)


@settings(max_examples=20, deadline=None)
@given(st.sampled_from([(2, 3), (3, 4), (3, 5), (4, 5)]), st.integers(0, 2**32))
def test_count_does_not_depend_on_search_order(size, seed):
    n, k = size
    assert len(brute_force(n, k, seed=seed)) == len(CATALOG.get((n, k)) or list(admissible_patterns(n, k)))


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.tuples(st.just(n), st.integers(n + 1, n + 2))), st.data())
def test_check_agrees_with_the_brute_rules_on_random_matrices(size, data):
    from brute_force import admissible

    n, k = size
    matrix = data.draw(st.lists(st.lists(st.integers(0, 1), min_size=k, max_size=k), min_size=n, max_size=n))
    result = check_pattern(matrix)
    consecutive = all(
        [i for i in range(n) if matrix[i][j]] == list(range(min((i for i in range(n) if matrix[i][j]), default=0), max((i for i in range(n) if matrix[i][j]), default=-1) + 1))
        and any(matrix[i][j] for i in range(n))
        for j in range(k)
    )
    assert result.admissible == (consecutive and admissible(matrix))


@pytest.mark.parametrize("dof,drives,family", [(1, 3, None), (2, 3, None), (3, 4, None), (3, 5, "g2se2"), (4, 5, None), (4, 6, None)])
def test_streamed_json_equals_the_plain_json(dof, drives, family):
    buffer = io.StringIO()
    families = write_enumeration(buffer, dof, drives, family=family, fmt="json")
    text = buffer.getvalue()
    patterns = list(admissible_patterns(dof, drives, family))
    assert json.loads(text) == {
        "dof": dof,
        "drives": drives,
        "count": len(patterns),
        "families": families,
        "matrices": [p.to_dict() for p in patterns],
    }
    # The layout: the head on the first line, one pattern a line, "]}" last.
    lines = text.splitlines()
    assert lines[0] == json.dumps({"dof": dof, "drives": drives, "count": len(patterns), "families": families})[:-1] + ', "matrices": ['
    assert [line.rstrip(",") for line in lines[1:-1]] == [json.dumps(p.to_dict()) for p in patterns]
    assert lines[-1] == "]}"


@pytest.mark.parametrize("dof,drives,family", [(1, 2, None), (2, 3, None), (3, 4, None), (3, 5, "g2se2"), (4, 6, None)])
def test_streamed_text_is_the_table_of_every_pattern(dof, drives, family):
    buffer = io.StringIO()
    write_enumeration(buffer, dof, drives, family=family)
    patterns = list(admissible_patterns(dof, drives, family))
    families = Counter(p.family for p in patterns)
    total = len(patterns)
    head = [f"{dof}-DOF, {drives} drives: {total} admissible pattern{'s' if total != 1 else ''} in {len(families)} "
            f"famil{'ies' if len(families) != 1 else 'y'}"] + [f"  {f:<12} {c}" for f, c in families.items()]
    body = []
    for p in patterns:
        columns = " ".join(f"[{s},{e}]" for s, e in p.columns)
        body += ["", f"{p.name}  (family {p.family}, {p.nonzeros} non-zeros, columns {columns})"]
        body += ["  " + row for row in p.table().splitlines()]
    assert buffer.getvalue() == "\n".join(head + body) + "\n"


def test_count_only_is_one_compact_line():
    buffer = io.StringIO()
    write_enumeration(buffer, 3, fmt="json", count_only=True)
    assert buffer.getvalue() == ('{"dof": 3, "drives": 4, "count": 34, "families": '
                                 '{"g4": 5, "g3s": 8, "g3e": 5, "g2s2": 8, "g2se": 8}}\n')


# --------------------------------------------------------------------------
# Counting without listing (synthesis.counting)

@pytest.fixture
def no_cycle_collection():
    """The cyclic garbage collector paused for one test: the ~10^5 parsed matrices and the counting's
    caches built here hold no cycles, and the collector's repeated full passes over them took a quarter
    (the counts) to three quarters (the streamed matrices) of the test's time."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


LISTED = [(n, k) for n in range(1, 7) for k in (n + 1, n + 2, n + 3)]
QUICK = {(n, k) for n, k in LISTED if n <= 4 or (n, k) in {(5, 6), (5, 7)}}


@pytest.mark.usefixtures("no_cycle_collection")
@pytest.mark.parametrize(
    "dof,drives", [pytest.param(n, k, marks=() if (n, k) in QUICK else pytest.mark.slow) for n, k in LISTED]
)
def test_counting_equals_the_listing(dof, drives):
    listed = Counter(p.counts for p in admissible_patterns(dof, drives))
    counted = count_by_family(dof, drives)
    assert counted == dict(listed)
    assert list(counted) == sorted(counted, reverse=True)  # catalog order


@pytest.mark.parametrize(
    "dof,drives",
    [pytest.param(n, k, marks=pytest.mark.slow if (n, k) in {(5, 8), (4, 7), (5, 7)} else ())
     for n in range(1, 6) for k in (n + 1, n + 2, n + 3)],
)
def test_counting_equals_the_brute_force(dof, drives):
    found = brute_force_cached(dof, drives)
    by_family = Counter(tuple(sum(1 for s, _ in columns if s == axis) for axis in range(1, dof + 1)) for columns in found)
    assert count_by_family(dof, drives) == dict(by_family)


def test_counts_past_the_listing():
    # n = 7 is 4 250 943 patterns (the foundation's listing); n = 8, 9 are counted only.
    assert sum(count_by_family(7, 8).values()) == 4250943
    assert count_patterns(7)["2.1.1.1.1.1.1"] == sum(1 for _ in admissible_patterns(7, family="2.1.1.1.1.1.1"))


@pytest.mark.slow
@pytest.mark.usefixtures("no_cycle_collection")
def test_counts_for_n_8_and_9():
    eight = count_by_family(8, 9)
    assert len(eight) == number_of_families(8, 9) == 1430  # every family of k = n + 1 is realised
    assert sum(eight.values()) == 126331082
    assert sum(count_by_family(9, 10).values()) == 4254696334


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(st.integers(1, 4).flatmap(lambda n: st.tuples(st.just(n), st.integers(n + 1, n + 3))), st.data())
def test_family_counts_agree_with_the_brute_force(size, data):
    n, k = size
    family = data.draw(st.lists(st.integers(0, k), min_size=n, max_size=n).filter(lambda c: sum(c) == k)
                       if n > 1 else st.just([k]))
    found = brute_force_cached(n, k)
    expected = sum(1 for columns in found if Counter(s for s, _ in columns) == Counter(
        {axis: c for axis, c in enumerate(family, start=1) if c}))
    assert count_family(n, family) == expected


@settings(max_examples=40, deadline=None)
@given(st.sampled_from([(n, k) for n in range(2, 6) for k in (n + 1, n + 2) if (n, k) != (5, 7)]), st.data())
def test_a_family_listed_is_a_family_counted(size, data):
    n, k = size
    counts = data.draw(st.sampled_from(list(family_vectors(n, k))))
    name = family_name(counts)
    listed = [p.columns for p in admissible_patterns(n, k, name)]
    assert count_family(n, counts) == len(listed) == len(set(listed))
    assert all(check_pattern([list(r) for r in pattern_from_name(f"{name}-{i}", dof=n).rows]).admissible
               for i in (1, len(listed)) if listed)


@pytest.mark.parametrize("dof,drives", [(12, 13), (1000, 1001), (200, 2000)])
def test_sizes_past_the_limit_are_refused(dof, drives):
    with pytest.raises(InputError, match="families"):
        count_by_family(dof, drives)
    with pytest.raises(InputError, match="families"):
        count_family(dof, (drives,) + (0,) * (dof - 1))


@pytest.mark.usefixtures("no_cycle_collection")
@pytest.mark.parametrize("dof,drives,fmt", [(5, 6, "json"), (5, 6, "text"),
                                            pytest.param(5, 7, "json", marks=pytest.mark.slow),
                                            pytest.param(6, 7, "json", marks=pytest.mark.slow)])
def test_streamed_matrices_past_the_prefix_depth_are_n_by_k_and_the_patterns(dof, drives, fmt):
    # n >= 5 is where enumeration._lines starts sharing a prefix of axes (depth >= 1): the sizes the
    # tests above do not reach; every matrix must be n x k, its rows 0/1, and equal admissible_patterns'
    buffer = io.StringIO()
    write_enumeration(buffer, dof, drives, fmt=fmt)
    patterns = list(admissible_patterns(dof, drives))
    if fmt == "json":
        streamed = json.loads(buffer.getvalue())["matrices"]
        assert all(len(m["pattern"]) == dof and all(len(r) == drives and set(r) <= {0, 1} for r in m["pattern"])
                   for m in streamed)
        assert streamed == [p.to_dict() for p in patterns]
    else:
        blocks = buffer.getvalue().split("\n\n")[1:]
        assert len(blocks) == len(patterns)
        for block, p in zip(blocks, patterns):
            rows = [line.split() for line in block.splitlines()[1:]]
            assert len(rows) == dof and all(len(r) == drives for r in rows)
            assert rows == [["#" if x else "0" for x in row] for row in p.rows]
