"""Enumeration of admissible structure matrices (R1–R4, DESIGN.md §2)."""

import itertools
import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from brute_force import brute_force
from synthesis import InputError, admissible_patterns, check_pattern, count_patterns, pattern_from_name
from synthesis.patterns import canonical_columns, family_name, parse_family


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


@pytest.mark.parametrize("dof", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("extra", [1, 2])
def test_fast_search_agrees_with_brute_force(dof, extra):
    drives = dof + extra
    fast = [p.columns for p in admissible_patterns(dof, drives)]
    assert len(fast) == len(set(fast))
    assert set(fast) == brute_force(dof, drives)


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


@pytest.mark.parametrize("dof,drives,family", [(2, 3, None), (3, 4, None), (3, 5, "g2se2"), (4, 5, None), (4, 6, None)])
def test_streamed_json_equals_the_plain_json(dof, drives, family):
    import io
    import json

    from synthesis.patterns import dump_json

    buffer = io.StringIO()
    families = dump_json(buffer, dof, drives, family)
    data = json.loads(buffer.getvalue())
    patterns = list(admissible_patterns(dof, drives, family))
    assert data == {
        "dof": dof,
        "drives": drives,
        "count": len(patterns),
        "families": families,
        "matrices": [p.to_dict() for p in patterns],
    }
    assert all(p.json_line() == json.dumps(p.to_dict()) for p in patterns)
