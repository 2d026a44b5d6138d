"""The figure of a simulation: tracking error and line torques over time.

The legends sit outside the axes, right of the curves, so they cover none,
and the axis labels use mathtext (θ_d is a subscript, not an underscore).

References
----------
Chang & Tsai 1993, Sec. 7: the meshes stay loaded when every line torque
stays positive.

See Also
--------
synthesis.simulate.simulation : the simulations drawn here.
synthesis.render.figures.figure_bytes : SVG or PNG bytes of the figure.
"""

from __future__ import annotations

import matplotlib.figure
import numpy as np

from ..render.figures import plt  # matplotlib with its backend chosen once, there

__all__ = ["plot_simulations"]


def plot_simulations(simulations) -> matplotlib.figure.Figure:
    """A matplotlib figure: the largest tracking error, and each line's torque at the arm.

    Examples
    --------
    >>> from synthesis.simulate import bidirectional_moves, simulate
    >>> t = bidirectional_moves([0.0], [0.2], cycles=1, move_time=0.2, dwell=0.1)
    >>> fig = plot_simulations([simulate([[-2, -3]], "redundant", t, samples=50)])
    >>> len(fig.axes), fig.axes[0].get_ylabel()
    (2, 'max $|\\\\theta_d - \\\\theta|$ (rad)')
    """
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, layout="constrained")
    for s in simulations:
        t = s.response.times
        top.plot(t, np.abs(s.tracking_error).max(0), label=s.controller)
        for j, f in enumerate(s.line_torques, start=1):
            bottom.plot(t, f, label=f"{s.controller}, line {j}")
    top.set_yscale("log")
    top.set_ylabel(r"max $|\theta_d - \theta|$ (rad)")
    top.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    bottom.axhline(0.0, color="k", linewidth=0.5)
    bottom.set_xlabel(r"$t$ (s)")
    bottom.set_ylabel(r"line torque at the arm (N$\cdot$m)")
    bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    return fig
