"""The README and the documentation pages: printed outputs are the tool's, links resolve.

Every ``$ synthesis ...`` line of a ``console`` block that shows output, in
README.md or in a page under docs/, is run, and its output must match what
the page prints (doctest's ELLIPSIS and NORMALIZE_WHITESPACE rules: a ``...``
stands for any text, and a line the page wraps may be one line of the tool's).

A command shown without output (a usage line, a file written with ``--out``,
a pipe) is not run, nor is one that writes into the repository (``catalog``
other than ``catalog query``, ``report``).  The pages' ``python`` blocks are
doctests already (``--doctest-glob`` in pyproject.toml).

The README is the front door: short, with the two commands CI runs, and every
relative link in it and in the pages names a file (and a heading) that exists.
"""

from __future__ import annotations

import contextlib
import doctest
import functools
import io
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from synthesis.cli import main

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
DOCS = ROOT / "docs"
#: The Markdown pages: the README and every page of the site (not the build, not the generated API pages).
PAGES = [README] + sorted(p for p in DOCS.rglob("*.md") if not {"_build", "generated"} & set(p.parts))


def console_examples(text: str) -> list[tuple[int, str, str]]:
    """(line number, command, printed output) for each command with output in a console block.

    >>> console_examples("```console\\n$ synthesis a \\\\\\n  --b\\nout\\n$ synthesis c\\n```\\n")
    [(2, 'synthesis a --b', 'out\\n')]
    """
    examples = []
    for block in re.finditer(r"^```console\n(.*?)^```", text, re.S | re.M):
        first = text.count("\n", 0, block.start(1)) + 1
        lines = block.group(1).splitlines()
        i = 0
        while i < len(lines):
            if not lines[i].startswith("$ "):
                i += 1
                continue
            start, command = i, lines[i][2:]
            while command.endswith("\\"):
                i += 1
                command = command[:-1].rstrip() + " " + lines[i].strip()
            i += 1
            out = []
            while i < len(lines) and not lines[i].startswith("$ "):
                out.append(lines[i])
                i += 1
            if out:
                examples.append((first + start, command, "\n".join(out) + "\n"))
    return examples


def writes_into_the_repository(command: str) -> bool:
    """Whether a shown command writes into the checkout (a catalog or report folder, a browser page).

    >>> [writes_into_the_repository(c) for c in ("synthesis report s.toml --out r", "synthesis catalog query c",
    ...                                          "synthesis catalog browse c", "synthesis size --box '[1]'")]
    [True, False, True, False]
    """
    argv = shlex.split(command)
    return argv[1] == "report" or (argv[1] == "catalog" and argv[2:3] != ["query"])


def _name(page: Path) -> str:
    return str(page.relative_to(ROOT))


EXAMPLES = [(_name(page), line, command, want) for page in PAGES
            for line, command, want in console_examples(page.read_text(encoding="utf-8"))
            if not writes_into_the_repository(command)]


def test_the_pages_show_outputs():
    shown = {page for page, *_ in EXAMPLES}
    assert "README.md" in shown and "docs/guides/simulation.md" in shown
    assert len([e for e in EXAMPLES if e[0] == "README.md"]) >= 6
    assert len(EXAMPLES) >= 15


@functools.cache
def printed(argv: tuple[str, ...]) -> str:
    """What ``synthesis ARGV`` prints on stdout, run from the checkout's root.

    In-process (the pages show what a command prints, not how a process ends; the
    process is tests/test_cli_process.py's) and once per command: README.md and a
    guide that show the same command read one run.
    """
    out = io.StringIO()
    with contextlib.chdir(ROOT), contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        try:
            main(list(argv))
        except SystemExit:  # argparse: a usage error prints on stderr; the comparison shows what stdout had
            pass
    return out.getvalue()


