"""URDF robots in (kinident/io/urdf.py): the chain's FK equals yourdfpy's own FK in both
parameterisations (placements, and MDH/Hayati/DH through the joint-axis geometry), the UR5
description reproduces UR's published DH table, and every bad chain is an exit 2 naming the
joint or listing the candidate tips.

FK tolerance: 1e-12 (metres for positions, dimensionless for rotation entries) at random
joint values within the limits, for metre-sized arms whose rounding is ~1e-15.
"""
from __future__ import annotations

import importlib.metadata
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("yourdfpy")

import kinident  # noqa: E402
from kinident import convert, fk  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.io import load_urdf, read_chain, urdf_fk  # noqa: E402
from kinident.model.rotations import frame_matrix  # noqa: E402

FIXTURES = Path(__file__).parent / "fixtures"
ARM = str(FIXTURES / "arm6r.urdf")
UR5 = str(FIXTURES / "ur5.urdf")
FK_ATOL = 1e-12


def random_q(robot, count=100, seed=0):
    lim = robot.limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], (count, robot.n))


def assert_fk_equals_yourdfpy(path, tip, root=None):
    robot = load_urdf(path, tip, root)
    Q = random_q(robot)
    ref = urdf_fk(path, Q, tip, root)
    np.testing.assert_allclose(fk(robot, Q), ref, rtol=0, atol=FK_ATOL)
    for target in ("mdh", "hayati", "dh"):
        np.testing.assert_allclose(fk(convert(robot, target), Q), ref, rtol=0, atol=FK_ATOL, err_msg=target)
    return robot


@pytest.mark.parametrize("tip, root, n", [("tool0", None, 6), ("finger_left", None, 7), ("camera_link", None, 2),
                                          ("tool0", "link2", 4), ("finger_left", "link3", 4)])
def test_arm6r_fk_equals_yourdfpy(tip, root, n):
    robot = assert_fk_equals_yourdfpy(ARM, tip, root)
    assert robot.n == n and robot.convention == "urdf"


@pytest.mark.parametrize("tip", ["tool0", "marker", "ee_link"])
def test_ur5_fk_equals_yourdfpy(tip):
    assert_fk_equals_yourdfpy(UR5, tip)


def test_fixed_joints_fold_into_their_neighbours():
    robot = load_urdf(ARM, "tool0")
    chain = read_chain(ARM, "tool0")
    by_name = {j.name: j for j in chain.joints}
    assert [j.name for j in robot.joints] == ["j1", "j2", "j3", "j4", "j5", "j6"]
    assert [j.type for j in robot.joints] == ["R"] * 6
    # `mount` (world -> base_link) folds into j1, `elbow_fixed` into j4, the flange and tool into the tool
    pairs = {"j1": ("mount", "j1"), "j4": ("elbow_fixed", "j4")}
    from kinident.model.placements import placement_matrix

    for name, (a, b) in pairs.items():
        j = robot.joints[[r.name for r in robot.joints].index(name)]
        np.testing.assert_allclose(placement_matrix(j), by_name[a].origin @ by_name[b].origin, atol=1e-15)
    tool = frame_matrix(robot.tool_xyz, robot.tool_rpy)
    np.testing.assert_allclose(tool, by_name["flange_fixed"].origin @ by_name["tool_fixed"].origin, atol=1e-15)
    # limits as the file has them, a continuous joint without
    assert robot.joints[0].limits == (-3.0, 3.0) and robot.joints[3].limits is None
    assert robot.joints[2].axis == (0.0, -1.0, 0.0) and robot.joints[4].axis == pytest.approx((0.0, 0.6, 0.8))
    assert robot.base_xyz == (0.0, 0.0, 0.0) and robot.source == "URDF arm6r.urdf, world to tool0"


def test_ur5_matches_the_published_dh_table():
    """The ROS-Industrial UR5 description is built from UR's DH table: its FK from base_link is
    Rz(−π)·(the DH FK), and its geometric MDH table is the house's MDH conversion of the DH file
    up to the x axes' direction (a, α signs)."""
    robot = load_urdf(UR5, "tool0")
    dh = kinident.load_robot("ur5")
    Q = random_q(robot)
    np.testing.assert_allclose(fk(robot, Q), frame_matrix((0, 0, 0), (0, 0, -np.pi)) @ fk(dh, Q), atol=FK_ATOL)
    mine, ref = convert(robot, "mdh"), convert(dh, "mdh")
    for a, b in zip(mine.joints, ref.joints):
        assert abs(a.a) == pytest.approx(abs(b.a), abs=1e-12)
        assert a.d == pytest.approx(b.d, abs=1e-12)
        assert abs(a.alpha) == pytest.approx(abs(b.alpha), abs=1e-12)
        assert a.theta == pytest.approx(b.theta, abs=1e-12)
    hay = convert(robot, "hayati")
    assert [j.beta is not None for j in hay.joints] == [j.beta is not None for j in convert(dh, "hayati").joints]


