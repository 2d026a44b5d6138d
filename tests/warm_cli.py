"""``python -m synthesis`` runs forked from a warm interpreter, for tests that start dozens of them.

A cold ``python -m synthesis`` spends most of a short run importing sympy,
scipy, networkx and matplotlib: a 1-DOF design run to its ``folder-built``
stage takes about 3 s of CPU, 2 of them imports.  :class:`WarmCLI` starts one
server process (this file run as a script) that has imported every module of
the toolkit.  Each :meth:`WarmCLI.start` forks a new process from it, which
runs ``synthesis.__main__`` as ``python -m synthesis ARGV`` does:

- its own process id, working folder and environment;
- the caller's standard streams, passed over a Unix socket (file descriptors);
- the interpreter's default signal handlers, and faulthandler if asked for;
- a normal interpreter exit: ``sys.exit``'s status, flushed streams, atexit handlers.

Each run forks from the server, which never runs a command itself, so no run sees
another's state.  What differs from a cold start is what happens before ``main()``
(the imports), and the hash seed, drawn once for the server rather than once a
run.  Tests of the start itself, of hash-seed independence or of a run's
resources stay cold (``subprocess``).  tests/test_cli_signals.py runs some of its
cases both ways and compares them.
"""

from __future__ import annotations

import json
import os
import selectors
import signal
import socket
import subprocess
import sys
import tempfile
from pathlib import Path

_STREAMS = 3  # stdin, stdout, stderr


# -- the server (this file run as a script) ----------------------------------------------------


def _warm() -> None:
    """Import every module of the toolkit (not ``synthesis.__main__``, which runs a command)."""
    import gc
    import importlib
    import pkgutil
    import threading

    import synthesis

    for module in pkgutil.walk_packages(synthesis.__path__, "synthesis."):
        if module.name != "synthesis.__main__":
            importlib.import_module(module.name)
    assert threading.active_count() == 1, "an import started a thread: forking would copy a lock held by it"
    # out of the collector's reach: a run's collections (and its exit's) then walk only its own objects,
    # as a cold run's do, not the imported modules' hundreds of thousands
    gc.collect()
    gc.freeze()


def _serve(address: str) -> dict:
    """Fork a process for each request; return only in such a process, with its request.

    The server waits for each run (a pidfd tells when it has ended) and sends its
    status; so the runs' CPU time counts in the server's, which the test process waits for.
    """
    sys.path[0] = os.getcwd()  # as for -m: not this file's folder
    _warm()
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(address)
    listener.listen()
    events = selectors.DefaultSelector()
    events.register(listener, selectors.EVENT_READ)
    events.register(sys.stdin, selectors.EVENT_READ)  # end of file: the test process is done
    running = {}  # pidfd: (pid, the connection its status goes to)
    print("ready", flush=True)
    while True:
        for key, _ in events.select():
            if key.fileobj is sys.stdin:
                for pid, _ in running.values():
                    os.waitpid(pid, 0)
                raise SystemExit(0)
            if key.fileobj is listener:
                connection, _ = listener.accept()
                message, fds, _, _ = socket.recv_fds(connection, 1 << 20, _STREAMS)
                pid = os.fork()
                if pid == 0:
                    for fd, (_, other) in running.items():
                        os.close(fd)
                        other.close()
                    events.close()
                    listener.close()
                    connection.close()
                    request = json.loads(message)
                    _become(request, fds)
                    return request
                for fd in fds:
                    os.close(fd)
                connection.sendall(f"{pid}\n".encode())
                pidfd = os.pidfd_open(pid)
                running[pidfd] = (pid, connection)
                events.register(pidfd, selectors.EVENT_READ)
            else:
                events.unregister(key.fd)
                os.close(key.fd)
                pid, connection = running.pop(key.fd)
                _, status = os.waitpid(pid, 0)
                connection.sendall(f"{os.waitstatus_to_exitcode(status)}\n".encode())
                connection.close()


