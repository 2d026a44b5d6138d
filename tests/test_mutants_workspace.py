"""synthesis.workspace against a brute force over its grid (issue 26, mutation runs).

The sweep's ratings are recomputed pose by pose with the one-pose rating
(:func:`synthesis.effector.end_effector_ratings` on Eq. 13's terms at that pose,
the numeric route), the grid by hand (midpoints of equal cells), the largest
rating per drive by a loop over the grid that skips the singular poses.  The
arms are small (2R and 3R, a few points per joint) so that each test is fast.
Each docstring names the wrong answers caught.
"""

from __future__ import annotations

import json
import struct
import warnings
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest
import sympy

from synthesis import InputError
from synthesis.cli import main
from synthesis.dynamics import Arm, Link, terms_at_pose
from synthesis.effector import end_effector_ratings
from synthesis.render.figures import plt
from synthesis.workspace import WorkspaceRatings, flipped_note, plot_format, plot_workspace, workspace_ratings

# Eq. 16 (rounded): Eq. 17 redefines drive 2's sense, so the sweep reports drive 2 flipped
A2 = [[40, 40, 0], [5, 0, -24]]
ARM_2R = Arm("planar", (Link("3/10", 2, "3/20", ("3/200",), (-1, 2)), Link("1/4", 1, "1/8", ("1/200",), ("1/4", "5/2"))),
             (0, "-981/100"))
A3 = [[1, 1, 0, 0], [-2, 0, 1, 0], [6, 0, 0, 1]]
ARM_3R = Arm("planar", (Link("3/10", 2, "3/20", ("3/200",), (0, 1)), Link("1/4", 1, "1/8", ("1/200",), ("1/2", 2)),
                        Link("1/10", "1/2", "1/20", ("1/1000",), (-1, 1))), ("1/2", "-981/100"))
W_A, W_V = [[2, "1/2"], ["1/2", 1]], [3, "1/2"]


def _brute_force(A, arm, axes, accel, vel, W_a=None, W_v=None):
    """Each drive's rating at every pose of the grid, from the one-pose rating (NaN where J is singular)."""
    out = np.full((len(A[0]),) + tuple(len(ax) for ax in axes), np.nan)
    for index in np.ndindex(*out.shape[1:]):
        pose = [float(ax[i]) for ax, i in zip(axes, index)]
        try:
            terms = terms_at_pose(arm, pose, exact=False)
        except InputError:
            continue
        for d in end_effector_ratings(A, terms, accel, vel, W_a=W_a, W_v=W_v).drives:
            out[(d.drive - 1,) + index] = d.rating.value
    return out


def test_a_2r_sweep_is_the_pose_rating_at_every_midpoint():
    """3 points per joint over (−1, 2) and (1/4, 5/2): the midpoints of equal cells are by hand
    (−1/2, 1/2, 3/2) and (5/8, 11/8, 17/8); at each of the 9 poses every drive's rating (its largest facet
    total, Eq. 26–44) equals the one-pose rating with the same a_s, v_s and weights; the sweep keeps
    a_s, v_s, the weights, the sign-normalised A (Eq. 17) and the flipped drive.  Catches the range ends or
    cell edges used as poses, a_s and v_s or W_a and W_v interchanged, W_a not inverted, A not normalised,
    a facet dropped or the least facet kept, and the ratings of one drive filed under another."""
    ws = workspace_ratings(A2, ARM_2R, accel=3, vel="1/2", points=3, W_a=W_A, W_v=W_V)
    np.testing.assert_allclose(ws.axes[0], [-0.5, 0.5, 1.5], rtol=1e-15)
    np.testing.assert_allclose(ws.axes[1], [5 / 8, 11 / 8, 17 / 8], rtol=1e-15)
    assert ws.ratings.shape == (3, 3, 3) and ws.skipped == 0
    np.testing.assert_allclose(ws.ratings, _brute_force(A2, ARM_2R, ws.axes, 3, "1/2", W_A, W_V), rtol=1e-10)
    assert ws.accel == 3 and ws.vel == sympy.Rational(1, 2)
    assert ws.accel_weights == sympy.Matrix([[2, sympy.Rational(1, 2)], [sympy.Rational(1, 2), 1]])
    assert ws.vel_weights == sympy.diag(3, sympy.Rational(1, 2))
    assert ws.structure_matrix == sympy.Matrix([[40, -40, 0], [5, 0, -24]]) and ws.flipped_drives == (2,)