def test_load_robot_dispatches_urdf_and_front_door_takes_tip():
    assert kinident.load_robot(UR5, tip="marker") == load_urdf(UR5, "marker")
    exp = kinident.experiment(UR5, "position", {"tool": "free"}, tip="marker", poses=8)
    assert exp.model.convention == "urdf" and "tool_x" in exp.names
    exp = kinident.experiment(UR5, "position", tip="marker", convention="hayati", poses=8)
    assert exp.model.convention == "hayati"
    with pytest.raises(kinident.InputError, match="--tip"):  # a Robot has no chain to choose
        kinident.experiment(load_urdf(UR5, "marker"), "position", tip="marker", poses=8)
    sel = kinident.select_poses(UR5, "position", tip="marker", count=8, poses=100)
    assert sel.experiment.model.name == "ur5"


# -- errors: exit 2, one line naming the joint or listing the candidate tips -------------------
def run(capsys, *args):
    code = main(list(args))
    err = capsys.readouterr().err
    return code, err


CANDIDATES = "candidate tips: tool0, camera_link, finger_left, finger_right, object"


@pytest.mark.parametrize("args, words", [
    ([ARM], ["--tip", "give the chain's tip link", CANDIDATES]),
    ([ARM, "--tip", "nope"], ["--tip", "no link named 'nope'", CANDIDATES]),
    ([ARM, "--tip", "j2"], ["'j2' is a joint; its child link is 'link2'", CANDIDATES]),
    ([ARM, "--tip", "tool0", "--root", "camera_link"], ["not below the root 'camera_link'",
                                                        "candidate tips below 'camera_link': camera_link"]),
    ([ARM, "--tip", "tool0", "--root", "nowhere"], ["--root", "no link named 'nowhere'"]),
    ([ARM, "--tip", "finger_right"], ["joint finger_right_joint", "mimics joint 'finger_left_joint'"]),
    ([ARM, "--tip", "object"], ["joint object_joint", "floating"]),
    ([ARM, "--tip", "world"], ["no moving joint", "candidate tips"]),
    ([str(FIXTURES / "loop.urdf"), "--tip", "coupler"], ["joint rocker_joint", "closes a loop", "coupler_joint"]),
    (["puma560", "--tip", "tool0"], ["--tip", "URDF robots"]),
])
def test_bad_chains_exit_2_with_one_line(capsys, args, words):
    code, err = run(capsys, "show", *args)
    assert code == 2 and err.count("\n") == 1 and "Traceback" not in err
    for w in words:
        assert w in err, (w, err)


@pytest.mark.parametrize("text, words", [
    ('<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/>', ["not well-formed XML"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><child link="b"/>'
     '<axis xyz="0 0 1"/></joint></robot>', ["not a valid URDF"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><origin xyz="0 0 x"/></joint></robot>', ["not a valid URDF"]),
    ('<robot name="r"><link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="c"/>'
     '</joint></robot>', ["joint j", "names link 'c'"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><axis xyz="0 0 0"/></joint></robot>', ["joint j", "not a direction"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>', ["joint j", "limits"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/>'
     '<child link="b"/><origin xyz="nan 0 0"/></joint></robot>', ["joint j", "origin is not finite"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/>'
     '<child link="b"/><origin rpy="inf 0 0"/></joint></robot>', ["joint j", "origin is not finite"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="continuous"><parent link="a"/>'
     '<child link="b"/><origin xyz="0 0 1e9"/></joint></robot>', ["joint j", "beyond the bound of 1000 m"]),
    ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
     '<child link="b"/><limit lower="-1e9" upper="1" effort="1" velocity="1"/></joint></robot>',
     ["joint j", "beyond the bound of 1000 rad"]),
])
def test_bad_files_exit_2(tmp_path, capsys, text, words):
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    code, err = run(capsys, "show", str(path), "--tip", "b")
    assert code == 2 and err.count("\n") == 1, err
    for w in words:
        assert w in err, (w, err)


def test_missing_and_xacro_files_exit_2(tmp_path, capsys):
    assert run(capsys, "show", str(tmp_path / "none.urdf"))[0] == 2
    xacro = tmp_path / "r.urdf.xacro"
    xacro.write_text("<robot/>")
    code, err = run(capsys, "show", str(xacro))
    assert code == 2 and "expand it" in err


def test_single_leaf_needs_no_tip(tmp_path):
    path = tmp_path / "one.urdf"
    path.write_text('<robot name="one"><link name="a"/><link name="b"/><joint name="j" type="continuous">'
                    '<parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/></joint></robot>')
    robot = load_urdf(path)
    assert robot.n == 1 and robot.joints[0].limits is None and robot.source.endswith("a to b")


# -- example-robot-data's UR3, UR5, UR10 (optional; heavy, so not in any extra) ----------------
def _erd_urdf(name: str) -> str | None:
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if str(f).endswith(f"ur_description/urdf/{name}_robot.urdf"):
            return str(f.locate())
    return None


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10"])
def test_example_robot_data_ur(name):
    path = _erd_urdf(name)
    if path is None:
        pytest.skip("example-robot-data is not installed (pip install example-robot-data)")
    robot = assert_fk_equals_yourdfpy(path, "tool0")
    assert robot.n == 6
    hay = convert(robot, "hayati")
    assert sum(j.beta is not None for j in hay.joints) == 2  # joints 2-3-4 parallel
