"""Tasks on an existing engine, and the resumable shard folder (issue 22).

A long build is cut into shards (:class:`Shard`, :func:`shards`: a family,
or a chunk of :data:`SHARD_SIZE` patterns of a larger one, in catalog
order) and each shard is one task: a pure function of plain values that
returns bytes.  :func:`run_tasks` runs the tasks in this process, in a local
process pool, or on a Dask distributed cluster (``dask.distributed.Client``;
``local:N`` starts a LocalCluster), and yields each result as it finishes;
Dask runs again a task whose worker was lost.  The caller writes each result
atomically (:func:`write_atomically`) into the shard folder
(:func:`shard_folder`, ``.NAME.shards/`` beside the output), which
:func:`claim_shard_folder` keeps for ``--resume``.
"""

from __future__ import annotations

import concurrent.futures
import ctypes
import hashlib
import json
import multiprocessing
import os
import shutil
import signal
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

from .inputs import InputError  # not synthesis.io, which loads sympy: `synthesis catalog` plans before it
from .patterns import count_patterns, family_name, wanted_family

__all__ = ["SHARD_SIZE", "Shard", "shards", "run_tasks", "shard_folder", "claim_shard_folder",
           "write_atomically", "code_digest"]

#: Entries of one shard: a larger family is cut into chunks of this many, in name order.
SHARD_SIZE = 64


@dataclass(frozen=True)
class Shard:
    """One task of a build: the entries ``start`` to ``stop`` − 1 (0-based, in name order) of one family.

    ``first`` is the catalog position of its first entry; ``file`` the shard's name, the same
    in the resumable shard folder and in the store.

    >>> shards(2)
    [Shard(family='g3', start=0, stop=2, first=0, number=1), Shard(family='g2s', start=0, stop=2, first=2, number=2)]
    >>> shards(2)[1].file
    '00002-g2s-1.parquet'
    """

    family: str
    start: int
    stop: int
    first: int
    number: int

    @property
    def file(self) -> str:
        return f"{self.number:05d}-{self.family}-{self.start + 1}.parquet"


def shards(dof: int, drives: int | None = None, *, only=None, size: int = SHARD_SIZE) -> list[Shard]:
    """The shards of a build in catalog order (families counted, not listed); ``only``: these families."""
    counts = count_patterns(dof, drives)
    if only:
        k = drives or dof + 1
        wanted = {family_name(wanted_family(f, dof, k)) for f in only}
        counts = {f: c for f, c in counts.items() if f in wanted}
    out, first = [], 0
    for family, count in counts.items():
        for start in range(0, count, size):
            stop = min(count, start + size)
            out.append(Shard(family, start, stop, first, len(out) + 1))
            first += stop - start
    return out



def run_tasks(fn: Callable[..., bytes], tasks: dict, *, jobs: int = 1,
              scheduler: str | None = None) -> Iterator[tuple[str, bytes]]:
    """Run ``fn(*task)`` for each ``{name: task}`` and yield ``(name, result)`` as each finishes.

    Parameters
    ----------
    fn : callable
        A pure function of plain values to bytes, importable by name (a worker imports it).
    tasks : dict
        Name → tuple of arguments.
    jobs : int, optional (default 1)
        Processes of the local pool (1: this process); ignored with ``scheduler``.
    scheduler : str, optional
        ``"local:N"`` (a Dask LocalCluster of N worker processes, one thread each, on the
        loopback interface, forked from a fork server that has imported ``fn``'s module) or a
        Dask scheduler's address (``"tcp://host:8786"``).  A scheduler
        not reached within 10 s is an :class:`InputError`; Dask's configuration key
        ``synthesis.scheduler-timeout`` (``DASK_SYNTHESIS__SCHEDULER_TIMEOUT=30s``) sets that time.

    >>> sorted(run_tasks(str.encode, {"a": ("x",), "b": ("y",)}))
    [('a', b'x'), ('b', b'y')]
    """
    return _dask(fn, tasks, scheduler) if scheduler else _local(fn, tasks, jobs)


def _local(fn: Callable[..., bytes], tasks: dict, jobs: int):
    """(file, bytes) of each task as it finishes, in this process or a pool of ``jobs`` processes."""
    if jobs <= 1 or len(tasks) <= 1:
        for file, task in tasks.items():
            yield file, fn(*task)
        return
    others = set(multiprocessing.active_children())  # a caller's own processes, not the pool's
    pool = concurrent.futures.ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("fork"),
                                                  initializer=_die_with_parent)
    futures: dict = {}
    try:
        futures = {pool.submit(fn, *task): file for file, task in tasks.items()}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], future.result()
    except BrokenProcessPool:
        raise InputError("a worker process died; the finished shards are kept: run the same command "
                         "again with --resume") from None
    finally:
        if len(futures) == sum(f.done() for f in futures):
            pool.shutdown()
        else:  # interrupted: do not wait for the running tasks
            _stop(pool, set(multiprocessing.active_children()) - others)


