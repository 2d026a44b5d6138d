"""The gear-count explorer: exact factorisation, tolerance search, sweep, CLI (issue 7)."""

import itertools
import json
import math
import time
import tomllib
from fractions import Fraction
from pathlib import Path

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy import Rational as R

from synthesis import InputError
from synthesis.gears import _best_combinations, _key, _Piece, parse_teeth, realise, stage_ratios, sweep
from synthesis.kinematics import substitute_teeth
from synthesis.patterns import pattern_from_name
from synthesis.sizing import box_vertices, size_actuators
from synthesis.spec import load_spec, spec_from_text
from synthesis.statics import normalize_signs
from test_cli_patterns import run_exit as run

EQ16 = sympy.Matrix([[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]])
G2S2 = pattern_from_name("g2s-2")
ARM = Path(__file__).parents[1] / "examples" / "experimental-arm.toml"


def stages_of(text):
    """Per line table of a spec: (reductions, idlers); the most stage ratios of any component."""
    data = tomllib.loads(text)
    most = 0
    for line in data.get("line", []):
        compound = [i["link"] for i in line.get("idlers", []) if i["kind"] == "compound"]
        most = max([most, line.get("reductions", 0)] + [1 + compound.count(m) for m in set(compound)])
    return most


def check_solutions(result, target, teeth, max_stages, tolerance=0):
    assert result.solutions, result.reason
    keys = []
    for s in result.solutions:
        spec = spec_from_text(s.spec)  # accepted as it is
        A = spec.numeric_structure_matrix()
        assert A == s.structure_matrix
        error = max(abs(a - t) for a, t in zip(A, target))
        assert sympy.simplify(error - s.error) == 0
        assert float(error) <= float(tolerance) and (tolerance != 0 or error == 0)
        assert set(spec.teeth.values()) <= set(teeth)
        assert s.gears == len(spec.teeth) and s.largest == max(spec.teeth.values())
        assert stages_of(s.spec) <= max_stages
        keys.append((s.gears, s.largest))
    assert keys == sorted(keys)


def test_eq_16_is_realised_exactly():
    result = realise(G2S2, EQ16, range(10, 121), limit=5)
    check_solutions(result, EQ16, range(10, 121), 3)
    best = result.solutions[0]
    assert best.structure_matrix == EQ16
    # the least: 2 + 3 reduction stages (the signs of 40.96 and -24), one mesh for 1/8
    assert (best.gears, best.largest) == (16, 80)


def test_eq_16_with_centre_distances_and_external_meshes_only():
    result = realise(G2S2, EQ16, range(10, 121), limit=3, module=1, offsets=[50], internal=False)
    check_solutions(result, EQ16, range(10, 121), 3)
    for s in result.solutions:
        assert "internal" not in s.spec and "offsets = [50]" in s.spec


def test_a_3_dof_target_is_realised_line_by_line():
    pattern = pattern_from_name("g2se-1")
    target = sympy.Matrix([[R(1024, 25), 6, 0, 0], [R(128, 25), R(9, 2), 3, 0], [8, R(27, 8), R(7, 2), -24]])
    result = realise(pattern, target, range(10, 81), limit=4)
    check_solutions(result, target, range(10, 81), 3)


def test_lines_that_drive_one_wheel_agree_on_its_teeth():
    # g3-2: lines 1 and 2 both end on the wheel L2:in, one tooth number for both
    target = sympy.Matrix([[2, 3, 5], [R(3, 2), R(7, 3), 0]])
    result = realise(pattern_from_name("g3-2"), target, range(10, 121), limit=3)
    check_solutions(result, target, range(10, 121), 3)


pieces = st.builds(lambda w, t: _Piece(((t, t),) * w, Fraction(1), 2 * w), st.integers(0, 3), st.integers(10, 14))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.lists(st.tuples(pieces, pieces), min_size=1, max_size=4), min_size=1, max_size=3), st.integers(1, 6))
def test_the_best_combinations_are_those_of_a_full_sort(lines, limit):
    lines = [sorted(options, key=_key) for options in lines]
    full = sorted(itertools.product(*lines), key=_key)[:limit]
    found, _ = _best_combinations(lines, limit, lambda choice: choice)
    assert [_key(c) for c in found] == [_key(c) for c in full]


