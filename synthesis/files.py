"""Files and folders written atomically, under signals, and what a killed run left.

Conventions (DESIGN.md §8), re-exported by :mod:`synthesis.io`:

* a file is written to a temporary sibling, then renamed; an output folder
  is built under a temporary name, then renamed into place; an interrupted
  run leaves the previous file or folder intact;
* an output folder is replaced only when it is the tool's own earlier output
  (it holds a manifest, :data:`MANIFEST`), or empty, or absent, unless forced;
* SIGTERM and SIGHUP end a run as SIGINT does (:func:`handling_signals`): an
  exception unwinds every ``with`` block, so each writer removes its
  temporary and puts back what it had set aside; the last step (the renames)
  runs with the signals held;
* every temporary is named as the tool's: ``.<name>.<pid>.<random>.tmp``
  (a file or folder being built), ``.old`` (the previous folder during the
  swap) and ``.aside`` (a user's folder set aside by ``--force``), beside
  ``<name>``.  A run killed outright (SIGKILL, power loss) can leave one; the
  next run writing ``<name>`` removes it, or puts an ``.aside`` or ``.old``
  folder back where ``<name>`` is missing, and says so on stderr
  (:func:`clean_leftovers`).  A leftover whose process still runs is left
  alone.  Other hidden names (a resumable build's ``.<name>.shards/``) are
  never touched.

A test hook: with ``SYNTHESIS_PAUSE_AT`` set to a comma-separated list of
stages (or ``all``), :func:`checkpoint` prints ``synthesis-pause: STAGE`` on
stderr and waits for a line on stdin at each, so that a test can signal a
run at a known moment of its build.

See Also
--------
synthesis.io : the exact numbers; re-exports these writers.
synthesis.cli : installs the signal handlers for every command.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import select
import shutil
import signal
import sys
import tempfile
import threading
from pathlib import Path

from .inputs import InputError

__all__ = ["atomic_open", "atomic_directory", "atomic_write", "MANIFEST", "check_output_folder", "set_aside",
           "clean_leftovers", "handling_signals", "Terminated", "checkpoint", "SIGNALS"]

#: The file that marks a folder as the tool's own output (JSON: ``tool``, ``files``).
MANIFEST = ".synthesis-manifest.json"
_TOOL = "synthesis"
#: The signals that end a run cleanly (SIGINT, SIGTERM, SIGHUP).
SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class Terminated(KeyboardInterrupt):
    """A run ended by a signal (``signum``); a :class:`KeyboardInterrupt`, so
    every clean-up that handles Ctrl-C handles it."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def _cannot_write(path: Path, err: OSError) -> InputError:
    return InputError(f"cannot write {path}: {err.strerror or err}")


# -- signals -----------------------------------------------------------------------------------


@contextlib.contextmanager
def handling_signals():
    """SIGINT, SIGTERM and SIGHUP raise :class:`Terminated` in this process while the block runs.

    The first signal raises; any further one is ignored, so that the
    clean-up it starts is not cut short.  A forked worker inherits the
    handler but dies of the signal as if none were installed.  Outside the
    main thread this does nothing.  The previous handlers come back at the end.

    Python runs a signal handler between any two bytecodes, also inside a
    finaliser (``__del__``, a weakref callback), where it drops an exception
    and only reports it to :func:`sys.unraisablehook`: there the signal would
    be lost and the run go on to the end.  So a :class:`Terminated` dropped
    that way puts the handler back, and a thread sends the signal again every
    10 ms until it has been raised outside that hook: once the finaliser has
    returned.  (A single resend could arrive while the hook still runs, on a
    busy machine, and be dropped in turn.)
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    owner = os.getpid()
    in_hook = threading.Event()  # set while the hook below runs: a raise there would be lost
    raised = threading.Event()

    def handler(signum, frame):
        if os.getpid() != owner:  # a forked worker: die of the signal, silently
            signal.signal(signum, signal.SIG_DFL)
            os.kill(os.getpid(), signum)
            return
        if in_hook.is_set():  # the resending thread will send it again
            return
        for s in SIGNALS:
            signal.signal(s, signal.SIG_IGN)
        raised.set()
        raise Terminated(signum)

    def resend(signum):
        while not raised.wait(0.01):
            os.kill(owner, signum)

    previous_hook = sys.unraisablehook

    def dropped(unraisable):
        if not (isinstance(unraisable.exc_value, Terminated) and os.getpid() == owner):
            previous_hook(unraisable)
            return
        in_hook.set()
        try:
            raised.clear()
            for s in SIGNALS:
                signal.signal(s, handler)
            threading.Thread(target=resend, args=(unraisable.exc_value.signum,), daemon=True).start()
        finally:
            in_hook.clear()

    before = {s: signal.signal(s, handler) for s in SIGNALS}
    sys.unraisablehook = dropped
    try:
        yield
    finally:
        sys.unraisablehook = previous_hook
        for s, h in before.items():
            signal.signal(s, h)


@contextlib.contextmanager
def _held():
    """Hold the signals of :data:`SIGNALS` (delivered at the end of the block)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    before = signal.pthread_sigmask(signal.SIG_BLOCK, SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, before)


