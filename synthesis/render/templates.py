"""Jinja2 templates for LaTeX and Markdown output.

The templates live in the top-level ``templates/`` folder, installed as the
package ``synthesis.templates``.  Their delimiters do not clash with TeX's
braces: ``<< value >>`` for a value, ``<% for ... %>`` for a statement and
``<# ... #>`` for a comment.  The filter ``tex`` escapes TeX's special
characters in plain text; a user's own folder of templates with the same
names takes precedence over the shipped ones.

References
----------
Chang & Tsai (1993): the shipped templates typeset Eq. 15-17 (structure
matrices), 19/23 (domains), 25 (sizing) and 26-44 (end-effector sizing).

See Also
--------
synthesis.render.latex : compiles the LaTeX these templates produce.
"""

from __future__ import annotations

import os
from importlib import resources
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import jinja2

__all__ = ["environment", "tex_escape", "render"]

_TEX_SPECIALS = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}


def tex_escape(text) -> str:
    r"""Escape TeX's special characters in plain text.

    >>> print(tex_escape("50% of A_1 & #2"))
    50\% of A\_1 \& \#2
    """
    return "".join(_TEX_SPECIALS.get(ch, ch) for ch in str(text))


def environment(templates: str | os.PathLike | None = None) -> jinja2.Environment:
    """A Jinja2 environment with TeX-safe delimiters.

    Parameters
    ----------
    templates : path, optional
        A folder whose templates override the shipped ones of the same name.
    """
    import jinja2  # loaded on the first render, not by every stage that can render

    loaders = []
    if templates is not None:
        loaders.append(jinja2.FileSystemLoader(os.fspath(templates)))
    loaders.append(jinja2.FileSystemLoader(os.fspath(resources.files("synthesis.templates"))))
    env = jinja2.Environment(
        loader=jinja2.ChoiceLoader(loaders),
        block_start_string="<%",
        block_end_string="%>",
        variable_start_string="<<",
        variable_end_string=">>",
        comment_start_string="<#",
        comment_end_string="#>",
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
        autoescape=False,
    )
    env.filters["tex"] = tex_escape
    return env


def render(name: str, templates: str | os.PathLike | None = None, **context) -> str:
    """Render one template by name with the given values."""
    return environment(templates).get_template(name).render(**context)