def _become(request: dict, fds: list[int]) -> None:
    """Turn this forked process into the one ``python -m synthesis`` would have started."""
    for target, fd in enumerate(fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(request["cwd"])
    os.environ.clear()
    os.environ.update(request["env"])
    signal.signal(signal.SIGINT, signal.default_int_handler)  # as the interpreter sets them at its start
    for s in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(s, signal.SIG_DFL)
    if request["faulthandler"]:
        import faulthandler

        faulthandler.enable()
    sys.path[0] = os.getcwd()  # -m puts the working folder first


def _run_command(request: dict) -> None:
    import runpy

    sys.argv = ["-m", *request["argv"]]  # runpy puts the module's file in argv[0]
    runpy.run_module("synthesis", run_name="__main__", alter_sys=True)


# -- the tests' side ---------------------------------------------------------------------------


class WarmRun:
    """One forked run: the parts of :class:`subprocess.Popen` that the tests use."""

    def __init__(self, connection: socket.socket, argv: list[str], streams: dict):
        self._connection = connection.makefile("r")
        self._socket = connection
        self.args = argv
        self.stdin, self.stdout, self.stderr = (streams.get(name) for name in ("stdin", "stdout", "stderr"))
        self.pid = int(self._connection.readline())
        self.returncode = None

    def send_signal(self, sig: int) -> None:
        if self.returncode is None:
            os.kill(self.pid, sig)

    def kill(self) -> None:
        self.send_signal(signal.SIGKILL)

    def wait(self, timeout: float | None = None) -> int:
        if self.returncode is None:
            self._socket.settimeout(timeout)
            try:
                line = self._connection.readline()
            except TimeoutError:
                raise subprocess.TimeoutExpired(self.args, timeout) from None
            self.returncode = int(line)
            self._connection.close()
            self._socket.close()
        return self.returncode


class WarmCLI:
    """A warm server for one test process; :meth:`start` and :meth:`run` fork runs from it."""

    def __init__(self):
        self._folder = tempfile.TemporaryDirectory(prefix="synthesis-warm-")
        self._address = os.path.join(self._folder.name, "socket")
        log = open(os.path.join(self._folder.name, "server.log"), "w")
        self._server = subprocess.Popen([sys.executable, __file__, self._address], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=log, text=True)
        log.close()
        if self._server.stdout.readline() != "ready\n":
            self._server.wait()
            raise RuntimeError(f"the warm server did not start:\n{Path(log.name).read_text()}")

    def close(self) -> None:
        self._server.stdin.close()  # the server ends at the end of its stdin
        self._server.wait(timeout=30)
        self._folder.cleanup()

    def start(self, argv: list[str], *, cwd: Path, env: dict | None = None, stdin=None, stdout=None,
              stderr=None, faulthandler: bool = False) -> WarmRun:
        """``python -m synthesis ARGV`` in ``cwd``; each stream is None (this process's), PIPE, DEVNULL or a file."""
        request = {"argv": list(argv), "cwd": str(cwd), "env": dict(os.environ if env is None else env),
                   "faulthandler": faulthandler}
        child_fds, streams, ours = [], {}, []
        for target, (name, how) in enumerate((("stdin", stdin), ("stdout", stdout), ("stderr", stderr))):
            if how is None:
                child_fds.append(target)
            elif how == subprocess.DEVNULL:
                child_fds.append(os.open(os.devnull, os.O_RDWR))
                ours.append(child_fds[-1])
            elif how == subprocess.PIPE:
                read, write = os.pipe()
                mine, theirs = (write, read) if name == "stdin" else (read, write)
                streams[name] = open(mine, "w" if name == "stdin" else "r")
                child_fds.append(theirs)
                ours.append(theirs)
            else:
                child_fds.append(how.fileno())
        connection = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            connection.connect(self._address)
            socket.send_fds(connection, [json.dumps(request).encode()], child_fds)
        finally:
            for fd in ours:  # the child holds its own copies: its end of file is its exit
                os.close(fd)
        return WarmRun(connection, argv, streams)

    def run(self, argv: list[str], *, cwd: Path, env: dict | None = None,
            timeout: float = 300) -> subprocess.CompletedProcess:
        """Run to the end: as ``subprocess.run(..., capture_output=True, text=True)``, stdin empty."""
        with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
            status = self.start(argv, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=out, stderr=err).wait(timeout)
            out.seek(0)
            err.seek(0)
            return subprocess.CompletedProcess(argv, status, out.read(), err.read())


if __name__ == "__main__":
    _run_command(_serve(sys.argv[1]))
