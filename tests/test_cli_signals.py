"""Every ``--out`` command under SIGTERM, SIGHUP and SIGINT, at named moments of its build.

Each run is a real process running ``python -m synthesis``, started with the
test hook ``SYNTHESIS_PAUSE_AT=STAGE`` (:func:`synthesis.files.checkpoint`): it
prints ``synthesis-pause: STAGE`` on stderr and waits on stdin there, so
the signal arrives at a known moment, not after a sleep.  Each time the
previous output (the tool's own earlier folder or file, or a user's folder
replaced with ``--force``) must be intact byte for byte, nothing else may
be left beside it, the exit status is 128 + the signal, and stderr holds
one line and no traceback.  Then a SIGKILLed run's leftovers are cleaned
(or put back) by the next run, which says so.

The runs are forked from a warm interpreter that has imported the toolkit
(tests/warm_cli.py): a cold start spent most of a run's CPU on imports, two
thirds of this file's.  Each is still its own process with its own pid, folder,
environment, standard streams and signal handlers, and it exits as a cold run
does.  test_a_warm_run_is_a_cold_run runs cases of each kind both ways and
compares their statuses, messages and files.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
from warm_cli import WarmCLI

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
MANIFEST = ".synthesis-manifest.json"
SIGNALS = [signal.SIGTERM, signal.SIGHUP, signal.SIGINT]
SHORT_MOVES = '{"cycles": 1, "move_time": 0.05, "dwell": 0.02}'
ONE_DOF = str(EXAMPLES / "one-dof.toml")

# A 1-DOF requirement (one pattern): the signal handling is the command's, whatever it builds,
# and a build to the "folder-built" stage costs 2 s of CPU instead of 2-DOF's 8.
REQUIREMENT_1DOF = """dof = 1
drives = 2

[requirements]
box = [10]
joint_speed = [1]

[motor]
max_speed = 50

