"""The package's shape (issue 11's acceptance): imports, private names, sizes, one backend choice.

Every module of ``synthesis`` is parsed with :mod:`ast` (nothing is imported),
so the checks read the source as a reviewer would:

(a) the graph of synthesis-internal imports made at module level is acyclic.
    Imports inside a function body (the lazy imports that keep ``import
    synthesis`` cheap, PEP 562's façade among them) and under ``if
    TYPE_CHECKING:`` are excluded: they do not run while a module is being
    imported, so they cannot form an import cycle.  An import of a package's
    submodule is an edge to that submodule; the implicit import of the parent
    package that Python makes first is not drawn (it would make every package
    a cycle with its own submodules).
(b) no module imports another module's private (``_underscore``) name, at
    any level, nor reads one as an attribute of an imported module; a private
    module (``cli/_common.py``) may be imported by the modules of its own
    package only.  The tests, likewise, import no ``synthesis.cli`` internals.
(c) the command-line package is under 10 % of the package's lines.
(d) no module is over 600 lines.
(e) ``matplotlib.use`` is called once in the package (in ``synthesis.render.figures``).
"""

from __future__ import annotations

import ast
import json
import re
import subprocess
import sys
from pathlib import Path

import networkx as nx
import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "synthesis"

MAX_LINES = 600
# Modules allowed over MAX_LINES, with the reason (none today).
LONG_MODULE_EXCEPTIONS: dict[str, str] = {}


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}
TREES = {name: ast.parse(path.read_text(encoding="utf-8"), str(path)) for name, path in MODULES.items()}


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _resolve(importer: str, node: ast.ImportFrom) -> str:
    """The absolute module name of ``from <level><module> import ...`` in ``importer``."""
    if node.level == 0:
        return node.module or ""
    base = importer.split(".")
    if not _is_package(importer):
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _targets(importer: str, stmt: ast.stmt) -> list[tuple[str, str | None]]:
    """The synthesis modules (and names) one import statement refers to."""
    out = []
    if isinstance(stmt, ast.Import):
        out = [(a.name, None) for a in stmt.names]
    elif isinstance(stmt, ast.ImportFrom):
        base = _resolve(importer, stmt)
        for a in stmt.names:
            sub = f"{base}.{a.name}"
            out.append((sub, None) if sub in MODULES else (base, a.name))
    return [(m, n) for m, n in out if m == "synthesis" or m.startswith("synthesis.")]


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _module_level_imports(tree: ast.Module) -> list[ast.stmt]:
    """Import statements that run while the module is imported (not in functions, not TYPE_CHECKING)."""
    found, todo = [], list(tree.body)
    while todo:
        stmt = todo.pop(0)
        if isinstance(stmt, (ast.Import, ast.ImportFrom)):
            found.append(stmt)
        elif isinstance(stmt, ast.If) and _is_type_checking(stmt):
            todo.extend(stmt.orelse)
        elif isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
            continue
        else:  # class bodies, try/except, with, if: they run at import
            for field in ("body", "orelse", "finalbody", "handlers"):
                todo.extend(getattr(stmt, field, []) or [])
    return found


def import_graph() -> nx.DiGraph:
    """importer → imported, for the synthesis-internal imports made at module level."""
    graph = nx.DiGraph()
    graph.add_nodes_from(MODULES)
    for name, tree in TREES.items():
        for stmt in _module_level_imports(tree):
            for module, _ in _targets(name, stmt):
                if module in MODULES and module != name:
                    graph.add_edge(name, module)
    return graph


def _private(part: str) -> bool:
    return part.startswith("_") and not (part.startswith("__") and part.endswith("__"))


def _package_of(module: str) -> str:
    return module if _is_package(module) else module.rpartition(".")[0]


def private_imports(trees: dict[str, ast.Module] = TREES) -> list[str]:
    """Every import (or attribute read) of another module's private name, as 'importer: what'."""
    found = []
    for name, tree in trees.items():
        aliases = {}  # local name bound to a synthesis module by `import` / `from . import module`
        for stmt in (n for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))):
            for (module, item), alias in zip(_targets(name, stmt), stmt.names):
                if item is not None and _private(item) and module != name:
                    found.append(f"{name}: from {module} import {item}")
                owner = module.rpartition(".")[0]
                private_parts = [p for p in module.split(".") if _private(p)]
                if private_parts and _package_of(name) != owner:
                    found.append(f"{name}: imports the private module {module}")
                if item is None:
                    aliases[alias.asname or alias.name.split(".")[-1]] = module
        for node in ast.walk(tree):
            if (isinstance(node, ast.Attribute) and _private(node.attr) and isinstance(node.value, ast.Name)
                    and node.value.id in aliases and aliases[node.value.id] != name):
                found.append(f"{name}: {aliases[node.value.id]}.{node.attr}")
    return sorted(set(found))


