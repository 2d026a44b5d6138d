"""The gear-count explorer: tooth numbers that realise a structure matrix, and the forward sweep.

The package follows the stages of the search:

* :mod:`~synthesis.gears.factorise` — a ratio split into stage ratios of
  allowed tooth numbers (:func:`stage_ratios`, :func:`parse_teeth`);
* :mod:`~synthesis.gears.search` — a whole structure matrix realised line by
  line and ranked (:func:`realise`, :class:`GearSearch`, :class:`GearTrain`);
* :mod:`~synthesis.gears.specs` — a train as a
  :class:`~synthesis.spec.MechanismSpec` value and as its TOML text;
* :mod:`~synthesis.gears.sweep` — the forward exploration of a spec's wheels
  and its plot (:func:`sweep`, :func:`plot_sweep`).

References
----------
.. [1] Chang & Tsai 1993: Eq. 15 (A(N) in tooth numbers), Eq. 16 (the
   experimental train), Eq. 17 and 25 (the sweep's μ and ratings).

See Also
--------
synthesis.spec : the mechanism spec a solution is.
synthesis.design : the requirement-driven search built on :func:`realise`.
"""

from .factorise import BUDGET, MAX_TEETH, parse_teeth, stage_ratios
from .search import GearSearch, GearTrain, realise
from .specs import LineTrain, spec_toml, train_spec
from .sweep import SWEEP_POINTS, SweepRow, parse_vary, plot_sweep, sweep

__all__ = ["BUDGET", "MAX_TEETH", "parse_teeth", "stage_ratios", "GearTrain", "GearSearch", "realise",
           "LineTrain", "train_spec", "spec_toml", "SweepRow", "SWEEP_POINTS", "sweep", "parse_vary", "plot_sweep"]