def test_a_3r_sweep_is_the_pose_rating_at_every_midpoint():
    """A planar 3R over 2 points per joint (8 poses, 4 drives, A of pattern g2se-6 with two senses
    redefined): the ratings equal the one-pose ratings pose by pose, the grid by hand
    ((1/4, 3/4), (7/8, 13/8), (−1/2, 1/2)), and on_pose is called once per pose.  Catches the grid taken over
    two joints only, the joint ranges mixed up, and a missed or doubled progress call."""
    calls = []
    ws = workspace_ratings(A3, ARM_3R, accel=2, vel=1, points=2, on_pose=lambda: calls.append(1))
    assert len(calls) == 8
    for ax, hand in zip(ws.axes, ([0.25, 0.75], [7 / 8, 13 / 8], [-0.5, 0.5])):
        np.testing.assert_allclose(ax, hand, rtol=1e-15)
    assert ws.ratings.shape == (4, 2, 2, 2)
    np.testing.assert_allclose(ws.ratings, _brute_force(A3, ARM_3R, ws.axes, 2, 1), rtol=1e-10)
    assert ws.flipped_drives == (2, 4)


LINK = Link(1, 1, "1/2", ("1/12",), (-1, 1))
STRAIGHT = Arm("planar", (LINK, LINK), (0, -10))  # the middle of 3 points on joint 2 is q2 = 0: stretched out


def test_singular_poses_are_skipped_and_the_largest_rating_is_over_the_rest():
    """Over (−1, 1)² at 3 points the poses with q2 = 0 are singular (det J = l1 l2 sin q2): skipped, 3 of
    them, NaN; the others equal the one-pose ratings.  largest() gives per drive (1-based) the greatest of
    the finite ratings and the pose where it is, found by a loop over the grid.  Catches singular poses
    rated or counted wrong, the NaNs taken as the maximum, the least rating reported, the pose of another
    grid point, and drives numbered from 0."""
    ws = workspace_ratings([[40, 40, 0], [5, 0, -24]], STRAIGHT, accel=1, vel=2, points=3)
    assert ws.skipped == 3
    brute = _brute_force([[40, 40, 0], [5, 0, -24]], STRAIGHT, ws.axes, 1, 2)
    np.testing.assert_allclose(ws.ratings, brute, rtol=1e-10)  # NaN where brute is NaN
    assert np.isnan(ws.ratings[:, :, 1]).all()
    for (drive, value, pose), r in zip(ws.largest(), brute):
        best = max((r[i, j], (ws.axes[0][i], ws.axes[1][j])) for i in range(3) for j in range(3) if not np.isnan(r[i, j]))
        assert value == pytest.approx(best[0], rel=1e-10) and pose == pytest.approx(best[1])
    assert [d for d, _, _ in ws.largest()] == [1, 2, 3]


