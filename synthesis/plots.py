"""TEMPORARY: removed at integration. Use :mod:`synthesis.render.figures`."""

from .render.figures import figure_bytes, plot_actuator_box, plot_domain  # noqa: F401

__all__ = ["plot_domain", "plot_actuator_box", "figure_bytes"]
