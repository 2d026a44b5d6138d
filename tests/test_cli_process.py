"""The command line as a process: closed and broken pipes, size limits under a memory cap, imports.

* A closed stdout (``>&-``) ends with one line and status 1; a broken one
  (``| head -1``) quietly with status 141 (128 + SIGPIPE); a closed stderr
  changes nothing but the messages; never a traceback.
* Every input that sets the size of the work is refused in one line, status 2,
  before any large allocation: the child runs under ``RLIMIT_AS``.

What each command imports is checked in ``tests/test_architecture.py``.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ARM = str(ROOT / "examples" / "experimental-arm.toml")
PYTHON = [sys.executable, "-m", "synthesis"]

COMMANDS = {
    "version": ["--version"],
    "help": ["--help"],
    "enumerate": ["enumerate", "--dof", "4"],
    "enumerate-json": ["enumerate", "--dof", "4", "--format", "json"],
    "check": ["check", "--pattern", "[[1,1,0],[1,0,1]]"],
    "mechanism": ["mechanism", "g2s-2"],
    "statics": ["statics", "--matrix", "[[1,-1,0],[1,0,-1]]", "--torque", "[1,1]"],
    "domain": ["domain", "--matrix", "[[1,-1,0],[1,0,-1]]"],
    "size": ["size", "--matrix", "[[1,-1,0],[1,0,-1]]", "--box", "[1,1]"],
    "gears": ["gears", "--pattern", "g2s-2", "--target", "[[40.96,40.96,0],[5.12,0,-24]]", "--limit", "2"],
    "catalog-help": ["catalog", "--help"],
}


def shell(command: str, timeout: int = 300) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", "-c", command], capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def quoted(argv: list[str]) -> str:
    return " ".join("'" + a.replace("'", "'\\''") + "'" for a in [*PYTHON, *argv])


@pytest.mark.parametrize("name", COMMANDS)
@pytest.mark.slow
def test_a_closed_stdout_is_one_line_and_status_1(name):
    run = shell(f"{quoted(COMMANDS[name])} >&-")
    assert "Traceback" not in run.stderr
    if name in ("help", "version", "catalog-help"):  # argparse writes nothing it cannot: status 0
        assert run.returncode == 0
    else:
        assert (run.returncode, run.stderr) == (1, "synthesis: error: standard output is closed\n")


@pytest.mark.parametrize("name", COMMANDS)
@pytest.mark.slow
def test_a_broken_stdout_ends_quietly_with_141(name):
    # `| head -c 1` closes the pipe after a byte; bash reports the writer's status in PIPESTATUS
    run = shell(f"{quoted(COMMANDS[name])} 2>err.$$ | head -c 1 >/dev/null; s=${{PIPESTATUS[0]}}; cat err.$$ >&2; "
                f"rm -f err.$$; exit $s")
    assert "Traceback" not in run.stderr and "Exception ignored" not in run.stderr, run.stderr
    assert run.returncode in (0, 141)  # 0 when the whole output fitted in the pipe before head left


def test_a_long_output_into_a_broken_pipe_is_141():
    run = shell(f"{quoted(['enumerate', '--dof', '5'])} 2>err.$$ | head -1 >/dev/null; s=${{PIPESTATUS[0]}}; "
                f"cat err.$$ >&2; rm -f err.$$; exit $s")
    assert (run.returncode, run.stderr) == (141, "")


@pytest.mark.parametrize("name", ["enumerate", "statics", "check"])
@pytest.mark.slow
def test_a_closed_stderr_changes_only_the_messages(name):
    run = shell(f"{quoted(COMMANDS[name])} 2>&-")
    assert run.returncode == 0 and run.stdout and "Traceback" not in run.stdout


@pytest.mark.slow
def test_bad_input_with_a_closed_or_broken_stderr_is_status_2_and_nothing_on_stdout():
    # once, not for each command above: the runs are the same whatever the command of the first one
    bad = shell(f"{quoted(['statics', '--matrix', '[[1]]'])} 2>&-")
    assert bad.returncode == 2 and bad.stdout == ""  # the error line is lost with stderr, not sent to stdout
    broken = shell(f"{quoted(['statics', '--matrix', '[[1]]'])} 2> >(head -c 0)")
    assert broken.returncode == 2 and "Traceback" not in broken.stdout


# -- limits under a memory cap ---------------------------------------------------------------------

CAP = 1 << 30  # 1 GiB of address space: plenty for the imports, far too little for the absurd sizes


def capped():
    resource.setrlimit(resource.RLIMIT_AS, (CAP, CAP))


WIDE = json.dumps([[1, 2] * 150, [3, -1] * 150])  # 2 x 300
LIMITS = [
    (["simulate", ARM, "--trajectory", '{"cycles": 1000000000}'], "at most 1000 cycles are simulated"),
    (["simulate", ARM, "--trajectory", '{"cycles": 900, "dwell": 100}'], "at most 300 s are simulated"),
    (["statics", "--matrix", WIDE], "statics takes at most 12 rows and 40 columns"),
    (["domain", "--matrix", WIDE], "give numeric --limits"),
    (["domain", "--matrix", json.dumps([[1] * 30, [0] * 29 + [1], [1] + [0] * 29])], "2^k corners"),
    (["size", "--matrix", WIDE, "--box", "[1, 1]"], "size takes at most"),
    (["statics", "--matrix", json.dumps([[1] * 14] * 13)], "at most 12 rows"),
    (["enumerate", "--dof", "400", "--count"], "families to count"),
]


@pytest.mark.parametrize("argv, says", LIMITS, ids=[" ".join(a[:2]) + f" {i}" for i, (a, _) in enumerate(LIMITS)])
@pytest.mark.slow
def test_a_size_beyond_its_limit_is_one_line_under_a_memory_cap(argv, says):
    run = subprocess.run(PYTHON + argv, capture_output=True, text=True, timeout=300, preexec_fn=capped, cwd=ROOT)
    assert run.returncode == 2 and len(run.stderr.splitlines()) == 1 and says in run.stderr, run.stderr


def test_the_memory_cap_lets_a_real_run_through():
    # the cap is not what refuses: a small domain under the same cap answers
    run = subprocess.run(PYTHON + ["domain", "--matrix", "[[1,-1,0],[1,0,-1]]", "--limits", "[1,2,3]"],
                         capture_output=True, text=True, timeout=300, preexec_fn=capped, cwd=ROOT)
    assert run.returncode == 0 and "vertices (6)" in run.stdout


@pytest.mark.slow
def test_a_2_by_300_domain_with_limits_answers():
    # a zonotope of 300 generators: its vertices come from the edges (O(k^2)), not the 2^300 corners
    limits = json.dumps([1 + j % 5 for j in range(300)])
    run = subprocess.run(PYTHON + ["domain", "--matrix", WIDE, "--limits", limits, "--format", "json"],
                         capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    # two column directions, (1, 3) and (2, -1): a parallelogram of 2 facet pairs and 4 vertices
    assert len(data["vertices"]) == 4 and len(data["inequalities"]) == 2
