"""CPU of ``python -m synthesis`` runs started cold and forked warm (tests/warm_cli.py), with their outputs compared.

Run ``python benchmarks/bench_warm_cli.py [--repeat 3]``.  Each command of
tests/test_cli_signals.py's kinds (a file command, a report, a 1-DOF design
and a 2-DOF catalog folder) runs ``--repeat`` times cold, then as many times
forked from one warm server; the warm figure includes the server's start (its
imports) and exit.  The CPU is that of the processes waited for (user + sys,
``RUSAGE_CHILDREN``): the server waits for each warm run, and this script for
the server.  Every warm run must print and write what its cold run did (stdout,
stderr, status, the folder's files), or the script exits 1.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_cli_signals import REQUIREMENT_1DOF  # noqa: E402  (the signal tests' 1-DOF requirement)
from warm_cli import WarmCLI  # noqa: E402


COMMANDS = [
    ["statics", "--matrix", "[[1,-1,0],[1,0,-1]]", "--torque", "[1,1]", "--format", "json"],
    ["report", str(ROOT / "examples" / "one-dof.toml"), "--no-pdf", "--out", "{out}"],
    ["design", "{requirement}", "--top", "1", "--jobs", "1", "--no-pdf", "--out", "{out}"],
    ["catalog", "--dof", "2", "--no-pdf", "--no-sketches", "--jobs", "2", "--out", "{out}"],
]


def cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def outcome(run: subprocess.CompletedProcess, home: Path) -> tuple:
    """Status, stdout, stderr and the files written, with the run's own folder named HOME in them.

    A DuckDB file is compared by name only: its bytes differ between any two runs, cold or warm
    (tests/test_store.py compares its rows).
    """
    out = home / "out"
    written = {p.relative_to(out).as_posix(): b"" if p.suffix == ".duckdb" else
               p.read_bytes().replace(bytes(home), b"HOME") for p in sorted(out.rglob("*")) if p.is_file()}
    return run.returncode, run.stdout.replace(str(home), "HOME"), run.stderr.replace(str(home), "HOME"), written


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as scratch:
        requirement = Path(scratch) / "requirement-1dof.toml"
        requirement.write_text(REQUIREMENT_1DOF)

        def argv_in(command: list[str], home: Path) -> list[str]:
            return [a.format(out=home / "out", requirement=requirement) for a in command]

        before = cpu()
        cold = []
        for command in COMMANDS * args.repeat:
            home = Path(tempfile.mkdtemp(dir=scratch))
            run = subprocess.run([sys.executable, "-m", "synthesis", *argv_in(command, home)], capture_output=True,
                                 text=True, cwd=home)
            cold.append(outcome(run, home))
        cold_cpu = cpu() - before
        before = cpu()
        server = WarmCLI()
        warm = []
        for command in COMMANDS * args.repeat:
            home = Path(tempfile.mkdtemp(dir=scratch))
            warm.append(outcome(server.run(argv_in(command, home), cwd=home), home))
        server.close()
        warm_cpu = cpu() - before
    runs = len(COMMANDS) * args.repeat
    print(f"{runs} runs ({', '.join(c[0] for c in COMMANDS)}, {args.repeat} times each)")
    print(f"cold: {cold_cpu:.2f} s CPU; warm, server included: {warm_cpu:.2f} s CPU; ratio {warm_cpu / cold_cpu:.2f}")
    differ = [COMMANDS[i % len(COMMANDS)][0] for i, (c, w) in enumerate(zip(cold, warm)) if c != w]
    print(f"outputs and files: {'identical' if not differ else 'DIFFERENT for ' + ', '.join(differ)}")
    if differ:
        sys.exit(1)


if __name__ == "__main__":
    main()
