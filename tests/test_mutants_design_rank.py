"""synthesis.design.rank against hand derivations and brute force on one joint (issue 26, mutation runs).

One joint, two drives (g2-1), T = 10, W = 2, V = 20: a train A = [a1, a2] of the spec holds the box
|τ| ≤ T with the drives opposed (Eq. 17), so by Eq. 25 (c = 1) the ratings are ξ̂_j = T / |a_j| and the
worst motor speeds |a_j| W.  With three drives on one joint each sense of drive must reach T on its own:
the least total is min over the partitions of T / max_{+}|a| + T / max_{−}|a|.
"""

from __future__ import annotations

import numpy as np
import pytest

from synthesis.design.requirement import requirement_from_text
from synthesis.patterns import admissible_patterns
from test_mutants_design import requirement


# --- rank: exact designs, ranking, Pareto front ------------------------------------------------------

ONE_JOINT = dict(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=2)


@pytest.fixture
def one_joint():
    """search_designs for one joint and two drives (g2-1): four exact designs in 0.2 s.

    Function-scoped on purpose: mutmut maps each test to the functions it calls, and a module-scoped
    fixture's calls would be charged to the first test that uses it only."""
    from synthesis.design.rank import search_designs
    return search_designs(requirement(**ONE_JOINT))


def spec_matrix(design):
    from synthesis.spec import spec_from_text
    return spec_from_text(design.spec).numeric_structure_matrix()


def test_one_joint_designs_have_the_hand_ratings_of_their_specs(one_joint):
    """Each design re-read from its spec: A = [a1, a2] (the spec module), ratings T/|a_j| with T = 10 (module
    docstring, exact), motor speeds |a_j| W ≤ V, gears and largest gear from the spec's teeth, no actuator on a
    moving link (both on axis 1), two non-zeros, and no backlash control once a drive of two is lost (Sec. 7:
    one drive left).  Catches a rating or speed from the continuous optimum instead of the train, the wrong
    teeth counted, and the fail-safe class inverted."""
    from sympy import Abs, Integer
    from synthesis.spec import spec_from_text
    designs, rejected = one_joint
    assert designs and not rejected
    for d in designs:
        A = spec_matrix(d)
        assert A == d.structure_matrix
        assert d.actuator_limits == tuple(Integer(10) / Abs(A[0, j]) for j in range(2))
        assert d.total == sum(d.actuator_limits) and d.largest == max(d.actuator_limits)
        assert d.motor_speeds == tuple(2 * Abs(A[0, j]) for j in range(2)) and max(d.motor_speeds) <= 20
        teeth = spec_from_text(d.spec).teeth
        assert (d.gears, d.largest_gear) == (len(teeth), max(teeth.values()))
        assert (d.moving_actuators, d.nonzeros, d.failsafe) == (0, 2, False)
        # Eq. 17: the normalised A has the senses opposite, so the flipped drive is the one of A's own sign as drive 1
        assert d.flipped == ((2,) if A[0, 0] * A[0, 1] > 0 else ())


def test_the_ranking_follows_the_totals_then_the_gears(one_joint):
    """Ranks 1, 2, … in the order of the exact totals (ties by gears); the Pareto marks by brute-force domination
    over (total, gears, moving actuators).  Catches a reversed sort, ranks from 0 and the marks inverted."""
    designs, _ = one_joint
    keys = [(d.total, d.gears) for d in designs]
    assert keys == sorted(keys) and [d.rank for d in designs] == list(range(1, len(designs) + 1))
    trip = [(d.total, d.gears, d.moving_actuators) for d in designs]
    for d, mine in zip(designs, trip):
        assert d.pareto == (not any(all(o <= m for o, m in zip(other, mine)) and other != mine for other in trip))