def checkpoint(stage: str) -> None:
    """The test hook: pause at ``stage`` when ``SYNTHESIS_PAUSE_AT`` names it (see the module docstring)."""
    wanted = os.environ.get("SYNTHESIS_PAUSE_AT")
    if wanted and (wanted == "all" or stage in wanted.split(",")):
        sys.stderr.write(f"synthesis-pause: {stage}\n")
        sys.stderr.flush()
        # wait in short polls, not one blocking read: a signal the kernel hands to another thread
        # (a process pool's) does not interrupt this thread's read, and its handler runs only when
        # this thread runs Python again
        while not select.select([sys.stdin], [], [], 0.1)[0]:
            pass
        sys.stdin.readline()


# -- leftovers ---------------------------------------------------------------------------------


def _temporary(home: Path, path: Path, kind: str) -> Path:
    """A new hidden folder ``.<name>.<pid>.<random>.<kind>`` in ``home``."""
    return Path(tempfile.mkdtemp(dir=home, prefix=f".{path.name}.{os.getpid()}.", suffix=f".{kind}"))


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _say(line: str) -> None:
    with contextlib.suppress(OSError, AttributeError, ValueError):
        print(f"synthesis: {line}", file=sys.stderr)


def _restore(leftover: Path, path: Path) -> bool:
    """Put ``leftover/<name>`` back at ``path`` when ``path`` is missing."""
    kept = leftover / path.name
    if path.exists() or path.is_symlink() or not (kept.exists() or kept.is_symlink()):
        return False
    os.rename(kept, path)
    return True


def clean_leftovers(path: str | os.PathLike) -> list[str]:
    """Remove what a killed run writing ``path`` left beside it; restore what it had set aside.

    A ``.tmp`` is removed.  An ``.aside`` or ``.old`` folder holds the
    previous ``path``: it is put back when ``path`` is missing, else removed
    (the run that made it had put its new output in place).  A leftover of
    the current folder filled in place (``--out .``) is found inside it: an
    ``.old`` one's entries are moved back where their names are free.
    Leftovers of a process still running are kept.  Each action is said in
    one line on stderr.

    Returns
    -------
    list of str
        The lines said.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> (d / ".cat.999999999.abc.tmp").mkdir()
    >>> clean_leftovers(d / "cat")  # doctest: +ELLIPSIS
    ['removed .../.cat.999999999.abc.tmp, left by an interrupted run']
    >>> sorted(d.iterdir())
    []
    """
    path = Path(path).absolute()
    shape = re.compile(rf"\.{re.escape(path.name)}\.(?:(\d+)\.)?[a-z0-9_]+\.(tmp|old|aside)")
    homes = [path.parent] + ([path] if path.is_dir() and not path.is_symlink() else [])
    said = []
    for home in homes:
        try:
            entries = sorted(home.iterdir())
        except OSError:
            continue
        for entry in entries:
            match = shape.fullmatch(entry.name)
            if not match or (match[1] and _alive(int(match[1]))):
                continue
            if match[2] != "tmp" and home == path:  # an in-place swap's previous entries
                for inner in sorted(entry.iterdir()):
                    if not (path / inner.name).exists():
                        os.rename(inner, path / inner.name)
                said.append(f"moved back the entries of {entry}, left by an interrupted run")
            elif match[2] != "tmp" and _restore(entry, path):
                said.append(f"restored {path} from {entry}, left by an interrupted run")
            else:
                said.append(f"removed {entry}, left by an interrupted run")
            if entry.is_dir() and not entry.is_symlink():
                shutil.rmtree(entry, ignore_errors=True)
            else:
                entry.unlink(missing_ok=True)
    for line in said:
        _say(line)
    return said


