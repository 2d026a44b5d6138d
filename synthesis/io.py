"""Input and output shared by every stage: bad input, exact numbers, files.

Conventions (DESIGN.md §8):

* bad input raises :class:`InputError`, which the CLI turns into one line on
  stderr and exit status 2;
* numbers are read exactly: the JSON number ``40.96`` and the string
  ``"1024/25"`` are both ``Rational(1024, 25)``, never a float;
* files are written atomically: to a temporary name in the same folder, then
  renamed, so an interrupted run leaves the previous file intact.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from pathlib import Path

import sympy

__all__ = ["InputError", "parse_json", "parse_number", "parse_matrix", "exact_str", "exact_rows", "atomic_open", "atomic_directory", "atomic_write"]


class InputError(ValueError):
    """Bad input from a user: a one-line message naming the problem."""


def parse_json(text: str, what: str = "input"):
    """Parse JSON, keeping every decimal literal exact.

    >>> parse_json('[40.96, 2]')
    [1024/25, 2]
    """
    try:
        return json.loads(text, parse_float=sympy.Rational)
    except json.JSONDecodeError as err:
        raise InputError(f"malformed JSON in {what}: {err.msg} at line {err.lineno} column {err.colno}") from None


def parse_number(value, what: str = "entry") -> sympy.Expr:
    """One exact number or symbolic expression.

    Integers and decimals become rationals, strings are read by sympy
    (``"1024/25"``, ``"N1/N2"``, ``"sqrt(2)"``).

    >>> parse_number("1024/25"), parse_number(0.5), parse_number("a11")
    (1024/25, 1/2, a11)
    """
    if isinstance(value, bool) or value is None:
        raise InputError(f"{what} must be a number, got {json.dumps(value)}")
    if isinstance(value, float):
        return sympy.Rational(repr(value))
    if isinstance(value, (int, sympy.Basic)):
        return sympy.sympify(value)
    if isinstance(value, str):
        try:
            return sympy.Rational(value)
        except (TypeError, ValueError):
            pass
        try:
            return sympy.sympify(value, rational=True, convert_xor=False)
        except (sympy.SympifyError, SyntaxError, TypeError, ValueError):
            raise InputError(f"{what} is not a number or expression: {value!r}") from None
    raise InputError(f"{what} must be a number, got {json.dumps(value, default=str)}")


def parse_matrix(value, what: str = "matrix") -> sympy.ImmutableMatrix:
    """A rectangular matrix from JSON text or nested lists, exactly.

    >>> parse_matrix('[[40.96, "1024/25", 0], [5.12, 0, -24]]')
    Matrix([
    [1024/25, 1024/25,   0],
    [ 128/25,       0, -24]])
    """
    if isinstance(value, str):
        value = parse_json(value, what)
    if not isinstance(value, list) or not value or not all(isinstance(r, list) for r in value):
        raise InputError(f"{what} must be a non-empty list of rows")
    width = len(value[0])
    if width == 0:
        raise InputError(f"{what} has an empty row")
    for i, row in enumerate(value, start=1):
        if len(row) != width:
            raise InputError(f"ragged rows in {what}: row 1 has {width} entries, row {i} has {len(row)}")
    return sympy.ImmutableMatrix(
        [[parse_number(x, f"{what} entry ({i}, {j})") for j, x in enumerate(row, 1)] for i, row in enumerate(value, 1)]
    )


def exact_str(value) -> str:
    """An exact number or expression as a sympy-parsable string.

    >>> exact_str(sympy.Rational(1024, 25)), exact_str(sympy.Integer(-24))
    ('1024/25', '-24')
    """
    return str(sympy.sympify(value))


def exact_rows(matrix) -> list[list[str]]:
    """A matrix as rows of :func:`exact_str` strings (the JSON form of every stage).

    >>> exact_rows([[sympy.Rational(1024, 25), 0], [sympy.Symbol("N1") / 2, -24]])
    [['1024/25', '0'], ['N1/2', '-24']]
    """
    return [[exact_str(x) for x in row] for row in sympy.Matrix(matrix).tolist()]


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w"):
    """Open a temporary sibling of ``path`` for writing; rename it on success.

    An exception (or an interrupt) inside the ``with`` block removes the
    temporary file and leaves whatever was at ``path`` untouched.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike):
    """Build a folder under a temporary name; put it in place on success.

    Yields the temporary folder.  When the block ends normally the previous
    folder at ``path`` (if any) is moved aside and the new one renamed into
    its place, then the old one is deleted; when it raises (or the run is
    interrupted) the temporary folder is deleted and ``path`` is untouched.
    A run killed outright leaves at most a hidden ``.<name>.*.tmp`` folder
    beside ``path``, never a partial ``path``.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp()) / "cat"
    >>> with atomic_directory(d) as tmp:
    ...     _ = (tmp / "a.txt").write_text("new")
    >>> sorted(p.name for p in d.parent.iterdir()), (d / "a.txt").read_text()
    (['cat'], 'new')
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp"))
    try:
        yield tmp
        os.chmod(tmp, 0o755)
        old = None
        if path.exists():
            old = Path(tempfile.mkdtemp(dir=path.parent, prefix=f".{path.name}.", suffix=".old"))
            os.rename(path, old / path.name)
        os.rename(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def atomic_write(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write a file atomically: a temporary sibling, flushed, then renamed.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> atomic_write(d / "a.txt", "hello").read_text()
    'hello'
    """
    with atomic_open(path, "wb" if isinstance(data, bytes) else "w") as fh:
        fh.write(data)
    return Path(path)