@pytest.mark.parametrize("objective", ["max", "wheels", "mass"])
def test_other_objectives_rank_by_their_own_key(objective):
    """--objective max ranks by the largest rating, wheels by the gear count then total, mass by the gearbox mass
    then total (sorted here from each design's own numbers).  Catches every objective ranked by the total."""
    from synthesis.design.rank import search_designs
    designs, _ = search_designs(requirement(**ONE_JOINT), objective=objective)
    key = {"max": lambda d: float(d.largest), "wheels": lambda d: (d.gears, float(d.total)),
           "mass": lambda d: (d.gear_table.gearbox_mass, float(d.total))}[objective]
    assert designs and [key(d) for d in designs] == sorted(key(d) for d in designs)
    if objective == "max":  # the max objective's ratings are the least largest: T/|a_j| still (k = n + 1)
        assert all(d.actuator_limits == tuple(10 / abs(spec_matrix(d)[0, j]) for j in range(2)) for d in designs)


def test_bad_objective_and_jobs_are_input_errors():
    """An unknown objective and --jobs 0 are InputErrors naming the choices / the option."""
    from synthesis.design.rank import search_designs
    from synthesis.io import InputError
    with pytest.raises(InputError, match="total, max, mass, wheels.*'speed'"):
        search_designs(requirement(**ONE_JOINT), objective="speed")
    with pytest.raises(InputError, match="--jobs must be a positive integer, got 0"):
        search_designs(requirement(**ONE_JOINT), jobs=0)


def test_two_jobs_give_the_one_job_designs_and_count_progress(one_joint):
    """The forked pool (jobs = 2) returns the same ranked designs as one process, and progress runs once per
    pattern (one pattern here).  Catches results out of catalog order and a lost progress call."""
    from synthesis.design.rank import search_designs
    calls = []
    designs, rejected = search_designs(requirement(**ONE_JOINT), jobs=2, progress=lambda: calls.append(1))
    assert [(d.spec, d.rank, d.pareto) for d in designs] == [(d.spec, d.rank, d.pareto) for d in one_joint[0]]
    assert rejected == one_joint[1] and calls == [1]
    calls.clear()
    search_designs(requirement(**ONE_JOINT), progress=lambda: calls.append(1))
    assert calls == [1]


def test_three_drives_on_one_joint_take_the_least_senses():
    """n = 1, k = 3: per senses (drive 1 kept), each sense's drives must reach T (module docstring), so the least
    total is min over the partitions of T / max_{+}|a| + T / max_{−}|a| (brute force here); the reported
    flipped drives carry it (their ratings hold ±T).  Catches best_senses keeping a worse sense, or the flipped
    drives numbered from 0."""
    from synthesis.design.rank import search_designs
    designs, _ = search_designs(requirement(box="[10]", speed="[1]", max_speed="20", head="dof = 1\ndrives = 3"))
    assert designs
    for d in designs:
        a = [abs(x) for x in spec_matrix(d).row(0)]
        least = min(10 / max(a[j] for j in plus) + 10 / max(a[j] for j in range(3) if j not in plus)
                    for plus in ((0,), (0, 1), (0, 2)))
        assert d.total == least and set(d.flipped) <= {2, 3}  # drive 1 keeps its sense (Eq. 17), drives numbered from 1
        sign = [(-1 if j + 1 in d.flipped else 1) * (1 if spec_matrix(d)[0, j] > 0 else -1) for j in range(3)]
        assert sum(a[j] * d.actuator_limits[j] for j in range(3) if sign[j] > 0) >= 10
        assert sum(a[j] * d.actuator_limits[j] for j in range(3) if sign[j] < 0) >= 10


def test_best_senses_refuses_a_matrix_no_sense_can_load():
    """A = [[1, 0, 0]] (drives 2, 3 never turn): no sense keeps every drive unidirectional: InputError."""
    import sympy
    from synthesis.design.rank import best_senses
    from synthesis.io import InputError
    from synthesis.sizing import box_vertices
    with pytest.raises(InputError, match="^no choice of motor senses keeps every drive unidirectional$"):
        best_senses(sympy.Matrix([[1, 0, 0]]), box_vertices([10]), "total")


@pytest.mark.parametrize("seed", range(3))
def test_pareto_front_is_brute_force_domination(one_joint, seed):
    """pareto_front on designs with random (total, gears, moving actuators): a design is marked exactly when no
    other is no worse in all three and differs (brute force).  Catches strict and weak domination swapped."""
    import dataclasses
    import sympy
    from synthesis.design.rank import pareto_front
    rng = np.random.default_rng(seed)
    base = one_joint[0][0]
    designs = [dataclasses.replace(base, actuator_limits=(sympy.Integer(int(t)), sympy.Integer(0)), gears=int(g),
                                   moving_actuators=int(m)) for t, g, m in rng.integers(0, 3, (8, 3))]
    keys = [(int(d.total), d.gears, d.moving_actuators) for d in designs]
    want = [not any(all(o <= m for o, m in zip(other, mine)) and other != mine for other in keys) for mine in keys]
    assert pareto_front(designs) == want