def line_count(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


# -- the checks --------------------------------------------------------------------------------------


def test_the_parser_sees_the_package():
    # a guard against checking nothing: the stages and the subpackages are there, with their edges
    assert {"synthesis", "synthesis.statics", "synthesis.cli", "synthesis.render.figures",
            "synthesis.simulate.plant", "synthesis.gears.search"} <= set(MODULES)
    graph = import_graph()
    assert graph.has_edge("synthesis.domain", "synthesis.exact")
    assert graph.has_edge("synthesis.simulate", "synthesis.simulate.plant")
    assert graph.number_of_edges() > len(MODULES)


def test_no_import_cycle():
    graph = import_graph()
    cycles = list(nx.simple_cycles(graph))
    assert cycles == [], cycles
    assert nx.is_directed_acyclic_graph(graph)


def test_a_cycle_would_be_found():
    # the detector on a graph with one back edge added: the check is not vacuous
    graph = import_graph()
    graph.add_edge("synthesis.exact", "synthesis.domain")
    assert not nx.is_directed_acyclic_graph(graph)


def test_no_cross_module_private_import():
    assert private_imports() == []


def test_a_private_import_would_be_found():
    # the detector on planted sources (module names must exist; nothing is written)
    planted = {
        "synthesis.domain": ast.parse("from .statics import _tidy\nfrom . import exact\nexact._det(1)\n"),
        "synthesis.report": ast.parse("def f():\n    from .cli._common import emit\n"),
        "synthesis.cli.statics": ast.parse("from ._common import emit\nfrom .. import io\nio.InputError\n"),
    }
    assert private_imports(planted) == [
        "synthesis.domain: from synthesis.statics import _tidy",
        "synthesis.domain: synthesis.exact._det",
        "synthesis.report: imports the private module synthesis.cli._common",
    ]


def test_tests_import_no_cli_internals():
    found = []
    for path in sorted((ROOT / "tests").glob("*.py")):
        text = path.read_text(encoding="utf-8")
        if not re.search(r"synthesis\s*\.\s*cli", text):
            continue  # no import of synthesis.cli can be written without these words: no tree to walk
        for node in ast.walk(ast.parse(text)):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("synthesis.cli"):
                found += [f"{path.name}: from {node.module} import {a.name}" for a in node.names
                          if not (node.module == "synthesis.cli" and a.name == "main")]
            elif isinstance(node, ast.Import):
                found += [f"{path.name}: import {a.name}" for a in node.names
                          if a.name.startswith("synthesis.cli.")]
    assert found == []


def test_the_cli_is_under_a_tenth_of_the_package():
    total = sum(line_count(p) for p in MODULES.values())
    cli = sum(line_count(p) for p in (PACKAGE / "cli").rglob("*.py"))
    assert cli < total / 10, f"the CLI has {cli} of {total} lines ({100 * cli / total:.1f} %)"


def test_no_module_over_600_lines():
    long = {name: line_count(path) for name, path in MODULES.items()
            if line_count(path) > MAX_LINES and name not in LONG_MODULE_EXCEPTIONS}
    assert long == {}


def test_matplotlib_backend_is_chosen_once():
    calls = [
        name for name, tree in TREES.items() for node in ast.walk(tree)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "use"
        and isinstance(node.func.value, ast.Name) and node.func.value.id == "matplotlib"
    ]
    assert calls == ["synthesis.render.figures"]


@pytest.mark.slow
def test_the_facade_names_resolve_lazily_to_their_stage():
    # every exported name comes from the stage the façade says, and `import synthesis`
    # loads none of the heavy stages (run in a fresh interpreter)
    import subprocess
    import sys

    code = (
        "import sys, synthesis\n"
        "heavy = [m for m in ('synthesis.gears', 'synthesis.design', 'synthesis.dynamics', 'synthesis.simulate',\n"
        "                     'synthesis.render.figures', 'matplotlib', 'scipy') if m in sys.modules]\n"
        "print(heavy)\n"
        "bad = [n for n in synthesis.__all__ if n != 'failsafe' and not getattr(synthesis, n).__module__.startswith(\n"
        "       'synthesis.' + synthesis._EXPORTS[n])]\n"
        "print(bad, len(synthesis.__all__) == len(set(synthesis.__all__)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.splitlines() == ["[]", "[] True"]


@pytest.mark.slow
def test_synthesis_domain_starts_without_the_heavy_libraries():
    # issue 16 (exact at float speed): `synthesis domain --help` and a numeric run, k > n + 1 (whose
    # positive null vector is decided exactly, without scipy's linprog), load no scipy, networkx or
    # matplotlib; run in a fresh interpreter as the console script does, sys.modules read at exit
    import json
    import subprocess
    import sys

    code = (
        "import runpy, sys\n"
        "sys.argv = ['synthesis', *sys.argv[1:]]\n"
        "try:\n"
        "    runpy.run_module('synthesis', run_name='__main__')\n"
        "except SystemExit as stop:\n"
        "    assert not stop.code, stop.code\n"
        "print(sorted({m.partition('.')[0] for m in sys.modules} & {'scipy', 'networkx', 'matplotlib'}))\n"
    )
    A = [[1, 0, 0, -1, 0], [0, 2, 0, -1, 1], [0, 0, 1, -1, -1]]  # (3, 1, 4, 3, 1) is a null vector
    runs = {
        "help": ["domain", "--help"],
        "json": ["domain", "--matrix", json.dumps(A), "--limits", "[10, 10, 10, 10, 10]", "--format", "json"],
        "text": ["domain", "--matrix", json.dumps(A), "--limits", "[1, 2, 3, 4, 5]"],
    }
    for what, argv in runs.items():
        out = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True, check=True).stdout
        assert out.splitlines()[-1] == "[]", what
    assert '"senses": "motor senses: given; the null vector is positive' in subprocess.run(
        [sys.executable, "-m", "synthesis", *runs["json"]], capture_output=True, text=True, check=True).stdout


# -- what each command imports (issue 28), in a fresh interpreter, sys.modules read at exit ----------

from test_cli_process import COMMANDS as COMMAND_RUNS  # noqa: E402 - one list of sample runs for both files

PROBE = (
    "import runpy, sys\n"
    "sys.argv = ['synthesis', *sys.argv[1:]]\n"
    "try:\n"
    "    runpy.run_module('synthesis', run_name='__main__')\n"
    "except SystemExit:\n"
    "    pass\n"
    "sys.stdout.flush()\n"
    "print(sorted({m.partition('.')[0] for m in sys.modules} & {'sympy', 'numpy', 'scipy', 'matplotlib', 'networkx', "
    "'jinja2'}), file=sys.stderr)\n"
)
# the heavy libraries each command may load
COMMAND_IMPORTS = {
    "version": set(), "help": set(), "catalog-help": set(), "enumerate": set(), "enumerate-json": set(),
    "check": {"networkx"},
    "mechanism": {"sympy", "networkx"},
    "statics": {"sympy"}, "domain": {"sympy"}, "size": {"sympy", "numpy", "scipy"},
    "gears": {"sympy", "networkx", "numpy"},
}


@pytest.mark.parametrize("name", COMMAND_RUNS)
@pytest.mark.slow
def test_each_command_imports_only_what_it_uses(name):
    run = subprocess.run([sys.executable, "-c", PROBE, *COMMAND_RUNS[name]], capture_output=True, text=True,
                         timeout=300, cwd=ROOT)
    loaded = set(json.loads(run.stderr.splitlines()[-1].replace("'", '"')))
    assert loaded <= COMMAND_IMPORTS[name], (name, loaded)
    if name in ("version", "help", "enumerate", "check"):
        assert "sympy" not in loaded


@pytest.mark.slow
def test_a_simulation_without_a_figure_loads_no_matplotlib():
    """``synthesis.simulate`` imports its plot module (matplotlib, 0.5 s of CPU) only for a figure (issue 26).

    A trajectory over the cycle limit is refused after the simulate package is imported (its
    trajectories come from there), as a text or JSON run imports it: scipy loaded shows the
    package was, matplotlib absent that the plot module was not.
    """
    argv = ["simulate", str(ROOT / "examples" / "one-dof.toml"), "--trajectory", '{"cycles": 1000000000}']
    run = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert "at most 1000 cycles are simulated" in run.stderr
    loaded = set(json.loads(run.stderr.splitlines()[-1].replace("'", '"')))
    assert "scipy" in loaded and "matplotlib" not in loaded, loaded
