"""``synthesis enumerate`` in every format against the plain brute force of tests/brute_force.py.

The listing is built from shared pieces of text (synthesis.enumeration), so
each test here rebuilds what a line must say from the brute force's column
tuples alone: the 0/1 matrix from the intervals, the non-zeros, the
actuators per axis, the catalog order (families by descending count vector,
patterns by canonical columns) and the 1-based index within the family.
The text and LaTeX forms are parsed back and must say the same as the JSON.
"""

import io
import itertools
import json
import re
from collections import Counter

import pytest

from brute_force import brute_force, brute_force_by_hall
from synthesis.cli import main
from synthesis.counting import count_by_family
from synthesis.enumeration import _JSON, _TEXT, _chunks, _json_tokens, _text_tokens, write_enumeration

SIZES = [(1, 2), (1, 3), (2, 3), (2, 4), (3, 4), (3, 5), (3, 6), (4, 5), (4, 6), (5, 6)]


def run(capsys, *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def matrix(dof: int, columns) -> list[list[int]]:
    return [[int(s <= i <= e) for s, e in columns] for i in range(1, dof + 1)]


def per_axis(dof: int, columns) -> list[int]:
    return [sum(1 for s, _ in columns if s == axis) for axis in range(1, dof + 1)]


def expected(dof: int, drives: int) -> list[dict]:
    """The brute force's patterns in catalog order, with what each JSON line must hold but the names
    (Kuhn's augmenting paths up to n = 4, Hall's condition for n = 5: tests/brute_force.py)."""
    found = brute_force(dof, drives) if dof <= 4 else brute_force_by_hall(dof, drives)  # the same sets (test_patterns)
    assert all(list(c) == sorted(c, key=lambda x: (x[0], -x[1])) for c in found)  # canonical (R4)
    order = sorted(found, key=lambda c: ([-x for x in per_axis(dof, c)], [(s, -e) for s, e in c]))
    return [{"columns": [list(c) for c in columns], "pattern": matrix(dof, columns),
             "nonzeros": sum(e - s + 1 for s, e in columns), "actuators_per_axis": per_axis(dof, columns)}
            for columns in order]


@pytest.fixture(scope="module", params=SIZES, ids=[f"n{n}k{k}" for n, k in SIZES])
def listing(request):
    dof, drives = request.param
    return dof, drives, expected(dof, drives)


def test_json_lines_are_the_brute_force_patterns(capsys, listing):
    dof, drives, want = listing
    out = run(capsys, "enumerate", "--dof", str(dof), "--drives", str(drives), "--format", "json")
    lines = out.splitlines()
    head = json.loads(lines[0][:-len(', "matrices": [')] + "}")
    got = [json.loads(line.rstrip(",")) for line in lines[1:-1]]
    assert lines[-1] == "]}" and all(line.endswith(",") for line in lines[1:-2]) and not lines[-2].endswith(",")
    assert json.loads(out)["matrices"] == got
    assert [{k: v for k, v in m.items() if k not in ("name", "family")} for m in got] == want
    # names: the family's letters for the count vector, then the 1-based index within the family
    families = Counter(m["family"] for m in got)
    assert len(families) == len({tuple(m["actuators_per_axis"]) for m in got})
    index = Counter()
    for m in got:
        index[m["family"]] += 1
        assert m["name"] == f"{m['family']}-{index[m['family']]}"
    assert head == {"dof": dof, "drives": drives, "count": len(want), "families": dict(families)}
    counted = run(capsys, "enumerate", "--dof", str(dof), "--drives", str(drives), "--format", "json", "--count")
    assert json.loads(counted) == head


HEADER = re.compile(r"(\S+)-(\d+)  \(family (\S+), (\d+) non-zeros, columns (.*)\)")


def test_text_blocks_say_what_the_json_says(capsys, listing):
    dof, drives, want = listing
    size = ("--dof", str(dof), "--drives", str(drives))
    got = [json.loads(line.rstrip(",")) for line in run(capsys, "enumerate", *size, "--format", "json").splitlines()[1:-1]]
    out = run(capsys, "enumerate", *size)
    head, *blocks = out.split("\n\n")
    assert head + "\n" == run(capsys, "enumerate", *size, "--count")
    assert head.startswith(f"{dof}-DOF, {drives} drives: {len(want)} admissible pattern")
    assert len(blocks) == len(want) and out.endswith("\n") and not out.endswith("\n\n")
    for block, m in zip(blocks, got):
        name_line, *rows = block.rstrip("\n").split("\n")
        family, index, family_again, nonzeros, columns = HEADER.fullmatch(name_line).groups()
        assert (f"{family}-{index}", family_again, int(nonzeros)) == (m["name"], m["family"], m["nonzeros"])
        assert [[int(x) for x in c.strip("[]").split(",")] for c in columns.split(" ")] == m["columns"]
        assert all(row.startswith("  ") for row in rows)
        assert [[{"#": 1, "0": 0}[x] for x in row.split()] for row in rows] == m["pattern"] == matrix(dof, m["columns"])


@pytest.mark.parametrize("dof,drives", [(2, 3), (3, 4), (3, 5), (4, 5)])
def test_latex_tables_hold_the_brute_force_matrices_in_order(capsys, dof, drives):
    out = run(capsys, "enumerate", "--dof", str(dof), "--drives", str(drives), "--format", "latex")
    cells = re.findall(r"\\begin\{bmatrix\}(.*?)\\end\{bmatrix\}", out)
    matrices = [[[1 if x.strip() == r"\#" else int(x) for x in row.split("&")] for row in cell.split(r"\\")]
                for cell in cells]
    assert matrices == [m["pattern"] for m in expected(dof, drives)]


def test_a_family_alone_is_its_part_of_the_whole_listing(capsys):
    whole = [json.loads(line.rstrip(",")) for line in run(capsys, "enumerate", "--dof", "4", "--format", "json").splitlines()[1:-1]]
    for family in ("3.1.1.0", "2.1.1.1", "5.0.0.0"):
        alone = [json.loads(line.rstrip(",")) for line in
                 run(capsys, "enumerate", "--dof", "4", "--family", family, "--format", "json").splitlines()[1:-1]]
        assert alone and alone == [m for m in whole if m["actuators_per_axis"] == [int(c) for c in family.split(".")]]


@pytest.mark.parametrize("dof,drives", [(2, 3), (3, 5), (4, 5), (5, 6)])
@pytest.mark.parametrize("fmt", ["json", "text"])
def test_every_prefix_depth_writes_the_same_text(dof, drives, fmt):
    # the writer's prefix depth is 1 up to n = 7 and n - 6 past it (n = 8 lists 126 million patterns, too many
    # for a test): every depth 1..n must give the same pieces, so the depths of n >= 8 are checked here
    lay, tokens = (_JSON, _json_tokens) if fmt == "json" else (_TEXT, _text_tokens)
    families = count_by_family(dof, drives)
    texts = {depth: "".join("".join(pieces) for pieces, _ in _chunks(lay, tokens, dof, families.items(), depth=depth))
             for depth in range(1, dof + 1)}
    assert len(set(texts.values())) == 1
    assert texts[1].count("\n" if fmt == "json" else "non-zeros") == sum(families.values())


@pytest.mark.parametrize("fmt, mark", [("json", '"actuators_per_axis"'), ("text", "  (family ")])
def test_progress_counts_the_patterns_already_written(fmt, mark):
    """on_patterns is called a batch at a time with the number of patterns just written: at each call
    the running total equals the complete patterns in the output so far (counted by a mark each
    pattern's text has once: JSON's last key, the text's name line), and the total is the count
    worked out without listing (n = 4, k = 7: 5798 patterns, a dozen batches).  Catches a batch count that starts at 1, restarts at
    1, keeps only the last state's patterns or subtracts them (a progress bar that ends off the total)."""
    out = io.StringIO()
    seen = []

    def progress(lines):
        seen.append((lines, out.getvalue().count(mark)))

    families = write_enumeration(out, 4, 7, fmt=fmt, on_patterns=progress)
    assert len(seen) > 5 and all(lines > 0 for lines, _ in seen)
    running = list(itertools.accumulate(lines for lines, _ in seen))
    assert running == [written for _, written in seen]
    assert running[-1] == sum(families.values()) == out.getvalue().count(mark) == sum(count_by_family(4, 7).values())
