"""Building a catalog folder: shard tasks, the store, the documents (Sec. 3).

A build is one pure task per shard (:mod:`synthesis.shards`: a family, or a
chunk of a large one), each computing its entries with
:func:`synthesis.catalog.catalog_entry` and returning them as Parquet bytes;
the tasks run in this process, a local process pool or a Dask cluster.  The
folder (see :mod:`synthesis.catalog` for what it holds) is assembled from the
finished shards, in catalog order, under a temporary name and renamed into
place, so the bytes do not depend on the workers or on interruptions.
Up to n = :data:`DOCUMENTS_DOF` it holds the whole catalog's documents
beside the store; above, the store, and the documents of the families asked
for in ``families/FAMILY/``.

See Also
--------
synthesis.catalog : one entry of the catalog.
synthesis.store : the rows, the DuckDB view and the queries.
synthesis.shards : the tasks and the resumable shard folder.
"""

from __future__ import annotations

import itertools
import json
import shutil
from pathlib import Path
from typing import Callable

import pyarrow as pa
import pyarrow.parquet as pq

from .browser import write_browser
from .catalog import NAMES_LATEX, catalog_entry, least_coupled
from .io import InputError, atomic_directory, check_output_folder
from .patterns import admissible_patterns, family_latex, family_name, validate_size, wanted_family
from .render.dot import render_dot, render_dots
from .render.latex import compile_latex
from .render.templates import render
from .shards import (SHARD_SIZE, Shard, claim_shard_folder, code_digest, run_tasks, shard_folder, shards,
                     write_atomically)
from .store import STORE, shard_table, table_bytes, with_least_coupled, write_database

__all__ = ["build_catalog", "shard_task", "DOCUMENTS_DOF"]


def _work(pattern, sketches: bool, atlas: int | None = None) -> dict:
    """One entry with its sketch (and its atlas summary, issue 24, when ``atlas`` is given)."""
    entry = catalog_entry(pattern)
    if atlas is not None:
        from .atlas import atlas_summary

        entry["data"]["atlas"] = atlas_summary(pattern, atlas)
    if not sketches:
        entry["sketch"] = None
        entry["data"]["files"].pop("sketch")
    return entry


def _with_graphs(entries: list[dict], pdf: bool) -> list[dict]:
    """The entries with their graphs rendered (SVG, and PDF when ``pdf``), one ``dot`` process for all."""
    formats = ("svg", "pdf") if pdf else ("svg",)
    for entry, (svg, *graph_pdf) in zip(entries, render_dots([e["dot"] for e in entries], formats)):
        entry["graph_svg"], entry["graph_pdf"] = svg, graph_pdf[0] if pdf else None
    return entries


#: Up to this n a build writes the whole catalog's documents (catalog.json, .tex, .pdf, index.md,
#: graphs/, sketches/) beside the store; above it the store alone, and documents per family on request.
DOCUMENTS_DOF = 4


def shard_task(dof: int, drives: int, family: str, start: int, stop: int, first: int,
               pdf: bool, sketches: bool, atlas: int | None = None) -> bytes:
    """Compute one shard: its entries as Parquet bytes (:func:`synthesis.store.shard_table`).

    A pure function of plain arguments to plain bytes, so that a process pool or a Dask
    worker can run it, and run it again when a worker is lost.
    """
    patterns = itertools.islice(admissible_patterns(dof, drives, family), start, stop)
    entries = _with_graphs([_work(p, sketches, atlas) for p in patterns], pdf)
    return table_bytes(shard_table(entries, first=first, dof=dof, drives=drives, graph_pdf=True))


