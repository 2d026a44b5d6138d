"""Benchmark: ``synthesis design`` (issue 12).

Run ``python benchmarks/bench_design.py``.  Targets on the 2-core reference
machine: n = 2 (4 patterns) under 10 s; n = 3 (34 patterns) under 2 minutes
with 2 jobs.  It prints, per case, the wall time of the search (the library
call, imports excluded), the CPU time of this process and its workers
(``RUSAGE_SELF`` + ``RUSAGE_CHILDREN``: the pool is joined, so its workers
are counted), the designs found and rejected, and the best design.  For
n = 3 it runs 1 job and 2 jobs in the same run and prints the ratio of the
wall times; on a shared machine compare it with the CPU ratio (CPU time /
wall time is the parallelism actually obtained).
"""

from __future__ import annotations

import resource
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


def cpu_seconds() -> float:
    """User + system time of this process and its joined children."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run(label: str, requirement, jobs: int) -> tuple[float, float]:
    start, cpu = time.perf_counter(), cpu_seconds()
    result = design(requirement, jobs=jobs)
    seconds, cpu = time.perf_counter() - start, cpu_seconds() - cpu
    best = result.designs[0] if result.designs else None
    print(f"{label:<34} jobs {jobs}  {seconds:7.2f} s wall  {cpu:7.2f} s CPU  designs {len(result.designs):>3}  "
          f"rejected {len(result.rejected):>3}  "
          + (f"best {best.pattern} total {float(best.total):.4g} gears {best.gears}" if best else "no design"), flush=True)
    return seconds, cpu


def main() -> None:
    run("n = 2, examples/requirement-2dof", read_requirement(ROOT / "examples" / "requirement-2dof.toml"), 1)
    run("n = 2, end-effector form (pose)", read_requirement(ROOT / "examples" / "requirement-2dof-effector.toml"), 1)
    n3 = requirement_from_text(N3)
    one, one_cpu = run("n = 3, 34 patterns", n3, 1)
    two, two_cpu = run("n = 3, 34 patterns", n3, 2)
    print(f"n = 3: wall time 1 job / 2 jobs = {one / two:.2f}x; CPU time 2 jobs / 1 job = {two_cpu / one_cpu:.2f}x; "
          f"parallelism obtained with 2 jobs (CPU / wall) = {two_cpu / two:.2f}")


if __name__ == "__main__":
    main()
