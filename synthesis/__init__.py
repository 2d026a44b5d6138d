"""Synthesis of redundant-drive, backlash-free, gear-coupled robotic mechanisms.

An n-DOF arm driven by k >= n+1 unidirectional drives whose structure matrix
A has a null vector free of zeros keeps every gear mesh loaded: a bias along
the null vector changes no joint torque but keeps every drive pushing one way
(Chang & Tsai, 1993).  The pipeline, one module a stage:

``patterns``
    admissible structure-matrix patterns (R1–R4), families and names.
``dynamics``
    arm models (planar 2R/3R, the spatial 3-DOF arm of Fig. 5), Lagrange's
    equations and Eq. 13's G_i, P_i, f_i at a pose.
``effector``
    actuator sizing from end-effector performance (Eq. 26–44), over a pose
    or a workspace.

>>> from synthesis import admissible_patterns
>>> [p.name for p in admissible_patterns(2)]
['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
"""

from .dynamics import Arm, Link, arm_from_table, effector_terms, equations_of_motion
from .effector import end_effector_ratings, workspace_ratings
from .io import InputError
from .patterns import (
    CheckResult,
    Pattern,
    admissible_patterns,
    check_pattern,
    count_patterns,
    pattern_from_name,
)

__all__ = [
    "InputError",
    "CheckResult",
    "Pattern",
    "admissible_patterns",
    "check_pattern",
    "count_patterns",
    "pattern_from_name",
    "Arm",
    "Link",
    "arm_from_table",
    "equations_of_motion",
    "effector_terms",
    "end_effector_ratings",
    "workspace_ratings",
]
