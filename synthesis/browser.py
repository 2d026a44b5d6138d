"""The catalog browser: a static ``index.html`` over a catalog folder.

:func:`write_browser` writes, into a catalog folder::

    index.html                       the page (works from file://, no network)
    browser/app.js, browser/app.css  its code and style
    browser/katex/                   KaTeX (katex.min.js, katex.min.css, the woff2 fonts)
    browser/data/index.js            one line of summary per entry, column by column
                                     (what the list filters, counts and sorts)
    browser/data/FAMILY/K.js         the entries of a family in chunks of CHUNK,
                                     loaded only when one of them is shown
    browser/entries/NAME.json        the entry's row of catalog.json
    browser/entries/NAME.tex         the entry's section of catalog.tex (a fragment
                                     for a document with amsmath and graphicx)

The data files are scripts that assign into a global
(``window.SYNTHESIS_CATALOG``, ``window.SYNTHESIS_CHUNKS``), loaded by
``<script src>``, because a browser refuses ``fetch()`` of ``file://`` URLs.
The page keeps its filters, sort, page and open entries in the URL's
fragment (``#family=g2s2&motors=0&open=g2s2-6``), so a view can be shared.

Mathematics is rendered in the browser by KaTeX, copied from the npm package
that ``scripts/setup.sh`` installs (pinned, :data:`KATEX_VERSION`) into
``.cache/katex/``, or from the ``dist`` folder named by ``$SYNTHESIS_KATEX``.
Rendering in the browser ships about 0.6 MB of KaTeX once per folder; formulas
pre-rendered to HTML at build time would make every entry's data tens of times
larger than its TeX (a 4 x 5 matrix of fractions is about 40 kB of KaTeX HTML
against 0.3 kB of TeX), so the 4-DOF folder would grow by tens of MB instead.

All catalog data is read by :func:`_entries` (catalog.json today; the
Parquet/DuckDB store can replace it there alone).  The same folder gives the
same bytes.
"""

from __future__ import annotations

import functools
import json
import os
import re
import shutil
import tempfile
from collections import Counter
from importlib import resources
from pathlib import Path

import sympy
from sympy.parsing.sympy_parser import parse_expr

from .io import MANIFEST, InputError, atomic_write
from .minors import name_latex, where_lines
from .patterns import family_latex

__all__ = ["write_browser", "katex_dist", "failsafe_class", "sign_class", "KATEX_VERSION", "CHUNK"]

#: The KaTeX release whose files the page ships (scripts/setup.sh installs it).
KATEX_VERSION = "0.16.47"
#: Entries per data chunk of a family.
CHUNK = 64
_FOLDER = "browser"
_ASSETS = ("browser.html", "browser.js", "browser.css")
_EXPRESSION = re.compile(r"[A-Za-z0-9_+\-*/() ]+")


def _entries(folder: Path) -> list[dict]:
    """Every entry of the catalog in ``folder``, in catalog order: the page's one data source (the store,
    or an older folder's catalog.json, through :func:`synthesis.store.read_entries`)."""
    from .store import read_entries

    if not Path(folder).is_dir():
        raise InputError(f"{folder}: no such catalog folder; give a folder that `synthesis catalog` wrote")
    return read_entries(folder)


def katex_dist() -> Path:
    """The ``dist`` folder of KaTeX: ``$SYNTHESIS_KATEX``, or the one scripts/setup.sh installed."""
    given = os.environ.get("SYNTHESIS_KATEX")
    dist = Path(given) if given else Path(__file__).resolve().parents[1] / ".cache/katex/node_modules/katex/dist"
    if not (dist / "katex.min.js").is_file():
        raise InputError(f"KaTeX not found in {dist}: run scripts/setup.sh (npm install katex@{KATEX_VERSION}) "
                         "or set SYNTHESIS_KATEX to KaTeX's dist folder")
    return dist


def failsafe_class(failsafe: dict) -> str:
    """The fail-safe class of an entry (Sec. 7): what losing any one drive leaves.

    >>> failsafe_class({"every_torque_reachable": True, "backlash_control_survives": [False, True, False]})
    'torques kept, backlash control for some losses'
    >>> failsafe_class({"every_torque_reachable": True, "backlash_control_survives": [False, False, False]})
    'torques kept, backlash control lost'
    """
    if not failsafe["every_torque_reachable"]:
        return "some torque lost"
    survives = failsafe["backlash_control_survives"]
    if not any(survives):
        return "torques kept, backlash control lost"
    return f"torques kept, backlash control for {'every loss' if all(survives) else 'some losses'}"


