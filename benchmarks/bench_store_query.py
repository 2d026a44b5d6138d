"""Benchmark: catalog queries on a cursor of one in-memory DuckDB, against a ``duckdb.connect`` per query (issue 26).

Run ``python benchmarks/bench_store_query.py [--baseline REV] [--repeat 3]``.  The
conditions of tests/test_store.py (``WHERES``) run through
:func:`synthesis.store.query` twice in one process: with this checkout's
``synthesis/store.py`` and with the one at git revision ``REV`` (default d740e34,
before the change; a DuckDB connection opened per query), over four folders: the
committed 3-DOF and 4-DOF catalogs (their Parquet store), a copy of the 3-DOF one
with its ``catalog.duckdb`` index written, and a folder that holds only its
catalog.json.  The rows of both must be equal, query by query; it prints the best
CPU seconds of each and their ratio.
"""

from __future__ import annotations

import argparse
import importlib.util
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_store import WHERES  # noqa: E402
from synthesis import store  # noqa: E402


def module_at(rev: str, tmp: Path):
    """``synthesis/store.py`` as it was at ``rev``, imported beside this checkout's (its package: synthesis)."""
    path = tmp / "store_before.py"
    path.write_text(subprocess.run(["git", "show", f"{rev}:synthesis/store.py"], cwd=ROOT, check=True,
                                   capture_output=True, text=True).stdout)
    spec = importlib.util.spec_from_file_location("synthesis.store_before", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def folders(tmp: Path) -> list[Path]:
    indexed = tmp / "indexed"
    shutil.copytree(ROOT / "catalogs" / "3dof", indexed)
    store.write_database(indexed)
    old = tmp / "json-only"
    old.mkdir()
    shutil.copy(ROOT / "catalogs" / "3dof" / "catalog.json", old)
    return [ROOT / "catalogs" / "3dof", ROOT / "catalogs" / "4dof", indexed, old]


def run(module, places: list[Path]) -> tuple[list, float]:
    start = time.process_time()
    rows = [module.query(place, where, columns=["name", "nonzeros", "family", "least_coupled"])
            for place in places for where, _ in WHERES]
    rows += [module.query(place) for place in places]
    return rows, time.process_time() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default="d740e34", metavar="REV", help="the revision to compare with")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        before = module_at(args.baseline, Path(tmp))
        places = folders(Path(tmp))
        best = {"before": float("inf"), "after": float("inf")}
        for _ in range(args.repeat):
            old, t_old = run(before, places)
            new, t_new = run(store, places)
            assert new == old, "the rows differ"
            best = {"before": min(best["before"], t_old), "after": min(best["after"], t_new)}
    count = len(places) * (len(WHERES) + 1)
    print(f"{count} queries over {len(places)} folders, rows equal; best of {args.repeat} (CPU): "
          f"{best['before']:.2f} s at {args.baseline} (a connect per query), {best['after']:.2f} s now "
          f"(a cursor per query); ratio {best['before'] / best['after']:.2f}x")


if __name__ == "__main__":
    main()
