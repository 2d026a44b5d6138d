"""The gear explorer's ranking, teeth options, spec writer and sweep plot against independent expectations.

The rankings are checked against plain enumeration (``brute_force_ranking``),
the TOML against :mod:`tomllib` (an independent reader), the messages and
the figure against what each option documents.
"""

import json
import tomllib
from dataclasses import replace
from fractions import Fraction
from pathlib import Path

import matplotlib
import pytest
import sympy
from sympy import Rational as R

from synthesis import InputError
from synthesis.gears import parse_teeth, parse_vary, plot_sweep, spec_toml, stage_ratios, sweep, train_spec
from synthesis.gears.factorise import MAX_TEETH, describe_teeth
from synthesis.gears.specs import LineTrain, decimal_text
from synthesis.patterns import pattern_from_name
from synthesis.spec import load_spec, spec_from_text
from test_gears import EQ16_OFFSET_50_JSON, brute_force_ranking

EXAMPLES = Path(__file__).parents[1] / "examples"
ARM = EXAMPLES / "experimental-arm.toml"


@pytest.mark.parametrize("ratio", [Fraction(4, 21), Fraction(6, 35)])
def test_the_default_five_trains_are_the_first_five_of_plain_enumeration(ratio):
    # ratios below 1 put the largest tooth on a driving wheel, and several trains share a largest tooth:
    # the order is (largest tooth, sum of teeth), not the trains' lexicographic order
    expected = brute_force_ranking(ratio, range(10, 121))
    assert len(expected) > 5
    assert stage_ratios(R(ratio.numerator, ratio.denominator), 2, range(10, 121)) == (expected[:5], None)


@pytest.mark.parametrize(
    "text, teeth",
    [("10..13", (10, 11, 12, 13)), ("10..10", (10,)), ("1..3", (1, 2, 3)), ("20, 12,15", (12, 15, 20)),
     ("12,12", (12,)), (f"1..{MAX_TEETH}", tuple(range(1, MAX_TEETH + 1)))],
)
def test_teeth_options_read_as_written(text, teeth):
    assert parse_teeth(text) == teeth


@pytest.mark.parametrize(
    "text, message",
    [
        ("50..10", "teeth range 50..10 is empty: write LOW..HIGH with LOW <= HIGH"),
        ("10..20..30", "teeth range 10..20..30 is empty: write LOW..HIGH with LOW <= HIGH"),
        ("a..b", "teeth must be a range LOW..HIGH or a list A,B,C of integers, got 'a..b'"),
        (f"1..{MAX_TEETH + 1}", f"at most {MAX_TEETH} allowed tooth numbers, got {MAX_TEETH + 1}"),
        (f"5..{MAX_TEETH + 9}", f"at most {MAX_TEETH} allowed tooth numbers, got {MAX_TEETH + 5}"),
        (",".join(map(str, range(1, MAX_TEETH + 2))), f"at most {MAX_TEETH} allowed tooth numbers, got {MAX_TEETH + 1}"),
        ("0..5", "tooth numbers must be positive integers, got 0"),
        ("3,-2", "tooth numbers must be positive integers, got -2"),
    ],
)
def test_bad_teeth_options_say_why(text, message):
    with pytest.raises(InputError) as err:
        parse_teeth(text)
    assert str(err.value) == message


@pytest.mark.parametrize(
    "teeth, text",
    [((10, 11, 12), "10..12"), ((10, 11), "{10, 11}"), ((10, 12, 13), "{10, 12, 13}"),
     ((12,), "{12}"), ((11, 12, 13, 15), "{11, 12, 13, 15}")],
)
def test_teeth_are_described_as_a_range_only_when_they_are_one(teeth, text):
    assert describe_teeth(teeth) == text


@pytest.mark.parametrize(
    "x, text",
    [(R(1, 8), "0.125"), (R(-5, 4), "-1.25"), (R(3, 1000), "0.003"), (50, "50"), (0, "0"), (R(-1, 2), "-0.5"),
     (R(123, 20), "6.15")],
)
def test_decimal_text_by_hand(x, text):
    assert decimal_text(x) == text and sympy.Rational(text) == x


