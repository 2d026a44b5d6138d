"""The queryable catalog store: one row per entry in Parquet shards, indexed by DuckDB.

A catalog folder (:func:`synthesis.catalog.build_catalog`) holds::

    store/NNNNN-FAMILY-C.parquet   the entries in catalog order, one row each
    catalog.duckdb                 a DuckDB database of one view, ``entries``,
                                   over store/*.parquet

Each row has the typed columns a user filters on (:data:`COLUMNS`; those
are the columns a ``where`` may name) and, beside them, the text and LaTeX
fields of the entry, its drawings and the entry itself as the JSON of
``catalog.json`` (:data:`TEXT_COLUMNS`).

Choices written down here:

* The Parquet shards are byte-deterministic (pyarrow, zstd, no time stamp):
  the same build gives the same bytes.  The DuckDB file is not (its blocks
  carry changing headers), so it is only an *index rebuilt from the shards*:
  folders are compared by their Parquet shards and query results, and a
  folder without ``catalog.duckdb`` (or an older one with only
  ``catalog.json``) is queried through an in-memory database built the same
  way.  The view's path is relative (DuckDB's ``file_search_path`` is set to
  the folder when it is opened), so a folder can be moved.
* A ``where`` is parsed by :func:`parse_where` (comparisons of known columns
  with literals, ``AND``, ``OR``, ``NOT``, parentheses) into SQL whose values
  are bound as parameters; the database is opened read-only.

Examples
--------
>>> parse_where("nonzeros <= 14 AND NOT (family = 'g4' OR least_coupled = true)")
('("nonzeros" <= ? AND NOT ("family" = ? OR "least_coupled" = ?))', [14, 'g4', True])
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import os
import re
import threading
from pathlib import Path

from .inputs import InputError  # no sympy: `catalog query --help` stays light

__all__ = ["COLUMNS", "TEXT_COLUMNS", "STORE", "DATABASE", "parse_where", "query", "read_entries",
           "shard_table", "with_least_coupled", "write_database", "table_bytes"]

#: The store's folder of Parquet shards, and the DuckDB index beside it.
STORE, DATABASE = "store", "catalog.duckdb"

#: The typed columns (name, Parquet type, meaning); a ``where`` may name these.
COLUMNS = (
    ("position", "int64", "the entry's place in catalog order, from 0"),
    ("name", "string", "the pattern's name, e.g. g2s-2"),
    ("family", "string", "its family (actuators per axis), e.g. g2s or 3.1.0.1"),
    ("index", "int32", "its index within the family, from 1"),
    ("dof", "int32", "joints n"),
    ("drives", "int32", "drives k"),
    ("columns", "string", "the columns as intervals [s,e], e.g. '[1,2] [1,1] [2,2]'"),
    ("nonzeros", "int32", "non-zeros of the structure matrix"),
    ("gear_wheels", "int32", "gear wheels of the basic mechanism"),
    ("motors_on_moving_links", "int32", "motors carried by moving links (not by the base)"),
    ("failsafe", "string", "drives whose loss keeps backlash control: 'none', 'some' or 'all'"),
    ("every_torque_reachable", "bool", "every joint torque stays reachable after losing any one drive"),
    ("null_vector_signs", "string", "the signs of the null vector, e.g. '+-+' ('?': set by the tooth numbers; null for k > n+1)"),
    ("sign_class", "string", "'fixed' (every sign of mu set by the pattern), 'depends' (some by the tooth numbers), 'none' (k > n+1)"),
    ("least_coupled", "bool", "a least-coupled pattern of its family (Fig. 6)"),
)

#: The text and LaTeX fields beside the typed columns (all strings; JSON text where marked).
TEXT_COLUMNS = (
    ("pattern", "the # table, one row a line"),
    ("structure_matrix", "JSON: A(N) in tooth numbers (Eq. 15)"),
    ("structure_matrix_latex", "LaTeX of A(N)"),
    ("structure_matrix_ratios", "JSON: A by stage ratios"),
    ("structure_matrix_ratios_latex", "LaTeX of A by stage ratios"),
    ("definitions", "JSON: name -> expression"),
    ("null_vector", "JSON: the null vector (null for k > n+1)"),
    ("senses", "JSON: the motor senses of Eq. 17"),
    ("senses_latex", "JSON: their LaTeX"),
    ("boundary", "JSON: the boundary inequalities (Eq. 23)"),
    ("failsafe_note", "the fail-safe note (Sec. 7)"),
    ("where", "JSON: [[name LaTeX, [definition lines]], ...] as the LaTeX document prints them"),
    ("dot", "the graph in DOT"),
    ("graph_svg", "the graph rendered by Graphviz (SVG)"),
    ("sketch_svg", "the functional sketch (SVG; null without sketches)"),
    ("entry", "JSON: the entry exactly as catalog.json holds it"),
)

_TYPES = dict((name, kind) for name, kind, _ in COLUMNS)


def _schema(extra: tuple = ()):
    import pyarrow as pa

    kinds = {"int64": pa.int64(), "int32": pa.int32(), "string": pa.string(), "bool": pa.bool_()}
    fields = [pa.field(n, kinds[k]) for n, k, _ in COLUMNS if n != "least_coupled"]
    fields += [pa.field(n, pa.string()) for n, _ in TEXT_COLUMNS] + list(extra)
    return pa.schema(fields)


def _dump(x) -> str:
    """Compact JSON, as catalog.json writes it."""
    return json.dumps(x, ensure_ascii=False, separators=(",", ":"))


def _row(position: int, data: dict, dof: int, drives: int) -> dict:
    """The typed and text columns of one entry (``data``: its catalog.json entry)."""
    survives = data["failsafe"]["backlash_control_survives"]
    signs = data["null_vector_signs"]
    return {
        "position": position, "name": data["name"], "family": data["family"], "index": data["index"],
        "dof": dof, "drives": drives, "columns": " ".join(f"[{s},{e}]" for s, e in data["columns"]),
        "nonzeros": data["nonzeros"], "gear_wheels": data["gear_wheels"],
        "motors_on_moving_links": data["motors_on_moving_links"],
        "failsafe": "all" if all(survives) else "some" if any(survives) else "none",
        "every_torque_reachable": data["failsafe"]["every_torque_reachable"],
        "null_vector_signs": None if signs is None else "".join(signs),
        "sign_class": "none" if signs is None else "depends" if "?" in signs else "fixed",
        "pattern": "\n".join(" ".join("#" if x else "0" for x in row) for row in data["pattern"]),
        **{key: _dump(data[key]) for key in ("structure_matrix", "structure_matrix_ratios", "definitions",
                                              "null_vector", "senses", "senses_latex", "boundary")},
        "structure_matrix_latex": data["structure_matrix_latex"],
        "structure_matrix_ratios_latex": data["structure_matrix_ratios_latex"],
        "failsafe_note": data["failsafe"]["note"],
        "entry": _dump(data),
    }


def shard_table(entries: list[dict], *, first: int, dof: int, drives: int, graph_pdf: bool = False):
    """The Parquet table of a shard's entries (the store's columns but ``least_coupled``).

    Parameters
    ----------
    entries : list of dict
        Finished entries as :func:`synthesis.catalog.catalog_entry` gives them
        (``data``, ``where``, ``dot``, ``sketch``), with ``graph_svg`` (bytes)
        and, when ``graph_pdf``, ``graph_pdf`` (bytes or None).
    first : int
        The catalog position of the first entry.
    dof, drives : int
        n and k.
    graph_pdf : bool, optional (default False)
        Add a binary ``graph_pdf`` column (the build's work shards keep it).
    """
    import pyarrow as pa

    rows = []
    for position, e in enumerate(entries, start=first):
        row = _row(position, e["data"], dof, drives)
        row |= {"where": _dump(e["where"]), "dot": e["dot"], "graph_svg": e["graph_svg"].decode("utf-8"),
                "sketch_svg": e["sketch"]}
        if graph_pdf:
            row["graph_pdf"] = e["graph_pdf"]
        rows.append(row)
    extra = (pa.field("graph_pdf", pa.binary()),) if graph_pdf else ()
    return pa.Table.from_pylist(rows, schema=_schema(extra))


def table_bytes(table) -> bytes:
    """A table as Parquet bytes: zstd, no statistics of the long text columns; the same bytes every time."""
    import pyarrow.parquet as pq

    buffer = io.BytesIO()
    pq.write_table(table, buffer, compression="zstd", write_statistics=[n for n, _, _ in COLUMNS])
    return buffer.getvalue()


def with_least_coupled(table, least: set[str]):
    """A shard's table with ``least_coupled`` set from ``least`` (names), in its place among
    the typed columns and at the end of each ``entry``'s JSON (as in catalog.json); ``graph_pdf`` dropped."""
    import pyarrow as pa

    if "graph_pdf" in table.column_names:
        table = table.drop_columns(["graph_pdf"])
    flags = [name in least for name in table.column("name").to_pylist()]
    entries = [text[:-1] + ',"least_coupled":' + ("true" if f else "false") + "}"
               for text, f in zip(table.column("entry").to_pylist(), flags)]
    table = table.set_column(table.schema.get_field_index("entry"), "entry", pa.array(entries, pa.string()))
    at = table.schema.get_field_index("sign_class") + 1
    return table.add_column(at, pa.field("least_coupled", pa.bool_()), pa.array(flags, pa.bool_()))


_VIEW = f"CREATE VIEW entries AS SELECT * FROM read_parquet('{STORE}/*.parquet')"


def write_database(folder: Path) -> None:
    """Write ``catalog.duckdb`` into ``folder``: the view ``entries`` over its Parquet shards."""
    import duckdb

    connection = duckdb.connect(str(folder / DATABASE))
    try:
        connection.execute(f"SET file_search_path = '{_quoted(folder)}'")
        connection.execute(_VIEW)
    finally:
        connection.close()


def _quoted(path: Path) -> str:
    return str(Path(path).absolute()).replace("'", "''")


_LOCK = threading.Lock()


@functools.lru_cache(maxsize=1)
def _instance(pid: int):
    """The in-memory DuckDB of process ``pid`` (a forked child opens its own), which each query opens a
    cursor on: a cursor costs microseconds, a ``duckdb.connect`` some 20 ms of CPU, and a query of the
    3-DOF store about 5 ms."""
    import duckdb

    return duckdb.connect(":memory:")


@contextlib.contextmanager
def _connect(folder):
    """A cursor whose ``entries`` are the folder's rows (see the module notes).

    Its own session: the folder's ``file_search_path`` and a temporary view ``entries``, over the
    folder's ``catalog.duckdb`` attached read-only (detached again at the end), or over the Parquet
    shards, or over the rows of catalog.json.  One query at a time per process (the lock): a database
    file is attached once.
    """
    folder = Path(folder)
    with _LOCK:
        connection = _instance(os.getpid()).cursor()
        try:
            connection.execute(f"SET file_search_path = '{_quoted(folder)}'")
            if (folder / DATABASE).is_file():
                connection.execute(f"ATTACH '{_quoted(folder / DATABASE)}' AS catalog_index (READ_ONLY)")
                try:
                    connection.execute("CREATE TEMP VIEW entries AS SELECT * FROM catalog_index.entries")
                    yield connection
                finally:
                    connection.execute("DETACH catalog_index")
            else:
                if any((folder / STORE).glob("*.parquet")):
                    connection.execute(_VIEW.replace("CREATE VIEW", "CREATE TEMP VIEW"))
                elif (folder / "catalog.json").is_file():
                    connection.register("catalog_rows", _rows_of_catalog_json(folder / "catalog.json"))
                    connection.execute("CREATE TEMP VIEW entries AS SELECT * FROM catalog_rows")
                else:
                    raise InputError(f"{folder} is not a catalog folder (no {STORE}/*.parquet, no catalog.json)")
                yield connection
        finally:
            connection.close()


def _rows_of_catalog_json(path: Path):
    """The store's rows of an older folder that holds only catalog.json (no drawings)."""
    import pyarrow as pa

    catalog = json.loads(path.read_text(encoding="utf-8"))
    rows = []
    for position, data in enumerate(catalog["entries"]):
        row = _row(position, data, catalog["dof"], catalog["drives"])
        row |= {"least_coupled": data["least_coupled"], "where": None, "dot": None, "graph_svg": None, "sketch_svg": None}
        rows.append(row)
    schema = _schema()
    at = schema.get_field_index("sign_class") + 1
    return pa.Table.from_pylist(rows, schema=schema.insert(at, pa.field("least_coupled", pa.bool_())))


_TOKEN = re.compile(r"""\s*(?:
    (?P<number>-?\d+(?![\w.]))
  | (?P<string>'(?:[^']|'')*')
  | (?P<op><=|>=|<>|!=|=|<|>)
  | (?P<paren>[()])
  | (?P<word>[A-Za-z_][A-Za-z_0-9]*)
)""", re.VERBOSE)

_KEYWORDS = {"and", "or", "not", "true", "false", "like", "null", "is"}


def _tokens(text: str) -> list[tuple[str, str]]:
    out, at = [], 0
    text = text.rstrip()
    while at < len(text):
        m = _TOKEN.match(text, at)
        if m is None or m.end() == at:
            raise InputError(f"--where: cannot read {text[at:].strip()[:20]!r} (at character {at + 1})")
        kind = m.lastgroup
        value = m.group(kind)
        if kind == "word" and value.lower() in _KEYWORDS:
            kind, value = "keyword", value.lower()
        out.append((kind, value))
        at = m.end()
    return out


class _Parser:
    """where := or;  or := and (OR and)*;  and := not (AND not)*;
    not := NOT not | '(' or ')' | column op literal | column LIKE 'text' | column IS [NOT] NULL."""

    def __init__(self, text: str):
        self.tokens, self.at, self.params = _tokens(text), 0, []

    def peek(self, kind=None, value=None):
        if self.at < len(self.tokens):
            k, v = self.tokens[self.at]
            if (kind is None or k == kind) and (value is None or v == value):
                return self.tokens[self.at]
        return None

    def take(self, kind=None, value=None, want="a term"):
        token = self.peek(kind, value)
        if token is None:
            found = self.tokens[self.at][1] if self.at < len(self.tokens) else "the end"
            raise InputError(f"--where: expected {want}, found {found!r}")
        self.at += 1
        return token

    def parse(self) -> str:
        if not self.tokens:
            raise InputError("--where: empty condition")
        sql = self.either()
        if self.at < len(self.tokens):
            raise InputError(f"--where: unexpected {self.tokens[self.at][1]!r} after a complete condition")
        return sql

    def either(self) -> str:
        parts = [self.both()]
        while self.peek("keyword", "or"):
            self.at += 1
            parts.append(self.both())
        return parts[0] if len(parts) == 1 else "(" + " OR ".join(parts) + ")"

    def both(self) -> str:
        parts = [self.negation()]
        while self.peek("keyword", "and"):
            self.at += 1
            parts.append(self.negation())
        return parts[0] if len(parts) == 1 else "(" + " AND ".join(parts) + ")"

    def negation(self) -> str:
        if self.peek("keyword", "not"):
            self.at += 1
            return "NOT " + self.negation()
        if self.peek("paren", "("):
            self.at += 1
            inner = self.either()
            self.take("paren", ")", want="')'")
            return inner
        return self.comparison()

    def comparison(self) -> str:
        _, column = self.take("word", want="a column name")
        if column not in _TYPES:
            raise InputError(f"--where: unknown column {column!r}; known: {', '.join(_TYPES)}")
        kind = _TYPES[column]
        if self.peek("keyword", "is"):
            self.at += 1
            negated = self.peek("keyword", "not") is not None
            self.at += negated
            self.take("keyword", "null", want="NULL")
            return f'"{column}" IS {"NOT " if negated else ""}NULL'
        if self.peek("keyword", "like"):
            self.at += 1
            if kind != "string":
                raise InputError(f"--where: LIKE needs a text column, {column!r} is {kind}")
            op = "LIKE"
        else:
            op = self.take("op", want=f"a comparison after {column!r} (= != <> < <= > >= LIKE IS NULL)")[1]
        self.params.append(self.literal(column, kind))
        return f'"{column}" {"<>" if op == "!=" else op} ?'

    def literal(self, column: str, kind: str):
        token = self.peek()
        if kind.startswith("int") and token and token[0] == "number":
            self.at += 1
            return int(token[1])
        if kind == "bool" and token and token[1] in ("true", "false"):
            self.at += 1
            return token[1] == "true"
        if kind == "string" and token and token[0] == "string":
            self.at += 1
            return token[1][1:-1].replace("''", "'")
        want = {"bool": "true or false", "string": "a 'quoted' text"}.get(kind, "an integer")
        found = token[1] if token else "the end"
        raise InputError(f"--where: {column!r} is compared with {want}, found {found!r}")


def parse_where(text: str) -> tuple[str, list]:
    """A ``--where`` condition as SQL with ``?`` placeholders and its parameters.

    The grammar: comparisons ``column OP literal`` (OP one of ``= != <> < <=
    > >=``; ``LIKE 'text%'`` for text; ``IS [NOT] NULL``) of the columns of
    :data:`COLUMNS`, joined by ``AND``, ``OR``, ``NOT`` and parentheses
    (keywords in any case).  Literals: integers, ``'text'`` (``''`` for a
    quote), ``true``/``false``.  Anything else raises :class:`InputError`
    with one line; no text of ``text`` reaches the SQL but column names
    checked against :data:`COLUMNS`.

    >>> parse_where("name = 'a' OR failsafe != 'none'")
    ('("name" = ? OR "failsafe" <> ?)', ['a', 'none'])
    >>> parse_where("1=1; DROP TABLE x")
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: --where: cannot read '; DROP TABLE x' (at character 4)
    """
    parser = _Parser(text)
    return parser.parse(), parser.params


def _columns(connection, columns) -> list[str]:
    known = [row[0] for row in connection.execute("DESCRIBE entries").fetchall()]
    if columns is None:
        return [n for n, _, _ in COLUMNS if n in known]
    unknown = [c for c in columns if c not in known]
    if unknown:
        raise InputError(f"unknown column(s) {', '.join(unknown)}; known: {', '.join(known)}")
    return list(columns)


def query(folder, where: str | None = None, *, columns=None, family: str | None = None) -> list[dict]:
    """The rows of a catalog folder that satisfy ``where``, in catalog order, as dicts.

    Parameters
    ----------
    folder : path
        A catalog folder (with a store, or an older one with catalog.json only).
    where : str, optional
        A condition of :func:`parse_where` (default: every row).
    columns : list of str, optional
        The columns to return (default: the typed ones, :data:`COLUMNS`).
    family : str, optional
        Only this family (by its name in the store).

    Examples
    --------
    >>> from pathlib import Path
    >>> rows = query(Path("catalogs/2dof"), "nonzeros <= 4", columns=["name", "least_coupled"])
    >>> rows
    [{'name': 'g2s-2', 'least_coupled': True}]
    """
    sql, params = parse_where(where) if where is not None else ("TRUE", [])
    if family is not None:
        sql, params = f"({sql}) AND family = ?", params + [family]
    with _connect(folder) as connection:
        names = _columns(connection, columns)
        select = ", ".join(f'"{c}"' for c in names)
        result = connection.execute(f"SELECT {select} FROM entries WHERE {sql} ORDER BY position", params)
        return [dict(zip(names, row)) for row in result.fetchall()]


def read_entries(folder, family: str | None = None) -> list[dict]:
    """The entries of a catalog folder (those of one ``family``), in catalog order, as catalog.json holds them.

    >>> [e["name"] for e in read_entries("catalogs/2dof", family="g2s")]
    ['g2s-1', 'g2s-2']
    """
    return [json.loads(row["entry"]) for row in query(folder, columns=["entry"], family=family)]
