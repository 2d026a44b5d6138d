"""Benchmark: ``synthesis design`` (issue 12).

Run ``python benchmarks/bench_design.py``.  Targets on the 2-core reference
machine: n = 2 (4 patterns) under 10 s; n = 3 (34 patterns) under 2 minutes
with 2 jobs.  It prints, per case, the wall time of the search (the library
call, imports excluded), the designs found and rejected, and the best design;
for n = 3 also the ratio of the 1-job time to the 2-job time.
"""

from __future__ import annotations

import time
from pathlib import Path

from synthesis.design import design, read_requirement, requirement_from_text

ROOT = Path(__file__).parents[1]
N3 = """dof = 3
[requirements]
box = [100, 50, 20]
joint_speed = [1, 1, 2]
[motor]
max_speed = 60
[gears]
teeth = "10..100"
max_stages = 3
"""


def run(label: str, requirement, jobs: int) -> float:
    start = time.perf_counter()
    result = design(requirement, jobs=jobs)
    seconds = time.perf_counter() - start
    best = result.designs[0] if result.designs else None
    print(f"{label:<34} jobs {jobs}  {seconds:7.2f} s  designs {len(result.designs):>3}  rejected {len(result.rejected):>3}  "
          + (f"best {best.pattern} total {float(best.total):.4g} gears {best.gears}" if best else "no design"))
    return seconds


def main() -> None:
    run("n = 2, examples/requirement-2dof", read_requirement(ROOT / "examples" / "requirement-2dof.toml"), 1)
    n3 = requirement_from_text(N3)
    two = run("n = 3, 34 patterns", n3, 2)
    one = run("n = 3, 34 patterns", n3, 1)
    print(f"speed-up of 2 jobs over 1: {one / two:.2f}x")


if __name__ == "__main__":
    main()