def test_a_third_has_no_decimal_form():
    with pytest.raises(InputError) as err:
        decimal_text(R(1, 3))
    assert str(err.value) == "1/3 has no finite decimal form for the TOML spec; give module and offsets as decimals"


def test_the_spec_writer_is_read_back_by_tomllib():
    arm = load_spec(ARM)
    requirements = {"box": [R(201, 2), 50], "pose": ["pi/6", "pi/2"], "accel": 2, "vel": R(1, 2)}
    spec = replace(arm, name="bras expérimental", module=R(3, 2), offsets=(R(101, 2),), requirements=requirements)
    text = spec_toml(spec)
    assert text.startswith('name = "bras expérimental"\nmodule = 1.5\noffsets = [50.5]\npattern = "g2s-2"\n')
    data = tomllib.loads(text)
    assert data["requirements"] == {"box": [100.5, 50], "pose": ["pi/6", "pi/2"], "accel": 2, "vel": 0.5}
    assert data["arm"]["type"] == "planar" and data["arm"]["gravity"] == [0, -9.81]
    assert [link["length"] for link in data["arm"]["links"]] == [0.3, 0.25]
    assert data["teeth"] == arm.teeth and data["line"][0] == {"drive": 1, "idlers": [{"link": 1, "kind": "compound"}],
                                                              "reductions": 2}
    with pytest.raises(InputError) as err:
        spec_toml(replace(arm, requirements={"box": [100.5, 50]}))  # a float as given, not read exactly
    assert str(err.value) == "cannot write 100.5 in a TOML spec"


def test_a_bevel_train_and_an_unnamed_train_round_trip():
    spatial = load_spec(EXAMPLES / "spatial-arm.toml")
    again = spec_from_text(spec_toml(spatial))
    assert again.teeth == spatial.teeth and again.numeric_structure_matrix() == spatial.numeric_structure_matrix()
    assert 'meshes = ["bevel", "bevel+"]' in spec_toml(spatial)
    plain = train_spec(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),), ((10, 80), (10, 20), (10, 30)))
    assert plain.name == "" and plain.source == "<train>" and spec_toml(plain).startswith('pattern = "g2s-2"\n')
    with pytest.raises(ValueError):  # a tooth pair short
        train_spec(pattern_from_name("g2s-2"), (LineTrain(3, (), (), 2),), ((10, 80), (10, 20)))


def test_a_pattern_whose_name_means_another_size_is_written_by_its_columns():
    # g3-1 read back is the 2-DOF pattern; the 1-DOF one with three drives is written out
    from synthesis.patterns import check_pattern

    one_dof = check_pattern([[1, 1, 1]]).pattern
    spec = replace(load_spec(EXAMPLES / "one-dof.toml"))
    assert tomllib.loads(spec_toml(replace(spec, pattern=one_dof)))["columns"] == [[1, 1], [1, 1], [1, 1]]


@pytest.mark.parametrize(
    "text, message",
    [("N5", "--vary needs WHEEL=TEETH, e.g. N5=40..80, got 'N5'"),
     ("X5=1..3", "--vary needs WHEEL=TEETH, e.g. N5=40..80, got 'X5=1..3'"),
     ("=1..3", "--vary needs WHEEL=TEETH, e.g. N5=40..80, got '=1..3'")],
)
def test_bad_vary_options_say_why(text, message):
    with pytest.raises(InputError) as err:
        parse_vary(text)
    assert str(err.value) == message


def test_a_vary_option_splits_at_the_first_equals_sign():
    assert parse_vary(" N5 =60..62") == ("N5", (60, 61, 62))
    with pytest.raises(InputError) as err:
        parse_vary("N5=6=7")  # the teeth "6=7", not the wheel "N5=6"
    assert str(err.value) == "teeth must be a range LOW..HIGH or a list A,B,C of integers, got '6=7'"


