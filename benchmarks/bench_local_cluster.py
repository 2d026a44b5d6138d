"""Benchmark: ``--scheduler local:N`` with workers forked from a fork server, against spawned workers (issue 26).

Run ``python benchmarks/bench_local_cluster.py [--workers 2] [--repeat 2]``.  In one process, the
LocalCluster a build uses is started ``--repeat`` times each way, one shard task (the 3-DOF family
g4) run on it and the cluster closed: spawned workers (Dask's default, what synthesis used before)
and :func:`synthesis.shards._local_cluster` (workers forked from a fork server that has imported
``distributed`` and the task's module).  It prints the CPU seconds of each (this process, its
reaped children, each worker's own CPU as it reports it before the close, and the fork server's
own), the wall seconds and the ratios; the task's bytes are checked to be equal.
"""

from __future__ import annotations

import argparse
import os
import resource
import time


def _own_and_children() -> float:
    me, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + children.ru_utime + children.ru_stime


def _fork_server() -> float:
    """CPU of the fork server itself (its workers are counted by their own reports)."""
    import multiprocessing.forkserver as forkserver

    pid = forkserver._forkserver._forkserver_pid
    if not pid:
        return 0.0
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _worker_cpu() -> float:
    return sum(os.times()[:2])


def once(start, workers: int) -> tuple[float, float, bytes]:
    """(CPU s, wall s, the task's bytes) of one cluster: start, one task, close."""
    from dask.distributed import Client

    from synthesis.catalog_build import shard_task

    cpu, server, wall = _own_and_children(), _fork_server(), time.perf_counter()
    with start(workers) as cluster, Client(cluster) as client:
        data = client.submit(shard_task, 3, 4, "g4", 0, 1, 0, False, False, pure=False).result()
        in_workers = sum(client.run(_worker_cpu).values())
    return (_own_and_children() - cpu + _fork_server() - server + in_workers,
            time.perf_counter() - wall, data)


def spawned(workers: int):
    """The LocalCluster of ``local:N`` as synthesis started it before: Dask's default, spawned workers."""
    from dask.distributed import LocalCluster

    return LocalCluster(n_workers=workers, processes=True, threads_per_worker=1, host="127.0.0.1",
                        dashboard_address=None)


def main() -> None:
    from synthesis.shards import _local_cluster

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    forked = lambda n: _local_cluster(n, "synthesis.catalog_build")  # noqa: E731
    runs = {"spawned": [], "fork server": []}
    for _ in range(args.repeat):
        for name, start in (("spawned", spawned), ("fork server", forked)):
            runs[name].append(once(start, args.workers))
    assert len({data for r in runs.values() for _, _, data in r}) == 1, "the task's bytes differ"
    for name, r in runs.items():
    mean = {name: [sum(x[i] for x in r) / len(r) for i in (0, 1)] for name, r in runs.items()}
    for name, (cpu, wall) in mean.items():
        print(f"{name:12s} CPU {cpu:6.2f} s  wall {wall:6.2f} s  (mean of {args.repeat}, {args.workers} workers)")
    print(f"ratio fork server / spawned: CPU {mean['fork server'][0] / mean['spawned'][0]:.2f}, "
          f"wall {mean['fork server'][1] / mean['spawned'][1]:.2f}")


if __name__ == "__main__":
    main()
