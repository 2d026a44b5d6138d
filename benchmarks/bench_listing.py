"""Benchmark: the listing of admissible patterns, before and after its column tuples are cached (issue 26).

Run ``python benchmarks/bench_listing.py [--dof 6] [--drives 8]``.  It lists every
pattern of n, k twice in one run, through ``synthesis.patterns._family_columns``
as it was before (a new tuple per block and per completion, built by a
generator) and as it is now (the blocks and each completion set's columns
built once, :func:`functools.lru_cache`), each from cold caches, checks that the two give the same
column sequences in the same order, and prints the CPU seconds and the ratio.
"""

from __future__ import annotations

import argparse
import time

from synthesis import counting, patterns
from synthesis.counting import family_vectors, walk
from synthesis.patterns import _family_columns


def _family_columns_before(dof, counts):
    """The listing of main 4568cd1 (synthesis/patterns.py), for the comparison."""
    add = lambda prefix, axis, ends: prefix + tuple((axis, e) for e in ends)  # noqa: E731
    for prefix, _, ways in walk(dof, counts, add, ()):
        first = dof + 1 - len(ways[0])
        for way in ways:
            yield prefix + tuple((axis, e) for axis, ends in enumerate(way, start=first) for e in ends)


def cold() -> None:
    """Empty every cache of the search (counting's and the listing's), so that neither run starts warm."""
    for module in (counting, patterns):
        for value in vars(module).values():
            if hasattr(value, "cache_clear"):
                value.cache_clear()


def cpu(listing, dof, drives):
    cold()
    start = time.process_time()
    columns = [c for counts in family_vectors(dof, drives) for c in listing(dof, counts)]
    return columns, time.process_time() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, default=6)
    parser.add_argument("--drives", type=int, default=8)
    args = parser.parse_args()
    before, t_before = cpu(_family_columns_before, args.dof, args.drives)
    after, t_after = cpu(_family_columns, args.dof, args.drives)
    assert after == before, "the listing changed"
    print(f"n = {args.dof}, k = {args.drives}: {len(after)} patterns, the same columns in the same order")
    print(f"before {t_before:.2f} s CPU, after {t_after:.2f} s CPU, ratio {t_before / t_after:.2f}")


if __name__ == "__main__":
    main()