@pytest.mark.parametrize("page, line, command, want", EXAMPLES, ids=[f"{e[0]}:{e[1]}" for e in EXAMPLES])
@pytest.mark.slow
def test_a_printed_output_is_the_tools(page, line, command, want):
    argv = shlex.split(command)
    assert argv[0] == "synthesis" and not {"|", ">", "--out"} & set(argv), f"{page} line {line}: not a plain command"
    stdout = printed(tuple(argv[1:]))
    checker = doctest.OutputChecker()
    same = checker.check_output(want, stdout, doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    if argv[1] == "simulate":
        same = same or numbers_agree(want, stdout, rel=SIMULATE_REL)
    assert same, f"{page} line {line}: `{command}` prints\n{stdout}\nnot\n{want}"


NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")
# A simulated conventional drive loses contact and strikes its teeth: the impacts amplify the last
# bits of floating point, which differ between CPUs (numpy's SIMD kernels), to the 4th digit
# (0.000369727 here, 0.000369801 on an AMD EPYC). Its printed numbers are compared to 1 %.
SIMULATE_REL = 1e-2


def numbers_agree(want: str, got: str, rel: float) -> bool:
    """The same text around the numbers, and each number within ``rel`` of the one shown.

    >>> numbers_agree("error [0.000369727, 54] rad", "error [0.000369801, 54] rad", 1e-2)
    True
    >>> numbers_agree("error [0.00037, 54] rad", "error [0.00037, 55] rad", 1e-3)
    False
    >>> numbers_agree("error 1 rad", "error 1 m", 1e-2)
    False
    """
    if NUMBER.sub("#", " ".join(want.split())) != NUMBER.sub("#", " ".join(got.split())):
        return False
    return all(abs(float(a) - float(b)) <= rel * max(abs(float(a)), abs(float(b)))
               for a, b in zip(NUMBER.findall(want), NUMBER.findall(got)))


def test_the_readme_is_a_front_door():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 220
    # the two commands, exactly; CI runs the second one
    assert ("```sh\nbash scripts/main.sh    # set up, then build the catalogs and the example report under catalogs/\n"
            "bash scripts/test.sh    # set up, then run the tests\n```\n") in text
    assert "exec bash scripts/test.sh" in (ROOT / ".ci" / "run").read_text()
    # a picture of what the toolkit draws, committed
    pictures = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert pictures and all((ROOT / p).is_file() and p.endswith((".svg", ".png")) for p in pictures)
    # a line of the tour for every command, and a link into the site for every guide
    usage = subprocess.run([sys.executable, "-m", "synthesis", "--help"], capture_output=True, text=True).stdout
    commands = re.findall(r"^    ([a-z]+)\b", usage.split("COMMAND\n", 1)[1], re.M)
    assert len(commands) >= 12 and [c for c in commands if f"`{c}`" not in text] == []
    for guide in (DOCS / "guides").glob("*.md"):
        assert f"](docs/guides/{guide.name}" in text, guide.name


def _slug(heading: str) -> str:
    """The anchor of a Markdown heading, as GitHub and MyST (``myst_heading_anchors``) write it.

    >>> _slug("The atlas of derived mechanisms (`synthesis atlas`)")
    'the-atlas-of-derived-mechanisms-synthesis-atlas'
    """
    return re.sub(r"\s", "-", re.sub(r"[^\w\s-]", "", heading.strip().lower()))


def _anchors(page: Path) -> set[str]:
    text = re.sub(r"^```.*?^```", "", page.read_text(encoding="utf-8"), flags=re.S | re.M)
    return {_slug(h) for h in re.findall(r"^#{1,6} (.+)$", text, re.M)}


LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


@pytest.mark.parametrize("page", PAGES, ids=_name)
def test_every_relative_link_resolves(page):
    text = re.sub(r"^```.*?^```", "", page.read_text(encoding="utf-8"), flags=re.S | re.M)
    broken = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        file = (page.parent / path).resolve() if path else page
        if not file.exists():
            broken.append(target)
        elif anchor and file.suffix == ".md" and anchor not in _anchors(file):
            broken.append(target)
    assert not broken, f"{_name(page)}: {broken}"