@pytest.mark.parametrize("extra, words", [
    ("[gears]\nmax_gears = 2\n", "more than 2 gears"),
    ("[motor]\nmax_torque = 1\n", "exceeds max_torque 1 N m"),
])
def test_a_pattern_without_a_design_says_why(extra, words):
    """One joint, T = 10, W = 2, V = 20: a train needs more than 2 wheels (each drive its own reduction of ~10, one
    stage at most 10 with teeth 10..100), and the least largest rating is T / |a| ≥ T W / V = 1, so max_torque 1 N m
    leaves no margin once the speed margin δ is kept (|a| < V / W).  Both reject the pattern naming the limit.
    Catches the limits ignored (a design returned)."""
    from synthesis.design.rank import Rejection, design_pattern
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, one_joint_requirement(extra))
    assert isinstance(result, Rejection) and words in result.reason


def test_a_torque_limit_above_the_least_largest_rating_keeps_designs():
    """max_torque 1.1 N m lies above T W / ((1 − δ) V) ≈ 1.02: designs remain, each with largest rating ≤ 1.1.
    Catches the torque comparison inverted."""
    from synthesis.design.rank import design_pattern
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, one_joint_requirement("[motor]\nmax_torque = 1.1\n"))
    assert isinstance(result, list) and result and all(d.largest <= 1.1 for d in result)


def one_joint_requirement(extra: str):
    """ONE_JOINT with one extra key in its table (``[motor]\nkey = …`` or ``[gears]\nkey = …``)."""
    table, line = extra.split("\n", 1)
    text = ('dof = 1\n[requirements]\nbox = [10]\njoint_speed = [2]\n[motor]\nmax_speed = 20\n'
            '[gears]\nteeth = "10..100"\nmax_stages = 2\n')
    head = text.index(table) + len(table) + 1
    if table == "[motor]":
        head = text.index("\n", text.index("max_speed")) + 1
    return requirement_from_text(text[:head] + line + text[head:])


def test_the_json_of_a_design_holds_its_exact_numbers(one_joint):
    """Design.to_dict: exact numbers as strings (limits, total, largest, speeds, A), the contract's keys and the gear
    table's; a float limit makes the total a JSON float; no gear table means an infinite gearbox mass.  Catches
    a key renamed or dropped and floats printed as strings."""
    import dataclasses
    import sympy
    d = one_joint[0][0]
    data = d.to_dict()
    assert data["actuator_limits"] == [str(x) for x in d.actuator_limits] and data["total"] == str(d.total)
    assert data["largest"] == str(max(d.actuator_limits)) and data["motor_speeds"] == [str(v) for v in d.motor_speeds]
    assert data["structure_matrix"] == [[str(x) for x in d.structure_matrix.row(0)]]
    assert (data["pattern"], data["rank"], data["gears"], data["largest_gear"], data["moving_actuators"], data["nonzeros"],
            data["pareto"], data["flipped_drives"], data["backlash_control_after_loss"]) == \
        ("g2-1", 1, d.gears, d.largest_gear, 0, 2, True, list(d.flipped), False)
    assert data["wheels"] == d.gear_table.wheels and data["gearbox_mass_kg"] == d.gearbox_mass and data["spec"] == d.spec
    assert data["reflected_inertia_kgm2"] == list(d.gear_table.reflected_inertia)
    assert data["pattern_front"] is True and "gear_table" in data and "end_effector" not in data
    mixed = dataclasses.replace(d, actuator_limits=(0.25, sympy.Rational(1, 2)), gear_table=None)
    assert mixed.total == 0.75 and isinstance(mixed.total, float) and mixed.to_dict()["total"] == 0.75
    assert mixed.to_dict()["actuator_limits"] == [0.25, "1/2"] and mixed.gearbox_mass == float("inf")
    assert "wheels" not in mixed.to_dict()


