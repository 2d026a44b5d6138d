"""Sphinx configuration of the synthesis documentation (built by scripts/docs.sh)."""

import importlib
import inspect
import os
import re
import sys
from pathlib import Path

from sphinx.util.nodes import make_refnode

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import apigen  # noqa: E402  (docs/apigen.py: the API pages and the equation index)

import synthesis  # noqa: E402

project = "synthesis"
author = "The synthesis developers"
copyright = "2026, the synthesis developers"
try:
    from importlib.metadata import version as _version

    release = _version("backlash-free-synthesis")
except Exception:  # a checkout that is not installed
    release = "0.1.0"
version = release

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_nb",  # Markdown pages (MyST) and the tutorial notebook
]

# The pages.  _build, the MathJax copy and this folder's helpers are not pages.
exclude_patterns = ["_build", "_static", "api/generated/equations-table.md", "api/generated/schemas.md", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
root_doc = "index"

# The API reference and the equation index are written from the package on every build,
# so a module added to synthesis/ appears without editing a page.
apigen.write_api(HERE / "api" / "generated")
apigen.write_equations(HERE / "api" / "generated" / "equations-table.md")
apigen.write_schemas(HERE / "api" / "generated" / "schemas.md", HERE.parent / "synthesis")

# autodoc / autosummary / numpydoc
autosummary_generate = False  # the pages are written by apigen; autosummary only draws the tables
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"  # the numpydoc Parameters section carries the types
autodoc_member_order = "bysource"
autodoc_use_type_comments = False  # the sources annotate, and autodoc_typehints = "none" shows no annotation
numpydoc_show_class_members = False  # autodoc's :members: lists them once
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks = set()
add_module_names = False

# The tutorial is executed by tests/test_tutorial.py; the site renders it as it is.
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# Mathematics from the local MathJax copy scripts/docs.sh puts into _static/mathjax:
# no network, neither in the build nor in a reader's browser.
mathjax_path = "mathjax/tex-svg-full.js"
if not (HERE / "_static" / "mathjax" / "tex-svg-full.js").exists():
    raise RuntimeError("docs/_static/mathjax/tex-svg-full.js is missing: build with `bash scripts/docs.sh`")

# Warnings are errors (scripts/docs.sh: -W --keep-going -n).  Nitpicky, except for
# the names of other libraries (no intersphinx: the build has no network) and the
# informal type words of numpydoc sections.
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(sympy|numpy|np|networkx|nx|scipy|matplotlib|jinja2|graphviz|jsonschema|argparse|pathlib|typing|collections|fractions|os|io)(\..*)?"),
    (r"py:.*", r"(Matrix|Expr|Symbol|Rational|Fraction|Path|ndarray|DiGraph|MultiGraph|Graph|Figure|Axes|Environment|ArgumentParser|Namespace|Iterator|Iterable|Sequence|Mapping|Callable|TextIO|IO)"),
]

html_theme = "pydata_sphinx_theme"
html_title = "synthesis"
html_static_path = ["_static"]
html_css_files = ["custom.css"]
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 4,
    "navbar_end": ["navbar-icon-links"],  # no theme switcher that needs nothing but also no network
}
html_show_sourcelink = False
html_last_updated_fmt = None

# numpydoc's References sections often list a work the text does not cite by its [1].
suppress_warnings = ["ref.citation"]


def _escape_bars(app, what, name, obj, options, lines):
    """Docstrings write absolute values and determinants as |x|; reST reads |x| as a substitution.

    Escape every bar outside inline literals, tables, literal blocks and doctests.
    """
    literal_indent = None
    in_doctest = False
    for i, line in enumerate(lines):
        stripped = line.strip()
        indent = len(line) - len(line.lstrip())
        if not stripped:
            in_doctest = False
            continue
        if literal_indent is not None:
            if indent > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith(">>>") or in_doctest:
            in_doctest = True
            continue
        if stripped.startswith(("+-", "+=")) or (stripped.startswith("|") and stripped.endswith(("|", "+"))
                                                   and stripped.count("|") > 2):
            continue
        parts = line.split("``")
        for k in range(0, len(parts), 2):  # outside ``...``
            parts[k] = re.sub(r"(?<!\\)\|", r"\\|", parts[k])
        lines[i] = "``".join(parts)
        if stripped.endswith("::"):
            literal_indent = indent


def _resolve_by_import(app, env, node, contnode):
    """A short or re-exported name (``realise`` in synthesis.gears, ``Arm`` in synthesis.dynamics).

    The name is looked up as Python would from the current module (and class), then linked to
    the entry of the object's defining module, or of its nearest documented parent.  A name
    that imports but has no entry (a private helper, a module constant, another library) is
    printed without a link.  A name that does not import at all stays a warning: it is a
    broken reference.
    """
    if node.get("refdomain") != "py":
        return None
    if os.environ.get("DOCS_DEBUG"):
        print("MISSING", node["reftarget"], node.get("py:module"), node.get("py:class"), file=sys.stderr)
    target = node["reftarget"].lstrip("~.")
    modname, clsname = node.get("py:module"), node.get("py:class")
    bases = [b for b in (f"{modname}.{clsname}" if modname and clsname else None, modname,
                         modname.rpartition(".")[0] if modname else None, "synthesis", "") if b is not None]
    for base in bases:
        obj, path = _lookup(f"{base}.{target}" if base else target)
        if obj is None:
            continue
        domain = env.get_domain("py")
        for full in _documented_names(obj, path):
            entry = domain.objects.get(full)
            if entry is not None:
                return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode, full)
        return contnode
    # A name of a submodule the package does not import (``compile_latex`` in synthesis.render):
    # the one documented object of that name under the current package.
    package = modname.rpartition(".")[0] if modname and "." in modname else (modname or "synthesis")
    entries = env.get_domain("py").objects
    found = [full for full in entries if full.endswith(f".{target}") and full.startswith(f"{package}.")]
    if len(found) == 1:
        entry = entries[found[0]]
        return make_refnode(app.builder, node["refdoc"], entry.docname, entry.node_id, contnode, found[0])
    return None


def _lookup(dotted):
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for i, attr in enumerate(parts[cut:], cut):
            if hasattr(obj, attr):
                obj = getattr(obj, attr)
            elif inspect.isclass(obj) and attr in getattr(obj, "__annotations__", {}) and i == len(parts) - 1:
                return obj, parts[:i]  # a dataclass field: the class's entry
            else:
                return None, None
        return obj, parts
    return None, None


def _documented_names(obj, path):
    """The full names an entry of ``obj`` may have: its own, then its parents'."""
    names = []
    if getattr(obj, "__module__", None) and getattr(obj, "__qualname__", None):
        names.append(f"{obj.__module__}.{obj.__qualname__}")
    if inspect.ismodule(obj):
        names.append(obj.__name__)
    for cut in range(len(path), 0, -1):
        names.append(".".join(path[:cut]))
    parent, ppath = _lookup(".".join(path[:-1])) if len(path) > 1 else (None, None)
    if parent is not None and inspect.isclass(parent):
        names.append(f"{parent.__module__}.{parent.__qualname__}")
    return names


def setup(app):
    app.connect("autodoc-process-docstring", _escape_bars)
    app.connect("missing-reference", _resolve_by_import)
    import numpydoc.numpydoc

    from numpydoc_template import get_doc_object_once  # the docstring template compiled once, not ~2000 times

    numpydoc.numpydoc.get_doc_object = get_doc_object_once()
