"""Benchmark: catalog builds (catalog issue).

Run ``python benchmarks/bench_catalog.py``.  Prints the time of the 3-DOF
catalog with everything but the PDF (one process), of the whole 4-DOF catalog
with its PDF and two worker processes (issue 16: under 60 s), its
catalog.json size (under 3 MB) and its longest boundary line
(expression + lower + upper, under 160 characters).
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path

from synthesis.catalog import build_catalog


def timed(label: str, **options) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        out = build_catalog(out=Path(tmp) / "c", **options)
        print(f"{label}: {time.perf_counter() - start:.1f} s")
        data = json.loads((out / "catalog.json").read_text())
        lines = [len(b["expression"]) + len(b["lower"]) + len(b["upper"]) for e in data["entries"] for b in e["boundary"]]
        size = (out / "catalog.json").stat().st_size / 1e6
        print(f"  catalog.json {size:.1f} MB; {len(lines)} boundary lines, median {sorted(lines)[len(lines) // 2]}, "
              f"longest {max(lines)} characters")


if __name__ == "__main__":
    timed("3-DOF catalog, 34 entries, no PDF, --jobs 1", dof=3, pdf=False)
    timed("4-DOF catalog, 442 entries, with PDF, --jobs 2", dof=4, jobs=2)