def sign_class(entry: dict) -> str:
    """The null-vector sign class: how many signs of μ depend on the tooth numbers (``?``).

    >>> sign_class({"null_vector_signs": ["+", "-", "?"]}), sign_class({"null_vector_signs": ["+", "-", "+"]})
    ('1 sign depends on the teeth', 'all signs fixed')
    >>> sign_class({"null_vector_signs": None, "null_space_dimension": 2})
    'null space of dimension 2'
    """
    signs = entry["null_vector_signs"]
    if signs is None:
        return f"null space of dimension {entry['null_space_dimension']}"
    unknown = signs.count("?")
    if not unknown:
        return "all signs fixed"
    return f"{unknown} sign{'s' if unknown > 1 else ''} depend{'' if unknown > 1 else 's'} on the teeth"


@functools.lru_cache(maxsize=65536)
def _where(name: str, value: str) -> tuple[str, list[str]]:
    """A definition of the "where" block in LaTeX, broken as the catalog's LaTeX breaks it."""
    if not _EXPRESSION.fullmatch(value):
        raise InputError(f"catalog definition {name} = {value!r} is not an expression of names")
    symbols = {s: sympy.Symbol(s) for s in re.findall(r"[A-Za-z_]\w*", value)}
    return name_latex(sympy.Symbol(name)), where_lines(_expression(value, symbols))


def _expression(value: str, symbols: dict):
    """``value`` (names, integers, ``+ - * /``, parentheses: :data:`_EXPRESSION`) as ``parse_expr`` reads it.

    ``parse_expr`` turns each integer into a sympy ``Integer`` and each name into its symbol, then
    evaluates the Python expression; this does the same in one ``eval`` without sympy's tokenizer
    (a tenth of the time), falling back to ``parse_expr`` when a name would shadow ``Integer``.

    >>> x, y = sympy.symbols("x y")
    >>> _expression("x*(y - 1)/2", {"x": x, "y": y}) == parse_expr("x*(y - 1)/2")
    True
    """
    if "Integer" in symbols:
        return parse_expr(value, local_dict=symbols)
    code = re.sub(r"(?<!\w)\d+", lambda m: f"Integer({m.group()})", value)
    return eval(code, {"__builtins__": {}, "Integer": sympy.Integer}, symbols)  # noqa: S307 - checked by _EXPRESSION


def _summary(entries: list[dict]) -> dict:
    """The list's data: per family its name, LaTeX and count, and one column per filter."""
    counts = Counter(e["family"] for e in entries)
    families = list(counts)
    number = {f: i for i, f in enumerate(families)}
    first = {e["family"]: e for e in reversed(entries)}
    failsafe = sorted({failsafe_class(e["failsafe"]) for e in entries})
    signs = sorted({sign_class(e) for e in entries}, key=lambda s: (s[0].isdigit(), s))
    column = lambda f: [f(e) for e in entries]  # noqa: E731
    return {
        "dof": len(entries[0]["pattern"]) if entries else None,
        "drives": len(entries[0]["columns"]) if entries else None,
        "count": len(entries),
        "chunk": CHUNK,
        "katex": KATEX_VERSION,
        "families": [[f, family_latex(first[f]["actuators_per_axis"]), counts[f]] for f in families],
        "failsafe_classes": failsafe,
        "sign_classes": signs,
        "columns": {
            "family": column(lambda e: number[e["family"]]),
            "index": column(lambda e: e["index"]),
            "nonzeros": column(lambda e: e["nonzeros"]),
            "gears": column(lambda e: e["gear_wheels"]),
            "motors": column(lambda e: e["motors_on_moving_links"]),
            "failsafe": column(lambda e: failsafe.index(failsafe_class(e["failsafe"]))),
            "signs": column(lambda e: signs.index(sign_class(e))),
            "sign_text": column(lambda e: "".join(e["null_vector_signs"] or [])),
            "least": column(lambda e: int(e["least_coupled"])),
        },
    }


def _view(entry: dict, tex: bool) -> dict:
    """What the entry's view shows: its LaTeX, the boundary, the "where" block, the files."""
    return {
        "name": entry["name"],
        "columns": entry["columns"],
        "pattern": entry["pattern"],
        "A": entry["structure_matrix_ratios_latex"],
        "AN": entry["structure_matrix_latex"],
        "signs": entry["null_vector_signs"],
        "senses": entry["senses_latex"],
        "nullity": entry.get("null_space_dimension"),
        "boundary": [[b["lower_latex"], b["expression_latex"], b["upper_latex"]] for b in entry["boundary"]],
        "where": [_where(x, v) for x, v in entry["definitions"].items()],
        "failsafe": entry["failsafe"]["note"],
        "files": entry["files"],
        "tex": tex,
    }


def _tex_sections(folder: Path, count: int) -> list[str] | None:
    """catalog.tex cut into its entries' sections (None when absent or not one section an entry)."""
    try:
        text = (folder / "catalog.tex").read_text(encoding="utf-8")
    except FileNotFoundError:
        return None
    body = text.split("\\end{document}")[0]
    sections = ["\\subsection*" + s for s in body.split("\n\\subsection*")[1:]]
    return [s.rstrip() + "\n" for s in sections] if len(sections) == count else None


