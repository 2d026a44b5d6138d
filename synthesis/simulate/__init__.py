"""Time-domain simulation of backlash, and redundant-drive control that keeps the meshes loaded.

The seed paper ends with the controller it plans (computed torque, Sec. 7);
the follow-up experiment reports that redundant drives improved the 2-DOF
arm's repeatability by an order of magnitude.  This package shows the
principle in simulation, in floats: the exact A, A⁺ and μ come from
:mod:`synthesis.statics` once, the arm's equations of motion from
:mod:`synthesis.dynamics`, lambdified once.

Modules, in the order a run goes through them:

:mod:`~synthesis.simulate.plant`
    the arm (M q̈ + h = τ) and its lines with a lumped dead zone each (the default);
:mod:`~synthesis.simulate.meshes`
    or every mesh of the mechanism graph with its own dead zone;
:mod:`~synthesis.simulate.control`
    computed torque and its allocation to k ≥ n + 1 drives (Eq. 11), active line damping;
:mod:`~synthesis.simulate.trajectory`
    quintic point-to-point moves reached from either side;
:mod:`~synthesis.simulate.integrate`
    ``solve_ivp`` with contact events;
:mod:`~synthesis.simulate.simulation`
    one run and its measures, and the comparison of both controllers;
:mod:`~synthesis.simulate.plot`
    the figure.

References
----------
Chang & Tsai 1993, Eq. 1–5, 11–12, 16–17 and Sec. 7.

See Also
--------
synthesis.dynamics : the arm models.
synthesis.failsafe : the lost-drive table a lost-drive run is checked against.
"""

from .control import (
    Controller,
    conventional_controller,
    drive_law,
    least_norm_allocation,
    motor_senses,
    redundant_controller,
)
from .integrate import Response, equilibrium, integrate
from .meshes import MeshModel, MeshParameters, MeshTrain, mesh_energy, mesh_model, mesh_train
from .plant import (
    Model,
    NumericArm,
    Parameters,
    constant_inertia,
    default_arm,
    dead_zone_torque,
    energy,
    line_model,
    line_ratios,
    numeric_model,
)
from .simulation import Comparison, Simulation, compare, simulate, simulate_spec, spec_arm
from .trajectory import Trajectory, bidirectional_moves

__all__ = [
    "Parameters", "NumericArm", "numeric_model", "constant_inertia", "default_arm", "Model", "line_model",
    "line_ratios", "dead_zone_torque", "energy", "MeshParameters", "MeshTrain", "mesh_train", "MeshModel", "mesh_model",
    "mesh_energy", "Controller", "motor_senses", "least_norm_allocation", "redundant_controller",
    "conventional_controller", "drive_law", "Trajectory", "bidirectional_moves", "Response", "equilibrium", "integrate",
    "Simulation", "simulate", "simulate_spec", "spec_arm", "Comparison", "compare", "plot_simulations",
]


def __getattr__(name: str):
    """``plot_simulations`` is imported on first use: matplotlib costs a simulation run without a figure 0.5 s."""
    if name == "plot_simulations":
        from .plot import plot_simulations

        return plot_simulations
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