def test_shift_false_keeps_only_wheels_above_the_undercut_limit():
    """gears.shift = false: no wheel below z_min = 2 / sin²α (ISO 53 rack, α = 20°: 17.1 teeth).  With teeth 18..100
    the designs remain, each smallest wheel ≥ 18; with 17..100 the trains found use 17-tooth pinions, so the
    pattern is rejected naming the limit.  Catches the filter inverted or skipped."""
    import math
    from synthesis.design.rank import Rejection, design_pattern, search_designs
    from synthesis.spec import spec_from_text
    z_min = 2 / math.sin(math.radians(20)) ** 2
    one = dict(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=2, extra="shift = false\n")
    designs, _ = search_designs(requirement(teeth="18..100", **one))
    assert designs and all(min(spec_from_text(d.spec).teeth.values()) >= z_min for d in designs)
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, requirement(teeth="17..100", **one))
    assert isinstance(result, Rejection)
    assert result.reason == f"a wheel of 17 teeth is below the undercut limit z_min = {z_min:.1f} and gears.shift = false"


def test_end_effector_designs_carry_the_exact_route_ratings():
    """The end-effector form: exact_design of the paper's spec rates its exact A by Performance.rate (the route of
    ``synthesis size --spec … --pose``), exact at a pose of multiples of π, with the route and floats in
    end_effector; over a workspace grid each limit is the largest over the grid, never below 0.  Catches the
    route's limits replaced by floats (or, at a pose of no closed form, 0.5 rad, the floats by None), a key of
    end_effector renamed and the workspace's clamp dropped."""
    from pathlib import Path
    from synthesis.design.rank import exact_design
    from synthesis.spec import load_spec
    root = Path(__file__).parents[1]
    text = (root / "examples" / "requirement-2dof-effector.toml").read_text()
    spec = load_spec(root / "examples" / "experimental-arm.toml")
    r = requirement_from_text(text)
    d = exact_design(spec, r)
    rated = r.performance.rate(spec.numeric_structure_matrix())
    assert d.actuator_limits == tuple(x.limit.exact for x in rated.drives)
    assert d.end_effector == {"route": "exact", "limits_float": [x.limit.value for x in rated.drives],
                              "loads": [x.loads for x in rated.drives]}
    assert d.flipped == tuple(rated.flipped_drives) and "[requirements]" in d.spec and "[arm]" in d.spec
    assert d.to_dict()["end_effector"] == d.end_effector
    import tomllib
    tables = tomllib.loads(d.spec)
    assert tables["requirements"] == {"pose": ["pi/6", "pi/2"], "accel": 2, "vel": 0.5}
    assert tables["arm"] == tomllib.loads(text)["arm"]
    numeric = requirement_from_text(text.replace('pose = ["pi/6", "pi/2"]', "pose = [0.5, 1.2]"))
    dn = exact_design(spec, numeric)
    floats = [x.limit.value for x in numeric.performance.rate(spec.numeric_structure_matrix()).drives]
    assert list(dn.actuator_limits) == floats and dn.end_effector["route"] == "numeric"
    w = requirement_from_text(text.replace('pose = ["pi/6", "pi/2"]', "workspace = 2"))
    dw = exact_design(spec, w)
    largest = w.performance.rate(spec.numeric_structure_matrix()).largest()
    assert dw.actuator_limits == tuple(max(0.0, v) for _, v, _ in largest)
    assert dw.end_effector["route"] == "workspace" and dw.end_effector["poses"] == [list(p) for _, _, p in largest]
    assert dw.end_effector["limits_float"] == list(dw.actuator_limits)


def test_one_joint_three_drives_least_largest_by_hand():
    """--objective max, n = 1, k = 3: each sense's drives share ±T, so with a group G of one sense the least largest
    rating is T / Σ_{j∈G} |a_j| for each of its drives; the least over the partitions (drive 1 in the + group) of
    max(T / Σ_+ |a|, T / Σ_− |a|) is the design's largest, and its total is no less than the least total.
    Catches the senses chosen or valued by the total under the max objective."""
    from synthesis.design.rank import search_designs
    designs, _ = search_designs(requirement(box="[10]", speed="[1]", max_speed="20", head="dof = 1\ndrives = 3"),
                                objective="max")
    assert designs
    for d in designs:
        a = [abs(x) for x in spec_matrix(d).row(0)]
        least = min(max(10 / sum(a[j] for j in plus), 10 / sum(a[j] for j in range(3) if j not in plus))
                    for plus in ((0,), (0, 1), (0, 2)))
        assert d.largest == least
    assert [float(d.largest) for d in designs] == sorted(float(d.largest) for d in designs)


