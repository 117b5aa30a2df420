"""A calibrated URDF that drops into a robot's description (issue 17, section 4).

- The built-in UR arms carry Universal Robots' joint and link names, limits and ratings: the URDF
  `identify convert ur5 --to urdf` writes has the joints, links and limits of the ROS-Industrial
  UR5 description (tests/fixtures/ur5.urdf) and the same FK from base_link to tool0, checked with
  yourdfpy to 1e-12 m (rounding of 15-digit origins).
- `calibrate --marker` writes the fitted tracker frame and marker as fixed frames: yourdfpy's FK
  from `tracker` to the marker equals the calibrated model's prediction of the tool point to
  1e-9 m (the 15 significant digits of a URDF origin leave ~1e-15 m).
- `simulate --truth truth.urdf` is the robot that made the data: yourdfpy's FK from `tracker` to
  the marker reproduces the simulated points to 1e-10 m, with a noise of 1e-12 m per coordinate
  (max over 120 coordinates ~4e-12 m) and 17-digit CSV values.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

yourdfpy = pytest.importorskip("yourdfpy")

import kinident  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.errors import InputError  # noqa: E402
from kinident.io import robot_from_dict, robot_yaml, urdf_fk  # noqa: E402
from kinident.methods import Points  # noqa: E402

FIXTURE = Path(__file__).parent / "fixtures" / "ur5.urdf"
UR_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint",
             "wrist_3_joint"]
UR_LINKS = ["shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link", "wrist_3_link"]
CAL_ATOL = 1e-9  # m: the brief's bound for a written URDF against the calibrated model
TRUTH_ATOL = 1e-10  # m: noise 1e-12 m per coordinate; the miss before this change was 3.2 mm


def _urdf(path):
    return yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)


def _points(path, Q, tip: str, base: str = "tracker") -> np.ndarray:
    """yourdfpy's position of link `tip` in frame `base` at the joint values Q of the moving joints."""
    model = _urdf(path)
    names = [j.name for j in model.robot.joints if j.type != "fixed"]
    out = []
    for q in Q:
        model.update_cfg(dict(zip(names, q.tolist())))
        out.append(model.get_transform(frame_to=tip, frame_from=base)[:3, 3])
    return np.array(out)


def _data(path) -> tuple[np.ndarray, np.ndarray]:
    rows = list(csv.DictReader(open(path)))
    n = sum(1 for k in rows[0] if k.startswith("q"))
    return (np.array([[float(r[f"q{i}"]) for i in range(1, n + 1)] for r in rows]),
            np.array([[float(r[c]) for c in "xyz"] for r in rows]))


# -- the built-in UR arms --------------------------------------------------------------------
@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_builtin_ur_arms_carry_universal_robots_names_and_limits(tmp_path, capsys, name):
    out = tmp_path / f"{name}.urdf"
    assert main(["convert", name, "--to", "urdf", "--output", str(out)]) == 0
    robot = _urdf(out).robot
    moving = [j for j in robot.joints if j.type != "fixed"]
    assert [j.name for j in moving] == UR_JOINTS
    assert [j.child for j in moving] == UR_LINKS
    assert moving[0].parent == "base_link_inertia" and robot.joints[0].parent == "base_link"
    assert {lk.name for lk in robot.links} == {"base_link", "base_link_inertia", *UR_LINKS, "tool0"}
    for j in moving:
        assert j.limit.effort > 0 and j.limit.velocity > 0  # no longer 0 and 0
    assert moving[2].limit.lower == pytest.approx(-math.pi, abs=1e-14)  # ur_description's elbow: ±180°


def test_ur5_urdf_matches_the_ros_industrial_description(tmp_path, capsys):
    """Same joints, links, position limits and efforts as the ROS-Industrial description, and the
    same FK from base_link to tool0: the calibrated URDF can replace it."""
    out = tmp_path / "ur5.urdf"
    assert main(["convert", "ur5", "--to", "urdf", "--output", str(out)]) == 0
    ours, ros = _urdf(out).robot, _urdf(FIXTURE).robot
    mine = {j.name: j for j in ours.joints if j.type != "fixed"}
    theirs = {j.name: j for j in ros.joints if j.type != "fixed"}
    assert list(mine) == list(theirs)
    for name, j in mine.items():
        t = theirs[name]
        assert (j.parent, j.child) == (t.parent, t.child) or name == "shoulder_pan_joint"
        assert (j.limit.lower, j.limit.upper, j.limit.effort) == pytest.approx((t.limit.lower, t.limit.upper,
                                                                               t.limit.effort), abs=1e-14)
        assert j.limit.velocity == pytest.approx(math.pi, abs=1e-14)  # 180°/s (the fixture's older 3.15, 3.2)
    Q = np.random.default_rng(0).uniform(-math.pi, math.pi, (50, 6))
    np.testing.assert_allclose(urdf_fk(out, Q, "tool0", "base_link"), urdf_fk(FIXTURE, Q, "tool0", "base_link"),
                               rtol=0, atol=1e-12)