def build_catalog(
    dof: int,
    out,
    *,
    drives: int | None = None,
    jobs: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    only=None,
    families=(),
    templates=None,
    pdf: bool = True,
    sketches: bool = True,
    on_entry: Callable[[dict], None] | None = None,
    shard_size: int = SHARD_SIZE,
    atlas: int | None = None,
) -> Path:
    """Build the catalog folder of every admissible n-DOF pattern.

    The build is a set of independent tasks, one per shard (:func:`shards`:
    a family, or a chunk of :data:`SHARD_SIZE` entries of a larger one), run
    in this process, a local process pool (``jobs``) or on a Dask cluster
    (``scheduler``).  Each finished shard is written atomically into the
    shard folder ``.NAME.shards/`` beside ``out`` (:func:`shard_folder`), so
    that an interrupted build loses no finished shard and ``resume``
    computes only the missing ones; the folder is then assembled from the
    shards, in catalog order, and the shard folder removed.  The bytes do
    not depend on ``jobs``, ``scheduler`` or interruptions.

    Parameters
    ----------
    dof : int
        n.
    out : path
        The catalog folder; replaced atomically when the build succeeds.
    drives : int, optional
        k (default n + 1).
    jobs : int
        Worker processes of the local pool (default 1: this process).
    scheduler : str, optional
        Run the tasks on Dask instead: ``"local:N"`` (a LocalCluster of N
        worker processes) or a scheduler's address (``"tcp://host:8786"``).
    resume : bool
        Keep the finished shards of an interrupted build of the same plan
        (n, k, options, shard size, code); without it an existing shard
        folder is refused.
    only : list of str, optional
        Build these families alone (a partial catalog).
    families : list of str
        For n > 4 (:data:`DOCUMENTS_DOF`), the families whose documents
        (index.md, catalog.tex/pdf, graphs, sketches) are written, into
        ``families/FAMILY/``.
    templates : path, optional
        A folder of templates overriding ``catalog.tex`` and ``catalog.md``.
    pdf : bool
        Render the graphs to PDF and compile ``catalog.tex`` with pdflatex
        (when it is installed).
    sketches : bool
        Draw the functional sketches.
    on_entry : callable, optional
        Called with each finished entry's data (for progress).
    shard_size : int
        Entries per shard (default :data:`SHARD_SIZE`).
    atlas : int, optional
        Add to each entry its ``atlas``: :func:`synthesis.atlas.atlas_summary`
        with this many added wheels (n <= 3 only).

    Returns
    -------
    pathlib.Path
        The catalog folder.
    """
    if not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"--jobs must be a positive integer, got {jobs!r}")
    n, k = validate_size(dof, drives)
    documents = n <= DOCUMENTS_DOF
    wanted = [family_name(wanted_family(f, n, k)) for f in families]
    plan_shards = shards(n, k, only=only, size=shard_size)
    pdf = pdf and shutil.which("pdflatex") is not None
    out = Path(out).absolute()
    check_output_folder(out)
    home = shard_folder(out)
    if atlas is not None and n > 3:
        raise InputError(f"--atlas is for n <= 3 (the cost grows fast), not n = {n}")
    plan = {"tool": "synthesis catalog", "dof": n, "drives": k, "shard_size": shard_size, "atlas": atlas,
            "only": sorted({s.family for s in plan_shards}) if only else None,
            "pdf": pdf and documents, "sketches": sketches, "code": code_digest()}
    claim_shard_folder(home, plan, resume)
    done = {p.name for p in home.glob("*.parquet")}
    tasks = {s.file: (n, k, s.family, s.start, s.stop, s.first, plan["pdf"], sketches, atlas)
             for s in plan_shards if s.file not in done}
    try:
        for data in _finished(home, [s.file for s in plan_shards if s.file in done], tasks, jobs, scheduler):
            for text in pq.read_table(pa.BufferReader(data), columns=["entry"]).column("entry").to_pylist():
                if on_entry is not None:
                    on_entry(json.loads(text))
    except BaseException:
        if not any(home.glob("*.parquet")):
            shutil.rmtree(home, ignore_errors=True)  # nothing finished to keep
        raise
    _assemble(out, home, plan_shards, n, k, documents=documents, wanted=wanted, templates=templates,
              pdf=pdf)
    shutil.rmtree(home)
    return out