def test_exact_and_float_totals_rank_exactly():
    """pareto_front compares rational totals exactly (1 and 1 + 10⁻²⁰ are different totals, the smaller dominates,
    though equal as floats) and float totals (the end-effector form) as floats.  Catches rationals compared as
    floats and floats not accepted."""
    import dataclasses
    import sympy
    from synthesis.design.rank import pareto_front
    base = dataclasses.replace(search_designs_one(), gears=8, moving_actuators=0)
    tiny = sympy.Rational(1, 10**20)
    exact = [dataclasses.replace(base, actuator_limits=(sympy.Integer(1) + tiny, sympy.Integer(0))),
             dataclasses.replace(base, actuator_limits=(sympy.Integer(1), sympy.Integer(0)))]
    assert pareto_front(exact) == [False, True]
    floats = [dataclasses.replace(base, actuator_limits=(0.5, 0.25)), dataclasses.replace(base, actuator_limits=(0.5, 0.5))]
    assert pareto_front(floats) == [True, False]


def search_designs_one():
    from synthesis.design.rank import search_designs
    return search_designs(requirement(**ONE_JOINT))[0][0]


ONE = dict(box="[10]", speed="[2]", max_speed="20", head="dof = 1")


def test_a_train_at_the_limits_is_kept():
    """teeth 10 and 100 only, one stage: each drive's reduction is exactly 100/10 = 10 = V/W, so the motors run at
    exactly V = 20 (allowed: |φ̇| ≤ V) and each rating is exactly T/10 = 1; max_torque = 1 N m is then met (a
    rating may equal it).  Catches the speed and torque limits made strict."""
    from synthesis.design.rank import search_designs
    text = requirement_text_one("10,100", 1)
    for r in (requirement_from_text(text), requirement_from_text(text.replace("max_speed = 20\n", "max_speed = 20\nmax_torque = 1\n"))):
        designs, rejected = search_designs(r)
        assert not rejected and designs
        d = designs[0]
        assert d.motor_speeds == (20, 20) and d.actuator_limits == (1, 1) and abs(d.structure_matrix[0, 0]) == 10


def requirement_text_one(teeth: str, stages: int) -> str:
    return ('dof = 1\n[requirements]\nbox = [10]\njoint_speed = [2]\n[motor]\nmax_speed = 20\n'
            f'[gears]\nteeth = "{teeth}"\nmax_stages = {stages}\n')


def test_every_allowed_stage_is_used_and_trains_are_not_repeated():
    """teeth 10..20 and three stages: one stage reaches 2 at most, so the reduction V/W = 10 is capped at 2³ = 8,
    which needs all three stages (A = ±8, negative: an odd number of external meshes).  No two designs share a
    train.  Catches the stage count not passed to the tolerance search, and the two searches (with internal
    meshes and without) not deduplicated."""
    from synthesis.design.rank import search_designs
    designs, _ = search_designs(requirement(teeth="10..20", stages=3, **ONE))
    assert designs and all(d.structure_matrix.tolist() == [[-8, -8]] for d in designs)
    specs = [d.spec for d in search_designs(requirement(**ONE_JOINT))[0]]
    assert len(specs) == len(set(specs))


def test_idlers_false_keeps_the_trains_without_idlers():
    """gears.idlers = false on one joint: its trains are plain reductions (no idler), so designs remain, none with an
    idler (line_trains).  Catches the filter inverted (only trains with idlers kept) or crashing."""
    from synthesis.design.rank import search_designs
    from synthesis.gears.specs import line_trains
    from synthesis.spec import spec_from_text
    designs, rejected = search_designs(one_joint_requirement("[gears]\nidlers = false\n"))
    assert designs and not rejected
    assert not any(line.idlers for d in designs for line in line_trains(spec_from_text(d.spec)))