[gears]
teeth = "10..40"
max_stages = 2
"""

# command, the stages a run passes through; {requirement} is a 1-DOF requirement file
FOLDERS = {
    "catalog": (["catalog", "--dof", "2", "--no-pdf", "--no-sketches", "--jobs", "2"],
                ["folder-started", "catalog-entry", "folder-built"]),
    "report": (["report", ONE_DOF, "--no-pdf"], ["folder-started", "folder-built"]),
    "design": (["design", "{requirement}", "--top", "1", "--jobs", "1", "--no-pdf"], ["folder-built"]),
}
FILES = {
    "enumerate": ["enumerate", "--dof", "3"],
    "check": ["check", "--pattern", "[[1,1,0],[1,0,1]]"],
    "mechanism": ["mechanism", "g2s-2", "--format", "json"],
    "statics": ["statics", "--matrix", "[[1,-1,0],[1,0,-1]]", "--torque", "[1,1]"],
    "domain": ["domain", "--matrix", "[[1,-1,0],[1,0,-1]]", "--limits", "[1,2,3]"],
    "size": ["size", "--matrix", "[[1,-1,0],[1,0,-1]]", "--box", "[1,1]"],
    "gears": ["gears", "--pattern", "g2s-2", "--target", "[[40.96,40.96,0],[5.12,0,-24]]"],
    # the 1-DOF train under one controller: the write is the command's, whatever it simulated (1.8 s of CPU, not 3.6)
    "simulate": ["simulate", ONE_DOF, "--controller", "redundant", "--trajectory", SHORT_MOVES, "--format", "json"],
}
SLOW = {"report", "design", "simulate", "gears", "size", "mechanism"}


@pytest.fixture(scope="module")
def warm():
    cli = WarmCLI()
    yield cli
    cli.close()


def digest(root: Path) -> dict:
    """Every file under ``root`` (or ``root`` itself) by relative path, with its bytes."""
    if root.is_file():
        return {".": root.read_bytes()}
    return {p.relative_to(root).as_posix(): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def earlier_output(target: Path, folder: bool, users: bool) -> None:
    """An earlier output at ``target``: the tool's own (a manifest lists its files) or a user's folder."""
    if not folder:
        target.write_text("an earlier result\n")
        return
    (target / "sub").mkdir(parents=True)
    (target / "notes.txt").write_text("mine\n")
    (target / "sub" / "data.csv").write_bytes(b"1,2\n")
    if not users:
        (target / MANIFEST).write_text(json.dumps({"tool": "synthesis", "files": ["notes.txt", "sub/data.csv"]}))


def signalled_run(argv: list[str], stage: str, sig: int, cwd: Path, warm: WarmCLI | None) -> tuple[int, list[str]]:
    """Run ``synthesis ARGV`` until it pauses at ``stage``, send ``sig``; its status and stderr lines.

    The run is forked from ``warm``; with None, it is a cold ``python -m synthesis``.
    """
    env = dict(os.environ, SYNTHESIS_PAUSE_AT=stage, COLUMNS="200")
    # faulthandler: a run still alive 120 s after the signal is aborted, and its threads' stacks
    # are the failure's message
    streams = {"cwd": cwd, "env": env, "stdin": subprocess.PIPE, "stdout": subprocess.DEVNULL,
               "stderr": subprocess.PIPE}
    if warm is None:
        proc = subprocess.Popen([sys.executable, "-X", "faulthandler", "-m", "synthesis", *argv], text=True, **streams)
    else:
        proc = warm.start(argv, faulthandler=True, **streams)
    try:
        said = []
        while True:
            line = proc.stderr.readline()
            assert line, f"the run ended before {stage}: {''.join(said)}"
            if line == f"synthesis-pause: {stage}\n":
                break
            said.append(line)
        proc.send_signal(sig)
        try:
            status = proc.wait(timeout=120)
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGABRT)
            proc.wait()
            pytest.fail(f"still running 120 s after {signal.Signals(sig).name} at {stage}:\n{proc.stderr.read()}")
        rest = proc.stderr.read().splitlines()
    finally:
        proc.kill()
        proc.wait()
    return status, rest


def check_untouched(tmp_path: Path, target: Path, before: dict, status: int, said: list[str], sig: int,
                    resumable: bool = False) -> None:
    """The earlier output intact, no temporary beside it; a catalog build may leave its resumable
    shard folder ``.NAME.shards/`` (its plan inside), which ``--resume`` finishes (issue 22)."""
    assert status == 128 + sig
    name = signal.Signals(sig).name
    assert said == (["synthesis: interrupted"] if sig == signal.SIGINT else [f"synthesis: terminated by {name}"])
    assert digest(target) == before
    left = sorted(p.name for p in tmp_path.iterdir())
    shards = f".{target.name}.shards"
    if resumable and shards in left:
        assert (tmp_path / shards / "plan.json").is_file()
        left.remove(shards)
    assert left == [target.name]  # no temporary beside it


FOLDER_CASES = [
    pytest.param(command, stage, sig, users, id=f"{command}-{'force-' if users else ''}{stage}-{signal.Signals(sig).name}",
                 marks=[pytest.mark.slow] if command in SLOW else [])
    for command, (_, stages) in FOLDERS.items()
    for users in (False, True)
    for stage in (["folder-set-aside"] if users else []) + stages
    for sig in SIGNALS
]


def folder_run(tmp_path_factory, home: Path, command: str, stage: str, sig: int, users: bool,
               warm: WarmCLI | None) -> tuple[Path, dict, int, list[str]]:
    """An earlier folder ``home/out``, then ``synthesis COMMAND --out home/out`` signalled at ``stage``."""
    requirement = tmp_path_factory.mktemp("requirement") / "requirement-1dof.toml"  # not beside the output
    requirement.write_text(REQUIREMENT_1DOF)
    target = home / "out"
    earlier_output(target, folder=True, users=users)
    before = digest(target)
    argv = [a.format(requirement=requirement) for a in FOLDERS[command][0]]
    argv += ["--out", str(target)] + (["--force"] if users else [])
    return (target, before, *signalled_run(argv, stage, sig, home, warm))


def file_run(home: Path, command: str, sig: int, warm: WarmCLI | None) -> tuple[Path, dict, int, list[str]]:
    """An earlier file ``home/out.txt``, then ``synthesis COMMAND --out home/out.txt`` signalled as it writes."""
    target = home / "out.txt"
    earlier_output(target, folder=False, users=False)
    before = digest(target)
    return (target, before, *signalled_run(FILES[command] + ["--out", str(target)], "file-written", sig, home, warm))


@pytest.mark.parametrize("command, stage, sig, users", FOLDER_CASES)
@pytest.mark.slow
def test_a_signalled_folder_build_leaves_the_earlier_folder(tmp_path_factory, tmp_path, warm, command, stage, sig,
                                                            users):
    target, before, status, said = folder_run(tmp_path_factory, tmp_path, command, stage, sig, users, warm)
    check_untouched(tmp_path, target, before, status, said, sig, resumable=command == "catalog")


FILE_CASES = [
    pytest.param(command, sig, id=f"{command}-{signal.Signals(sig).name}",
                 marks=[pytest.mark.slow] if command in SLOW else [])
    for command in FILES for sig in SIGNALS
]


@pytest.mark.parametrize("command, sig", FILE_CASES)
@pytest.mark.slow
def test_a_signalled_file_write_leaves_the_earlier_file(tmp_path, warm, command, sig):
    target, before, status, said = file_run(tmp_path, command, sig, warm)
    check_untouched(tmp_path, target, before, status, said, sig)


@pytest.mark.parametrize("command, stage, sig, users", [
    ("design", "folder-built", signal.SIGTERM, False),
    ("catalog", "catalog-entry", signal.SIGINT, True),
    ("report", "folder-set-aside", signal.SIGHUP, True),
    ("simulate", "file-written", signal.SIGINT, False),
    ("statics", "file-written", signal.SIGHUP, False),
])
@pytest.mark.slow
def test_a_warm_run_is_a_cold_run(tmp_path_factory, warm, command, stage, sig, users):
    """The same signalled case as a cold ``python -m synthesis`` and forked warm: the same status, messages and files.

    Would catch: a warm run unlike a cold start (a signal handler, a stream or the exit
    left as the server had them), which would make the cases above test the harness, not the CLI.
    """
    seen = []
    for cli in (None, warm):
        home = tmp_path_factory.mktemp("cold" if cli is None else "warm")
        if stage == "file-written":
            target, before, status, said = file_run(home, command, sig, cli)
        else:
            target, before, status, said = folder_run(tmp_path_factory, home, command, stage, sig, users, cli)
        check_untouched(home, target, before, status, said, sig, resumable=command == "catalog")
        seen.append((status, said, digest(target), sorted(p.name for p in home.iterdir())))
    assert seen[0] == seen[1]


@pytest.mark.parametrize("argv, code", [(["--help"], 0), (["mechanism", "g2s-2", "--format", "json"], 0),
                                        (["statics", "--matrix", "[[1, 1], [1]]", "--torque", "[1, 1]"], 2)])
def test_a_warm_run_prints_what_a_cold_run_prints(tmp_path, warm, argv, code):
    """Cold and warm runs to the end: the same status, stdout and stderr (the last, one line of bad input)."""
    cold = subprocess.run([sys.executable, "-m", "synthesis", *argv], capture_output=True, text=True, cwd=tmp_path)
    hot = warm.run(argv, cwd=tmp_path)
    assert (hot.returncode, hot.stdout, hot.stderr) == (cold.returncode, cold.stdout, cold.stderr)
    assert cold.returncode == code and (cold.stdout if code == 0 else cold.stderr.count("\n") == 1)


@pytest.mark.slow
def test_an_exception_puts_a_forced_folder_back(tmp_path, warm):
    # not a signal: a build that fails midway (a user's template with a syntax error) restores the folder
    target, mine = tmp_path / "out", tmp_path / "templates"
    earlier_output(target, folder=True, users=True)
    mine.mkdir()
    (mine / "catalog.md").write_text("<< broken\n")  # the delimiters are << >>
    before = digest(target)
    run = warm.run([*FOLDERS["catalog"][0], "--out", str(target), "--force", "--templates", str(mine)], cwd=tmp_path)
    assert run.returncode != 0
    left = sorted(p.name for p in tmp_path.iterdir())
    assert digest(target) == before and left in (["out", "templates"], [".out.shards", "out", "templates"])
    if ".out.shards" in left:  # the finished shards are kept for --resume (issue 22)
        assert (tmp_path / ".out.shards" / "plan.json").is_file()


@pytest.mark.parametrize("stage", ["folder-set-aside", "catalog-entry", "folder-built"])
@pytest.mark.slow
def test_the_next_run_cleans_what_a_killed_run_left(tmp_path, warm, stage):
    # SIGKILL: no clean-up can run; the next run puts the user's folder back (or removes the temporary) and says so
    target = tmp_path / "out"
    earlier_output(target, folder=True, users=True)
    before = digest(target)
    argv = FOLDERS["catalog"][0] + ["--out", str(target), "--force"]
    status, _ = signalled_run(argv, stage, signal.SIGKILL, tmp_path, warm)
    assert status == -signal.SIGKILL
    left = sorted(p.name for p in tmp_path.iterdir())
    assert "out" not in left and any(name.startswith(".out.") and name.endswith(".aside") for name in left)
    # the store branch's resumable shards are named distinctly and must survive the clean-up
    (tmp_path / ".out.shards").mkdir(exist_ok=True)  # a killed build at these stages has left it already
    (tmp_path / ".out.shards" / "0.json").write_text("{}")
    left = sorted(p.name for p in tmp_path.iterdir())
    run = warm.run(["enumerate", "--dof", "2", "--count"], cwd=tmp_path)
    assert run.returncode == 0 and sorted(p.name for p in tmp_path.iterdir()) == left  # only a run writing out cleans
    run = warm.run([*FOLDERS["catalog"][0], "--out", str(target)], cwd=tmp_path)
    said = run.stderr.splitlines()
    # the user's folder was set aside: it is put back (and then refused without --force), the temporaries removed
    assert run.returncode == 2 and "not a folder synthesis wrote" in said[-1]
    assert said[:-1] and all(line.startswith("synthesis: ") and "left by an interrupted run" in line for line in said[:-1])
    assert any(line.startswith(f"synthesis: restored {target} from ") for line in said)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.shards", "out"]
    assert digest(target) == before


def finalised_signal() -> tuple[int, list[str]]:
    """SIGINT sent and handled inside a finaliser (``__del__``) in a handling_signals block: signum, how far it got."""
    from synthesis.files import Terminated, handling_signals

    class Finalised:
        def __del__(self):
            os.kill(os.getpid(), signal.SIGINT)
            end = time.monotonic() + 0.05
            while time.monotonic() < end:  # the handler runs here, inside the finaliser
                pass

    reached = []
    with pytest.raises(Terminated) as stop:
        with handling_signals():
            Finalised()  # no reference kept: __del__ runs at once
            reached.append("after the finaliser")
            end = time.monotonic() + 5
            while time.monotonic() < end:
                pass
    return stop.value.signum, reached


def test_a_signal_whose_exception_a_finaliser_drops_still_ends_the_run():
    """A signal whose handler runs inside a finaliser (``__del__``): Python drops the exception there.

    Here __del__ sends SIGINT to this process and runs on, so the handler raises inside it and
    Python only reports the exception to sys.unraisablehook.  The run must still end with
    Terminated (the handler is put back and the signal sent again).  Would catch: the signal lost
    and the run going on to the end with status 0, as a 3-DOF catalog build did once in CI
    (tests/test_store.py's interrupted build exited 0 after its SIGINT).
    """
    assert finalised_signal() == (signal.SIGINT, ["after the finaliser"])


def test_a_resent_signal_that_arrives_while_the_hook_still_runs_is_sent_again(monkeypatch):
    """As above, with the main thread held up in the hook after it has started the resending thread.

    Would catch: one resend, 10 ms later, that arrives while the hook still runs (on a busy
    machine, the main thread descheduled in Thread.start) and is dropped in turn, so that the
    signal is lost: the test above failed so once in 15 runs beside four busy processes.
    """
    start = threading.Thread.start

    def held_up(thread):
        start(thread)
        time.sleep(0.05)  # the handler runs in this sleep, inside the hook

    monkeypatch.setattr(threading.Thread, "start", held_up)
    assert finalised_signal() == (signal.SIGINT, ["after the finaliser"])