# -- files -------------------------------------------------------------------------------------


@contextlib.contextmanager
def atomic_open(path: str | os.PathLike, mode: str = "w"):
    """Open a temporary sibling of ``path`` for writing; rename it on success.

    The file gets the mode ``open`` would give it (0666 less the umask).
    An exception (or an interrupt) inside the ``with`` block removes the
    temporary file and leaves whatever was at ``path`` untouched.  A path
    that cannot be written (a missing or read-only folder) raises
    :class:`InputError`.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> with atomic_open(d / "a.txt") as fh:
    ...     _ = fh.write("half")
    ...     raise RuntimeError("disk full")
    Traceback (most recent call last):
    ...
    RuntimeError: disk full
    >>> sorted(d.iterdir())
    []
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        clean_leftovers(path)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.{os.getpid()}.", suffix=".tmp")
    except OSError as err:
        raise _cannot_write(path, err) from None
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, mode, **({} if "b" in mode else {"encoding": "utf-8"})) as fh:
            yield fh
            checkpoint("file-written")
            fh.flush()
            os.fsync(fh.fileno())
        if path.is_dir():
            raise InputError(f"cannot write {path}: it is a folder")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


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


# -- folders -----------------------------------------------------------------------------------


def _files(folder: Path) -> list[str]:
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if not p.is_dir())


def check_output_folder(path: str | os.PathLike) -> None:
    """Refuse to replace ``path`` unless the tool wrote it (or it is empty or absent).

    A folder is the tool's own when it holds :data:`MANIFEST` naming this
    tool and every file in the folder is listed there; a file the user added
    to it, a folder without a manifest, or a plain file is refused.

    Raises
    ------
    InputError
        One line naming the path and saying ``--force`` replaces it anyway.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "notes.txt").write_text("mine")
    >>> check_output_folder(d)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    synthesis.io.InputError: ... is not a folder synthesis wrote (no .synthesis-manifest.json); give another --out, ...
    """
    path = Path(path)
    if not path.exists() and not path.is_symlink():
        return
    if path.is_symlink() or not path.is_dir():
        raise InputError(f"{path} is a file, not a folder synthesis wrote; give another --out, or --force to replace it")
    found = _files(path)
    if not found:
        return
    try:
        manifest = json.loads((path / MANIFEST).read_text(encoding="utf-8"))
        listed = set(manifest["files"]) if manifest.get("tool") == _TOOL else None
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        listed = None
    if listed is None:
        raise InputError(f"{path} is not a folder synthesis wrote (no {MANIFEST}); give another --out, or --force to replace it")
    foreign = [f for f in found if f not in listed and f != MANIFEST]
    if foreign:
        shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise InputError(f"{path} holds files synthesis did not write ({shown}); give another --out, or --force to replace it")


def _write_manifest(folder: Path) -> None:
    files = [f for f in _files(folder) if f != MANIFEST]
    (folder / MANIFEST).write_text(json.dumps({"tool": _TOOL, "files": files}, indent=1) + "\n", encoding="utf-8")


def _in_place(path: Path) -> bool:
    """Whether ``path`` must be filled in place: the current folder (or one
    holding it), or a mount point, cannot be renamed away."""
    if not path.is_dir():
        return False
    here, there = Path.cwd().resolve(), path.resolve()
    return here == there or there in here.parents or os.path.ismount(there)


def _move_entries(source: Path, target: Path, keep: tuple[Path, ...] = ()) -> None:
    for entry in sorted(source.iterdir()):
        if entry not in keep:
            os.rename(entry, target / entry.name)


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike, *, force: bool = False):
    """Build a folder under a temporary name; put it in place on success.

    Yields the temporary folder.  When the block ends normally a manifest
    (:data:`MANIFEST`) listing every file is written into it, the previous
    folder at ``path`` (if any) is moved aside and the new one renamed into
    its place, then the old one is deleted, all with the signals held; when
    it raises (or the run is interrupted or signalled) the temporary folder
    is deleted and ``path`` is untouched.  A run killed outright leaves at
    most a hidden ``.<name>.<pid>.*.tmp`` (or ``.old``) folder beside
    ``path``, never a partial ``path``; the next run cleans it
    (:func:`clean_leftovers`).

    The current folder (``--out .``) or a mount point cannot be renamed;
    it is filled in place instead: the new files are built in a hidden
    folder inside it, then the old entries are moved aside and the new ones
    moved in, entry by entry.

    Parameters
    ----------
    path : path
        The folder to write.
    force : bool, optional (default False)
        Replace ``path`` even when :func:`check_output_folder` refuses it
        (a user's folder, a file).

    Raises
    ------
    InputError
        When ``path`` is not the tool's own (see :func:`check_output_folder`)
        and ``force`` is not given, or when it cannot be written.

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp()) / "cat"
    >>> with atomic_directory(d) as tmp:
    ...     _ = (tmp / "a.txt").write_text("new")
    >>> sorted(p.name for p in d.parent.iterdir()), (d / "a.txt").read_text()
    (['cat'], 'new')
    >>> sorted(p.name for p in d.iterdir())
    ['.synthesis-manifest.json', 'a.txt']
    """
    path = Path(path).absolute()
    clean_leftovers(path)
    if not force:
        check_output_folder(path)
    in_place = _in_place(path)
    home = path if in_place else path.parent
    try:
        home.mkdir(parents=True, exist_ok=True)
        tmp = _temporary(home, path, "tmp")
    except OSError as err:
        raise _cannot_write(path, err) from None
    old = None
    try:
        checkpoint("folder-started")
        yield tmp
        checkpoint("folder-built")
        _write_manifest(tmp)
        os.chmod(tmp, 0o777 & ~_umask())
        with _held():
            old = _temporary(home, path, "old")
            if in_place:
                _move_entries(path, old, keep=(tmp, old))
                _move_entries(tmp, path)
                tmp.rmdir()
            else:
                if path.exists() or path.is_symlink():
                    os.rename(path, old / path.name)
                os.rename(tmp, path)
            shutil.rmtree(old, ignore_errors=True)
            old = None  # in place: nothing to put back
    except BaseException:
        with _held():
            shutil.rmtree(tmp, ignore_errors=True)
            if old is not None and in_place:
                _move_entries(old, path)
            elif old is not None:
                _restore(old, path)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
        raise


@contextlib.contextmanager
def set_aside(path: str | os.PathLike):
    """Move whatever is at ``path`` to a hidden sibling while the block runs.

    For ``--force``: the block can then write ``path`` afresh.  On success
    the old content is deleted; on any failure, exception or signal it is
    put back (and whatever the block left at ``path`` removed).  A run
    killed outright leaves the old content in a hidden
    ``.<name>.<pid>.*.aside`` sibling, never lost: the next run puts it back
    where ``path`` is missing (:func:`clean_leftovers`).

    >>> import tempfile, pathlib
    >>> f = pathlib.Path(tempfile.mkdtemp()) / "f"
    >>> _ = f.write_text("mine")
    >>> with set_aside(f):
    ...     f.exists()
    False
    >>> f.exists()
    False
    """
    path = Path(path).absolute()
    clean_leftovers(path)
    if (not path.exists() and not path.is_symlink()) or _in_place(path):
        yield
        return
    with _held():
        aside = _temporary(path.parent, path, "aside")
        os.rename(path, aside / path.name)
    try:
        checkpoint("folder-set-aside")
        yield
    except BaseException:
        with _held():
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path, ignore_errors=True)
            elif path.exists() or path.is_symlink():
                path.unlink()
            os.rename(aside / path.name, path)
            aside.rmdir()
        raise
    with _held():
        shutil.rmtree(aside, ignore_errors=True)