def test_the_gear_bound_is_inclusive_and_shift_false_after_it_still_says_why():
    """max_gears equal to the fewest wheels of the unconstrained search keeps those designs (t.gears ≤ max_gears);
    with max_gears = 2 and shift = false no train is left before the undercut check, which must not fail on
    an empty list: the rejection names the gear bound and the pattern.  Catches the bound made strict and the
    undercut message computed over no trains."""
    from synthesis.design.rank import Rejection, design_pattern, search_designs
    fewest = min(d.gears for d in search_designs(requirement(**ONE_JOINT))[0])
    designs, _ = search_designs(one_joint_requirement(f"[gears]\nmax_gears = {fewest}\n"))
    assert designs and all(d.gears == fewest for d in designs)
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, requirement(stages=2, extra="max_gears = 2\nshift = false\n", **ONE))
    assert isinstance(result, Rejection) and result.pattern == "g2-1" and "more than 2 gears" in result.reason


def test_a_step_beyond_the_stages_reach_is_rejected_with_the_search_reason():
    """g3-1 on two joints, teeth 15..60, two stages: the optimum's step on link 1 is −16, beyond what two external
    stages (at most 4 each, ratios 1/16..16 of one sign) realise, so the pattern is rejected naming the stages
    and the tolerance search's own reason (the line and the ratio).  Catches the reason or the pattern lost."""
    from synthesis.design.rank import Rejection, design_pattern
    (pattern,) = [p for p in admissible_patterns(2, 3) if p.name == "g3-1"]
    result = design_pattern(pattern, requirement(teeth="15..60", stages=2))
    assert isinstance(result, Rejection) and result.pattern == "g3-1"
    assert result.reason.startswith("no train within 2 stages reaches the optimum ratios: line 1 ")
    assert result.to_dict() == {"pattern": "g3-1", "reason": result.reason}


def test_the_torque_message_names_the_rating_and_the_remedy():
    """The max_torque rejection is one line: the least largest rating in N m with its exact value, the limit, and
    what to change.  Catches a unit or the remedy lost."""
    import re
    from synthesis.design.rank import design_pattern
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, one_joint_requirement("[motor]\nmax_torque = 1\n"))
    assert re.fullmatch(r"the motor speed limit leaves no torque margin: the least largest rating [0-9.]+ N m \(\d+/\d+\) "
                        r"exceeds max_torque 1 N m: raise \[motor\] max_torque \(or max_speed\), or relax \[requirements\]",
                        result.reason)


def test_exact_design_of_the_paper_train_counts_by_hand():
    """The paper's g2s-2 spec (columns [1, 2], [1, 1], [2, 2]): one motor on axis 2 rides on link 1 (moving 1), four
    non-zeros, as many gears as teeth; the default objective is the total (as the box form's Eq. 25 ratings of
    a three-drive spec re-read are the design's own).  Catches the moving actuators miscounted."""
    from pathlib import Path
    from synthesis.design.rank import exact_design, search_designs
    from synthesis.spec import load_spec, spec_from_text
    spec = load_spec(Path(__file__).parents[1] / "examples" / "experimental-arm.toml")
    d = exact_design(spec, requirement(stages=3))
    assert (d.moving_actuators, d.nonzeros, d.gears) == (1, 4, len(spec.teeth))
    # the requirement's gear keys, not the spec's module 1 and offsets [50], size the table: module "auto" (ISO 54
    # per step) sizes the steps from their torques, so not every mesh keeps 1 mm, and no offset is imposed
    assert spec.module == 1 and {row.rating.mesh.module for row in d.gear_table.rows} != {1}
    assert d.gear_table.safe
    r3 = requirement(box="[10]", speed="[1]", max_speed="20", head="dof = 1\ndrives = 3")
    (best, *_), _ = search_designs(r3)
    again = exact_design(spec_from_text(best.spec), r3)
    assert again.actuator_limits == best.actuator_limits and again.flipped == best.flipped


