"""Joint limits of the cell (issue 17, section 6): the robot's own limits come from the URDF's
<limit> tags or the robot file's `limits:`; `--limits` narrows them, on the command line, in
an experiment file and in the Python API; every pose the tool draws stays within them."""
from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import kinident
from kinident.methods import PLAN_KEYS, POSE_KEYS, plan
from kinident.methods.experiment import experiment

from cli_helpers import one_error_line, run

FIXTURES = Path(__file__).parent / "fixtures"
ARM = str(FIXTURES / "arm6r.urdf")
# Drawn poses may touch a limit but never pass it: the draw is lo + (hi − lo)·u, u in [0, 1), so
# rounding can put it at most a few ulps past; 1e-12 rad is a thousand times that.
EDGE = 1e-12


def urdf_limits(path: str, names) -> dict[str, tuple[float, float] | None]:
    """Each joint's <limit lower upper> read straight from the XML (None: a continuous joint)."""
    root = ET.parse(path).getroot()
    out = {}
    for j in root.findall("joint"):  # the robot's own joints, not ros2_control's
        if j.get("name") in names:
            lim = j.find("limit")
            out[j.get("name")] = None if j.get("type") == "continuous" else (float(lim.get("lower")),
                                                                             float(lim.get("upper")))
    return out


def within(Q: np.ndarray, lo, hi) -> bool:
    return bool(np.all(Q >= lo - EDGE) and np.all(Q <= hi + EDGE))


def test_a_urdfs_limit_tags_bound_the_candidates_and_a_continuous_joint_gets_pi():
    names = ["j1", "j2", "j3", "j4", "j5", "j6"]
    lims = urdf_limits(ARM, names)
    sel = kinident.select_poses(ARM, "position", tip="tool0", count=8, poses=2000, n_random=2, design=False)
    Q = sel.candidates.Q
    for k, name in enumerate(names):
        lo, hi = lims[name] or (-math.pi, math.pi)  # continuous: the ±π every robot without limits gets
        assert within(Q[:, k], lo, hi), name
        # the draw fills the range (uniform: 2,000 draws come within 1 % of each end, so the
        # limits are the URDF's and not a default ±π cut)
        assert Q[:, k].min() < lo + 0.01 * (hi - lo) and Q[:, k].max() > hi - 0.01 * (hi - lo), name


def test_limits_narrow_the_candidates_by_name_or_index_in_the_urdfs_radians():
    sel = kinident.select_poses(ARM, "position", tip="tool0", count=8, poses=1000, n_random=2, design=False,
                                limits="j2=-0.5:0.5,q5=0:1.5")
    Q = sel.candidates.Q
    assert within(Q[:, 1], -0.5, 0.5) and within(Q[:, 4], 0.0, 1.5)
    assert within(Q[:, 0], -3.0, 3.0)  # the others keep the URDF's
    assert within(sel.experiment.Q[:, 1], -0.5, 0.5)


def test_the_command_line_limits_show_in_the_drawn_poses(tmp_path, capsys):
    """`simulate` writes the poses it drew: with --limits in the URDF's radians and a bound in
    degrees, every one is inside, and a prismatic joint takes millimetres."""
    out = tmp_path / "data.csv"
    code, _, err = run(["simulate", ARM, "--tip", "finger_left", "--method", "position", "--poses", "400",
                        "--limits", "j1=-1:1,j3=-30:60deg", "--limits", "finger_left_joint=10:30mm",
                        "--output", str(out)], capsys)
    assert code == 0, err
    data = np.genfromtxt(out, delimiter=",", names=True)
    assert within(data["q1"], -1.0, 1.0)
    assert within(data["q3"], math.radians(-30), math.radians(60))
    assert within(data["q7"], 0.010, 0.030)
    assert within(data["q2"], -2.0, 2.0)