def test_the_json_and_text_carry_the_sweep():
    """to_dict: the points per joint, the axes, a_s, v_s and the weights exactly, A and its flips, the
    skipped count and per drive the largest rating and its pose (from the brute force); the text's first line
    names the points, a_s, v_s, the flips and the skipped poses, then one line per drive with the largest
    rating to 6 figures and its pose.  Catches a key dropped, the grid size of a wrong axis, a wrong value
    under a key, and a text line that names another drive or another number."""
    ws = workspace_ratings(A2, ARM_2R, accel=3, vel="1/2", points=2, W_a=W_A, W_v=W_V)
    brute = _brute_force(A2, ARM_2R, ws.axes, 3, "1/2", W_A, W_V)
    data = json.loads(json.dumps(ws.to_dict()))
    assert data["points"] == 2 and data["axes"] == [[-0.25, 1.25], [0.8125, 1.9375]]
    assert data["accel"] == "3" and data["vel"] == "1/2"
    assert data["weights"] == {"accel": [["2", "1/2"], ["1/2", "1"]], "vel": [["3", "0"], ["0", "1/2"]]}
    assert data["structure_matrix"] == [["40", "-40", "0"], ["5", "0", "-24"]] and data["flipped_drives"] == [2]
    assert data["skipped"] == 0
    assert [d["drive"] for d in data["drives"]] == [1, 2, 3]
    for d, r in zip(data["drives"], brute):
        i, j = np.unravel_index(np.argmax(r), r.shape)
        assert d["rating"] == pytest.approx(r[i, j], rel=1e-10) and d["pose"] == [ws.axes[0][i], ws.axes[1][j]]
    first, header, *rows = ws.to_text().splitlines()
    assert first == "2 points per joint; a_s = 3, v_s = 1/2; drive sense 2 redefined (Eq. 17); 0 singular poses skipped"
    assert header.split() == ["drive", "largest", "rating", "at", "pose", "(rad)"]
    assert len(rows) == 3
    for row, d in zip(rows, data["drives"]):
        number, value, pose = row.split(maxsplit=2)
        assert int(number) == d["drive"] and float(value) == pytest.approx(d["rating"], rel=1e-5)
        assert [float(x) for x in pose.strip("()").split(",")] == pytest.approx(d["pose"], rel=1e-5)


def test_flipped_note_in_words():
    """The drive senses in words (Eq. 17): none, one (singular noun), several (plural, comma-separated).
    Catches the plural for one drive, the singular for two, and a wrong separator."""
    assert flipped_note([]) == "drive senses as given"
    assert flipped_note([3]) == "drive sense 3 redefined (Eq. 17)"
    assert flipped_note([1, 3]) == "drive senses 1, 3 redefined (Eq. 17)"


@pytest.mark.parametrize("points", [0, -2, 2.0, "3", None])
def test_the_number_of_points_must_be_a_positive_integer(points):
    """points >= 1, an int: 0, a negative, a float or a string is refused in one line naming it.
    Catches 0 let through (an empty grid, a NaN maximum) and a float accepted."""
    with pytest.raises(InputError, match=rf"^the number of grid points must be a positive integer, got {points!r}$"):
        workspace_ratings(A2, ARM_2R, accel=1, vel=1, points=points)


def test_one_point_per_joint_is_the_centre_of_the_ranges():
    """points = 1: the single pose is the centre of each range, ((−1 + 2)/2, (1/4 + 5/2)/2) = (1/2, 11/8).
    Catches 1 refused (points < 2) and an off-by-one in the midpoints."""
    ws = workspace_ratings(A2, ARM_2R, accel=1, vel=1, points=1)
    assert [ax.tolist() for ax in ws.axes] == [[0.5], [11 / 8]]
    np.testing.assert_allclose(ws.ratings, _brute_force(A2, ARM_2R, ws.axes, 1, 1), rtol=1e-10)


@pytest.mark.parametrize("kwargs, message", [
    (dict(accel=-1, vel=1), r"^the acceleration a_s must be a number >= 0, got -1$"),
    (dict(accel=1, vel="-1/2"), r"^the velocity v_s must be a number >= 0, got '-1/2'$"),
    (dict(accel=1, vel=1, W_a=[[1, 2], [2, 1]]), r"^W_a must be positive definite$"),
    (dict(accel=1, vel=1, W_v=[1, 0]), r"^W_v must be positive definite$"),
])
def test_bad_requirements_are_named(kwargs, message):
    """A negative a_s or v_s, or a weight matrix that is not positive definite, is refused naming which
    (Eq. 14).  Catches a_s and v_s or W_a and W_v named for each other, or not named."""
    with pytest.raises(InputError, match=message):
        workspace_ratings(A2, ARM_2R, points=2, **kwargs)


