"""Every ``--out`` command under SIGTERM, SIGHUP and SIGINT, at named moments of its build.

Each run is a real process (``python -m synthesis``) started with the test
hook ``SYNTHESIS_PAUSE_AT=STAGE`` (:func:`synthesis.files.checkpoint`): it
prints ``synthesis-pause: STAGE`` on stderr and waits on stdin there, so
the signal arrives at a known moment, not after a sleep.  Each time the
previous output (the tool's own earlier folder or file, or a user's folder
replaced with ``--force``) must be intact byte for byte, nothing else may
be left beside it, the exit status is 128 + the signal, and stderr holds
one line and no traceback.  Then a SIGKILLed run's leftovers are cleaned
(or put back) by the next run, which says so.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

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


def signalled_run(argv: list[str], stage: str, sig: int, cwd: Path) -> tuple[int, list[str]]:
    """Run ``synthesis ARGV`` until it pauses at ``stage``, send ``sig``; its status and stderr lines."""
    env = dict(os.environ, SYNTHESIS_PAUSE_AT=stage, COLUMNS="200")
    # -X faulthandler: a run still alive 120 s after the signal is aborted, and its threads' stacks
    # are the failure's message
    proc = subprocess.Popen([sys.executable, "-X", "faulthandler", "-m", "synthesis", *argv], cwd=cwd, env=env,
                            text=True, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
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


@pytest.mark.parametrize("command, stage, sig, users", FOLDER_CASES)
@pytest.mark.slow
def test_a_signalled_folder_build_leaves_the_earlier_folder(tmp_path_factory, tmp_path, command, stage, sig, users):
    requirement = tmp_path_factory.mktemp("requirement") / "requirement-1dof.toml"  # not beside the output
    requirement.write_text(REQUIREMENT_1DOF)
    target = tmp_path / "out"
    earlier_output(target, folder=True, users=users)
    before = digest(target)
    argv = [a.format(requirement=requirement) for a in FOLDERS[command][0]]
    argv += ["--out", str(target)] + (["--force"] if users else [])
    status, said = signalled_run(argv, stage, sig, tmp_path)
    check_untouched(tmp_path, target, before, status, said, sig, resumable=command == "catalog")


FILE_CASES = [
    pytest.param(command, sig, id=f"{command}-{signal.Signals(sig).name}",
                 marks=[pytest.mark.slow] if command in SLOW else [])
    for command in FILES for sig in SIGNALS
]


@pytest.mark.parametrize("command, sig", FILE_CASES)
@pytest.mark.slow
def test_a_signalled_file_write_leaves_the_earlier_file(tmp_path, command, sig):
    target = tmp_path / "out.txt"
    earlier_output(target, folder=False, users=False)
    before = digest(target)
    status, said = signalled_run(FILES[command] + ["--out", str(target)], "file-written", sig, tmp_path)
    check_untouched(tmp_path, target, before, status, said, sig)


@pytest.mark.slow
def test_an_exception_puts_a_forced_folder_back(tmp_path):
    # not a signal: a build that fails midway (a user's template with a syntax error) restores the folder
    target, mine = tmp_path / "out", tmp_path / "templates"
    earlier_output(target, folder=True, users=True)
    mine.mkdir()
    (mine / "catalog.md").write_text("<< broken\n")  # the delimiters are << >>
    before = digest(target)
    run = subprocess.run([sys.executable, "-m", "synthesis", *FOLDERS["catalog"][0], "--out", str(target), "--force",
                          "--templates", str(mine)], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode != 0
    left = sorted(p.name for p in tmp_path.iterdir())
    assert digest(target) == before and left in (["out", "templates"], [".out.shards", "out", "templates"])
    if ".out.shards" in left:  # the finished shards are kept for --resume (issue 22)
        assert (tmp_path / ".out.shards" / "plan.json").is_file()


@pytest.mark.parametrize("stage", ["folder-set-aside", "catalog-entry", "folder-built"])
@pytest.mark.slow
def test_the_next_run_cleans_what_a_killed_run_left(tmp_path, stage):
    # SIGKILL: no clean-up can run; the next run puts the user's folder back (or removes the temporary) and says so
    target = tmp_path / "out"
    earlier_output(target, folder=True, users=True)
    before = digest(target)
    argv = FOLDERS["catalog"][0] + ["--out", str(target), "--force"]
    status, _ = signalled_run(argv, stage, signal.SIGKILL, tmp_path)
    assert status == -signal.SIGKILL
    left = sorted(p.name for p in tmp_path.iterdir())
    assert "out" not in left and any(name.startswith(".out.") and name.endswith(".aside") for name in left)
    # the store branch's resumable shards are named distinctly and must survive the clean-up
    (tmp_path / ".out.shards").mkdir(exist_ok=True)  # a killed build at these stages has left it already
    (tmp_path / ".out.shards" / "0.json").write_text("{}")
    left = sorted(p.name for p in tmp_path.iterdir())
    run = subprocess.run([sys.executable, "-m", "synthesis", "enumerate", "--dof", "2", "--count"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0 and sorted(p.name for p in tmp_path.iterdir()) == left  # only a run writing out cleans
    run = subprocess.run([sys.executable, "-m", "synthesis", *FOLDERS["catalog"][0], "--out", str(target)],
                         capture_output=True, text=True, cwd=tmp_path)
    said = run.stderr.splitlines()
    # the user's folder was set aside: it is put back (and then refused without --force), the temporaries removed
    assert run.returncode == 2 and "not a folder synthesis wrote" in said[-1]
    assert said[:-1] and all(line.startswith("synthesis: ") and "left by an interrupted run" in line for line in said[:-1])
    assert any(line.startswith(f"synthesis: restored {target} from ") for line in said)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".out.shards", "out"]
    assert digest(target) == before


def test_a_signal_whose_exception_a_finaliser_drops_still_ends_the_run():
    """A signal whose handler runs inside a finaliser (``__del__``): Python drops the exception there.

    Here __del__ sends SIGINT to this process and runs on, so the handler raises inside it and
    Python only reports the exception to sys.unraisablehook.  The run must still end with
    Terminated (the handler is put back and the signal sent again).  Would catch: the signal lost
    and the run going on to the end with status 0, as a 3-DOF catalog build did once in CI
    (tests/test_store.py's interrupted build exited 0 after its SIGINT).
    """
    import time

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
    assert stop.value.signum == signal.SIGINT and reached == ["after the finaliser"]
