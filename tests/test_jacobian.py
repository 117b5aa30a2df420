"""The identification Jacobian (kinident/kinematics/jacobian.py) and batched FK (kinident/kinematics/fk.py).

Random robots (1..7 joints, DH / MDH / Hayati, mixed R/P, random base and tool, every parameter
family on) are checked against central differences, against an independent matrix-product FK,
and for the gains; the invariants of the geometry (pose order, units, base frame) are in
tests/test_invariants.py, for these robots and for URDF-placement robots alike.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from kinident import Family, Joint, Robot, fk, jacobian, load_robot, numeric_jacobian

from robots import FAMILIES, MEASURES, check_scaling, poses, row_robots

# Central differences with h = 1e-6 (numeric_jacobian's default) are good to ~1e-9 relative:
# truncation is h²/6·|f'''| ~ 1e-12·reach, and rounding is ~eps·|f|/h, where |f| (the tool
# position, at most ~17 m for these random robots: 7 rows of |a|+|d| <= 2 m plus base and tool)
# gives ~4e-9 m absolute at worst; rotation vectors (|f| ~ 1 rad) are better still. We compare
# each column relative to its own largest entry, floored at 1 (SI: m/m, m/rad, rad/rad) because
# the rounding error scales with |f|, not with the column (a gain column with q ≈ 0 is ~0 but
# still carries ~1e-9 of differencing noise). 1e-7 then leaves a margin of ~25x while still
# catching any wrong axis, sign, lever arm or missing factor, which are O(1) errors.
FD_RTOL = 1e-7


@st.composite
def robot_and_poses(draw, min_n: int = 1, max_n: int = 5, **kw):
    robot = draw(row_robots(**kw))
    return robot, draw(poses(robot, min_n, max_n))


def col(robot: Robot, name: str) -> int:
    return robot.parameter_names.index(name)


def assert_matches_fd(Ja: np.ndarray, Jn: np.ndarray) -> None:
    assert Ja.shape == Jn.shape
    scale = np.maximum(np.abs(Jn).max(axis=0), 1.0)
    err = (np.abs(Ja - Jn) / scale).max(axis=0)
    worst = int(np.argmax(err))
    assert err[worst] <= FD_RTOL, f"column {worst}: relative error {err[worst]:.3g}"


# -- independent kinematics: plain 4x4 products of the documented conventions ----------------
def _rot(axis: int, t: float) -> np.ndarray:
    c, s = math.cos(t), math.sin(t)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T = np.eye(4)
    T[i, i], T[i, j], T[j, i], T[j, j] = c, -s, s, c
    return T


def _trans(v) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = v
    return T


def _rpy(r) -> np.ndarray:  # URDF: Rz(yaw)·Ry(pitch)·Rx(roll)
    return _rot(2, r[2]) @ _rot(1, r[1]) @ _rot(0, r[0])


def reference_fk(robot: Robot, q) -> np.ndarray:
    T = _trans(robot.base_xyz) @ _rpy(robot.base_rpy)
    for j, qi in zip(robot.joints, q):
        th = j.theta + (qi if j.type == "R" else 0.0)
        d = j.d + (qi if j.type == "P" else 0.0)
        if robot.convention == "dh":
            T = T @ _rot(2, th) @ _trans((0, 0, d)) @ _trans((j.a, 0, 0)) @ _rot(0, j.alpha)
        elif j.beta is None:
            T = T @ _rot(0, j.alpha) @ _trans((j.a, 0, 0)) @ _rot(2, th) @ _trans((0, 0, d))
        else:
            T = T @ _rot(0, j.alpha) @ _rot(1, j.beta) @ _trans((j.a, 0, 0)) @ _rot(2, th)
    T = T @ _trans(robot.tool_xyz)
    if robot.tool_rpy is not None:
        T = T @ _rpy(robot.tool_rpy)
    return T


# -- analytic == central differences ----------------------------------------------------------
@settings(max_examples=150, deadline=None)
@given(robot_and_poses(), st.sampled_from(sorted(MEASURES)))
def test_analytic_matches_central_differences(rq, measure):
    robot, Q = rq
    assert_matches_fd(jacobian(robot, Q, measure), numeric_jacobian(robot, Q, measure))


@settings(max_examples=25, deadline=None)
@given(robot_and_poses())
def test_fk_matches_independent_matrix_product(rq):
    robot, Q = rq
    T = fk(robot, Q)
    for i, q in enumerate(Q):
        np.testing.assert_allclose(T[i], reference_fk(robot, q), rtol=0, atol=1e-12)


# -- shape and layout --------------------------------------------------------------------------
@settings(max_examples=25, deadline=None)
@given(robot_and_poses(), st.sampled_from(sorted(MEASURES)))
def test_shape_and_pose_major_layout(rq, measure):
    robot, Q = rq
    k, p = MEASURES[measure], len(robot.parameter_names)
    J = jacobian(robot, Q, measure)
    assert J.shape == (Q.shape[0] * k, p)
    bx, by, bz, yaw = (col(robot, nm) for nm in ("base_x", "base_y", "base_z", "base_yaw"))
    tip = fk(robot, Q)[:, :3, 3]
    for i in range(Q.shape[0]):
        block = J[k * i:k * (i + 1)]
        # the block of pose i is the Jacobian of pose i alone
        np.testing.assert_allclose(block, jacobian(robot, Q[i], measure), rtol=0, atol=1e-13)
        # rows 0..2 are x, y, z: base_x/y/z move the tool point by the world unit vectors
        np.testing.assert_array_equal(block[:3, [bx, by, bz]], np.eye(3))
        # base yaw is a rotation about world z through the base origin
        w = np.array([0.0, 0.0, 1.0])
        np.testing.assert_allclose(block[:3, yaw], np.cross(w, tip[i] - np.array(robot.base_xyz)), atol=1e-13)
        if measure == "pose":  # rows 3..5: the rotation vector (translations don't turn the tool)
            np.testing.assert_array_equal(block[3:, [bx, by, bz]], np.zeros((3, 3)))
            np.testing.assert_allclose(block[3:, yaw], w, atol=1e-15)


def _fd_by_name(robot: Robot, Q, name: str, h: float = 1e-6):
    """d(tool pose)/d(name) by differencing robots rebuilt with `with_values` (by name, not by
    index) — gains via the values vector. Rotation as a world-frame vector from (R+ - R-)/2h·Rᵀ."""
    if robot.parameter(name).family is Family.GAIN:
        v = robot.values
        i = robot.all_parameter_names.index(name)
        vp, vm = v.copy(), v.copy()
        vp[i] += h
        vm[i] -= h
        Tp, Tm = fk(robot, Q, vp), fk(robot, Q, vm)
    else:
        x = robot.nominal()[name]
        Tp, Tm = fk(robot.with_values({name: x + h}), Q), fk(robot.with_values({name: x - h}), Q)
    dp = (Tp[:, :3, 3] - Tm[:, :3, 3]) / (2 * h)
    W = (Tp[:, :3, :3] - Tm[:, :3, :3]) / (2 * h) @ np.swapaxes(fk(robot, Q)[:, :3, :3], 1, 2)
    dr = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=1)
    return np.concatenate([dp, dr], axis=1).reshape(-1)


@settings(max_examples=15, deadline=None)
@given(robot_and_poses(max_n=3))
def test_columns_follow_parameter_names(rq):
    robot, Q = rq
    J = jacobian(robot, Q, "pose")
    assert J.shape[1] == len(robot.parameter_names)
    for c, name in enumerate(robot.parameter_names):
        ref = _fd_by_name(robot, Q, name)
        scale = max(np.abs(ref).max(), 1.0)
        assert np.abs(J[:, c] - ref).max() <= FD_RTOL * scale, name


def test_parameter_names_with_all_families():
    robot = load_robot("puma560-dh").with_families(*FAMILIES)
    names = robot.parameter_names
    assert names[:24] == tuple(f"{f}{i}" for f in ("a", "d", "alpha", "theta") for i in range(1, 7))
    assert names[24:30] == tuple(f"k{i}" for i in range(1, 7))
    assert names[30:] == ("base_x", "base_y", "base_z", "base_roll", "base_pitch", "base_yaw",
                          "tool_x", "tool_y", "tool_z")
    framed = replace(robot, tool_rpy=(0.0, 0.0, 0.0))
    assert framed.parameter_names[-3:] == ("tool_roll", "tool_pitch", "tool_yaw")
    assert jacobian(load_robot("puma560-dh"), np.zeros((2, 6))).shape == (6, 24)


# -- invariants (pose order, units, base frame: tests/test_invariants.py) ----------------------
def _yaml_robot(tmp_path, robot: Robot, unit: str, s: float) -> Robot:
    """Write `robot` as YAML with lengths written ×s under `units: {length: unit}` and load it."""
    doc = {
        "name": robot.name, "convention": robot.convention, "units": {"length": unit, "angle": "rad"},
        "joints": [{"type": j.type, "a": j.a * s, "d": j.d * s, "alpha": j.alpha, "theta": j.theta}
                   for j in robot.joints],
        "base": {"xyz": [v * s for v in robot.base_xyz], "rpy": list(robot.base_rpy)},
        "tool": {"xyz": [v * s for v in robot.tool_xyz]},
    }
    path = tmp_path / f"{robot.name}-{unit}-{s:g}.yaml"
    path.write_text(yaml.safe_dump(doc))
    return load_robot(str(path)).with_families(*robot.families)


@pytest.mark.parametrize("builtin", ["puma560-dh", "stanford", "puma560"])
@pytest.mark.parametrize("measure", sorted(MEASURES))
def test_units_via_yaml_loader(tmp_path, builtin, measure):
    robot = replace(load_robot(builtin), base_xyz=(0.1, -0.2, 0.3), base_rpy=(0.3, -0.2, 0.1),
                    tool_xyz=(0.05, 0.02, 0.1)).with_families(*FAMILIES)
    Q = np.random.default_rng(7).uniform(robot.limits[:, 0], robot.limits[:, 1], (5, robot.n))
    J = jacobian(robot, Q, measure)
    # the same robot written in millimetres loads to the same SI robot and Jacobian
    same = _yaml_robot(tmp_path, robot, "mm", 1000.0)
    np.testing.assert_allclose(same.values, robot.values, rtol=1e-15, atol=1e-18)
    np.testing.assert_allclose(jacobian(same, Q, measure), J, rtol=0, atol=1e-12)
    # metre-valued numbers loaded as mm: the robot shrinks 1000x
    small = _yaml_robot(tmp_path, robot, "mm", 1.0)
    Qsmall = Q * np.array([1.0 if j.type == "R" else 1e-3 for j in robot.joints])
    check_scaling(robot, small, Q, Qsmall, 1e-3, measure)
    # ... and conversely the m robot is the mm-numbers robot scaled 1000x
    check_scaling(small, robot, Qsmall, Q, 1000.0, measure)


# -- gains, prismatic joints -------------------------------------------------------------------
@settings(max_examples=25, deadline=None)
@given(robot_and_poses(), st.sampled_from(sorted(MEASURES)))
def test_gain_column_is_q_times_joint_column(rq, measure):
    robot, Q = rq
    k = MEASURES[measure]
    J = jacobian(robot, Q, measure)
    for i, j in enumerate(robot.joints, start=1):
        # revolute: θ_i = k_i·q_i + θ offset; prismatic: d_i = k_i·q_i + d offset
        other = J[:, col(robot, f"theta{i}" if j.type == "R" else f"d{i}")]
        q_rows = np.repeat(Q[:, i - 1], k)
        np.testing.assert_allclose(J[:, col(robot, f"k{i}")], q_rows * other, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("measure", sorted(MEASURES))
def test_stanford_prismatic_joint(measure):
    robot = load_robot("stanford").with_families(*FAMILIES)
    assert [j.type for j in robot.joints] == ["R", "R", "P", "R", "R", "R"]
    Q = np.random.default_rng(3).uniform(robot.limits[:, 0], robot.limits[:, 1], (6, robot.n))
    k = MEASURES[measure]
    J = jacobian(robot, Q, measure)
    assert_matches_fd(J, numeric_jacobian(robot, Q, measure))
    J = J.reshape(len(Q), k, -1)
    # frame 2 (before joint 3): its z axis is the slide direction, its origin the pivot of θ3
    T02 = fk(replace(robot, joints=robot.joints[:2], tool_xyz=(0.0, 0.0, 0.0)), Q[:, :2])
    z2, o2 = T02[:, :3, 2], T02[:, :3, 3]
    tip = fk(robot, Q)[:, :3, 3]
    np.testing.assert_allclose(J[:, :3, col(robot, "d3")], z2, atol=1e-14)
    # d3 carries q3: the column is the derivative with respect to the joint variable itself
    h, e3 = 1e-6, np.eye(6)[2]
    dq = (fk(robot, Q + h * e3)[:, :3, 3] - fk(robot, Q - h * e3)[:, :3, 3]) / (2 * h)
    np.testing.assert_allclose(J[:, :3, col(robot, "d3")], dq, atol=1e-8)
    # the fixed θ3 (-90°) is still a parameter: a rotation about z2 through o2
    np.testing.assert_allclose(J[:, :3, col(robot, "theta3")], np.cross(z2, tip - o2), atol=1e-13)
    np.testing.assert_allclose(J[:, :3, col(robot, "k3")], Q[:, 2:3] * z2, atol=1e-14)
    if k == 6:
        np.testing.assert_array_equal(J[:, 3:, col(robot, "d3")], 0.0)
        np.testing.assert_allclose(J[:, 3:, col(robot, "theta3")], z2, atol=1e-14)


def test_hayati_rows_must_be_revolute_and_have_no_d():
    rows = (Joint("R", a=0.3), Joint("R", a=0.2, d=0.7, beta=0.01), Joint("P", a=0.1))
    robot = Robot("h", "hayati", rows)
    assert "beta1" in robot.parameter_names and "d2" not in robot.parameter_names
    # d of a beta row is ignored
    other = Robot("h", "hayati", (rows[0], replace(rows[1], d=-5.0), rows[2]))
    Q = np.random.default_rng(1).uniform(-1, 1, (4, 3))
    np.testing.assert_array_equal(fk(robot, Q), fk(other, Q))
    with pytest.raises(ValueError):
        Robot("h", "hayati", (Joint("P", beta=0.1),)).parameter_names


# -- FK batching -------------------------------------------------------------------------------
@settings(max_examples=25, deadline=None)
@given(robot_and_poses())
def test_fk_batching(rq):
    robot, Q = rq
    T = fk(robot, Q)
    assert T.shape == (Q.shape[0], 4, 4)
    single = [fk(robot, q) for q in Q]
    assert all(t.shape == (1, 4, 4) for t in single)
    np.testing.assert_allclose(T, np.concatenate(single), rtol=0, atol=1e-13)
    np.testing.assert_allclose(fk(robot, Q.tolist()), T, rtol=0, atol=0)
    np.testing.assert_array_equal(T[:, 3], np.tile([0.0, 0.0, 0.0, 1.0], (Q.shape[0], 1)))
    R = T[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, 1, 2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)


def test_fk_rejects_wrong_shape():
    robot = load_robot("puma560-dh")
    with pytest.raises(ValueError):
        fk(robot, np.zeros(5))
    with pytest.raises(ValueError):
        fk(robot, np.zeros((2, 3, 6)))
