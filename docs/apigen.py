"""Write the API reference and the equation index from the package itself.

``docs/conf.py`` calls :func:`write_api` before Sphinx reads a page, so a
module another branch adds appears in the reference without editing a page:
every module of ``synthesis`` is found by walking the package, and each gets
one page (``docs/api/generated/<module>.rst``, git-ignored) with

* the module's docstring (``automodule``);
* an autosummary table of its public names, then one ``autofunction`` /
  ``autoclass`` / ``autodata`` entry per name defined in it;
* for names of its ``__all__`` defined in another module (the façade
  ``synthesis`` and the subpackages re-export), a table linking each name to
  the entry of the module that defines it.

The public names of a module are its ``__all__`` when it has one, otherwise
the functions and classes defined in it whose names do not start with ``_``.
Private modules (a name part starting with ``_``) and ``synthesis.__main__``
are left out.

:func:`write_equations` writes the table of ``docs/equations.md``: each
equation number (or range) of the paper cited in a docstring, with the
functions and classes whose docstrings cite it.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import shutil
from pathlib import Path

PACKAGE = "synthesis"


def module_names(package: str = PACKAGE) -> list[str]:
    """Every public module of ``package``, the package first, in name order."""
    root = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(root.__path__, prefix=f"{package}."):
        parts = info.name.split(".")
        if any(p.startswith("_") for p in parts[1:]):
            continue
        names.append(info.name)
    return sorted(names)


def _is_function(obj) -> bool:
    """A function, also behind functools' wrappers (``lru_cache``, ``cache``)."""
    return inspect.isfunction(inspect.unwrap(obj)) if callable(obj) and not inspect.isclass(obj) else False


def _defined_here(module, name: str) -> bool:
    obj = getattr(module, name)
    return getattr(obj, "__module__", module.__name__) == module.__name__


def public_names(module) -> list[str]:
    """The module's ``__all__``, or its own public functions and classes."""
    if hasattr(module, "__all__"):
        return list(module.__all__)
    return sorted(
        name for name, obj in vars(module).items()
        if not name.startswith("_") and (_is_function(obj) or inspect.isclass(obj))
        and obj.__module__ == module.__name__
    )


def target(module, name: str) -> str:
    """The full name under which ``module.name`` is documented."""
    obj = getattr(module, name)
    if _is_function(obj) or inspect.isclass(obj):
        return f"{obj.__module__}.{obj.__qualname__}"
    return f"{module.__name__}.{name}"


def _relative(full: str, modname: str) -> str:
    """``full`` relative to ``modname`` when inside it (autosummary's rule for the current module)."""
    return full[len(modname) + 1:] if full.startswith(f"{modname}.") else full


def _kind(obj) -> str:
    if inspect.isclass(obj):
        return "exception" if issubclass(obj, BaseException) else "class"
    if _is_function(obj):
        return "function"
    return "data"


def module_page(modname: str) -> str:
    """The reST source of one module's page."""
    module = importlib.import_module(modname)
    names = public_names(module)
    own = [n for n in names if _defined_here(module, n) or _kind(getattr(module, n)) == "data"]
    elsewhere = [n for n in names if n not in own]
    title = f"``{modname}``"
    lines = [title, "=" * len(title), "", f".. automodule:: {modname}", "   :no-members:", ""]
    listed = [n for n in own if _kind(getattr(module, n)) != "data"]  # a constant's summary would be int's
    if listed:
        lines += [".. rubric:: Names defined here", "", ".. autosummary::", ""]
        lines += [f"   {n}" for n in listed] + [""]
    if elsewhere:
        lines += [".. rubric:: Names re-exported here", "",
                  f"Importable as ``{modname}.NAME``; each is documented in the module that defines it.", "",
                  ".. autosummary::", ""]
        lines += [f"   ~{_relative(target(module, n), modname)}" for n in elsewhere] + [""]
    for n in own:
        kind = _kind(getattr(module, n))
        if kind == "data":
            lines += _data_entry(module, n)
            continue
        lines += [f".. auto{kind}:: {modname}.{n}"]
        if kind in ("class", "exception"):
            lines += ["   :members:", "   :show-inheritance:"]
        lines += [""]
    return "\n".join(lines)


