"""Pieces every command shares: output formats, output files, progress.

``--out FILE`` is written with :func:`synthesis.io.atomic_open` (atomic,
honouring the umask; an unwritable path is one line and exit status 2).

See Also
--------
synthesis.io : the atomic writers and the output-folder manifest.
"""

from __future__ import annotations

import contextlib
import json
import sys
import time

from ..io import atomic_open, atomic_write, check_output_folder, set_aside

__all__ = ["add_output", "output", "emit", "to_json", "Progress", "progress", "claim_folder"]


def add_output(parser, formats: list[str]) -> None:
    """Add ``--format`` (the first choice is the default) and ``--out``."""
    parser.add_argument("--format", choices=formats, default=formats[0], help=f"output format (default {formats[0]})")
    parser.add_argument("--out", metavar="FILE", help="write to FILE (atomically) instead of standard output")


def to_json(data) -> str:
    """Stable JSON: the keys in the order given, two-space indent, a final newline."""
    return json.dumps(data, indent=2, ensure_ascii=False) + "\n"


@contextlib.contextmanager
def output(out: str | None):
    """A text stream for the result: ``out`` written atomically, or stdout."""
    if out:
        with atomic_open(out) as fh:
            yield fh
    else:
        yield sys.stdout


def emit(text: str | bytes, out: str | None) -> None:
    """Write the result to ``out`` atomically, or to standard output."""
    if out:
        atomic_write(out, text)
    elif isinstance(text, bytes):
        sys.stdout.buffer.write(text)
    else:
        sys.stdout.write(text)


class Progress:
    """A counter on stderr, shown only when stderr is a terminal.

    >>> with Progress("patterns") as bar:
    ...     bar.step()
    """

    def __init__(self, label: str, total: int | None = None, stream=None):
        self.label, self.total, self.count = label, total, 0
        self.stream = stream or sys.stderr
        self.shown = self.stream.isatty()
        self._last = 0.0

    def _show(self, end: str = "") -> None:
        of = f"/{self.total}" if self.total else ""
        self.stream.write(f"\r{self.label}: {self.count}{of}{end}")
        self.stream.flush()

    def step(self, n: int = 1) -> None:
        self.count += n
        if self.shown and time.monotonic() - self._last > 0.2:
            self._last = time.monotonic()
            self._show()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self.shown:
            self._show(" done\n" if exc[0] is None else " stopped\n")
        return False


def progress(items, label: str, total: int | None = None):
    """Yield ``items``, counting them with a :class:`Progress`."""
    with Progress(label, total) as bar:
        for item in items:
            bar.step()
            yield item


def claim_folder(out, force: bool):
    """For ``--out DIR``: refuse now (before the work) a folder the tool did not write, unless ``force``.

    Returns the context to write the folder in: with ``force``,
    :func:`synthesis.io.set_aside` (the old content is put back if the run
    fails), otherwise nothing to do.
    """
    if not force:
        check_output_folder(out)
        return contextlib.nullcontext()
    return set_aside(out)