def test_bad_sweeps_say_why():
    arm = load_spec(ARM)
    with pytest.raises(InputError) as err:
        sweep(arm, {"N98": (10,), "N99": (10,)}, [100, 50])
    assert str(err.value) == "no wheel N98, N99 in this spec's A(N)"
    with pytest.raises(InputError) as err:
        sweep(arm, {}, [100, 50])
    assert str(err.value) == "a sweep needs 1..5000 points, got 1"
    with pytest.raises(InputError) as err:
        sweep(arm, {"N1": range(10, 81), "N2": range(10, 81)}, [100, 50])
    assert str(err.value) == "a sweep needs 1..5000 points, got 5041"


def test_a_simple_idler_can_be_swept_though_it_is_not_in_a():
    spec = spec_from_text(json.loads(EQ16_OFFSET_50_JSON)["solutions"][0]["spec"])
    A = spec.structure_matrix()
    idle = sorted(set(spec.teeth) - {s.name for s in A.free_symbols}, key=lambda w: int(w[1:]))
    assert idle == ["N6"]  # a simple idler's teeth cancel from A (its ratio is 1)
    rows = sweep(spec, {"N6": (10, 40, 200)}, [100, 50])
    assert all(r.structure_matrix == spec.numeric_structure_matrix() for r in rows)
    # between N5 = 80 and N7 = 10 on link 1: |d1 − d2| = (80 − 10)/2 = 35 <= 50 <= d1 + d2 = 45 + N6
    assert [r.fits for r in rows] == [True, True, True] and all(r.note == "" for r in rows)


def test_the_sweep_plot_shows_the_rows():
    arm = load_spec(ARM)
    rows = sweep(arm, {"N6": (68, 70, 72, 74, 76), "N8": (12, 24)}, [100, 50])
    fig = plot_sweep(rows)
    top, bottom = fig.axes
    assert tuple(fig.get_size_inches()) == (6.4, 6.4)
    assert top.get_shared_x_axes().joined(top, bottom)
    assert top.get_ylabel() == "rating xi_hat_j" and bottom.get_ylabel() == "null vector mu_j / max |mu|"
    assert bottom.get_xlabel() == "teeth N6"
    for ax in (top, bottom):
        assert all(line.get_visible() for line in ax.xaxis.get_gridlines())
        assert {line.get_alpha() for line in ax.yaxis.get_gridlines()} == {0.3}
        assert {t.get_fontsize() for t in ax.get_legend().get_texts()} == {matplotlib.font_manager.FontProperties(size="small").get_size_in_points()}
    curves = {line.get_label(): line for line in top.lines}
    # one curve per drive and per value of the other varied wheel, N8
    assert set(curves) == {f"drive {j}, N8={n}" for j in (1, 2, 3) for n in (12, 24)} | {"does not fit the offsets"}
    for n in (12, 24):
        group = [r for r in rows if r.teeth["N8"] == n]
        for j in (1, 2, 3):
            line = curves[f"drive {j}, N8={n}"]
            assert list(line.get_xdata()) == [68, 70, 72, 74, 76] and line.get_marker() == "o"
            assert list(line.get_ydata()) == [float(r.actuator_limits[j - 1]) for r in group]
        mus = {line.get_label(): line for line in bottom.lines}
        for j in (1, 2, 3):
            line = mus[f"mu_{j}, N8={n}"]  # each point's μ over its largest |μ_j|
            assert line.get_marker() == "o"
            assert list(line.get_ydata()) == pytest.approx(
                [float(r.null_vector[j - 1]) / max(abs(float(m)) for m in r.null_vector) for r in group])
    crosses = curves["does not fit the offsets"]
    assert crosses.get_linestyle() == "None" and crosses.get_marker() == "x" and crosses.get_markersize() == 10
    assert crosses.get_color() == "black"
    assert sorted(set(crosses.get_xdata())) == [74, 76]  # the idler spans the 50 mm offset up to N6 = 72