def topology(text):
    data = tomllib.loads(text)
    return data["pattern"], data.get("line", [])


def test_a_fixed_train_keeps_the_spec_topology():
    arm = load_spec(ARM)
    result = realise(arm.pattern, EQ16, range(10, 121), limit=3, module=arm.module, offsets=arm.offsets, train=arm)
    check_solutions(result, EQ16, range(10, 121), 3)
    for s in result.solutions:
        assert topology(s.spec) == topology(ARM.read_text()) and s.gears == 18
    assert result.solutions[0].largest <= max(arm.teeth.values())
    wrong_sign = realise(arm.pattern, [[1, 1, 0], [1, 0, 24]], range(10, 121), train=arm)
    assert "line 3" in wrong_sign.reason and "negative ratio here, the target a positive one" in wrong_sign.reason


def test_an_allowed_set_of_teeth_is_respected():
    teeth = parse_teeth("12,15,16,20,24,48,64,96,120")
    result = realise(G2S2, EQ16, teeth, limit=4)
    check_solutions(result, EQ16, teeth, 3)


def brute_force_best(ratio, stages, teeth):
    """The least largest tooth over every product of ``stages`` ratios, by plain enumeration."""
    best = None
    pairs = list(itertools.product(teeth, repeat=2))
    for combo in itertools.combinations_with_replacement(pairs, stages):
        if math.prod(a for a, _ in combo) * ratio.denominator == math.prod(b for _, b in combo) * ratio.numerator:
            top = max(max(p) for p in combo)
            best = top if best is None else min(best, top)
    return best


@pytest.mark.parametrize("ratio, stages", [(Fraction(21, 4), 2), (Fraction(35, 6), 2), (Fraction(9, 20), 1), (Fraction(7, 2), 3)])
def test_stage_ratios_agree_with_brute_force(ratio, stages):
    teeth = range(10, 21) if stages == 3 else range(10, 36)
    found = stage_ratios(sympy.Rational(ratio.numerator, ratio.denominator), stages, teeth, limit=3)
    best = brute_force_best(ratio, stages, teeth)
    if best is None:
        assert found == []
        return
    assert max(max(p) for p in found[0]) == best
    for train in found:
        assert math.prod(Fraction(a, b) for a, b in train) == ratio


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.integers(10, 40), st.integers(10, 40)), min_size=1, max_size=2))
def test_a_product_of_stage_ratios_is_found_again(stages):
    ratio = math.prod(Fraction(a, b) for a, b in stages)
    found = stage_ratios(sympy.Rational(ratio.numerator, ratio.denominator), len(stages), range(10, 41), limit=1)
    assert found and math.prod(Fraction(a, b) for a, b in found[0]) == ratio
    assert max(max(p) for p in found[0]) <= max(max(p) for p in stages)


def test_a_prime_too_large_for_any_tooth_is_the_reason():
    start = time.monotonic()
    result = realise(G2S2, [[1, 1, 0], ["127/64", 0, 1]], range(10, 121))
    assert result.solutions == ()
    assert "step on link 1" in result.reason and "prime factor 127" in result.reason
    assert time.monotonic() - start < 2


def test_too_large_a_reduction_and_the_budget_are_reasons():
    result = realise(G2S2, [[1, 1, 0], [1, 0, -5000]], range(10, 121))
    assert "motor reduction A[2] = -5000" in result.reason and "1728" in result.reason
    start = time.monotonic()
    result = realise(G2S2, [[1, 1, 0], [1, 0, "-25538/1001"]], range(10, 121), budget=2000)
    assert result.solutions == () and "budget of 2000 ran out" in result.reason
    assert time.monotonic() - start < 2


def within_sqrt_2(x, tol):
    """|x - sqrt(2)| <= tol, exactly: (x - tol)^2 <= 2 <= (x + tol)^2."""
    return (x <= tol or (x - tol) ** 2 <= 2) and 2 <= (x + tol) ** 2