def test_a_structure_matrix_for_another_arm_and_latex_are_refused():
    """A 3-joint A on a 2-joint arm is refused naming both sizes; a sweep has no LaTeX form.
    Catches the size check dropped (a numpy shape error instead) and a garbled message."""
    with pytest.raises(InputError, match=r"^the structure matrix has 3 joints but the arm has 2$"):
        workspace_ratings(A3, ARM_2R, accel=1, vel=1, points=2)
    ws = WorkspaceRatings((np.array([0.0]),), np.array([[1.0]]), 0)
    with pytest.raises(InputError, match=r"^a workspace sweep has no LaTeX form; use --format text or json"):
        ws.to_latex()


def _svg_texts(path):
    """The SVG's text elements, whitespace dropped (mathtext writes one glyph a line)."""
    svg = ElementTree.parse(path).getroot()
    return ["".join("".join(t.itertext()).split()) for t in svg.iter("{http://www.w3.org/2000/svg}text")]


# a 3-joint sweep of 2 drives with rating 12 i + 4 j + k at grid index (i, j, k): the largest over joint 1
# (i = 1) is 12 + 4 j + k, from 12 to 23 for drive 1 and 24 more for drive 2
SWEEP_3 = WorkspaceRatings((np.arange(2.0), np.arange(3.0), np.arange(4.0)),
                           np.arange(2 * 2 * 3 * 4, dtype=float).reshape(2, 2, 3, 4), 0)


def test_the_plot_shows_each_drives_largest_over_joint_1_against_the_last_two_joints(tmp_path):
    """Two panels titled drive 1 and drive 2, axes θ_2 and θ_3 (the last two joints), a colour bar per panel
    labelled ξ̂_j whose ticks span the largest rating over joint 1, by hand 12 … 23 for drive 1 and 36 … 47 for
    drive 2 (not 0 … 11, the least, nor all the values); written as SVG by fmt="svg" over the suffix.
    Catches the first two joints shown, the maximum over another joint or none, panels numbered from 0, and
    the format not taken from fmt."""
    plot_workspace(SWEEP_3, tmp_path / "r.figure", fmt="svg")
    texts = _svg_texts(tmp_path / "r.figure")
    assert [t for t in texts if t.startswith("drive")] == ["drive1", "drive2"]
    assert texts.count("θ2(rad)") == 2 and texts.count("θ3(rad)") == 2 and "θ1(rad)" not in texts
    bars = [i for i, t in enumerate(texts) if t.endswith("(Nm)ξ1") or t.endswith("(Nm)ξ2")]
    assert [texts[i][-1] for i in bars] == ["1", "2"]
    start = texts.index("drive2") + 1
    for (lo, hi), (a, b) in zip(((12, 23), (36, 47)), ((start, bars[0]), (bars[0] + 1, bars[1]))):
        ticks = [float(t.replace("−", "-")) for t in texts[a:b]]
        assert lo <= min(ticks) and max(ticks) <= hi and max(ticks) - min(ticks) >= 8


def _png_text_keys(png):
    """The keywords of a PNG's tEXt chunks (PNG spec §11.3.4), read chunk by chunk."""
    keys, at = [], 8
    while at < len(png):
        length, kind = struct.unpack(">I4s", png[at:at + 8])
        if kind == b"tEXt":
            keys.append(png[at + 8:at + 8 + length].split(b"\0")[0].decode())
        at += 12 + length
    return keys


