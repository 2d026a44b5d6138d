"""Benchmark: catalog builds (catalog issue).

Run ``python benchmarks/bench_catalog.py``.  Prints the time of the 3-DOF
catalog with everything but the PDF (one process), and of the 4-DOF catalog
with two worker processes, also without the PDF.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from synthesis.catalog import build_catalog


def timed(label: str, **options) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        build_catalog(out=Path(tmp) / "c", pdf=False, **options)
        print(f"{label}: {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    timed("3-DOF catalog, 34 entries, no PDF, --jobs 1", dof=3)
    timed("4-DOF catalog, 442 entries, no PDF, --jobs 2", dof=4, jobs=2)
