"""Jinja2 templates shipped with the toolkit (installed as ``synthesis.templates``)."""
