"""A plain brute force for the admissible patterns, to check the fast search.

Every multiset of k row intervals is built as a 0/1 matrix and the rules are
checked directly on it: R1 by counting each row's non-zeros, R2 by deleting
each column in turn and finding a largest row–column matching with Kuhn's
augmenting paths.  Nothing here shares code with ``synthesis.patterns``.
"""

from __future__ import annotations

import itertools
import random


def _matching_covers_rows(matrix: list[list[int]], skip: int) -> bool:
    n, k = len(matrix), len(matrix[0])
    owner = [-1] * k  # column -> row

    def augment(row: int, seen: list[bool]) -> bool:
        for col in range(k):
            if col != skip and matrix[row][col] and not seen[col]:
                seen[col] = True
                if owner[col] < 0 or augment(owner[col], seen):
                    owner[col] = row
                    return True
        return False

    return all(augment(row, [False] * k) for row in range(n))


def admissible(matrix: list[list[int]]) -> bool:
    """R1 and R2 checked on the matrix itself (R3 holds by construction)."""
    if any(sum(row) < 2 for row in matrix):
        return False
    return all(_matching_covers_rows(matrix, j) for j in range(len(matrix[0])))


def brute_force(dof: int, drives: int, seed: int | None = None) -> set[tuple[tuple[int, int], ...]]:
    """The admissible patterns as canonical column tuples.

    ``seed`` shuffles the order in which intervals are combined, to show the
    result does not depend on the order of the search.
    """
    intervals = [(s, e) for s in range(1, dof + 1) for e in range(s, dof + 1)]
    if seed is not None:
        random.Random(seed).shuffle(intervals)
    found = set()
    for columns in itertools.combinations_with_replacement(intervals, drives):
        matrix = [[int(s <= i <= e) for s, e in columns] for i in range(1, dof + 1)]
        if admissible(matrix):
            found.add(tuple(sorted(columns, key=lambda c: (c[0], -c[1]))))
    return found