def _attribute_doc(module, name: str) -> str:
    """The ``#:`` comment (or docstring) of a module constant, in the module or one of its submodules."""
    from sphinx.pycode import ModuleAnalyzer

    candidates = [module.__name__]
    if hasattr(module, "__path__"):
        candidates += [m for m in module_names() if m.startswith(f"{module.__name__}.")]
    for modname in candidates:
        try:
            docs = ModuleAnalyzer.for_module(modname).find_attr_docs()
        except Exception:  # a module without source: no comment to find
            continue
        if ("", name) in docs and getattr(importlib.import_module(modname), name, None) is getattr(module, name):
            return "\n".join(docs[("", name)]).strip()
    return ""


def _data_entry(module, name: str) -> list[str]:
    """A module constant: its value and its ``#:`` comment (autodata would show the docstring of ``int``)."""
    doc = _attribute_doc(module, name)
    lines = [f".. py:data:: {module.__name__}.{name}", f"   :value: {_value(getattr(module, name))}", ""]
    return lines + [f"   {line}" for line in doc.splitlines()] + [""]


def _value(value) -> str:
    """``repr(value)``, a set's members in sorted order: a set's own order follows the hash seed, and
    the page would change from one build to the next.

    >>> _value({"vel", "accel", "pose"}), _value(frozenset({10, 2})), _value(set()), _value(("b", "a"))
    ("{'accel', 'pose', 'vel'}", 'frozenset({2, 10})', 'set()', "('b', 'a')")
    """
    if not isinstance(value, (set, frozenset)) or not value:
        return repr(value)
    try:
        ordered = sorted(value)
    except TypeError:  # members that do not compare: by their text
        ordered = sorted(value, key=repr)
    members = "{" + ", ".join(map(repr, ordered)) + "}"
    return members if type(value) is set else f"{type(value).__name__}({members})"


def write_api(folder: Path) -> list[str]:
    """Write one page per module into ``folder`` (emptied first) and an index; return the modules."""
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    names = module_names()
    for name in names:
        (folder / f"{name}.rst").write_text(module_page(name), encoding="utf-8")
    toc = ["Modules", "=======", "", ".. toctree::", "   :maxdepth: 1", ""] + [f"   {n}" for n in names]
    (folder / "index.rst").write_text("\n".join(toc) + "\n", encoding="utf-8")
    return names


_EQ = re.compile(r"Eqs?\.\s?(\d+(?:\s?[–-]\s?\d+)?(?:(?:,\s?|\s?and\s|/)\d+(?:\s?[–-]\s?\d+)?)*)")


def equations_cited(text: str) -> set[str]:
    """The equation labels a docstring cites: ``"17"``, ``"26–44"`` ...

    >>> sorted(equations_cited("Eq. 19, 22-23 and Eq. 25; Eq. 38/44"), key=lambda s: int(s.split("–")[0]))
    ['19', '22–23', '25', '38', '44']
    """
    labels = set()
    for group in _EQ.findall(text or ""):
        for part in re.split(r",\s?|\s?and\s|/", group):
            part = re.sub(r"\s?[–-]\s?", "–", part.strip())
            if part:
                labels.add(part)
    return labels


def write_equations(path: Path) -> None:
    """Write the equation → function table (MyST Markdown) included by ``equations.md``."""
    cited: dict[str, set[str]] = {}
    for modname in module_names():
        module = importlib.import_module(modname)
        for name in public_names(module):
            obj = getattr(module, name)
            if not (_is_function(obj) or inspect.isclass(obj)) or not _defined_here(module, name):
                continue
            role = "class" if inspect.isclass(obj) else "func"
            for label in equations_cited(inspect.getdoc(obj)):
                cited.setdefault(label, set()).add(f"{{py:{role}}}`~{modname}.{name}`")
    rows = ["| Eq. | implemented or used by |", "|---|---|"]
    for label in sorted(cited, key=lambda s: tuple(int(x) for x in s.split("–"))):
        rows.append(f"| {label} | {', '.join(sorted(cited[label], key=lambda r: r.split('~')[1]))} |")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(rows) + "\n", encoding="utf-8")


def write_schemas(path: Path, package_dir: Path) -> list[str]:
    """Write a section per JSON Schema shipped in the package (``synthesis/**/*.json``); return their names."""
    files = sorted(p for p in package_dir.rglob("*.json") if "schema" in p.name)
    out = []
    for p in files:
        rel = p.relative_to(package_dir.parent).as_posix()
        out += [f"### `{rel}`", "", f"```{{literalinclude}} /../{rel}", ":language: json", "```", ""]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return [p.name for p in files]
