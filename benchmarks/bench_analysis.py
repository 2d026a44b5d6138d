"""Benchmark: one Analysis handed on, against re-analysing the matrix at every stage (issue 11).

Run ``python benchmarks/bench_analysis.py [--repeat 3]``.  For a random
rational 4 x 5 structure matrix with a positive null vector and for the
experimental arm's spec (Eq. 16), the same pipeline — μ, A⁺, the drive
torques of 16 required torques, the torque domain, the sizing for a box and
the fail-safe table — runs twice in the same process: once passing the
matrix to every stage (each stage analyses it again) and once passing one
:class:`synthesis.analysis.Analysis`.  It prints the best time of each and
their ratio; the results are checked to be equal.
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from random_matrices import biased_matrix, rational_vector  # noqa: E402
from synthesis.analysis import analyze  # noqa: E402
from synthesis.domain import torque_domain  # noqa: E402
from synthesis.failsafe import failsafe  # noqa: E402
from synthesis.sizing import box_vertices, size_actuators  # noqa: E402
from synthesis.spec import load_spec  # noqa: E402
from synthesis.statics import null_vector, pseudo_inverse, solve_torques  # noqa: E402


def pipeline(A, torques, box):
    """Every stage of statics → domain → sizing → fail-safe, on whatever A is (matrix or Analysis)."""
    out = [null_vector(A), pseudo_inverse(A)]
    out += [solve_torques(A, t, 1).drive_torques for t in torques]
    out.append(torque_domain(A).inequalities)
    sizing = size_actuators(A, box)
    out.append(sizing.actuator_limits)
    out.append(tuple(x.backlash_control for x in failsafe(A, list(sizing.actuator_limits))))
    return out


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rng = random.Random(2026)
    spec = load_spec(Path(__file__).resolve().parents[1] / "examples" / "experimental-arm.toml")
    cases = {
        "random rational 4 x 5": biased_matrix(rng, 4, 5),
        "experimental arm (Eq. 17)": spec.analysis.sign_normalized().structure_matrix,
    }
    for label, A in cases.items():
        n = A.rows
        torques = [rational_vector(rng, n) for _ in range(16)]
        box = box_vertices([10] * n)
        assert pipeline(A, torques, box) == pipeline(analyze(A), torques, box)
        matrix = best(lambda: pipeline(A, torques, box), args.repeat)
        handed = best(lambda: pipeline(analyze(A), torques, box), args.repeat)
        print(f"{label:<28} matrix at every stage {matrix:7.3f} s   one Analysis {handed:7.3f} s   ratio {matrix / handed:5.2f}")


if __name__ == "__main__":
    main()
