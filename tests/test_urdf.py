"""Arms from URDF (synthesis.urdf, [arm] urdf = ...): reading, refusing, and the same ratings as the TOML arm."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy

from synthesis.design.requirement import requirement_from_text
from synthesis.dynamics import numeric_model, terms_at_pose
from synthesis.effector import rate_drives
from synthesis.io import InputError
from synthesis.simulate import spec_arm
from synthesis.spec import load_spec
from synthesis.urdf import UrdfError, read_urdf, urdf_from_text

EXAMPLES = Path(__file__).parents[1] / "examples"
R = sympy.Rational

INERTIAL = '<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>'


def robot(*parts: str) -> str:
    return '<robot name="r">' + "".join(parts) + "</robot>"


def link(name: str, inertial: str = INERTIAL) -> str:
    return f'<link name="{name}">{inertial}</link>'


def joint(name: str, parent: str, child: str, kind: str = "revolute", extra: str = "") -> str:
    limit = '<limit lower="-1" upper="1" effort="5" velocity="2"/>' if kind == "revolute" else ""
    return f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{limit}{extra}</joint>'


@pytest.mark.slow
def test_the_spatial_arm_from_urdf_equals_its_toml_table():
    toml, urdf = load_spec(EXAMPLES / "spatial-arm.toml"), load_spec(EXAMPLES / "spatial-arm-urdf.toml")
    assert urdf.arm_model.kind == "chain" and urdf.arm_model.exact
    a, b = numeric_model(toml.arm_model), numeric_model(urdf.arm_model)
    for q in np.random.default_rng(1).uniform(-1.4, 1.4, (5, 3)):
        assert np.allclose(a.mass_matrix(q), b.mass_matrix(q), rtol=0, atol=1e-12)
        assert np.allclose(a.gravity(q), b.gravity(q), rtol=0, atol=1e-12)
        pose = [float(x) for x in q]
        ra = rate_drives(toml.numeric_structure_matrix(), toml.arm_model, accel=1, vel=1, pose=pose)
        rb = rate_drives(urdf.numeric_structure_matrix(), urdf.arm_model, accel=1, vel=1, pose=pose)
        assert np.allclose([d.limit.value for d in ra.drives], [d.limit.value for d in rb.drives], rtol=0, atol=1e-12)
    # at a pose of multiples of pi both are exact, and equal
    pose = [0, "pi/2", "-pi/2"]
    ta, tb = terms_at_pose(toml.arm_model, pose), terms_at_pose(urdf.arm_model, pose)
    assert tb.exact and ta.f == tb.f and ta.G == tb.G
    A = toml.numeric_structure_matrix()
    assert [d.limit.exact for d in rate_drives(A, toml.arm_model, accel=1, vel=1, pose=pose).drives] == \
           [d.limit.exact for d in rate_drives(A, urdf.arm_model, accel=1, vel=1, pose=pose).drives]


def test_the_project_arm_merges_fixed_links_and_snaps_right_angles():
    chain = read_urdf(EXAMPLES / "three-dof-arm.urdf")
    assert [l.name for l in chain.links] == ["column", "upper_arm", "forearm"]  # the fixed pedestal does not move
    assert chain.links[0].origin == (0, 0, R(1, 10))  # mount 0.05 + waist 0.05
    assert chain.links[1].rotation == sympy.Matrix([[1, 0, 0], [0, 0, -1], [0, 1, 0]])  # roll pi/2, exact
    forearm = chain.links[2]
    assert forearm.mass == R(17, 10)  # with the 0.6 kg payload at 0.28
    assert forearm.com == ((R(11, 10) * R(13, 100) + R(6, 10) * R(28, 100)) / R(17, 10), 0, 0)
    assert forearm.inertia[1, 1] == R(1, 100) + R(11, 10) * (forearm.com[0] - R(13, 100)) ** 2 \
        + R(6, 10) * (R(28, 100) - forearm.com[0]) ** 2
    assert chain.tip == (R(34, 100), 0, 0)  # the massless tool frame, 6 cm beyond the payload
    assert [l.effort for l in chain.links] == [60, 60, 20] and chain.links[2].velocity == 3
    assert chain.links[1].limits == (R(-14, 10), R(16, 10))


def test_an_inertial_frame_is_turned_into_the_link_frame():
    chain = read_urdf(EXAMPLES / "spatial-arm.urdf")
    assert chain.links[0].inertia == sympy.diag(R(3, 100), R(3, 100), R(2, 100))  # pitched by pi/2: izz = 0.02
    assert chain.links[0].com == (0, 0, R(15, 100))


def test_continuous_joints_turn_a_full_circle():
    chain = read_urdf(EXAMPLES / "six-dof-arm.urdf")
    assert chain.dof == 6 and chain.links[5].limits == (-sympy.pi, sympy.pi) and chain.links[5].effort == 28
    assert chain.effector == ("x", "y", "z", "rx", "ry", "rz")


def test_a_branched_tree_needs_tip_and_its_side_branch_is_merged():
    text = robot(link("base", ""), link("a"), link("b"), link("camera"), link("c"),
                 joint("j1", "base", "a"), joint("j2", "a", "b"), joint("j3", "b", "c"),
                 joint("cam", "a", "camera", "fixed", '<origin xyz="0 1 0"/>'))
    with pytest.raises(UrdfError, match=r"^arm.urdf: the tree branches below 'base' \(leaves 'c', 'camera'\): give tip$"):
        urdf_from_text(text, "arm.urdf")
    chain = urdf_from_text(text, "arm.urdf", tip="c")
    assert chain.dof == 3 and chain.links[0].mass == 2 and chain.links[0].com == (0, R(1, 2), 0)
    two = urdf_from_text(text, "arm.urdf", tip="b", effector=["x", "y"])
    assert two.dof == 2 and two.links[1].mass == 2  # link c, held at 0, rides on b


@pytest.mark.parametrize("text,message", [
    (robot(link("base", ""), link("a", ""), joint("j", "base", "a")),
     "arm.urdf: link 'a': a moving link needs an <inertial> (its mass and inertia)"),
    (robot(link("base", ""), link("a", INERTIAL.replace('value="1"', 'value="-2"')), joint("j", "base", "a")),
     "arm.urdf: link 'a': mass must be positive, got -2"),
    (robot(link("base", ""), link("a", INERTIAL.replace('ixy="0"', 'ixy="0.02"')), joint("j", "base", "a")),
     "arm.urdf: link 'a': inertia is not positive definite"),
    (robot(link("base", ""), link("a", INERTIAL.replace('izz="0.01"', 'izz="0.03"')), joint("j", "base", "a")),
     "arm.urdf: link 'a': inertia breaks the triangle inequality (principal moments 0.01, 0.01, 0.03: "
     "each must be at most the sum of the other two)"),
    (robot(link("base", ""), link("a"), link("b"), joint("j1", "base", "a"), joint("j2", "a", "b"), joint("j3", "b", "a")),
     "arm.urdf: link 'a' has two parent joints, 'j1' and 'j3' (a loop: URDF describes trees)"),
    (robot(link("base", ""), link("a"), joint("j", "base", "forearm")),
     "arm.urdf: joint 'j': unknown child link 'forearm'"),
    (robot(link("base", ""), link("a"), joint("slide", "base", "a", "prismatic")),
     "arm.urdf: joint 'slide': prismatic joints are not supported (only revolute, continuous and fixed)"),
    (robot(link("base", ""), link("a"), joint("j", "base", "a", extra='<axis xyz="0 0 0"/>')),
     "arm.urdf: joint 'j': the axis is the zero vector"),
    (robot(link("base", ""), link("a"), joint("j", "base", "a", "revolute").replace('lower="-1"', 'lower="2"')),
     "arm.urdf: joint 'j': limit lower (2) must be below upper (1)"),
    (robot(link("base", ""), link("a"), joint("j", "base", "a", "fixed")),
     "arm.urdf: no revolute or continuous joint between base and tip"),
    ('<robot name="r"><link name="a">', "arm.urdf: malformed XML: "),
])
def test_bad_urdfs_get_one_line_naming_the_element(text, message):
    with pytest.raises(UrdfError) as err:
        urdf_from_text(text, "arm.urdf")
    line = str(err.value)
    assert "\n" not in line
    assert line == message or (message.endswith(": ") and line.startswith(message))


def test_a_pure_loop_is_refused():
    # every link has a parent: there is no root, the walk up goes round
    text = robot(link("a"), link("b"), joint("j1", "a", "b"), joint("j2", "b", "a"))
    with pytest.raises(UrdfError, match="^arm.urdf: the joints form a loop through link 'a'$"):
        urdf_from_text(text, "arm.urdf")


def test_unknown_base_or_tip_and_effector_choices():
    text = robot(link("base", ""), link("a"), joint("j", "base", "a"))
    with pytest.raises(UrdfError, match="^arm.urdf: unknown tip link 'hand'$"):
        urdf_from_text(text, "arm.urdf", tip="hand")
    with pytest.raises(InputError, match="a chain of 1 joints needs effector"):
        urdf_from_text(text, "arm.urdf")
    assert urdf_from_text(text, "arm.urdf", effector=["rz"]).effector == ("rz",)


def _write_spec(tmp_path: Path, urdf: str, extra: str = "") -> Path:
    (tmp_path / "arm.urdf").write_text(urdf)
    spec = tmp_path / "spec.toml"
    spec.write_text('pattern = "g2s-2"\n[teeth]\nN1 = 64\nN2 = 16\n[arm]\nurdf = "arm.urdf"\neffector = ["x", "z"]\n'
                    'gravity = [0, 0, -9.81]\n' + extra)
    return spec


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "synthesis", *args], capture_output=True, text=True)


PLANAR = robot(link("base", ""), link("a", INERTIAL.replace('<mass', '<origin xyz="0.15 0 0"/><mass')),
               link("b", INERTIAL.replace('<mass', '<origin xyz="0.1 0 0"/><mass')), link("tool0", ""),
               joint("shoulder", "base", "a", extra='<axis xyz="0 -1 0"/>'),
               joint("elbow", "a", "b", extra='<origin xyz="0.3 0 0"/><axis xyz="0 -1 0"/>'),
               joint("flange", "b", "tool0", "fixed", '<origin xyz="0.25 0 0"/>'))


@pytest.mark.slow
def test_size_reads_a_urdf_spec_and_fills_the_box_from_its_efforts(tmp_path):
    spec = _write_spec(tmp_path, PLANAR)
    out = _cli("size", "--spec", str(spec), "--pose", "[0.3, 1.2]", "--accel", "1", "--vel", "1", "--format", "json")
    assert out.returncode == 0, out.stderr
    assert len(json.loads(out.stdout)["drives"]) == 3
    out = _cli("size", "--spec", str(spec))
    assert out.returncode == 0, out.stderr
    assert f"required box |tau_i| <= [5, 5]: the effort limits of {tmp_path / 'arm.urdf'}" in out.stderr
    assert load_spec(spec).required.to_dict()["box_from"] == str(tmp_path / "arm.urdf")


@pytest.mark.slow
def test_a_bad_urdf_exits_2_with_one_line(tmp_path):
    spec = _write_spec(tmp_path, PLANAR.replace('<joint name="elbow" type="revolute"', '<joint name="elbow" type="prismatic"'))
    out = _cli("size", "--spec", str(spec), "--pose", "[0.3, 1.2]", "--accel", "1", "--vel", "1")
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0
    assert f"{tmp_path / 'arm.urdf'}: joint 'elbow': prismatic joints are not supported" in out.stderr
    (tmp_path / "spec.toml").write_text('pattern = "g2s-2"\n[arm]\nurdf = "missing.urdf"\n')
    out = _cli("size", "--spec", str(tmp_path / "spec.toml"), "--box", "[1, 1]")
    assert out.returncode == 2 and "[arm].urdf: no such file" in out.stderr


def test_design_takes_joint_speed_from_the_urdf(tmp_path):
    (tmp_path / "arm.urdf").write_text(PLANAR)
    text = ('dof = 2\n[requirements]\npose = [0.3, 1.2]\naccel = 1\nvel = 1\n[motor]\nmax_speed = 50\n'
            '[gears]\nteeth = "10..40"\nmax_stages = 1\n[arm]\nurdf = "arm.urdf"\neffector = ["x", "z"]\n')
    r = requirement_from_text(text, str(tmp_path / "req.toml"))
    assert r.joint_speed == (2, 2) and r.performance is not None
    assert r.notes() == [f"requirements.joint_speed = [2, 2]: the velocity limits of {tmp_path / 'arm.urdf'}"]
    assert r.to_dict()["from_urdf"] == {"joint_speed": str(tmp_path / "arm.urdf")}
    assert Path(r.performance.arm_table["urdf"]).is_absolute()  # a design's spec elsewhere names the same file
    box = requirement_from_text(text.replace("pose = [0.3, 1.2]\naccel = 1\nvel = 1\n", ""), str(tmp_path / "req.toml"))
    assert box.box == (5, 5) and box.performance is None and dict(box.from_urdf).keys() == {"joint_speed", "box"}


def test_simulate_takes_a_urdf_arm():
    toml, urdf = spec_arm(load_spec(EXAMPLES / "spatial-arm.toml")), spec_arm(load_spec(EXAMPLES / "spatial-arm-urdf.toml"))
    q, qd = np.array([0.2, 0.4, -0.7]), np.array([0.5, -0.3, 0.8])
    assert np.allclose(toml.mass_matrix(q), urdf.mass_matrix(q), atol=1e-12)
    assert np.allclose(toml.bias(q, qd), urdf.bias(q, qd), atol=1e-12)
    assert np.allclose(toml.tip(q), urdf.tip(q), atol=1e-12)


def test_the_package_exports_the_urdf_reader_and_the_chain():
    """`synthesis.read_urdf` and `synthesis.SerialChain` are the module's own (they were reachable only as
    synthesis.urdf.read_urdf and synthesis.chain.SerialChain); reading the spatial arm's URDF through the
    package gives the chain whose mass matrix equals the TOML table's at a random pose."""
    import synthesis
    from synthesis.chain import SerialChain

    assert synthesis.read_urdf is read_urdf and synthesis.SerialChain is SerialChain
    assert {"read_urdf", "SerialChain"} <= set(synthesis.__all__)
    chain = synthesis.read_urdf(EXAMPLES / "spatial-arm.urdf")
    assert isinstance(chain, synthesis.SerialChain)
    q = np.random.default_rng(2).uniform(-1.4, 1.4, 3)
    toml = numeric_model(load_spec(EXAMPLES / "spatial-arm.toml").arm_model)
    assert np.allclose(numeric_model(chain).mass_matrix(q), toml.mass_matrix(q), rtol=0, atol=1e-12)