def test_a_worker_returns_its_index_and_the_patterns_design():
    """The pool's worker (_indexed) returns the index it was given with design_pattern's result, so that results land
    in catalog order (run here in-process: the pool's forked children are invisible to coverage)."""
    from synthesis.design.rank import _indexed, design_pattern
    (pattern,) = admissible_patterns(1, 2)
    r = requirement(**ONE_JOINT)
    index, result = _indexed((7, (pattern, r, "total")))
    assert index == 7 and [d.spec for d in result] == [d.spec for d in design_pattern(pattern, r)]


def test_best_senses_by_hand_for_one_joint_and_three_drives():
    """A = [1, 2, 4], T = 10 (n = 1, k = 3), drive 1 kept positive.  Each sense's drives must reach ±T: the least
    total is min over the partitions of T/max_+|a| + T/max_−|a| = 10/2 + 10/4 = 15/2; the least largest is
    min of max(T/Σ_+|a|, T/Σ_−|a|) = max(10/3, 10/4) = 10/3 with drive 3 flipped.  The partition {1, 3} / {2} has
    least-max ratings (0, 5, 5/2), largest 5 but sum 15/2, below the 55/6 of (10/3, 10/3, 5/2).  Catches the senses
    valued by the total under the max objective."""
    import sympy
    from synthesis.design.rank import best_senses
    from synthesis.sizing import box_vertices
    A = sympy.Matrix([[1, 2, 4]])
    _, flipped, sizing = best_senses(A, box_vertices([10]), "max")
    assert max(sizing.actuator_limits) == sympy.Rational(10, 3) and flipped == (3,)
    _, _, sizing = best_senses(A, box_vertices([10]), "total")
    assert sum(sizing.actuator_limits) == sympy.Rational(15, 2)


def test_the_gear_table_is_built_from_the_requirements_gear_keys():
    """[gears] module = 2 (fixed, no offsets for one joint), pressure_angle = 25, material = "C45", min_safety = [1.5,
    1.1]: every mesh of each design's table has module 2 mm and 25°, the table names C45 and those minima, and its
    dynamic factor K_v exceeds 1 (ISO 6336: the wheels turn at the motor speeds).  With module 1/2 mm and minima
    of 50 no table is buildable, and the pattern is rejected saying so.  Catches a gear key not passed on."""
    from synthesis.design.rank import Rejection, design_pattern, search_designs
    keys = 'module = 2\noffsets = []\npressure_angle = 25\nmaterial = "C45"\nmin_safety = [1.5, 1.1]\n'
    designs, rejected = search_designs(requirement(stages=2, extra=keys, **ONE))
    assert designs and not rejected
    for d in designs:
        table = d.gear_table
        assert (table.material, table.min_safety) == ("C45", (1.5, 1.1))
        assert all((row.rating.mesh.module, row.rating.mesh.pressure_angle) == (2, 25) for row in table.rows)
        assert all(row.rating.factors["K_v"] > 1 for row in table.rows)
    (pattern,) = admissible_patterns(1, 2)
    result = design_pattern(pattern, requirement(stages=2, extra="module = 0.5\noffsets = []\nmin_safety = [50, 50]\n", **ONE))
    # the table's first finding is reported: line 1's motor reductions, whose ~1 N m no 1/2 mm module carries at S_F = 50
    assert isinstance(result, Rejection)
    assert result.reason.startswith("the gear table is not buildable: line 1, motor reductions: no module up to 1/2 mm")


def test_a_patterns_designs_are_its_front():
    """design_pattern returns the pattern's front over (total, wheels, gearbox mass): no returned design is no worse than
    another in all three and better in one (brute force).  Catches dominance read as strictly better in all three
    (designs with as many wheels as a better one kept)."""
    from synthesis.design.rank import design_pattern
    for r in (requirement(**ONE_JOINT), requirement(box="[10]", speed="[2]", max_speed="30", head="dof = 1", stages=2),
              requirement(box="[10]", speed="[2]", max_speed="20", head="dof = 1", stages=2, teeth="15..100")):
        (pattern,) = admissible_patterns(1, 2)
        designs = design_pattern(pattern, r)
        keys = [(d.total, d.gears, d.gearbox_mass) for d in designs]
        assert designs
        for mine in keys:
            assert not any(all(o <= m for o, m in zip(other, mine)) and other != mine for other in keys)
