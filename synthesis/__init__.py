"""Synthesis of redundant-drive, backlash-free, gear-coupled robotic mechanisms.

An n-DOF arm driven by k >= n+1 unidirectional drives whose structure matrix
A has a null vector free of zeros keeps every gear mesh loaded: a bias along
the null vector changes no joint torque but keeps every drive pushing one way
(Chang & Tsai, 1993).  The pipeline, one module a stage:

``patterns``
    admissible structure-matrix patterns (R1–R4), families and names;
``mechanism``
    the mechanism graph (bodies, turning pairs, meshes, actuators) and its
    validation;
``construction``
    transmission lines, basic mechanisms, idlers, reductions, mesh kinds;
``kinematics``
    the structure matrix A(N) from the fundamental-circuit equations (Eq. 15);
``spec``
    the TOML mechanism spec a designer writes;
``diagrams``
    the graph in Graphviz DOT.

>>> from synthesis import admissible_patterns
>>> [p.name for p in admissible_patterns(2)]
['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
"""

from .construction import add_idler, add_reduction, basic_mechanism, set_mesh_kind, transmission_line
from .diagrams import to_dot
from .io import InputError
from .kinematics import singular_drives, structure_matrix, substitute_teeth
from .mechanism import Mechanism
from .patterns import (
    CheckResult,
    Pattern,
    admissible_patterns,
    check_pattern,
    count_patterns,
    pattern_from_name,
)
from .spec import MechanismSpec, load_spec, spec_from_text

__all__ = [
    "InputError",
    "CheckResult",
    "Pattern",
    "admissible_patterns",
    "check_pattern",
    "count_patterns",
    "pattern_from_name",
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
]