def _stop(pool: concurrent.futures.ProcessPoolExecutor, workers: set) -> None:
    """Shut ``pool`` down without waiting for its running tasks: end its ``workers``, join its manager thread.

    Left running, the manager thread may close its wake-up pipe while the interpreter's exit
    writes to it (concurrent.futures' ``_python_exit`` does not take the pool's lock), and a
    traceback (OSError: Bad file descriptor) then follows the run's one-line message.
    """
    for worker in workers:
        worker.terminate()
    pool.shutdown(cancel_futures=True)  # the pool is broken now: the thread ends, nothing is left to wait for


def _die_with_parent() -> None:
    """In a pool worker (Linux): end with SIGTERM when the process that started it ends, even killed outright."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _dask(fn: Callable[..., bytes], tasks: dict, scheduler: str):
    """(file, bytes) of each task as it finishes on a Dask cluster: ``local:N`` (a LocalCluster of
    N worker processes on the loopback interface) or a scheduler's address."""
    import dask
    from dask.distributed import Client, as_completed

    cluster = None
    if scheduler.startswith("local:"):
        workers = scheduler.removeprefix("local:")
        if not workers.isdigit() or int(workers) < 1:
            raise InputError(f"--scheduler local:N needs a positive number of workers, got {scheduler!r}")
        cluster = address = _local_cluster(int(workers), fn.__module__)
    else:
        address = scheduler
    try:
        try:
            client = Client(address, timeout=dask.config.get("synthesis.scheduler-timeout", "10s"))
        except (OSError, TimeoutError, ValueError) as err:
            raise InputError(f"--scheduler: cannot reach {scheduler!r} ({err})") from None
        with client:
            futures = {client.submit(fn, *task, key=f"synthesis-{fn.__name__}-{file}-{_digest(repr(task))}"): file
                       for file, task in tasks.items()}
            for future in as_completed(futures):
                yield futures[future], future.result()
                future.release()
    finally:
        if cluster is not None:
            cluster.close()


def _local_cluster(workers: int, preload: str):
    """The Dask LocalCluster of ``--scheduler local:N``: ``workers`` processes of one thread each, on the
    loopback interface, no dashboard (a context manager; its ``scheduler_address`` takes tasks).

    The workers are forked from a fork server that has imported ``distributed`` and ``preload`` (the
    module of the task function) once, instead of spawned: a spawned worker imports both again, seconds
    of CPU each.  The fork server is the process's own (one for every cluster it starts); a worker
    that Dask restarts later is spawned as by default.
    """
    import dask
    from dask.distributed import LocalCluster
    from distributed.utils import get_mp_context

    with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"}):
        get_mp_context().set_forkserver_preload(["distributed", preload])  # read when the server starts
        return LocalCluster(n_workers=workers, processes=True, threads_per_worker=1, host="127.0.0.1",
                            dashboard_address=None)


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def code_digest() -> str:
    """A digest of the package's Python sources: shards of other code are not resumed."""
    home = Path(__file__).parent
    h = hashlib.sha256()
    for path in sorted(home.rglob("*.py")):
        h.update(str(path.relative_to(home)).encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def shard_folder(out) -> Path:
    """The resumable shard folder of the catalog folder ``out``: ``.NAME.shards/`` beside it.

    >>> shard_folder("/tmp/c5")
    PosixPath('/tmp/.c5.shards')
    """
    out = Path(out).absolute()
    return out.parent / f".{out.name}.shards"


def claim_shard_folder(home: Path, plan: dict, resume: bool) -> None:
    """Make ``home`` the shard folder of ``plan``: new, or with ``resume`` an earlier one of the same plan."""
    if home.exists() and not any(home.glob("*.parquet")):
        shutil.rmtree(home)  # nothing finished to keep (e.g. the scheduler could not be reached)
    if home.exists():
        found = sorted(p.name for p in home.glob("*.parquet"))
        try:
            old = json.loads((home / "plan.json").read_text())
        except (OSError, ValueError):
            old = None
        if not resume:
            raise InputError(f"{home} holds {len(found)} finished shard(s) of an interrupted build: "
                             f"add --resume to finish it, or remove {home} to start again")
        if old != plan:
            differ = sorted(k for k in plan if old is None or old.get(k) != plan[k])
            verb = "differs" if len(differ) == 1 else "differ"
            raise InputError(f"--resume: {home} holds shards of another build (its {', '.join(differ)} {verb}); "
                             f"remove it to start again")
        return
    home.mkdir(parents=True)
    write_atomically(home / "plan.json", (json.dumps(plan, indent=1) + "\n").encode())


def write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` under a temporary name, then rename it into place."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.part")
    tmp.write_bytes(data)
    os.replace(tmp, path)