def _script(variable: str, key: str | None, value) -> str:
    """A data file: a script assigning ``value`` into a global (``<script src>`` works from file://)."""
    data = json.dumps(value, ensure_ascii=False, separators=(",", ":"))
    if key is None:
        return f"window.{variable}={data};\n"
    return f"(window.{variable}=window.{variable}||{{}})[{json.dumps(key)}]={data};\n"


def _write_files(tmp: Path, folder: Path, entries: list[dict], katex: Path) -> None:
    (tmp / "katex/fonts").mkdir(parents=True)
    for name in ("katex.min.js", "katex.min.css"):
        shutil.copyfile(katex / name, tmp / "katex" / name)
    for font in sorted((katex / "fonts").glob("*.woff2")):
        shutil.copyfile(font, tmp / "katex/fonts" / font.name)
    templates = resources.files("synthesis.templates")
    (tmp / "app.js").write_text(templates.joinpath("browser.js").read_text(encoding="utf-8"), encoding="utf-8")
    (tmp / "app.css").write_text(templates.joinpath("browser.css").read_text(encoding="utf-8"), encoding="utf-8")
    (tmp / "data").mkdir()
    (tmp / "data/index.js").write_text(_script("SYNTHESIS_CATALOG", None, _summary(entries)), encoding="utf-8")
    sections = _tex_sections(folder, len(entries))
    (tmp / "entries").mkdir()
    chunks: dict[tuple[str, int], list[dict]] = {}
    for i, e in enumerate(entries):
        row = json.dumps(e, ensure_ascii=False, separators=(",", ":")) + "\n"
        (tmp / "entries" / f"{e['name']}.json").write_text(row, encoding="utf-8")
        if sections is not None:
            (tmp / "entries" / f"{e['name']}.tex").write_text(sections[i], encoding="utf-8")
        chunks.setdefault((e["family"], (e["index"] - 1) // CHUNK), []).append(_view(e, sections is not None))
    for (family, k), views in chunks.items():
        (tmp / "data" / family).mkdir(exist_ok=True)
        (tmp / "data" / family / f"{k}.js").write_text(_script("SYNTHESIS_CHUNKS", f"{family}/{k}", views),
                                                       encoding="utf-8")


def _update_manifest(folder: Path) -> None:
    """List the page's files in the folder's manifest, when it has one (a rebuild then accepts them)."""
    path = folder / MANIFEST
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
        listed = set(manifest["files"])
    except (OSError, ValueError, KeyError, TypeError):
        return
    listed = {f for f in listed if f != "index.html" and not f.startswith(_FOLDER + "/")}
    ours = ["index.html"] + sorted(p.relative_to(folder).as_posix() for p in (folder / _FOLDER).rglob("*")
                                   if p.is_file())
    manifest["files"] = sorted(listed | set(ours))
    atomic_write(path, json.dumps(manifest, indent=1) + "\n")


def write_browser(folder) -> Path:
    """Write the catalog browser (``index.html`` and its ``browser/`` folder) into a catalog folder.

    Parameters
    ----------
    folder : path
        A catalog folder (it holds ``catalog.json``; ``catalog.tex`` gives each
        entry its LaTeX link when present).

    Returns
    -------
    pathlib.Path
        The page, ``folder/index.html``.

    Raises
    ------
    InputError
        When the folder holds no catalog, or KaTeX is not installed.

    Notes
    -----
    ``browser/`` is built under a temporary name and renamed into place, then
    ``index.html`` is written atomically: an interrupted run leaves the old
    page or the new one. A folder with a ``.synthesis-manifest.json`` gets
    the page's files listed in it.

    Examples
    --------
    >>> import tempfile, shutil, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp()) / "2dof"
    >>> _ = shutil.copytree("catalogs/2dof", d)
    >>> write_browser(d).name, sorted(p.name for p in (d / "browser/data").iterdir())
    ('index.html', ['g2s', 'g3', 'index.js'])
    """
    folder = Path(folder)
    entries = _entries(folder)
    katex = katex_dist()
    tmp = Path(tempfile.mkdtemp(dir=folder, prefix=f".{_FOLDER}.", suffix=".tmp"))
    try:
        _write_files(tmp, folder, entries, katex)
        os.chmod(tmp, 0o755)
        old = folder / _FOLDER
        aside = None
        if old.exists():
            aside = Path(tempfile.mkdtemp(dir=folder, prefix=f".{_FOLDER}.", suffix=".old"))
            os.rename(old, aside / _FOLDER)
        os.rename(tmp, old)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if aside is not None:
        shutil.rmtree(aside, ignore_errors=True)
    page = resources.files("synthesis.templates").joinpath("browser.html").read_text(encoding="utf-8")
    dof = len(entries[0]["pattern"]) if entries else "?"
    atomic_write(folder / "index.html", page.replace("@DOF@", str(dof)).replace("@COUNT@", f"{len(entries):,}"))
    _update_manifest(folder)
    return folder / "index.html"