def test_robot_file_names_and_ratings_round_trip():
    doc = yaml.safe_load("""
name: arm
units: {length: mm, angle: deg}
joints:
  - {type: R, a: 0, d: 100, alpha: 0, theta: 0, limits: [-90, 90], name: j1, link: l1, effort: 10, velocity: 90}
  - {type: P, a: 50, d: 0, alpha: 90, theta: 0, limits: [0, 200], name: slide, link: carriage, velocity: 250}
urdf: {root: world_aligned, root_rpy: [0, 0, 90], base: base, tool: flange}
""")
    robot = robot_from_dict(doc, "arm.yaml")
    assert robot.joints[0].velocity == pytest.approx(math.pi / 2) and robot.joints[1].velocity == pytest.approx(0.25)
    assert robot.urdf_names["root_rpy"] == pytest.approx((0, 0, math.pi / 2))
    back = robot_from_dict(yaml.safe_load(robot_yaml(robot)), "back.yaml")
    for a, b in zip(robot.joints, back.joints):
        assert (a.name, a.link, a.effort) == (b.name, b.link, b.effort)
        assert a.velocity == pytest.approx(b.velocity, rel=1e-15)
    assert {k: v for k, v in back.urdf_names.items() if k != "root_rpy"} == {"root": "world_aligned", "base": "base",
                                                                          "tool": "flange"}
    assert back.urdf_names["root_rpy"] == pytest.approx(robot.urdf_names["root_rpy"], rel=1e-15)


@pytest.mark.parametrize("row, extra, field", [
    ("name: j1, link: l1", "", None),
    ("name: 'a b', link: l1", "", "joints[0].name"),
    ("name: j1, link: tool0", "", "joints[0].link"),  # the tool link's default name
    ("name: j1, link: l1, effort: -1", "", "joints[0].effort"),
    ("name: j1, link: l1, velocity: x", "", "joints[0].velocity"),
    ("name: j1, link: l1", "urdf: {root_rpy: [0, 0, 1]}", "urdf.root_rpy"),
    ("name: j1, link: l1", "urdf: {base: l1}", "joints[0].link"),
    ("name: j1, link: l1", "urdf: {tip: x}", "urdf"),
])
def test_bad_names_and_ratings_name_the_field(row, extra, field):
    text = f"name: arm\njoints:\n  - {{type: R, a: 0, d: 0, alpha: 0, theta: 0, {row}}}\n{extra}\n"
    if field is None:
        robot_from_dict(yaml.safe_load(text), "arm.yaml")
        return
    with pytest.raises(InputError) as err:
        robot_from_dict(yaml.safe_load(text), "arm.yaml")
    assert field in str(err.value) and "\n" not in str(err.value)


# -- calibrate --marker and simulate --truth ---------------------------------------------------
URDF_ARGS = [str(FIXTURE), "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free"]
BUILTIN_ARGS = ["ur5", "--method", "position", "--base", "free", "--tool", "free", "--rod", "0.05"]


@pytest.mark.parametrize("args", [URDF_ARGS, BUILTIN_ARGS], ids=["urdf", "builtin-with-rod"])
def test_truth_urdf_is_the_robot_that_made_the_data(tmp_path, capsys, args):
    data, truth = tmp_path / "data.csv", tmp_path / "truth.urdf"
    assert main(["simulate", *args, "--poses", "40", "--seed", "2", "--noise", "1e-12m", "--output", str(data),
                 "--truth", str(truth)]) == 0
    Q, X = _data(data)
    assert np.abs(_points(truth, Q, "marker") - X).max() < TRUTH_ATOL
    assert np.abs(X).max() > 0.1  # real points, not zeros


@pytest.mark.parametrize("args", [URDF_ARGS, BUILTIN_ARGS], ids=["urdf", "builtin-with-rod"])
def test_calibrate_marker_writes_the_fitted_frames(tmp_path, capsys, args):
    data, cal, plain = tmp_path / "data.csv", tmp_path / "cal.urdf", tmp_path / "plain.urdf"
    assert main(["simulate", *args, "--poses", "60", "--seed", "3", "--output", str(data)]) == 0
    assert main(["calibrate", *args, "--data", str(data), "--output-robot", str(cal), "--marker"]) == 0
    assert main(["calibrate", *args, "--data", str(data), "--output-robot", str(plain)]) == 0
    capsys.readouterr()
    opts = {"base": "free", "tool": "free", **({"rod": 0.05} if "--rod" in args else {})}
    result = kinident.calibrate(args[0], str(data), method="position", options=opts,
                                tip="marker" if args is URDF_ARGS else None)
    fitted = result.experiment.simulate(result.values, result.unknown_values)
    assert isinstance(fitted, Points)
    Q = result.experiment.Q
    assert np.abs(_points(cal, Q, "marker") - fitted.xyz).max() < CAL_ATOL
    # Without --marker the URDF is the robot's description: no tracker, the marker as it was.
    links = {lk.name for lk in _urdf(plain).robot.links}
    assert "tracker" not in links and (args is URDF_ARGS) == ("marker" in links)


def test_marker_needs_a_urdf_output(tmp_path, capsys):
    data = tmp_path / "data.csv"
    assert main(["simulate", *BUILTIN_ARGS, "--poses", "30", "--output", str(data)]) == 0
    capsys.readouterr()
    for extra in ([], ["--output-robot", str(tmp_path / "cal.yaml")]):
        assert main(["calibrate", *BUILTIN_ARGS, "--data", str(data), "--marker", *extra]) == 2
        err = capsys.readouterr().err
        assert "--marker" in err and err.count("\n") == 1
    assert not (tmp_path / "cal.yaml").exists()
