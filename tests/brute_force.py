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


def brute_force_by_hall(dof: int, drives: int) -> set[tuple[tuple[int, int], ...]]:
    """The same set as :func:`brute_force`, by Hall's theorem instead of matchings, every multiset at once.

    R1 and R2 together say: for every non-empty set S of rows, the columns that meet S number at
    least |S| + 1.  (Deleting column j leaves a matching that covers every row iff, by Hall's
    theorem, every S still meets |S| columns; S meets j or not, so every S must meet |S| + 1;
    S = one row is R1.)  Each interval is a bit mask of its rows; for each multiset of k intervals
    (in the canonical order) the columns meeting each S are summed in one array operation.
    Nothing here shares code with ``synthesis`` or with :func:`brute_force`'s augmenting paths.
    """
    import numpy as np

    intervals = [(s, e) for s in range(1, dof + 1) for e in range(dof, s - 1, -1)]  # (s, -e): canonical
    masks = [sum(1 << (i - 1) for i in range(s, e + 1)) for s, e in intervals]
    subsets = np.arange(1, 1 << dof)
    meets = np.array([[(m & S) != 0 for S in subsets] for m in masks], dtype=np.int16)  # interval x S
    need = np.array([bin(S).count("1") + 1 for S in subsets], dtype=np.int16)
    combos = np.array(list(itertools.combinations_with_replacement(range(len(intervals)), drives)), dtype=np.int8)
    met = np.zeros((len(combos), len(subsets)), dtype=np.int16)
    for j in range(drives):
        met += meets[combos[:, j]]
    keep = combos[(met >= need).all(axis=1)]
    return {tuple(intervals[i] for i in row) for row in keep.tolist()}
