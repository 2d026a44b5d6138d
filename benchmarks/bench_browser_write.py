"""Benchmark: ``write_browser`` on the 4-DOF catalog, its "where" definitions read by ``parse_expr`` and by ``eval`` (issue 26).

Run ``python benchmarks/bench_browser_write.py [--dof 4]``.  It writes the catalog page
into two copies of ``catalogs/NDOF`` in one run: once with each definition read by
sympy's ``parse_expr`` (as before), once by ``synthesis.browser._expression`` (Python's
``eval`` over the same symbols and sympy Integers), the definitions' cache emptied before
each.  It checks that the two folders hold the same bytes, and prints the CPU seconds
and their ratio.
"""

from __future__ import annotations

import argparse
import hashlib
import shutil
import tempfile
import time
from pathlib import Path

from sympy.parsing.sympy_parser import parse_expr

from synthesis import browser

ROOT = Path(__file__).resolve().parents[1]


def digest(folder: Path) -> dict[str, str]:
    return {str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
            for p in sorted(folder.rglob("*")) if p.is_file()}


def written(dof: int, home: Path, expression) -> tuple[dict, float]:
    folder = home / f"{dof}dof-{expression.__name__}"
    shutil.copytree(ROOT / "catalogs" / f"{dof}dof", folder, ignore=shutil.ignore_patterns("*.pdf", "browser", "index.html"))
    browser._where.cache_clear()
    kept, browser._expression = browser._expression, expression
    try:
        start = time.process_time()
        browser.write_browser(folder)
        return digest(folder), time.process_time() - start
    finally:
        browser._expression = kept


def by_parse_expr(value: str, symbols: dict):
    """The definitions as main 4568cd1 read them."""
    return parse_expr(value, local_dict=symbols)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dof", type=int, default=4)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as home:
        before, t_before = written(args.dof, Path(home), by_parse_expr)
        after, t_after = written(args.dof, Path(home), browser._expression)
    assert after == before, "the pages differ"
    print(f"catalogs/{args.dof}dof: {len(after)} files, the same bytes")
    print(f"parse_expr {t_before:.2f} s CPU, eval {t_after:.2f} s CPU, ratio {t_before / t_after:.2f}")


if __name__ == "__main__":
    main()
