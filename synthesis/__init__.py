"""Synthesis of redundant-drive, backlash-free, gear-coupled robotic mechanisms.

An n-DOF arm driven by k >= n+1 unidirectional drives whose structure matrix
A has a null vector free of zeros keeps every gear mesh loaded: a bias along
the null vector changes no joint torque but keeps every drive pushing one way
(Chang & Tsai, 1993).  The pipeline, in the order a design goes through it:

``patterns``, ``counting``, ``enumeration``
    admissible structure-matrix patterns (R1–R4), families and names; their
    counts without listing; the streamed listing ``synthesis enumerate`` writes.
``mechanism``, ``construction``
    the mechanism graph (bodies, turning pairs, meshes, actuators) and its
    validation; transmission lines, basic mechanisms, idlers, reductions.
``kinematics``
    the structure matrix A(N) from the fundamental-circuit equations (Eq. 15).
``spec``, ``requirements``
    the TOML mechanism spec a designer writes, with its ``[requirements]``
    (the required torques) and ``[arm]`` (``arm``) parsed into values.
``exact``, ``analysis``
    the exact kernel, and the one :class:`Analysis` of A (μ, Eq. 16–17, A⁺)
    handed to every later stage.
``statics``
    null space, pseudo-inverse, Eq. 11–12, the least bias.
``domain``, ``minors``
    the available joint-torque domain: facets, vertices, closed form
    (Eq. 19, 22–23), and the closed form with named minors.
``sizing``, ``failsafe``
    the least actuator limits for a required torque domain (Eq. 25); the arm
    with one drive lost (Sec. 7).
``arm``, ``dynamics``, ``effector``, ``workspace``
    arm models (planar 2R/3R, the spatial arm of Fig. 5); Lagrange's equations
    and Eq. 13 at a pose (exact or compiled); the end-effector sizing
    (Eq. 26–44) at a pose and over the workspace.
``chain``, ``urdf``
    the user's own arm: a serial chain of revolute joints (exact terms, or a
    compiled model), read from a URDF file.
``gears``, ``design``
    tooth numbers that realise a target A (complete specs, ranked) and the
    forward sweep; every pattern searched for its best train for a requirement.
``simulate``
    time-domain backlash simulation, conventional and redundant control.
``diagrams``, ``sketch``, ``render``
    the graph in Graphviz DOT, the functional sketch (Fig. 2, 4), and the one
    rendering layer (LaTeX, DOT, matplotlib figures such as Fig. 9, templates).
``catalog``, ``report``
    the catalogs of basic mechanisms, and the derivation for one spec.

The names below are loaded on first use.  Three stages are reached as
modules only, because a function of theirs has the module's own name:
``synthesis.design.design``, ``synthesis.simulate.simulate`` (and
``compare``, ``simulate_spec``).  ``synthesis.failsafe`` is the function
(the package keeps that name for it over the module of the same name).

References
----------
Chang, S.-L., Tsai, L.-W., "On the Redundant-Drive Backlash-Free Robotic
Mechanisms", ASME J. Mech. Design 115(2), 1993: Eq. 5 (τ = Aξ), Eq. 11–19,
Eq. 25, Eq. 26–44, Sec. 7.

See Also
--------
synthesis.cli : the command line, a thin layer over these names.

>>> from synthesis import admissible_patterns
>>> [p.name for p in admissible_patterns(2)]
['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
"""

import importlib
import sys
import types

# The façade loads each stage on first use (PEP 562), so that a command or an
# ``import synthesis`` pays only for the stages it touches.  In pipeline order.
_EXPORTS = {
    "InputError": "io",
    # patterns, their counts and listing
    "CheckResult": "patterns",
    "Pattern": "patterns",
    "admissible_patterns": "patterns",
    "check_pattern": "patterns",
    "count_patterns": "patterns",
    "pattern_from_name": "patterns",
    "count_by_family": "counting",
    "write_enumeration": "enumeration",
    # mechanisms and A(N)
    "Mechanism": "mechanism",
    "transmission_line": "construction",
    "basic_mechanism": "construction",
    "add_idler": "construction",
    "add_reduction": "construction",
    "set_mesh_kind": "construction",
    "structure_matrix": "kinematics",
    "substitute_teeth": "kinematics",
    "singular_drives": "kinematics",
    "StageRatio": "kinematics",
    "MechanismSpec": "spec",
    "load_spec": "spec",
    "spec_from_text": "spec",
    "summarize": "spec",
    "to_dot": "diagrams",
    # the analysis of A, statics, domain, sizing
    "Analysis": "analysis",
    "analyze": "analysis",
    "statics_report": "statics",
    "null_vector": "statics",
    "null_space": "statics",
    "normalize_signs": "statics",
    "pseudo_inverse": "statics",
    "solve_torques": "statics",
    "unidirectional_controllability": "statics",
    "TorqueDomain": "domain",
    "torque_domain": "domain",
    "closed_form": "boundary",
    "minor_form": "minors",
    "Requirements": "requirements",
    "requirements_from_table": "requirements",
    "box_vertices": "requirements",
    "read_samples": "requirements",
    "size_actuators": "sizing",
    # dynamics and the end-effector sizing
    "Arm": "arm",
    "Link": "arm",
    "arm_from_table": "arm",
    "equations_of_motion": "dynamics",
    "effector_terms": "dynamics",
    "numeric_model": "dynamics",
    "terms_at_pose": "dynamics",
    "end_effector_ratings": "effector",
    "rate_drives": "effector",
    "workspace_ratings": "workspace",
    # the user's own arm: a serial chain, read from URDF
    "SerialChain": "chain",
    "read_urdf": "urdf",
    # gear trains and design
    "GearSearch": "gears",
    "GearTrain": "gears",
    "realise": "gears",
    "stage_ratios": "gears",
    "sweep": "gears",
    "Requirement": "design",
    "read_requirement": "design",
}


_EXPORTS["failsafe"] = "failsafe"


class _Facade(types.ModuleType):
    """The package's class: the module ``synthesis.failsafe`` and its function share a
    name, and the import system binds a submodule on its package once loaded; the
    function keeps the name."""

    def __setattr__(self, name, value):
        if not (name == "failsafe" and isinstance(value, types.ModuleType)):
            super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Facade


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'synthesis' has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))


__all__ = list(_EXPORTS)
