"""Fuzzing the command line in-process: no input ends in a traceback or a partial file.

Every JSON option (``--matrix``, ``--box``, ``--limits``, ``--pattern``,
``--target``, ``--parameters``, ``--trajectory``) gets random JSON values
(NaN, ±Infinity, huge and tiny numbers, strings, nesting, empty lists) and
valid inputs with one entry mutated; the example TOML specs get one value
mutated or deleted.  Each run must end with exit status 0, 1 or 2, at most one
line on stderr, no traceback, no temporary left behind, and no output file after bad input
(status 2).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import tempfile
import tomllib
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from synthesis.cli import main

ROOT = Path(__file__).resolve().parents[1]
# the mechanism specs among the examples (requirement-*.toml are requirements for `synthesis design`)
SPECS = sorted(p for p in (ROOT / "examples").glob("*.toml") if not p.name.startswith("requirement"))
A = [[40.96, -40.96, 0], [5.12, 0, -24]]

scalars = st.one_of(
    st.none(), st.booleans(),
    st.integers(), st.integers(min_value=-10 ** 400, max_value=10 ** 400),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([float("nan"), float("inf"), float("-inf"), 1e308, -1e308, 5e-324, 1e-300, 0.0, -0.0]),
    st.text(max_size=12),
    st.sampled_from(["1024/25", "pi/3", "sqrt(2)", "oo", "zoo", "nan", "N1", "1/0", "", "[", "x**x", "1e999"]),
)
json_values = st.recursive(
    scalars,
    lambda inner: st.one_of(st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=8), inner, max_size=3)),
    max_leaves=12,
)


def mutated(base):
    """``base`` (nested lists / dicts) with one leaf replaced by a random JSON value."""
    paths = list(_leaves(base))

    @st.composite
    def build(draw):
        value = json.loads(json.dumps(base))
        path = draw(st.sampled_from(paths))
        target = value
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = draw(json_values)
        return value

    return build()


def _leaves(value, path=()):
    if isinstance(value, list):
        for i, x in enumerate(value):
            yield from _leaves(x, path + (i,))
    elif isinstance(value, dict):
        for k, x in value.items():
            yield from _leaves(x, path + (k,))
    else:
        yield path


def run(argv: list[str], out: Path | None) -> tuple[int, str]:
    """Run the CLI in-process; the exit status and stderr."""
    err, sink = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(sink):
        try:
            code = main(argv + (["--out", str(out)] if out is not None else []))
        except SystemExit as stop:  # argparse
            code = stop.code
    return code, err.getvalue()


# A note that cli/statics.py (not this engineer's) prints on stderr before the
# work; with a later error it makes two lines (test_note_and_error_are_two_lines).
KNOWN_NOTE = "motor senses redefined so that the null vector is positive (Eq. 17)"


def check(argv: list[str], suffix: str = ".txt") -> None:
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / f"result{suffix}"
        code, err = run(argv, out)
        assert code in (0, 1, 2), (argv, code, err)
        lines = [line for line in err.strip().splitlines() if KNOWN_NOTE not in line]
        assert "Traceback" not in err and len(lines) <= 1, (argv, err)
        left = sorted(p.name for p in Path(folder).iterdir())
        # 0: the result; 1: a complete answer saying "none found" (written too); 2: bad input, nothing written
        allowed = {0: [["result" + suffix]], 1: [[], ["result" + suffix]], 2: [[]]}[code]
        assert left in allowed, (argv, code, left, err)


def dump(value) -> str:
    return json.dumps(value)  # NaN and Infinity come out as JSON's NaN and Infinity literals


FUZZ = settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])

# (command, option, a valid value, the other arguments)
JSON_OPTIONS = [
    ("statics", "--matrix", A, ["--torque", "[100, 50]", "--format", "json"]),
    ("statics", "--torque", [100, 50], ["--matrix", dump(A), "--format", "json"]),
    ("statics", "--limits", [10, 12, 6], ["--matrix", dump(A), "--torque", "[100, 50]", "--format", "json"]),
    ("domain", "--matrix", A, ["--format", "json"]),
    ("domain", "--limits", [10, 12, 6], ["--matrix", dump(A), "--format", "json"]),
    ("domain", "--box", [100, 50], ["--matrix", dump(A), "--limits", "[10, 12, 6]", "--format", "svg"]),
    ("size", "--matrix", A, ["--box", "[100, 50]", "--format", "json"]),
    ("size", "--box", [100, 50], ["--matrix", dump(A), "--format", "json"]),
    ("size", "--vertices", [[100, 50], [-100, -50]], ["--matrix", dump(A), "--format", "json"]),
    ("check", "--pattern", [[1, 1, 0], [1, 0, 1]], ["--format", "json"]),
    ("gears", "--target", [[1, 1, 0], [2, 0, 1]],
     ["--pattern", "g2s-2", "--teeth", "10..30", "--max-stages", "1", "--limit", "1", "--budget", "2000"]),
]
IDS = [f"{c} {o}" for c, o, _, _ in JSON_OPTIONS]


@pytest.mark.parametrize("command, option, valid, rest", JSON_OPTIONS, ids=IDS)
@FUZZ
@given(data=st.data())
@pytest.mark.slow
def test_json_options_never_crash(command, option, valid, rest, data):
    suffix = ".svg" if "svg" in rest else ".txt"
    value = data.draw(st.one_of(json_values, mutated(valid)))
    check([command, *rest, option, dump(value)], suffix)


@pytest.mark.parametrize("command, option, valid, rest", JSON_OPTIONS, ids=IDS)
@FUZZ
@given(text=st.text(max_size=30))
@pytest.mark.slow
def test_json_options_take_any_text(command, option, valid, rest, text):
    check([command, *rest, option, text], ".svg" if "svg" in rest else ".txt")


@pytest.mark.parametrize("box, code", [("[1e300, 1]", 0), ("[8e307, 1]", 2), ("[1.7e308, 5]", 2), ("[1e300, 1, 1]", 0),
                                       ("[1.7e308, 1, 1]", 2)])
def test_a_box_at_the_float_range_draws_or_says_why(box, code):
    """Near 1e308 matplotlib's ticks overflow (a traceback at 8e307): one line and exit 2, never numpy's warnings."""
    A3 = [[40, -40, 0, 1], [5, 0, -24, 1], [1, 2, 3, -9]]
    matrix, limits = (A, "[10, 12, 6]") if box.count(",") == 1 else (A3, "[10, 12, 6, 5]")
    with tempfile.TemporaryDirectory() as folder, warnings.catch_warnings():
        warnings.simplefilter("always")  # a warning shown once per process would hide behind test order
        got, err = run(["domain", "--matrix", dump(matrix), "--limits", limits, "--box", box, "--format", "svg"],
                       Path(folder) / "d.svg")
        assert (got, len(err.splitlines())) == (code, 0 if code == 0 else 1), err
        if code == 2:
            assert err.startswith("synthesis domain: error: the required box (") and "too large to draw" in err
        else:
            assert ET.parse(Path(folder) / "d.svg").getroot().tag.endswith("svg")


@pytest.mark.parametrize("argv", [
    ["statics", "--matrix", "[[40, -40, 0], [5, 0, -24]]", "--limits", "[1e20, 12, 6]"],  # Fig. 8's box flat in floats
    ["domain", "--matrix", "[[40, -40, 0, 1], [5, 0, -24, 1], [1, 2, 3, -9]]", "--limits", "[1e308, 12, 6, 5]"],
])
def test_a_picture_degenerate_in_floats_is_one_line(argv):
    """scipy's hull of points too far apart in size was a QhullError traceback: one line and exit 2."""
    with tempfile.TemporaryDirectory() as folder:
        code, err = run([*argv, "--format", "svg"], Path(folder) / "p.svg")
        assert code == 2 and len(err.splitlines()) == 1, err
        assert err.startswith(f"synthesis {argv[0]}: error: the picture cannot be drawn in floating point")
        assert not list(Path(folder).iterdir())


