"""Design from requirements: every admissible pattern searched for its best buildable gear train (issue 12).

The stages, each a module:

* :mod:`~synthesis.design.requirement` — the requirement file, read strictly;
* :mod:`~synthesis.design.performance` — its end-effector form (a pose or a
  workspace grid, a_s, v_s with an ``[arm]``: Eq. 13, 26–44);
* :mod:`~synthesis.design.optimum` — the continuous optimum of A's
  magnitudes and signs (it saturates the motor speed limits);
* :mod:`~synthesis.design.rank` — realised in tooth numbers by the gear
  explorer's tolerance search, recomputed exactly from the spec, ranked, Pareto;
* :mod:`~synthesis.design.output` — tables, the Pareto plot and the folder.

References
----------
.. [1] Chang & Tsai 1993: Sec. 3 (the choice of structure matrix, "a
   compromise between mechanical complexity, inertia load and the
   coupling"), Eq. 15–17, Eq. 25, Sec. 6 (Eq. 13, 26–44), Sec. 7.

See Also
--------
synthesis.gears : the tolerance search that realises the ratios.
synthesis.sizing : Eq. 25.
synthesis.effector : Eq. 26–44, the ratings of the end-effector form.
"""

from __future__ import annotations

from .optimum import Optimum, continuous_optimum, float_ratings, requirement_ratings
from .performance import FloatRater, Performance, float_rater, performance_from_table
from .output import DesignResult, plot_pareto, write_design_folder
from .rank import Design, Rejection, design_pattern, exact_design, search_designs
from .requirement import Requirement, read_requirement, requirement_from_text

__all__ = ["design", "Requirement", "read_requirement", "requirement_from_text", "Optimum", "continuous_optimum",
           "float_ratings", "requirement_ratings", "Performance", "performance_from_table", "FloatRater", "float_rater",
           "Design", "Rejection", "design_pattern", "exact_design", "DesignResult", "plot_pareto",
           "write_design_folder"]


def design(requirement: Requirement, *, objective: str = "total", jobs: int = 1, progress=None) -> DesignResult:
    """Search every admissible pattern of the requirement's n and k for its best design.

    Parameters
    ----------
    requirement : Requirement
    objective : {"total", "max"}, optional (default "total")
        Minimise the sum of the Eq. 25 ratings (Eq. 26–44 in the end-effector
        form), or their largest.
    jobs : int, optional (default 1)
        Worker processes, one pattern at a time each, the costliest first.
    progress : callable, optional
        Called once per pattern done.

    Returns
    -------
    DesignResult
        Every admissible pattern appears in ``designs`` or ``rejected``.

    Examples
    --------
    >>> r = requirement_from_text('dof = 1\\n[requirements]\\nbox = [10]\\njoint_speed = [1]\\n'
    ...                           '[motor]\\nmax_speed = 20\\n[gears]\\nteeth = "10..100"\\nmax_stages = 2')
    >>> best = design(r).designs[0]
    >>> best.pattern, [str(x) for x in best.motor_speeds], round(float(best.total), 3)
    ('g2-1', ['484/25', '99/5'], 1.022)

    The optimum 10/20 + 10/20 = 1 saturates both motors at 20 rad/s; the
    realised train keeps the 2 % speed margin of the tolerance search.
    """
    designs, rejected = search_designs(requirement, objective=objective, jobs=jobs, progress=progress)
    return DesignResult(requirement, tuple(designs), tuple(rejected), objective)