def test_tolerance_finds_the_best_train_for_sqrt_2():
    tol = R(1, 1000)
    target = sympy.Matrix([[1, 1, 0], [sympy.sqrt(2), 0, 1]])
    teeth = range(10, 121)
    result = realise(G2S2, target, teeth, tolerance=tol, limit=3)
    check_solutions(result, target, teeth, 3, tol)
    # brute force: one internal mesh a/b, the least largest tooth within the tolerance
    best = min(max(a, b) for a in teeth for b in teeth if a != b and within_sqrt_2(Fraction(a, b), Fraction(1, 1000)))
    assert (result.solutions[0].gears, result.solutions[0].largest) == (2, best)
    with pytest.raises(InputError, match="tolerance"):
        realise(G2S2, target, teeth)


def test_sweep_matches_the_sizing_of_each_point():
    arm = load_spec(ARM)
    rows = sweep(arm, {"N8": (10, 12, 14), "N6": (16, 20)}, [100, 50])
    assert len(rows) == 6
    for row in rows:
        A = substitute_teeth(arm.structure_matrix(), {**arm.teeth, **row.teeth})
        assert row.structure_matrix == A
        assert A * row.null_vector == sympy.zeros(2, 1)
        expected = size_actuators(normalize_signs(A).structure_matrix, box_vertices([100, 50])).actuator_limits
        assert row.actuator_limits == tuple(expected)
    assert rows[1].teeth == {"N8": 10, "N6": 20}
    assert [r.structure_matrix for r in rows if r.teeth == {"N8": 12, "N6": 16}] == [EQ16]


def test_cli_json_contract(capsys):
    status, out, _ = run(capsys, "gears", "--pattern", "g2s-2", "--target", "[[40.96,40.96,0],[5.12,0,-24]]",
                         "--teeth", "10..120", "--limit", "2", "--format", "json")
    assert status == 0
    data = json.loads(out)
    assert [sorted(s) for s in data["solutions"]] == [["error", "gears", "largest", "spec"]] * 2
    assert data["solutions"][0]["error"] == "0"
    assert spec_from_text(data["solutions"][0]["spec"]).numeric_structure_matrix() == EQ16


def test_cli_no_train_is_status_1(capsys):
    status, out, _ = run(capsys, "gears", "--pattern", "g2s-2", "--target", '[[1,1,0],[1,0,"-127"]]')
    assert status == 1 and out.startswith("no train exists within the bounds") and "127" in out


@pytest.mark.parametrize("argv, words", [
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0"], "malformed JSON"),
    (["--pattern", "g2s-2", "--target", "[[1,1],[1,0]]"], "2 x 2"),
    (["--pattern", "g2s-2", "--target", "[[1,1,1],[1,0,1]]"], "needs a zero"),
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0,1]]", "--teeth", "50..10"], "is empty"),
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0,1]]", "--teeth", "ten"], "teeth must be"),
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0,1]]", "--teeth", "1..1000000000"], "at most 1000"),
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0,1]]", "--tolerance", "-1"], "tolerance"),
    (["--pattern", "g2s-2", "--target", "[[1,1,0],[1,0,1]]", "--module", "1"], "both module and offsets"),
    (["--pattern", "g9-9", "--target", "[[1]]"], "g9"),
    (["--sweep", "--spec", "examples/experimental-arm.toml", "--vary", "N99=10..12", "--box", "[1,1]"], "N99"),
    (["--sweep", "--spec", "examples/experimental-arm.toml", "--box", "[1,1]"], "--vary"),
])
def test_bad_input_is_one_line_and_status_2(capsys, argv, words):
    status, out, err = run(capsys, "gears", *argv)
    assert status == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and words in err


def test_cli_sweep_outputs_are_deterministic(capsys, tmp_path):
    args = ["gears", "--sweep", "--spec", str(ARM), "--vary", "N8=10..13", "--box", "[100,50]"]
    status, out, _ = run(capsys, *args, "--format", "csv")
    assert status == 0
    assert out.splitlines()[0].startswith("N8,A11") and "12,1024/25,1024/25,0,128/25,0,-24,75,-75,16,625/64" in out
    svgs = []
    for name in ("a.svg", "b.svg"):
        assert run(capsys, *args, "--format", "svg", "--out", str(tmp_path / name))[0] == 0
        svgs.append((tmp_path / name).read_bytes())
    assert svgs[0] == svgs[1] and svgs[0].startswith(b"<?xml")