def test_the_png_is_a_panel_of_3_2_by_3_inches_per_drive_with_nothing_cut_at_the_edges(tmp_path):
    """The PNG (format from the last suffix, in capitals too) of a 2-drive sweep is 2 × 3.2 in by 3 in at
    100 dpi, 640 × 300 px, with a white border (no label cut at an edge: the layout makes room for the labels
    and colour bars), no Software chunk (a matplotlib version would make the file differ between installs),
    and viridis colours from both ends of the map whatever the user's matplotlib settings (here a grey map
    and flat shading), drawn without a warning.  Catches a wrong figure size, the suffix not read, taken
    from the first dot or not lower-cased, no constrained layout (the x labels run off the bottom), the fixed
    metadata lost, and the colour map or the shading left to the user's settings or misspelt."""
    path = tmp_path / "sweep.v2.PNG"
    with warnings.catch_warnings(), plt.rc_context({"image.cmap": "gray", "pcolor.shading": "flat"}):
        warnings.simplefilter("error")
        plot_workspace(SWEEP_3, path)
    png = path.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", png[16:24]) == (640, 300)
    assert "Software" not in _png_text_keys(png)
    rgb = plt.imread(path)[..., :3]
    for edge in (rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]):
        assert (edge > 0.99).all()
    viridis = plt.get_cmap("viridis")
    for end in (0.0, 1.0):
        assert (np.abs(rgb - viridis(end)[:3]).max(axis=-1) < 0.01).any()


def test_a_plot_is_png_pdf_or_svg():
    """The format is fmt, or the path's last suffix lower-cased; only png, pdf and svg are written (the
    metadata are fixed for those three).  A path without a suffix or with another one is an input error,
    raised before anything is drawn, naming the format and the path.  Catches the suffix taken after the first
    dot, a traceback from matplotlib instead of the one-line error, and a message without the path."""
    assert plot_format("run.v2/ratings.SVG") == "svg" and plot_format("ratings", "pdf") == "pdf"
    for path, fmt, got in (("ratings.dat", None, "dat"), ("ratings", None, "ratings"), ("ratings.png", "jpg", "jpg")):
        with pytest.raises(InputError, match=rf"^a plot is written as png, pdf or svg \(the file's suffix\), got '{got}' "
                                             rf"for '{path}'$"):
            plot_workspace(SWEEP_3, path, fmt)


def test_the_cli_refuses_a_plot_it_cannot_write_before_the_sweep(capsys, tmp_path, monkeypatch):
    """synthesis size --over-workspace N --plot ratings.dat: exit status 2 and one line naming the formats
    (the guide's rule for bad input), nothing written, and no sweep started (the format is checked first:
    the sweep stands replaced by one that fails the test).  Caught a traceback and exit 1 from matplotlib
    after the whole sweep."""
    def no_sweep(*args, **kwargs):
        raise AssertionError("the sweep ran before the plot's format was checked")

    monkeypatch.setattr("synthesis.effector.workspace_ratings", no_sweep)
    spec = str(Path(__file__).parent.parent / "examples" / "experimental-arm.toml")
    plot = tmp_path / "ratings.dat"
    status = main(["size", "--spec", spec, "--over-workspace", "50", "--accel", "1", "--vel", "1", "--plot", str(plot)])
    out, err = capsys.readouterr()
    assert status == 2 and out == "" and not plot.exists()
    (line,) = err.splitlines()
    assert line.startswith("synthesis size: error: ") and "png, pdf or svg" in line and "'dat'" in line


def test_the_svg_and_pdf_carry_no_date(tmp_path):
    """A one-drive plot as SVG has no <dc:date> and as PDF no /CreationDate, so the file is the same on
    every run (not only within a second).  Catches the fixed metadata of either format lost."""
    ws = WorkspaceRatings((np.arange(2.0), np.arange(2.0)), np.arange(4.0).reshape(1, 2, 2), 0)
    plot_workspace(ws, tmp_path / "r.svg")
    assert b"<dc:date>" not in (tmp_path / "r.svg").read_bytes()
    plot_workspace(ws, tmp_path / "r.pdf")
    pdf = (tmp_path / "r.pdf").read_bytes()
    assert pdf[:5] == b"%PDF-" and b"/CreationDate" not in pdf
