"""synthesis.design.performance: the float Eq. 26–44 rater against the exact route, the grid by hand (issue 26).

The second method is :meth:`Performance.rate` — :func:`synthesis.effector.rate_drives`, the exact Eq. 26–44
of ``synthesis size --spec … --pose`` (tested on its own in test_effector*.py): the float rater the search
uses must give the same limits for any A, at a pose and over a workspace grid.  The grid of a joint with
limits [lo, hi] and N points is the cell midpoints lo + (i + 1/2)(hi − lo)/N.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
import sympy
from sympy import Rational as R

from synthesis.design.performance import _poses, float_rater, performance_from_table
from synthesis.design.requirement import requirement_from_text
from synthesis.io import InputError

EFFECTOR = (Path(__file__).parents[1] / "examples" / "requirement-2dof-effector.toml").read_text()
LINK = {"length": 1, "mass": 1, "com": R(1, 2), "inertia": R(1, 10), "limits": [R(1, 2), R(5, 2)]}
ARM = {"type": "planar", "gravity": [0, -10], "links": [LINK, LINK]}


def effector(need: str):
    """The example requirement with its pose/accel/vel lines replaced by ``need``."""
    start, end = EFFECTOR.index("pose = "), EFFECTOR.index("joint_speed")
    return requirement_from_text(EFFECTOR[:start] + need + "\n" + EFFECTOR[end:]).performance


MATRICES = [[[R(1024, 25), R(1024, 25), 0], [R(128, 25), 0, -24]], [[3, -2, 0], [1, 0, 5]], [[-2, 1, 0], [3, 0, 4]],
            [[1, 2, 0], [-1, 0, -3]]]


@pytest.mark.parametrize("need", ['pose = ["pi/6", "pi/2"]\naccel = 2\nvel = 0.5',
                                  'pose = [0.4, 1.1]\naccel = 1\nvel = 2\nweights = { accel = [1, 4], vel = [[2, 0.5], [0.5, 1]] }'])
@pytest.mark.parametrize("rows", MATRICES)
def test_float_rater_at_a_pose_is_the_exact_route(need, rows):
    """At a pose, each drive's float limit is rate_drives' (exact at multiples of π, floats elsewhere), 0 for a drive that
    never loads, for A's of either sense (Eq. 17 applied by the rater).  Catches a facet's weights w = c/(c·A_j)
    mutated, W_a⁻¹ or W_v⁻¹ misapplied, and the gravity term or the clamp at 0 lost."""
    p = effector(need)
    A = sympy.Matrix(rows)
    want = [d.limit.value for d in p.rate(A).drives]
    assert float_rater(p)(np.array(A.tolist(), dtype=float)) == pytest.approx(want, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("rows", MATRICES[:2])
def test_float_rater_over_a_workspace_is_the_exact_route_largest(rows):
    """workspace = 3: each drive's float limit is the largest over the grid of rate_drives' (clamped at 0).  Catches
    the grid's points mutated and the max over poses replaced."""
    p = effector("workspace = 3\naccel = 2\nvel = 0.5")
    A = sympy.Matrix(rows)
    want = [max(0.0, value) for _, value, _ in p.rate(A).largest()]
    assert float_rater(p)(np.array(A.tolist(), dtype=float)) == pytest.approx(want, rel=1e-9, abs=1e-12)


def test_the_workspace_grid_is_the_cell_midpoints():
    """workspace = 2 over the example's limits [-1.5, 1.5] and [0.2, 2.9]: midpoints (−0.75, 0.75) and (0.875, 2.225),
    every pair; a pose requirement gives its one pose in floats."""
    np.testing.assert_allclose(_poses(effector("workspace = 2\naccel = 2\nvel = 0.5")),
                               list(itertools.product([-0.75, 0.75], [0.875, 2.225])), rtol=1e-12)
    np.testing.assert_allclose(_poses(effector('pose = ["pi/6", "pi/2"]\naccel = 2\nvel = 0.5')), [(np.pi / 6, np.pi / 2)])


def test_a_zero_in_the_null_vector_is_inf_and_a_singular_pose_everywhere_is_an_error():
    """A with parallel columns 1, 2 (μ has a zero) cannot load every drive: every limit inf.  A stretched arm (q2 = 0) has
    a singular end-effector Jacobian, so a pose requirement there has no pose left: InputError."""
    p = effector('pose = [0.3, 0.7]\naccel = 2\nvel = 0.5')
    assert np.isinf(float_rater(p)(np.array([[1.0, 2.0, 0.0], [1.0, 2.0, 1.0]]))).all()
    with pytest.raises(InputError, match="singular at every pose"):
        float_rater(effector("pose = [0.3, 0]\naccel = 2\nvel = 0.5"))


