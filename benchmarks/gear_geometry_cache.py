"""The gear sizing with and without synthesis.gears.geometry.cached_mesh_geometry's memory.

Runs ``design()`` of the two example requirements (joint and end-effector form), once with the
meshes recomputed at every call (the former behaviour) and once remembered, checks the two
JSON results are byte-identical, and prints both CPU times and their ratio, in one run.

    .venv/bin/python benchmarks/gear_geometry_cache.py
"""

import json
import time
from pathlib import Path

from synthesis.design import design, read_requirement
from synthesis.gears import geometry, strength, table

EXAMPLES = Path(__file__).parents[1] / "examples"


def uncached(z1, z2, module, kind="external", pressure_angle=20, min_contact=geometry.MIN_CONTACT):
    """Every call a fresh mesh_geometry, as before the memory."""
    return geometry.mesh_geometry(z1, z2, module, kind=kind, pressure_angle=pressure_angle, min_contact=min_contact)


def timed_designs(requirements) -> tuple[list[str], float]:
    geometry.cached_mesh_geometry.cache_clear()
    start = time.process_time()
    out = [json.dumps(design(r).to_dict(), sort_keys=True) for r in requirements]
    return out, time.process_time() - start


def main() -> None:
    requirements = [read_requirement(EXAMPLES / name) for name in ("requirement-2dof.toml",
                                                                  "requirement-2dof-effector.toml")]
    design(requirements[0])  # warm the other caches (imports, lambdified terms) for both runs
    cached = geometry.cached_mesh_geometry
    strength.cached_mesh_geometry = table.cached_mesh_geometry = uncached
    try:
        old, t_old = timed_designs(requirements)
    finally:
        strength.cached_mesh_geometry = table.cached_mesh_geometry = cached
    new, t_new = timed_designs(requirements)
    assert old == new, "the designs differ"
    print(f"design() of {len(requirements)} requirements: recomputed meshes {t_old:.2f} s, "
          f"remembered {t_new:.2f} s, ratio {t_new / t_old:.2f} ({cached.cache_info()})")


if __name__ == "__main__":
    main()
