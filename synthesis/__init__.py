"""Synthesis of redundant-drive, backlash-free, gear-coupled robotic mechanisms.

An n-DOF arm driven by k >= n+1 unidirectional drives whose structure matrix
A has a null vector free of zeros keeps every gear mesh loaded: a bias along
the null vector changes no joint torque but keeps every drive pushing one way
(Chang & Tsai, 1993).  The pipeline, one module a stage:

``patterns``
    admissible structure-matrix patterns (R1–R4), families and names.
``gears``
    tooth numbers, stages and idlers that realise a target structure
    matrix (complete mechanism specs, ranked); the forward sweep.

>>> from synthesis import admissible_patterns
>>> [p.name for p in admissible_patterns(2)]
['g3-1', 'g3-2', 'g2s-1', 'g2s-2']
"""

from .gears import GearSearch, GearTrain, realise, stage_ratios, sweep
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
    "GearSearch",
    "GearTrain",
    "realise",
    "stage_ratios",
    "sweep",
]