def test_a_robot_files_limits_are_in_its_units_and_limits_override_them(tmp_path, capsys):
    robot = tmp_path / "arm.yaml"
    robot.write_text("name: arm\nconvention: mdh\nunits: {length: mm, angle: deg}\njoints:\n"
                     "  - {type: R, alpha: 0, a: 0, d: 300, theta: 0, limits: [-120, 120], name: base}\n"
                     "  - {type: R, alpha: -90, a: 50, d: 0, theta: 0, limits: [-60, 150]}\n"
                     "  - {type: R, alpha: 0, a: 400, d: 0, theta: 0, limits: [-80, 200]}\n"
                     "tool: {xyz: [300, 0, 0]}\n")
    exp = experiment(str(robot), "position", poses=1500)
    assert within(exp.Q, np.radians([-120, -60, -80]), np.radians([120, 150, 200]))
    assert exp.Q[:, 0].min() < math.radians(-118) and exp.Q[:, 0].max() > math.radians(118)
    # --limits: the robot file's unit (deg), by name or q-index, a bound's own unit first
    exp = experiment(str(robot), "position", poses=800, limits=["base=-10:10", "q3=0:1rad"])
    assert within(exp.Q[:, 0], math.radians(-10), math.radians(10))
    assert within(exp.Q[:, 2], 0.0, 1.0)
    assert within(exp.Q[:, 1], math.radians(-60), math.radians(150))
    # on the command line, in the JSON report's candidates
    code, out, err = run(["poses", str(robot), "--method", "position", "--count", "6", "--candidates", "300",
                          "--limits", "q2=0:90", "--format", "json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["cell"]["limits"] == {"q2": [0.0, math.radians(90)]}
    q2 = np.array([p["q"][1] for p in d["poses"]])
    assert within(q2, 0.0, math.radians(90))


def test_the_python_api_takes_si_numbers_and_keeps_the_keys_consistent():
    assert "limits" in PLAN_KEYS and "workspace" in PLAN_KEYS and "angles" in POSE_KEYS
    exp = kinident.experiment("ur5", "position", poses=500, limits={"q1": (-0.25, 0.25), "elbow_joint": (0, 1)})
    assert within(exp.Q[:, 0], -0.25, 0.25) and within(exp.Q[:, 2], 0.0, 1.0)
    # the plan keeps them (setup rebuilds the same cell), and the user's robot keeps its own
    p = plan("ur5", "position", limits={"q1": (-0.25, 0.25)})
    assert p.model.limits[0].tolist() == [-0.25, 0.25]
    assert p.robot.limits[0].tolist() == [-2 * math.pi, 2 * math.pi]
    again = plan(p.robot, p.method, p.options, **p.setup)
    assert again.model.limits.tolist() == p.model.limits.tolist()
    # the convenience forms split the keywords the same way
    r = kinident.analyze("ur5", "position", poses=40, limits="q1=-20:20")
    assert within(r.experiment.Q[:, 0], math.radians(-20), math.radians(20))


def test_a_poses_file_outside_the_limits_but_inside_the_robots_is_used_with_a_warning(tmp_path, capsys):
    exp = kinident.experiment("ur5", "position", poses=10, seed=2)
    Q = exp.Q.copy()
    Q[3, 0] = 2.0  # rad: inside ur5's ±360°, outside the cell's q1 ±20°
    f = tmp_path / "p.csv"
    f.write_text(kinident.io.poses_csv(np.clip(Q, -6, 6)))
    got = kinident.experiment("ur5", "position", poses_file=str(f), limits="q1=-20:20")
    assert np.array_equal(got.Q, np.clip(Q, -6, 6))
    assert any("row 5" in w and "leave the cell" in w for w in got.warnings)


@pytest.mark.parametrize("limits, needle", [
    ("q1=170:-170", "lower limit must be below"),
    ("q1=10:10", "lower limit must be below"),
    ("q9=0:10", "unknown joint 'q9'"),
    ("wrist_9=0:10", "unknown joint 'wrist_9'"),
    ("q1=-400:0", "outside joint 1's own range"),
    ("q3=-200:0", "outside joint 3's own range"),
    ("q1=a:1", "expected a number"),
    ("q1=0:1furlong", "unknown unit 'furlong'"),
    ("q1=0", "expected LOWER:UPPER"),
    ("q1", "expected JOINT=LOWER:UPPER"),
    ("q1=0:1,shoulder_pan_joint=2:3", "given twice"),
])
def test_bad_limits_exit_2_with_one_line_naming_the_item(limits, needle, tmp_path, capsys):
    out = tmp_path / "r.md"
    code, _, err = run(["poses", "ur5", "--method", "position", "--count", "6", "--candidates", "50",
                        "--limits", limits, "--output", str(out)], capsys)
    assert code == 2
    one_error_line(err, "--limits", needle)
    assert not out.exists()


def test_bad_limits_in_the_python_api_are_input_errors():
    with pytest.raises(kinident.InputError, match="outside joint 1's own range"):
        kinident.plan("ur5", "position", limits={"q1": (-7.0, 0.0)})  # SI: beyond ±2π
    with pytest.raises(kinident.InputError, match="lower limit"):
        kinident.plan("ur5", "position", limits={"q1": (1.0, -1.0)})


def test_the_experiment_files_limits_and_the_command_line_over_them(tmp_path, capsys):
    exp = tmp_path / "exp.yaml"
    exp.write_text("robot: ur5\nmethod: position\nlimits: {q1: [-30, 30], elbow_joint: '-45:45'}\n")
    code, out, err = run(["poses", "--config", str(exp), "--count", "6", "--candidates", "200", "--format", "json"],
                         capsys)
    assert code == 0, err
    assert json.loads(out)["cell"]["limits"] == {"q1": [math.radians(-30), math.radians(30)],
                                                 "q3": [math.radians(-45), math.radians(45)]}
    code, out, err = run(["poses", "--config", str(exp), "--count", "6", "--candidates", "200", "--format", "json",
                          "--limits", "q2=-10:10"], capsys)
    assert code == 0, err
    assert json.loads(out)["cell"]["limits"] == {"q2": [math.radians(-10), math.radians(10)]}
    exp.write_text("robot: ur5\nmethod: position\nlimits: {q1: [30, -30]}\n")
    code, _, err = run(["analyze", "--config", str(exp)], capsys)
    assert code == 2
    one_error_line(err, "exp.yaml: limits q1=30:-30", "lower limit must be below")
    exp.write_text("robot: ur5\nmethod: position\nlimits: [q1=-30:30]\n")
    setup = kinident.load_config(exp).setup
    assert within(setup.experiment(poses=200).Q[:, 0], math.radians(-30), math.radians(30))
