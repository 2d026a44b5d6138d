"""TEMPORARY: removed at integration. Use :mod:`synthesis.render.templates`."""

from .render.templates import environment, render, tex_escape  # noqa: F401

__all__ = ["environment", "tex_escape", "render"]
