"""The URDF placements convention ("urdf", kinident/model/placements.py and compile.py): its
FK against an independent matrix product, its Jacobian against central differences, and its
exact conversions to MDH, Hayati and DH rows and back.

Tolerances: FK comparisons to 1e-12 m (metre-sized random robots: rounding is ~1e-15 m); the
analytic Jacobian to 1e-7 relative of central differences with h = 1e-6, as in
tests/test_jacobian.py (FD error ~1e-9).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from kinident import Family, Joint, Robot, convert, fk, jacobian, numeric_jacobian
from kinident.model.compile import axis_turn
from kinident.model.placements import (NEAR_PARALLEL, PARALLEL_TOL, axis_angles, hayati_candidates, rows_to_urdf,
                                      urdf_to_rows)
from kinident.model.rotations import rot3

from robots import AXES, FAMILIES, urdf_robots
from robots import random_poses as poses

FD_RTOL = 1e-7
FK_ATOL = 1e-12


def _frame(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = xyz
    if rpy is not None:
        T[:3, :3] = rot3(2, rpy[2]) @ rot3(1, rpy[1]) @ rot3(0, rpy[0])
    return T


def _rodrigues(u, t) -> np.ndarray:
    u = np.asarray(u)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(t) * K + (1 - math.cos(t)) * K @ K


def reference_fk(robot: Robot, q) -> np.ndarray:
    T = _frame(robot.base_xyz, robot.base_rpy)
    for j, qi in zip(robot.joints, q):
        T = T @ _frame((j.x, j.y, j.z), j.frame_rpy) @ _frame((0, 0, 0), (j.roll, j.pitch, j.yaw))
        M = np.eye(4)
        if j.type == "R":
            M[:3, :3] = _rodrigues(j.axis, j.gain * qi + j.theta)
        else:
            M[:3, 3] = (j.gain * qi + j.d) * np.asarray(j.axis)
        T = T @ M
    return T @ _frame(robot.tool_xyz, robot.tool_rpy)


@settings(max_examples=40, deadline=None)
@given(urdf_robots(), st.integers(0, 1000))
def test_fk_matches_independent_product(robot, seed):
    Q = poses(robot, 5, seed)
    T = fk(robot, Q)
    for k, q in enumerate(Q):
        np.testing.assert_allclose(T[k], reference_fk(robot, q), rtol=0, atol=FK_ATOL)


@settings(max_examples=60, deadline=None)
@given(urdf_robots(), st.sampled_from(["position", "pose"]), st.integers(0, 1000))
def test_jacobian_matches_central_differences(robot, measure, seed):
    robot = robot.with_families(*FAMILIES)
    Q = poses(robot, 4, seed)
    Ja, Jn = jacobian(robot, Q, measure), numeric_jacobian(robot, Q, measure)
    scale = np.maximum(np.abs(Jn).max(axis=0), 1.0)
    assert float((np.abs(Ja - Jn) / scale).max()) <= FD_RTOL


def test_parameters_are_records_in_table_order():
    robot = Robot("two", "urdf", (Joint("R", x=0.1, name="a"), Joint("P", z=0.2, axis=(1.0, 0.0, 0.0), name="b")))
    names = robot.parameter_names
    assert names == ("x1", "x2", "y1", "y2", "z1", "z2", "roll1", "roll2", "pitch1", "pitch2", "yaw1", "yaw2", "d2",
                     "theta1")
    p = robot.parameter("roll2")
    assert (p.family, p.joint, p.unit.value, p.symbol, p.latex) == (Family.ROLL, 2, "angle", "roll2",
                                                                    r"\mathrm{roll}_{2}")
    assert robot.parameter("x1").is_length and robot.parameter("d2").family is Family.D
    assert robot.joint_variable(1).name == "d2" and robot.joint_variable(0).name == "theta1"
    # with_values changes the placement by name
    moved = robot.with_values({"x1": 0.3, "yaw2": 0.1})
    assert moved.joints[0].x == 0.3 and moved.joints[1].yaw == 0.1
    assert robot.reach == pytest.approx(0.3)


def test_constant_steps_have_no_column():
    robot = Robot("tilted", "urdf", (Joint("R", frame_rpy=(0.3, 1.0, -0.2), axis=(0.0, 0.6, 0.8), x=0.2),))
    const = [s for s in robot.steps if s.constant]
    assert len(const) >= 5  # the frame's three turns and the axis turn there and back
    assert all(s.param == -1 for s in const)
    assert jacobian(robot, np.zeros((1, 1))).shape == (3, len(robot.parameter_names))


@pytest.mark.parametrize("axis", AXES)
def test_axis_turn_maps_local_axis_onto_joint_axis(axis):
    turn, k = axis_turn(axis)
    C = np.eye(3)
    for ax, ang in turn:
        C = C @ rot3(ax, ang)
    np.testing.assert_allclose(C[:, k], axis, atol=1e-15)


def test_placement_rotation_parameters_are_free_of_gimbal_lock():
    """A URDF origin with pitch 90° (UR's shoulder): its own rpy would lose a rank; the turns
    about the frame's own axes do not."""
    robot = Robot("locked", "urdf", (Joint("R", frame_rpy=(0.0, math.pi / 2, 0.0), axis=(0.0, 1.0, 0.0), z=0.1),
                                     Joint("R", x=0.3, axis=(0.0, 1.0, 0.0))), tool_xyz=(0.2, 0.05, 0.1))
    cols = [robot.parameter_names.index(n) for n in ("roll1", "pitch1", "yaw1")]
    J = jacobian(robot, poses(robot, 6, 1), "pose")[:, cols]
    assert np.linalg.matrix_rank(J, tol=1e-10) == 3


# -- conversions -----------------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(urdf_robots(min_joints=1, parallel_runs=True), st.sampled_from(["mdh", "hayati", "dh"]), st.integers(0, 99))
def test_conversion_keeps_fk(robot, target, seed):
    """Exact to 1e-12, except MDH (and DH) of nearly parallel axes: their common normal lies
    ~L/γ away, so rounding grows like eps·L/γ (test_nearly_parallel_axes_are_exact_in_hayati);
    such robots are left to Hayati here. Axes within PARALLEL_TOL of parallel are taken as
    parallel, which drops their tilt γ: the FK may then move by up to sin γ per metre of reach
    (≤ 1e-9·L), and the tolerance grows by that much."""
    sines = [math.sin(g) for g in axis_angles(robot)]
    if target != "hayati":
        assume(all(not PARALLEL_TOL <= s < 1e-3 for s in sines))
    Q = poses(robot, 20, seed)
    converted = convert(robot, target)
    assert converted.convention == target or (target == "hayati" and converted.convention == "mdh")
    scale = max(1.0, robot.reach)
    dropped = sum(s for s in sines if 0.0 < s < PARALLEL_TOL)  # tilts taken as parallel
    atol = (FK_ATOL + 2.0 * dropped) * scale
    np.testing.assert_allclose(fk(converted, Q), fk(robot, Q), rtol=0, atol=atol)
    back = convert(converted, "urdf")
    np.testing.assert_allclose(fk(back, Q), fk(robot, Q), rtol=0, atol=atol)


def test_a_tilt_just_below_the_parallel_tolerance_costs_at_most_its_sine():
    """Found by hypothesis: axes 1-3 coincide, axis 4 is rolled by 1e-9 rad (sin just below
    PARALLEL_TOL). MDH takes it as parallel and loses the tilt, ~1e-9 (rad, and m per metre);
    Hayati's rows keep it exactly."""
    y = (0.0, 1.0, 0.0)
    joints = (Joint("R", frame_rpy=(0.0, 1.720703125, 0.0), axis=y), Joint("R", axis=y), Joint("R", axis=y),
              Joint("R", axis=y, roll=1e-9))
    robot = Robot("tilt", "urdf", joints)
    Q = poses(robot, 20, 0)
    s = max(math.sin(g) for g in axis_angles(robot))
    assert 0.0 < s < PARALLEL_TOL
    for target in ("mdh", "dh"):
        assert np.abs(fk(convert(robot, target), Q) - fk(robot, Q)).max() <= 2.0 * s
    np.testing.assert_allclose(fk(convert(robot, "hayati"), Q), fk(robot, Q), rtol=0, atol=FK_ATOL)


def test_parallel_runs_become_hayati_rows():
    """A UR-like chain (axes 2, 3, 4 parallel): to Hayati, rows 3 and 4 get β; to MDH, the run's
    offset sits in its last axis, as in UR's published table."""
    y = (0.0, 1.0, 0.0)
    joints = (Joint("R", z=0.09), Joint("R", y=0.136, frame_rpy=(0.0, math.pi / 2, 0.0), axis=y),
              Joint("R", y=-0.12, z=0.425, axis=y), Joint("R", z=0.392, frame_rpy=(0.0, math.pi / 2, 0.0), axis=y),
              Joint("R", y=0.093), Joint("R", z=0.095, axis=y))
    robot = Robot("ur-like", "urdf", joints, tool_xyz=(0.0, 0.08, 0.0))
    assert hayati_candidates(robot) == [3, 4]
    h = urdf_to_rows(robot, "hayati")
    assert [j.beta is not None for j in h.joints] == [False, False, True, True, False, False]
    assert h.joints[1].d == pytest.approx(0.136 - 0.12 + 0.093, abs=1e-15)
    m = urdf_to_rows(robot, "mdh")
    assert [abs(j.d) < 1e-15 for j in m.joints[1:3]] == [True, True]
    assert m.joints[3].d == pytest.approx(0.136 - 0.12 + 0.093, abs=1e-15)
    assert abs(m.joints[2].a) == pytest.approx(0.425, abs=1e-15) and abs(m.joints[3].a) == pytest.approx(0.392)


@pytest.mark.parametrize("tilt", [1e-3, 1e-6, 1e-8])
def test_nearly_parallel_axes_are_exact_in_hayati(tilt):
    """Hayati's rows are built from the geometry directly, so a tilt of 1e-8 rad between two
    axes costs nothing; MDH's common normal runs off like a/tilt."""
    y = (0.0, 1.0, 0.0)
    tilted = (0.0, math.cos(tilt), math.sin(tilt))  # towards axis 2: the axes meet ~0.4/tilt away
    robot = Robot("tilted", "urdf", (Joint("R", z=0.1), Joint("R", x=0.05, axis=y), Joint("R", z=0.4, axis=tilted),
                                     Joint("R", z=0.3, axis=(1.0, 0.0, 0.0))), tool_xyz=(0.1, 0.0, 0.05))
    assert tilt < NEAR_PARALLEL and 3 in hayati_candidates(robot)
    Q = poses(robot, 50, 3)
    np.testing.assert_allclose(fk(convert(robot, "hayati"), Q), fk(robot, Q), rtol=0, atol=FK_ATOL)
    assert max(abs(j.d) for j in convert(robot, "mdh").joints) > 0.01 / tilt


def test_rows_to_urdf_keeps_names_limits_and_gains():
    from kinident import load_robot

    puma = load_robot("puma560").with_values({"theta2": 0.1})
    u = rows_to_urdf(puma)
    assert u.convention == "urdf" and [j.name for j in u.joints] == [f"joint{i}" for i in range(1, 7)]
    assert [j.limits for j in u.joints] == [j.limits for j in puma.joints]
    assert u.joints[1].theta == 0.1  # the offset stays an offset
    Q = poses(puma, 30, 2)
    np.testing.assert_allclose(fk(u, Q), fk(puma, Q), rtol=0, atol=FK_ATOL)


def test_urdf_robot_rejects_row_fields():
    with pytest.raises(ValueError):
        Robot("bad", "urdf", (Joint("R", a=0.1),))
    with pytest.raises(ValueError):
        Robot("bad", "mdh", (Joint("R", x=0.1),))
    with pytest.raises(ValueError):
        Robot("bad", "urdf", (Joint("R", axis=(0.0, 0.0, 2.0)),))


# -- invariants (units, base frame, pose order): tests/test_invariants.py
