"""Synthesis of redundant-drive, backlash-free, gear-coupled robotic mechanisms.

An n-DOF arm driven by k >= n+1 unidirectional drives whose structure matrix
A has a null vector free of zeros keeps every gear mesh loaded: a bias along
the null vector changes no joint torque but keeps every drive pushing one way
(Chang & Tsai, 1993).  The pipeline, one module a stage:

``patterns``
    admissible structure-matrix patterns (R1–R4), families and names.
``mechanism``
    the mechanism graph (bodies, turning pairs, meshes, actuators) and its
    validation.
``construction``
    transmission lines, basic mechanisms, idlers, reductions, mesh kinds.
``kinematics``
    the structure matrix A(N) from the fundamental-circuit equations (Eq. 15).
``spec``
    the TOML mechanism spec a designer writes (with its ``requirements``).
``exact``, ``analysis``
    the exact kernel, and the one analysis of A (μ, Eq. 17, A⁺) every stage takes.
``statics``
    null space, sign normalisation (Eq. 16–17), pseudo-inverse, Eq. 11–12, the bias.
``domain``
    the available joint-torque domain: facets, vertices, closed form (Eq. 19, 23).
``sizing``
    the least actuator limits for a required torque domain (Eq. 25).
``failsafe``
    the arm with one drive lost (Sec. 7).
``dynamics``
    arm models (planar 2R/3R, the spatial 3-DOF arm of Fig. 5), Lagrange's
    equations and Eq. 13's G_i, P_i, f_i at a pose.
``effector``
    actuator sizing from end-effector performance (Eq. 26–44).
``diagrams``, ``sketch``, ``plots``
    the graph in Graphviz DOT, the functional sketch (Fig. 2, 4), the domain
    plots (Fig. 8, 9).
``simulate``
    time-domain backlash simulation, conventional and redundant control
    (imported as ``synthesis.simulate``, not through this façade).
``gears``
    tooth numbers, stages and idlers that realise a target structure
    matrix (complete mechanism specs, ranked); the forward sweep.

>>> from synthesis import admissible_patterns
>>> [p.name for p in admissible_patterns(2)]
['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
"""

import importlib

# The façade loads each stage on first use (PEP 562), so that a command or an
# ``import synthesis`` pays only for the stages it touches.
_EXPORTS = {
    "Analysis": "analysis",
    "analyze": "analysis",
    "add_idler": "construction",
    "add_reduction": "construction",
    "basic_mechanism": "construction",
    "set_mesh_kind": "construction",
    "transmission_line": "construction",
    "to_dot": "diagrams",
    "TorqueDomain": "domain",
    "closed_form": "domain",
    "torque_domain": "domain",
    "Arm": "dynamics",
    "Link": "dynamics",
    "arm_from_table": "dynamics",
    "effector_terms": "dynamics",
    "equations_of_motion": "dynamics",
    "end_effector_ratings": "effector",
    "workspace_ratings": "effector",
    "GearSearch": "gears",
    "GearTrain": "gears",
    "realise": "gears",
    "stage_ratios": "gears",
    "sweep": "gears",
    "InputError": "io",
    "singular_drives": "kinematics",
    "structure_matrix": "kinematics",
    "substitute_teeth": "kinematics",
    "Mechanism": "mechanism",
    "CheckResult": "patterns",
    "Pattern": "patterns",
    "admissible_patterns": "patterns",
    "check_pattern": "patterns",
    "count_patterns": "patterns",
    "pattern_from_name": "patterns",
    "Requirements": "requirements",
    "box_vertices": "requirements",
    "read_samples": "requirements",
    "requirements_from_table": "requirements",
    "size_actuators": "sizing",
    "MechanismSpec": "spec",
    "load_spec": "spec",
    "spec_from_text": "spec",
    "summarize": "spec",
    "normalize_signs": "statics",
    "null_space": "statics",
    "null_vector": "statics",
    "pseudo_inverse": "statics",
    "solve_torques": "statics",
    "statics_report": "statics",
    "unidirectional_controllability": "statics",
}


# The module synthesis.failsafe and its function share a name: import the
# function now, or the first import of the module would shadow it.
from .failsafe import failsafe  # noqa: E402


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'synthesis' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))


__all__ = [
    "InputError",
    # patterns
    "CheckResult",
    "Pattern",
    "admissible_patterns",
    "check_pattern",
    "count_patterns",
    "pattern_from_name",
    # mechanisms
    "Mechanism",
    "transmission_line",
    "basic_mechanism",
    "add_idler",
    "add_reduction",
    "set_mesh_kind",
    "structure_matrix",
    "substitute_teeth",
    "singular_drives",
    "MechanismSpec",
    "load_spec",
    "spec_from_text",
    "summarize",
    "to_dot",
    # statics, domain, sizing
    "Analysis",
    "analyze",
    "statics_report",
    "null_vector",
    "null_space",
    "normalize_signs",
    "pseudo_inverse",
    "solve_torques",
    "unidirectional_controllability",
    "TorqueDomain",
    "torque_domain",
    "closed_form",
    "Requirements",
    "requirements_from_table",
    "box_vertices",
    "read_samples",
    "size_actuators",
    "failsafe",
    # dynamics
    "Arm",
    "Link",
    "arm_from_table",
    "equations_of_motion",
    "effector_terms",
    "end_effector_ratings",
    "workspace_ratings",
    "GearSearch",
    "GearTrain",
    "realise",
    "stage_ratios",
    "sweep",
]