# the simulation runs for seconds when the input is valid: a few examples, marked slow
SIMULATE = [
    ("--trajectory", {"start": [0, 0], "goal": [0.5, 0.25]}),
    ("--parameters", {"backlash": 0.001}),
]
# A valid input (``{}``, a mutated one still valid) simulates one short cycle, 0.14 s, not the default
# 2 x (0.4 + 0.3) s: what is fuzzed is the option's value; the keys a drawn trajectory object gives
# override these; the default timing is simulated by tests/test_readme.py (README: synthesis simulate ...).
SHORT = {"cycles": 1, "move_time": 0.05, "dwell": 0.02}


def _short(value):
    return {**SHORT, **value} if isinstance(value, dict) else value


@pytest.mark.slow
@pytest.mark.parametrize("option, valid", SIMULATE, ids=[o for o, _ in SIMULATE])
@settings(max_examples=8, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_simulate_options_never_crash(option, valid, data):
    value = data.draw(st.one_of(json_values, mutated(valid)))
    timing = [dump(_short(value))] if option == "--trajectory" else [dump(value), "--trajectory", dump(SHORT)]
    check(["simulate", str(SPECS[0]), "--controller", "redundant", "--format", "json", option, *timing])


# TOML specs ----------------------------------------------------------------------

def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{json.dumps(k)} = {_toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def to_toml(doc: dict) -> str:
    """A small TOML writer: top-level values, tables, arrays of tables (nested values inline)."""
    plain = [f"{json.dumps(k)} = {_toml_value(v)}" for k, v in doc.items()
             if not isinstance(v, dict) and not (isinstance(v, list) and v and all(isinstance(x, dict) for x in v))]
    parts = ["\n".join(plain)]
    for k, v in doc.items():
        if isinstance(v, dict):
            parts.append(f"[{json.dumps(k)}]\n" + "\n".join(f"{json.dumps(a)} = {_toml_value(b)}" for a, b in v.items()))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            for item in v:
                parts.append(f"[[{json.dumps(k)}]]\n" + "\n".join(f"{json.dumps(a)} = {_toml_value(b)}" for a, b in item.items()))
    return "\n\n".join(parts) + "\n"


# TOML's nan and inf are left out here: spec.py (not this engineer's) lets them
# through as a TypeError traceback, pinned by test_spec_with_a_non_finite_float.
toml_scalars = st.one_of(
    st.booleans(), st.integers(min_value=-10 ** 30, max_value=10 ** 30), st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from([0, -1, 10 ** 20, 1e300, 5e-324, 0.5]), st.text(max_size=10),
)
toml_values = st.recursive(toml_scalars, lambda inner: st.lists(inner, max_size=3), max_leaves=6)


@st.composite
def mutated_spec(draw, path: Path):
    doc = tomllib.loads(path.read_text())
    paths = list(_leaves(doc)) + [(k,) for k in doc]
    where = draw(st.sampled_from(paths))
    target = doc
    for key in where[:-1]:
        target = target[key]
    if draw(st.booleans()) and isinstance(target, dict):
        del target[where[-1]]
    else:
        target[where[-1]] = draw(toml_values)
    return to_toml(doc)


def test_toml_writer_round_trips_the_examples():
    for path in SPECS:
        doc = tomllib.loads(path.read_text())
        assert tomllib.loads(to_toml(doc)) == doc, path.name


SPEC_COMMANDS = [
    ["mechanism", "{spec}", "--format", "json"],
    ["statics", "--spec", "{spec}", "--torque", "[1, 1]", "--format", "json"],
    ["size", "--spec", "{spec}", "--format", "json"],
]


@pytest.mark.parametrize("spec", SPECS, ids=[p.stem for p in SPECS])
@pytest.mark.parametrize("command", SPEC_COMMANDS, ids=[c[0] for c in SPEC_COMMANDS])
@settings(max_examples=10, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
@pytest.mark.slow
def test_mutated_specs_never_crash(spec, command, data):
    text = data.draw(mutated_spec(spec))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "spec.toml"
        path.write_text(text)
        check([a.replace("{spec}", str(path)) for a in command])


@pytest.mark.slow
@pytest.mark.parametrize("spec", SPECS, ids=[p.stem for p in SPECS])
@settings(max_examples=5, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_mutated_specs_never_crash_report(spec, data):
    text = data.draw(mutated_spec(spec))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "spec.toml"
        path.write_text(text)
        code, err = run(["report", str(path), "--no-pdf"], Path(folder) / "out")
        assert code in (0, 1, 2) and "Traceback" not in err and len(err.strip().splitlines()) <= 1, (text, err)
        left = sorted(p.name for p in Path(folder).iterdir())
        assert left == (["out", "spec.toml"] if code == 0 else ["spec.toml"]), (left, err)


# non-finite TOML floats, and a note that must not make an error two lines ---------

@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_spec_with_a_non_finite_float(tmp_path, value):
    doc = tomllib.loads((ROOT / "examples" / "one-dof.toml").read_text())
    doc["teeth"]["N1"] = float(value)
    (tmp_path / "s.toml").write_text(to_toml(doc))
    code, err = run(["mechanism", str(tmp_path / "s.toml")], None)
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, err


def test_note_and_error_are_two_lines():
    code, err = run(["statics", "--spec", str(ROOT / "examples" / "experimental-arm.toml"), "--torque", "[1]"], None)
    assert code == 2 and len(err.strip().splitlines()) == 1, err


# this round's options and limits (issue 28) ----------------------------------------

@FUZZ
@given(dof=st.one_of(st.integers(min_value=-5, max_value=10 ** 6), st.text(max_size=6)),
       drives=st.one_of(st.none(), st.integers(min_value=-5, max_value=10 ** 6), st.text(max_size=6)))
@pytest.mark.slow
def test_enumerate_sizes_never_crash(dof, drives):
    check(["enumerate", "--count", "--dof", str(dof), *(["--drives", str(drives)] if drives is not None else [])])


@FUZZ
@given(jobs=st.one_of(st.integers(min_value=-10 ** 6, max_value=10 ** 6), st.text(max_size=6)))
@pytest.mark.slow
def test_jobs_never_crash(jobs):
    # --jobs with a bad --dof: the run must end in one line, whatever --jobs is
    code, err = run(["catalog", "--dof", "0", "--jobs", str(jobs), "--out", "unused"], None)
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, (jobs, err)


@FUZZ
@given(rows=st.integers(min_value=1, max_value=30), columns=st.integers(min_value=1, max_value=500),
       command=st.sampled_from(["statics", "domain", "size"]))
def test_matrix_sizes_beyond_the_limits_are_one_line(rows, columns, command):
    most = 40 if command != "domain" or rows == 2 else 20  # the documented limits (docs/command-line.md: Limits)
    if (rows <= 12 and columns <= most) or rows >= columns:  # within them the work is done; k <= n is refused anyway
        return
    matrix = dump([[1 + (i + j) % 3 for j in range(columns)] for i in range(rows)])
    code, err = run([command, "--matrix", matrix] + (["--box", dump([1] * rows)] if command == "size" else []), None)
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, (rows, columns, err)


@FUZZ
@given(cycles=st.integers(min_value=1001, max_value=10 ** 12), dwell=st.floats(min_value=0, max_value=1e6))
def test_simulate_sizes_beyond_the_limits_are_one_line(cycles, dwell):
    for trajectory in ({"cycles": cycles}, {"cycles": 500, "dwell": 1 + dwell}):
        code, err = run(["simulate", str(SPECS[0]), "--trajectory", dump(trajectory)], None)
        assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1, (trajectory, err)
