"""Rendering: LaTeX compilation, Graphviz DOT, matplotlib figures, templates.

Every picture or document the toolkit writes goes through one of these
modules; the stages themselves compute values and never draw.

* :mod:`synthesis.render.latex` -- :func:`compile_latex` (pdflatex, reproducible);
* :mod:`synthesis.render.dot` -- :func:`render_dot` (Graphviz ``dot -T``);
* :mod:`synthesis.render.figures` -- the matplotlib figures (Fig. 8, Fig. 9)
  and :func:`figure_bytes`; the only place that selects matplotlib's backend;
* :mod:`synthesis.render.templates` -- Jinja2 templates with TeX-safe
  delimiters and the ``tex`` filter.

The submodules are imported on demand, so that ``import synthesis.render.dot``
does not load matplotlib.

References
----------
Chang & Tsai (1993), Fig. 8 (actuator domain), Fig. 9 (joint-torque domain).

See Also
--------
synthesis.domain : the torque domains drawn by :mod:`synthesis.render.figures`.
synthesis.diagrams : the DOT text rendered by :mod:`synthesis.render.dot`.
synthesis.sketch : the functional sketches (plain SVG, no renderer needed).
"""

REPRODUCIBLE_ENV = {"SOURCE_DATE_EPOCH": "0", "FORCE_SOURCE_DATE": "1"}
"""Environment that fixes the dates pdflatex and Graphviz stamp into a PDF."""