def test_routes_json_and_size_arguments():
    """route: exact at multiples of π, numeric elsewhere, workspace for a grid; to_dict and the size arguments carry
    the same numbers (exact strings), the weights the identity when not given and as given otherwise;
    spec_requirements writes a terminating decimal as a number and 1/3 as a string."""
    exact = effector('pose = ["pi/6", "pi/2"]\naccel = 2\nvel = 0.5')
    assert exact.route == "exact" and exact.to_dict() == {
        "pose": ["pi/6", "pi/2"], "workspace": None, "accel": "2", "vel": "1/2",
        "weights": {"accel": [["1", "0"], ["0", "1"]], "vel": [["1", "0"], ["0", "1"]]}, "route": "exact",
        "size_arguments": ["--pose", '["pi/6", "pi/2"]', "--accel", "2", "--vel", "1/2"]}
    assert exact.spec_requirements() == {"pose": ["pi/6", "pi/2"], "accel": 2, "vel": R(1, 2)}
    numeric = effector("pose = [0.5, 1.2]\naccel = 1/3\nvel = 1\nweights = { vel = [1, 4] }".replace("1/3", '"1/3"'))
    assert numeric.route == "numeric" and numeric.spec_requirements() == {"pose": [R(1, 2), R(6, 5)], "accel": "1/3", "vel": 1}
    assert numeric.size_arguments() == ["--pose", '["1/2", "6/5"]', "--accel", "1/3", "--vel", "1",
                                        "--weights", '[["1", "0"], ["0", "1"]]', '[["1", "0"], ["0", "4"]]']
    grid = effector("workspace = 4\naccel = 2\nvel = 1")
    assert grid.route == "workspace" and grid.to_dict()["workspace"] == 4 and grid.to_dict()["pose"] is None
    assert grid.size_arguments() == ["--over-workspace", "4", "--accel", "2", "--vel", "1"]
    assert grid.spec_requirements() == {"accel": 2, "vel": 1}


BAD = [
    ({"accel": 1, "vel": 1}, ARM, "needs requirements.pose or requirements.workspace"),
    ({"pose": [0, 1], "workspace": 2, "accel": 1, "vel": 1}, ARM, "exclude each other"),
    ({"pose": [0, 1], "vel": 1}, ARM, "needs requirements.accel"),
    ({"pose": [0, 1], "accel": 1}, ARM, "needs requirements.vel"),
    ({"pose": [0, 1], "accel": 1, "vel": 1}, {}, "needs an [arm] table"),
    ({"pose": [0, 1], "accel": 1, "vel": 1}, [1], "needs an [arm] table"),
    ({"pose": [0, 1], "accel": 1, "vel": 1}, {**ARM, "links": [LINK] * 3}, "[arm] has 3 links, the requirement 2 joints"),
    ({"pose": [0], "accel": 1, "vel": 1}, ARM, "requirements.pose must be a list of 2 joint angles"),
    ({"pose": "0, 1", "accel": 1, "vel": 1}, ARM, "requirements.pose must be a list of 2 joint angles"),
    ({"pose": [0, "x"], "accel": 1, "vel": 1}, ARM, "requirements.pose[2]"),
    ({"pose": [0, "sqrt(-1)"], "accel": 1, "vel": 1}, ARM, "requirements.pose[2] must be a real angle"),
    ({"workspace": 0, "accel": 1, "vel": 1}, ARM, "requirements.workspace must be a positive integer"),
    ({"workspace": True, "accel": 1, "vel": 1}, ARM, "requirements.workspace must be a positive integer"),
    ({"workspace": 2.5, "accel": 1, "vel": 1}, ARM, "requirements.workspace must be a positive integer"),
    ({"pose": [0, 1], "accel": 1, "vel": 1, "weights": {"speed": [1, 1]}}, ARM, "weights must be a table with accel"),
    ({"pose": [0, 1], "accel": 1, "vel": 1, "weights": [1, 1]}, ARM, "weights must be a table with accel"),
    ({"pose": [0, 1], "accel": 1, "vel": 1, "weights": {"vel": [1, -1]}}, ARM, "requirements.weights.vel"),
]


@pytest.mark.parametrize("need, arm, words", BAD, ids=[b[2][:30] for b in BAD])
def test_each_bad_end_effector_key_is_named(need, arm, words):
    """performance_from_table with one key wrong: an InputError naming the source and the key.  Catches a check
    dropped, both/neither of pose and workspace confused, and the weights' keys not checked."""
    with pytest.raises(InputError) as err:
        performance_from_table(need, arm, 2, "req.toml")
    assert str(err.value).startswith("req.toml: ") and words in str(err.value)


def test_a_good_table_reads_its_values():
    """pose as exact angles, accel/vel exact, a grid's points, weights as matrices (a list is the diagonal), the [arm]
    table kept as written."""
    p = performance_from_table({"pose": ["pi/6", 0.5], "accel": 2, "vel": R(1, 2), "weights": {"accel": [1, 4]}}, ARM, 2)
    assert p.pose == (sympy.pi / 6, R(1, 2)) and (p.accel, p.vel, p.points) == (2, R(1, 2), None)
    assert p.accel_weights == sympy.diag(1, 4) and p.vel_weights is None and p.weights[1] == sympy.eye(2)
    assert p.arm_table == ARM and p.arm.dof == 2
    g = performance_from_table({"workspace": 3, "accel": 1, "vel": 1}, ARM, 2)
    assert (g.pose, g.points) == (None, 3)
