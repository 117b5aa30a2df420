"""Invariants of the identification Jacobian that follow from the geometry, for both
parameterisations (DH/MDH/Hayati rows and URDF joint placements): pose order, units (m and mm)
and the base frame. Random robots from tests/robots.py.

Tolerances: the entries are sums of products of lengths up to ~17 m (7 rows of |a|+|d| ≤ 2 m
plus base and tool) and unit vectors, so rounding is ~eps·17 m ≈ 4e-15 per entry; 1e-12 (×s for
the ×s columns, or × the largest entry) leaves a wide margin while any wrong factor is O(1).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinident import jacobian

from robots import FAMILIES, MEASURES, ROBOTS, check_scaling, joint_scale, poses, rpy, scaled, xyz


def rpy_matrix(r) -> np.ndarray:
    """URDF's Rz(yaw)·Ry(pitch)·Rx(roll), written out independently of the package."""
    (cr, sr), (cp, sp), (cy, sy) = ((np.cos(a), np.sin(a)) for a in r)
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def _robot_and_poses(data, kind: str, min_n: int = 1):
    robot = data.draw(ROBOTS[kind]()).with_families(*FAMILIES)
    return robot, data.draw(poses(robot, min_n=min_n))


@pytest.mark.parametrize("kind", sorted(ROBOTS))
@settings(max_examples=25, deadline=None)
@given(data=st.data(), measure=st.sampled_from(sorted(MEASURES)))
def test_permuting_poses_permutes_row_blocks(kind, data, measure):
    robot, Q = _robot_and_poses(data, kind, min_n=2)
    perm = np.array(data.draw(st.permutations(range(Q.shape[0]))))
    k = MEASURES[measure]
    J = jacobian(robot, Q, measure).reshape(Q.shape[0], k, -1)
    Jp = jacobian(robot, Q[perm], measure).reshape(Q.shape[0], k, -1)
    np.testing.assert_allclose(Jp, J[perm], rtol=0, atol=1e-13)


@pytest.mark.parametrize("kind", sorted(ROBOTS))
@settings(max_examples=25, deadline=None)
@given(data=st.data(), measure=st.sampled_from(sorted(MEASURES)))
def test_units_metres_to_millimetres(kind, data, measure):
    robot, Q = _robot_and_poses(data, kind)
    s = 1000.0
    check_scaling(robot, scaled(robot, s), Q, Q * joint_scale(robot, s), s, measure)


@pytest.mark.parametrize("kind", sorted(ROBOTS))
@settings(max_examples=25, deadline=None)
@given(data=st.data(), new_xyz=xyz, new_rpy=rpy, measure=st.sampled_from(sorted(MEASURES)))
def test_base_frame_rotates_the_other_columns(kind, data, new_xyz, new_rpy, measure):
    robot, Q = _robot_and_poses(data, kind)
    moved = replace(robot, base_xyz=new_xyz, base_rpy=new_rpy)
    R = rpy_matrix(new_rpy) @ rpy_matrix(robot.base_rpy).T  # old world → new world
    k = MEASURES[measure]
    keep = [c for c, nm in enumerate(robot.parameter_names) if not nm.startswith("base_")]
    J = jacobian(robot, Q, measure).reshape(Q.shape[0], k, -1)[:, :, keep]
    Jm = jacobian(moved, Q, measure).reshape(Q.shape[0], k, -1)[:, :, keep]
    np.testing.assert_allclose(Jm[:, :3], R @ J[:, :3], rtol=0, atol=1e-12 * max(1.0, np.abs(J).max()))
    if k == 6:  # world-frame rotation vectors rotate the same way
        np.testing.assert_allclose(Jm[:, 3:], R @ J[:, 3:], rtol=0, atol=1e-12)
