"""synthesis.design.requirement: every key of a requirement read exactly, each bad key named (issue 26).

A full requirement (FULL) with each line wrong in turn must be refused with an InputError naming the
file and the key (DESIGN.md: one clear line, exit status 2 at the CLI); each key of FULL must land in its
field as an exact rational.  The expectations are the TOML file's own values and the documented bounds.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from synthesis.design.requirement import requirement_from_text
from test_mutants_design import requirement


# --- requirement: each key read, each bad key named ------------------------------------------------

FULL = ('dof = 2\ndrives = 4\n[requirements]\nbox = [80, 40.5]\njoint_speed = [2, 1.5]\n[motor]\nmax_speed = 120\n'
        'max_torque = 5\n[gears]\nteeth = "15..100"\nmax_stages = 3\nmodule = 1.5\noffsets = [50]\nmax_gears = 20\n'
        'idlers = false\nmaterial = "42CrMo4"\npressure_angle = 25\nmin_safety = [1.5, 1.1]\nshift = false\n')


def test_every_key_of_a_full_requirement_is_read_exactly():
    """Each key of FULL lands in its field, decimals as exact rationals (40.5 = 81/2, 1.5 = 3/2), the teeth range
    expanded, and to_dict gives them back as strings (the JSON contract).  Catches a key read into another
    field, a float where a rational is due, and a default overriding the file."""
    from sympy import Rational as R
    r = requirement_from_text(FULL)
    assert (r.dof, r.drives, r.box, r.joint_speed, r.max_speed, r.max_torque) == (2, 4, (80, R(81, 2)), (2, R(3, 2)), 120, 5)
    assert all(isinstance(x, R) for x in (*r.box, *r.joint_speed, r.max_speed, r.max_torque, r.module))
    assert (r.teeth, r.max_stages, r.module, r.offsets, r.max_gears, r.idlers) == (tuple(range(15, 101)), 3, R(3, 2), (50,), 20, False)
    assert (r.material, r.pressure_angle, r.min_safety, r.shift, r.performance) == ("42CrMo4", 25, (1.5, 1.1), False, None)
    assert r.search_module == R(3, 2)
    d = r.to_dict()
    assert d == {"dof": 2, "drives": 4, "box": ["80", "81/2"], "joint_speed": ["2", "3/2"], "max_speed": "120",
                 "max_torque": "5", "teeth": "15..100", "max_stages": 3, "module": "3/2", "offsets": ["50"],
                 "max_gears": 20, "idlers": False,
                 "gears": {"module": "3/2", "material": "42CrMo4", "pressure_angle": "25", "min_safety": [1.5, 1.1],
                           "shift": False}}


def test_the_defaults_of_a_minimal_requirement():
    """Without the optional keys: drives = dof + 1, no torque or gear limit, idlers allowed, module "auto" (its
    search module None), 42CrMo4 at 20°, S_min (1.4, 1.0), shift on; a teeth list prints as A,B,C; speed_span =
    (largest/smallest)^stages = (40/10)^2 = 16 by hand.  Catches a default changed."""
    from synthesis.design.requirement import speed_span
    r = requirement(teeth="10,20,40", stages=2)
    assert (r.drives, r.max_torque, r.max_gears, r.idlers, r.module, r.offsets, r.search_module) == (3, None, None, True, None, None, None)
    assert (r.material, r.pressure_angle, r.min_safety, r.shift) == ("42CrMo4", 20, (1.4, 1.0), True)
    assert r.to_dict()["teeth"] == "10,20,40" and "max_gears" not in r.to_dict() and r.to_dict()["max_torque"] is None
    assert speed_span(r) == 16.0
    auto = requirement(extra='module = "auto"\noffsets = [60]\n')
    assert (auto.module, auto.search_module, auto.offsets) == ("auto", None, (60,))
    assert auto.to_dict()["module"] == "auto" and auto.to_dict()["offsets"] == ["60"]
    assert requirement(extra='module = "auto"\n').to_dict().get("offsets") is None


def _swap(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


BAD = [  # (old line, new line, words the one-line error must hold)
    ("dof = 2", "dof = 0", "dof must be an integer >= 1, got 0"),
    ("dof = 2", "dof = true", "dof must be an integer >= 1, got True"),
    ("dof = 2", 'dof = "2"', "dof must be an integer >= 1"),
    ("drives = 4", "drives = 2", "drives must be an integer >= 3, got 2"),
    ("drives = 4", "colour = 4", "unknown key colour"),
    ("box = [80, 40.5]", "box = [80]", "requirements.box must be a list of 2 numbers (one per joint)"),
    ("box = [80, 40.5]", "box = [80, 0]", "requirements.box[2] must be positive, got 0"),
    ("box = [80, 40.5]", "box = [80, -1]", "requirements.box[2] must be positive, got -1"),
    ("box = [80, 40.5]", 'box = [80, "x"]', "requirements.box[2] must be a number"),
    ("box = [80, 40.5]", "box = [80, true]", "requirements.box[2] must be a number"),
    ("box = [80, 40.5]", "box = 80", "requirements.box must be a list of 2"),
    ("box = [80, 40.5]", "", "requirements.box is required"),
    ("box = [80, 40.5]", "box = [80, 40]\nspeed = 1", "unknown key requirements.speed"),
    ("joint_speed = [2, 1.5]", "", "requirements.joint_speed is required"),
    ("joint_speed = [2, 1.5]", "joint_speed = [2, 1.5, 1]", "requirements.joint_speed must be a list of 2"),
    ("max_speed = 120", "", "motor.max_speed is required"),
    ("max_speed = 120", "max_speed = 0", "motor.max_speed must be positive"),
    ("max_torque = 5", "max_torque = -5", "motor.max_torque must be positive"),
    ("max_torque = 5", "torque = 5", "unknown key motor.torque"),
    ('teeth = "15..100"', "", "gears.teeth is required"),
    ('teeth = "15..100"', "teeth = 15", "gears.teeth must be a string LOW..HIGH or A,B,C, got 15"),
    ("max_stages = 3", "", "gears.max_stages is required"),
    ("max_stages = 3", "max_stages = 0", "gears.max_stages must be an integer >= 1, got 0"),
    ("offsets = [50]", "", "gears.module and gears.offsets go together"),
    ("module = 1.5", "", "gears.module and gears.offsets go together"),
    ("module = 1.5", "module = 0", "gears.module must be positive"),
    ("offsets = [50]", "offsets = [50, 60]", "gears.offsets must be a list of 1 numbers"),
    ("max_gears = 20", "max_gears = 0", "gears.max_gears must be an integer >= 1, got 0"),
    ("idlers = false", "idlers = 0", "gears.idlers must be true or false, got 0"),
    ('material = "42CrMo4"', 'material = "wood"', "gears.material must be one of"),
    ("pressure_angle = 25", "pressure_angle = 31", "gears.pressure_angle must be between 10 and 30 degrees, got 31"),
    ("pressure_angle = 25", "pressure_angle = 9.5", "gears.pressure_angle must be between 10 and 30 degrees, got 19/2"),
    ("min_safety = [1.5, 1.1]", "min_safety = 1.5", "gears.min_safety must be [S_F, S_H], got "),
    ("min_safety = [1.5, 1.1]", "min_safety = [1.5]", "gears.min_safety must be a list of 2"),
    ("shift = false", "shift = 1", "gears.shift must be true or false, got 1"),
    ("[motor]", "[motor]\nmax_speed = 1\n[x]", "unknown key x"),
    ("max_stages = 3", "max_stages = 3\nmax_stages = 4", "malformed TOML"),
    ("max_speed = 120", "max_speed = nan", "numbers must be finite"),
    ("box = [80, 40.5]", "box = [80, 40]\npose = [0, 1]", "not both (box and pose)"),
    ("[motor]", "[arm]\nx = 1\n[motor]", "[arm] belongs to the end-effector form"),
]


@pytest.mark.parametrize("old, new, words", BAD, ids=[b[2][:40] for b in BAD])
def test_each_bad_key_is_an_input_error_naming_it(old, new, words):
    """FULL with one line wrong: an InputError naming the source and the key (DESIGN.md: one clear line).
    Catches a check dropped (the bad value accepted), a bound off by one, and the key misnamed."""
    from synthesis.io import InputError
    with pytest.raises(InputError) as err:
        requirement_from_text(_swap(FULL, old, new), "req.toml")
    assert str(err.value).startswith("req.toml: ") and words in str(err.value) and "\n" not in str(err.value)


def test_the_boundaries_of_each_check_are_accepted():
    """The least allowed values pass: dof 1 with drives 2, max_stages 1, max_gears 1, pressure angles 10 and 30, a
    one-joint arm's offsets []; the checks' bounds are inclusive.  Catches >= turned into >."""
    text = _swap(_swap(_swap(FULL, "max_stages = 3", "max_stages = 1"), "max_gears = 20", "max_gears = 1"),
                 "pressure_angle = 25", "pressure_angle = 10")
    r = requirement_from_text(text)
    assert (r.max_stages, r.max_gears, r.pressure_angle) == (1, 1, 10)
    assert requirement_from_text(_swap(FULL, "pressure_angle = 25", "pressure_angle = 30")).pressure_angle == 30
    one = requirement(box="[10]", speed="[2]", head="dof = 1\ndrives = 2", extra="module = 1\noffsets = []\n")
    assert (one.dof, one.drives, one.offsets) == (1, 2, ())


def test_read_requirement_names_a_missing_file(tmp_path):
    """A missing file is an InputError naming the path; a present one reads as its text does."""
    from synthesis.design.requirement import read_requirement
    from synthesis.io import InputError
    with pytest.raises(InputError, match="cannot read requirement .*nope.toml: No such file"):
        read_requirement(tmp_path / "nope.toml")
    (tmp_path / "r.toml").write_text(FULL)
    assert read_requirement(tmp_path / "r.toml") == requirement_from_text(FULL)


def test_missing_tables_are_named():
    """Without [motor], or with motor = 1 (not a table): "[motor] is required and must be a table"."""
    from synthesis.io import InputError
    start, end = FULL.index("[motor]"), FULL.index("[gears]")
    for text in (FULL[:start] + FULL[end:], "motor = 1\n" + FULL[:start] + FULL[end:]):
        with pytest.raises(InputError, match=r"req.toml: \[motor\] is required and must be a table"):
            requirement_from_text(text, "req.toml")


def test_a_urdf_arm_fills_the_missing_box_and_speeds_with_its_limits():
    """[arm] urdf = three-dof-arm.urdf (efforts 60, 60, 20 N m; velocities 2, 2, 3 rad/s): without box and joint_speed
    both are its limits, each named in notes() and from_urdf; a box given is kept and only the speeds are filled.
    Catches the limits swapped (velocity as the box) and a given box overwritten."""
    from pathlib import Path
    urdf = Path(__file__).parents[1] / "examples" / "three-dof-arm.urdf"
    base = (f'dof = 3\n[requirements]\n{{box}}[motor]\nmax_speed = 50\n[gears]\nteeth = "10..100"\nmax_stages = 2\n'
            f'[arm]\nurdf = "{urdf}"\n')
    r = requirement_from_text(base.format(box=""), "req.toml")
    assert (r.box, r.joint_speed, r.performance) == ((60, 60, 20), (2, 2, 3), None)
    assert r.from_urdf == (("joint_speed", str(urdf)), ("box", str(urdf)))
    notes = r.notes()
    assert any(n.startswith("requirements.joint_speed = [2, 2, 3]: the velocity limits of") for n in notes)
    assert any(n.startswith("requirements.box = [60, 60, 20]: the effort limits of") for n in notes)
    assert r.to_dict()["from_urdf"] == {"joint_speed": str(urdf), "box": str(urdf)}
    kept = requirement_from_text(base.format(box="box = [5, 6, 7]\n"), "req.toml")
    assert (kept.box, kept.joint_speed) == ((5, 6, 7), (2, 2, 3)) and [k for k, _ in kept.from_urdf] == ["joint_speed"]


EFFECTOR = (Path(__file__).parents[1] / "examples" / "requirement-2dof-effector.toml").read_text()


def test_the_end_effector_form_reads_its_performance():
    """The example's end-effector requirement: no box, a Performance with the file's pose, a_s, v_s and arm, and the
    JSON's end_effector that Performance's own; with drives = 4 it is refused (Eq. 26–44 need k = n + 1).
    Catches the performance table not read or read with the wrong arguments, and the drive check inverted."""
    import sympy
    from synthesis.io import InputError
    r = requirement_from_text(EFFECTOR, "eff.toml")
    assert r.box is None and r.performance is not None and (r.dof, r.drives) == (2, 3)
    assert r.performance.pose == (sympy.pi / 6, sympy.pi / 2) and (r.performance.accel, r.performance.vel) == (2, sympy.Rational(1, 2))
    assert r.performance.arm.dof == 2 and r.performance.arm_table["type"] == "planar"
    d = r.to_dict()
    assert d["box"] is None and d["end_effector"] == r.performance.to_dict()
    with pytest.raises(InputError) as err:
        requirement_from_text(EFFECTOR.replace("dof = 2", "dof = 2\ndrives = 4"), "eff.toml")
    assert str(err.value) == ("eff.toml: the end-effector form needs drives = dof + 1 (Eq. 26–44 decouple the drives "
                              "only then), got drives = 4")


def test_the_messages_of_the_form_checks_are_whole():
    """The one-line messages of the two forms, the module/offsets pair, the material list and a non-number angle,
    each in full: the user reads them as they are.  Catches a message mangled."""
    from synthesis.io import InputError
    cases = [
        (_swap(FULL, "[motor]", '[arm]\nx = 1\n[motor]'), "req.toml: [arm] belongs to the end-effector form (pose or "
         "workspace, accel, vel); the box form does not use it"),
        (_swap(FULL, "box = [80, 40.5]", ""), "req.toml: requirements.box is required (or the end-effector form: pose or "
         "workspace, accel, vel with [arm])"),
        (_swap(FULL, "offsets = [50]", ""), 'req.toml: gears.module and gears.offsets go together: give both or neither '
         '(or module = "auto")'),
        (_swap(FULL, 'material = "42CrMo4"', 'material = "wood"'), "req.toml: gears.material must be one of 42CrMo4, "
         "18CrNiMo7-6, C45, POM, got 'wood'"),
        (_swap(FULL, "pressure_angle = 25", 'pressure_angle = "20"'), "req.toml: gears.pressure_angle must be a number, got '20'"),
    ]
    for text, message in cases:
        with pytest.raises(InputError) as err:
            requirement_from_text(text, "req.toml")
        assert str(err.value) == message
    with pytest.raises(InputError, match=r"^<string>: dof must be an integer"):
        requirement_from_text(_swap(FULL, "dof = 2", "dof = 0"))


def test_the_gears_json_names_the_module_auto_or_exact():
    """to_dict's gears table: "auto" without a module and for module = "auto", the exact module otherwise."""
    assert requirement().to_dict()["gears"]["module"] == "auto"
    assert requirement(extra='module = "auto"\n').to_dict()["gears"]["module"] == "auto"
    assert requirement_from_text(FULL).to_dict()["gears"]["module"] == "3/2"


def test_a_file_read_names_itself_and_bad_bytes_are_an_input_error(tmp_path):
    """read_requirement passes the path on (an error inside names the file), reads UTF-8 (a τ in a comment), and a file
    that is not UTF-8 is an InputError naming it, not a crash."""
    from synthesis.design.requirement import read_requirement
    from synthesis.io import InputError
    path = tmp_path / "r.toml"
    path.write_text("# τ ≤ T\n" + _swap(FULL, "dof = 2", "dof = 0"), encoding="utf-8")
    with pytest.raises(InputError, match=f"^{path}: dof must be an integer"):
        read_requirement(path)
    path.write_bytes(b"dof = 2\n# \xff\xfe\n")
    with pytest.raises(InputError, match=f"^cannot read requirement {path}: "):
        read_requirement(path)