def _finished(home: Path, done: list[str], tasks: dict, jobs: int, scheduler: str | None):
    """The bytes of the shards kept from an earlier run, then of each task as it finishes (written first)."""
    for file in done:
        yield (home / file).read_bytes()
    for file, data in run_tasks(shard_task, tasks, jobs=jobs, scheduler=scheduler):
        write_atomically(home / file, data)
        yield data


def _assemble(out: Path, home: Path, plan_shards: list[Shard], n: int, k: int, *, documents: bool,
              wanted: list[str], templates, pdf: bool) -> None:
    """The catalog folder from the finished shards, in catalog order."""
    keys = [row for s in plan_shards for row in pq.read_table(
        home / s.file, columns=["name", "family", "nonzeros", "gear_wheels", "motors_on_moving_links"]).to_pylist()]
    least = least_coupled(keys)
    with atomic_directory(out) as tmp:
        (tmp / STORE).mkdir()
        rows = []
        for s in plan_shards:
            table = pq.read_table(home / s.file)
            (tmp / STORE / s.file).write_bytes(table_bytes(with_least_coupled(table, least)))
            if documents or s.family in wanted:
                rows += table.select(["entry", "where", "dot", "graph_svg", "graph_pdf", "sketch_svg"]).to_pylist()
        write_database(tmp)
        for row in rows:
            row["data"] = json.loads(row.pop("entry"))
            row["data"]["least_coupled"] = row["data"]["name"] in least
        if documents:
            _documents(tmp, rows, n, k, templates=templates, pdf=pdf, catalog_json=True)
            write_browser(tmp)
        for family in wanted:
            mine = [r | {"graph_pdf": pdf and render_dot(r["dot"], "pdf")} for r in rows if r["data"]["family"] == family]
            _documents(tmp / "families" / family, mine, n, k, templates=templates, pdf=pdf, catalog_json=False)


def _documents(folder: Path, rows: list[dict], n: int, k: int, *, templates, pdf: bool, catalog_json: bool) -> None:
    """catalog.json (when ``catalog_json``), index.md, catalog.tex (and .pdf), graphs/ and sketches/ of ``rows``."""
    (folder / "graphs").mkdir(parents=True)
    entries, where = [], {}
    for row in rows:
        name = row["data"]["name"]
        where[name] = json.loads(row["where"])
        (folder / "graphs" / f"{name}.dot").write_text(row["dot"])
        (folder / "graphs" / f"{name}.svg").write_text(row["graph_svg"])
        if pdf:
            (folder / "graphs" / f"{name}.pdf").write_bytes(row["graph_pdf"])
        if row["sketch_svg"] is not None:
            (folder / "sketches").mkdir(exist_ok=True)
            (folder / "sketches" / f"{name}.svg").write_text(row["sketch_svg"])
        entries.append(row["data"])
    families: dict[str, int] = {}
    for e in entries:
        families[e["family"]] = families.get(e["family"], 0) + 1
    if catalog_json:
        catalog = {"dof": n, "drives": k, "count": len(entries), "families": families,
                   "names_latex": [list(rule) for rule in NAMES_LATEX], "entries": entries}
        (folder / "catalog.json").write_text(_catalog_json(catalog))
    context = {"dof": n, "drives": k, "entries": entries, "families": families,
               "family_latex": {e["family"]: family_latex(e["actuators_per_axis"]) for e in entries},
               "pdf_graphs": pdf,
               "least": {f: [e["name"] for e in entries if e["family"] == f and e["least_coupled"]] for f in families},
               "where": where}
    (folder / "index.md").write_text(render("catalog.md", templates, **context))
    (folder / "catalog.tex").write_text(render("catalog.tex", templates, **context))
    if pdf:
        compile_latex(folder / "catalog.tex", runs=1)


def _catalog_json(catalog: dict) -> str:
    """The catalog as compact JSON with one entry a line (a diff shows the entries that changed)."""
    dump = lambda x: json.dumps(x, ensure_ascii=False, separators=(",", ":"))  # noqa: E731
    head = dump({k: v for k, v in catalog.items() if k != "entries"})[:-1]
    return head + ',"entries":[\n' + ",\n".join(dump(e) for e in catalog["entries"]) + "\n]}\n"
