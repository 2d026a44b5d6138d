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
    the TOML mechanism spec a designer writes.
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

from .construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind, transmission_line
from .diagrams import to_dot
from .domain import TorqueDomain, closed_form, torque_domain
from .dynamics import Arm, Link, arm_from_table, effector_terms, equations_of_motion
from .effector import end_effector_ratings, workspace_ratings
from .failsafe import failsafe
from .gears import GearSearch, GearTrain, realise, stage_ratios, sweep
from .io import InputError
from .kinematics import singular_drives, structure_matrix, substitute_teeth
from .mechanism import Mechanism
from .patterns import CheckResult, Pattern, admissible_patterns, check_pattern, count_patterns, pattern_from_name
from .sizing import box_vertices, read_samples, size_actuators
from .spec import MechanismSpec, load_spec, spec_from_text
from .statics import (
    normalize_signs,
    null_space,
    null_vector,
    pseudo_inverse,
    solve_torques,
    unidirectional_controllability,
)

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
    "to_dot",
    # statics, domain, sizing
    "null_vector",
    "null_space",
    "normalize_signs",
    "pseudo_inverse",
    "solve_torques",
    "unidirectional_controllability",
    "TorqueDomain",
    "torque_domain",
    "closed_form",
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
