"""Robots and poses for the property tests, shared by every test file that needs them: random
row robots (DH, MDH, Hayati) and random URDF-placement robots as hypothesis strategies, random
poses, and the geometrically similar robot (`scaled`)."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import strategies as st

from kinident import Family, Joint, Robot
from kinident.model import CONVENTIONS

FAMILIES = (Family.GAIN, Family.BASE, Family.TOOL)
ROW_CONVENTIONS = tuple(c for c in CONVENTIONS if c != "urdf")
PRISMATIC_SPAN = 0.3  # m: the travel of a random URDF robot's prismatic joints

angles = st.floats(-math.pi, math.pi, allow_nan=False, allow_infinity=False)
small = st.floats(-0.05, 0.05, allow_nan=False, allow_infinity=False)
lengths = st.floats(-1.0, 1.0, allow_nan=False, allow_infinity=False)
short = st.floats(-0.5, 0.5, allow_nan=False, allow_infinity=False)
xyz = st.tuples(lengths, lengths, lengths)
rpy = st.tuples(angles, angles, angles)
AXES = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0), (0.0, 0.0, -1.0),
        (0.0, 0.6, 0.8), (0.48, -0.6, 0.64)]


@st.composite
def row_robots(draw, min_joints: int = 1, max_joints: int = 7, conventions=ROW_CONVENTIONS) -> Robot:
    """DH, MDH or Hayati rows, mixed R/P, random base and tool, every family on."""
    conv = draw(st.sampled_from(conventions))
    n = draw(st.integers(min_joints, max_joints))
    joints = []
    for _ in range(n):
        hayati_row = conv == "hayati" and draw(st.booleans())
        jtype = "R" if hayati_row else draw(st.sampled_from("RP"))
        joints.append(Joint(type=jtype, a=draw(lengths), d=draw(lengths), alpha=draw(angles),
                            theta=draw(angles), beta=draw(angles) if hayati_row else None))
    robot = Robot(name="random", convention=conv, joints=tuple(joints), base_xyz=draw(xyz),
                  base_rpy=draw(rpy), tool_xyz=draw(xyz), tool_rpy=draw(st.none() | rpy))
    return robot.with_families(*FAMILIES)


@st.composite
def axes(draw):
    if draw(st.booleans()):
        return draw(st.sampled_from(AXES))
    v = np.array([draw(st.floats(-1, 1)) for _ in range(3)])
    if np.linalg.norm(v) < 0.1:
        return (0.0, 0.0, 1.0)
    return tuple(float(x) for x in v / np.linalg.norm(v))


@st.composite
def urdf_robots(draw, min_joints=1, max_joints=7, parallel_runs=False) -> Robot:
    """URDF joint placements (convention "urdf"), any axes, mixed R/P."""
    joints = []
    n = draw(st.integers(min_joints, max_joints))
    for i in range(n):
        kind = draw(st.sampled_from("RRRP"))
        if parallel_runs and i and draw(st.booleans()):  # an axis parallel to the previous one
            frame, axis = (0.0, 0.0, 0.0), joints[-1].axis
        else:
            frame, axis = (draw(angles), draw(angles), draw(angles)), draw(axes())
        joints.append(Joint(kind, theta=draw(small) if kind == "R" else 0.0, d=draw(small) if kind == "P" else 0.0,
                            x=draw(short), y=draw(short), z=draw(short), roll=draw(small), pitch=draw(small),
                            yaw=draw(small), frame_rpy=frame, axis=axis, name=f"j{i + 1}",
                            limits=(-PRISMATIC_SPAN, PRISMATIC_SPAN) if kind == "P" else None))
    return Robot("random-urdf", "urdf", tuple(joints), base_xyz=(draw(short), draw(short), draw(short)),
                 base_rpy=(draw(angles), draw(angles), draw(angles)),
                 tool_xyz=(draw(short), draw(short), draw(short)),
                 tool_rpy=draw(st.none() | st.tuples(angles, angles, angles)))


ROBOTS = {"rows": row_robots, "urdf": urdf_robots}  # the two parameterisations the invariants run over


@st.composite
def poses(draw, robot: Robot, min_n: int = 1, max_n: int = 5) -> np.ndarray:
    N = draw(st.integers(min_n, max_n))
    rows = [[draw(angles if j.type == "R" else lengths) for j in robot.joints] for _ in range(N)]
    return np.array(rows, dtype=float).reshape(N, robot.n)


def random_poses(robot: Robot, count: int, seed: int) -> np.ndarray:
    """Uniform joint values: ±π for a revolute joint, ±PRISMATIC_SPAN for a prismatic one."""
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-math.pi, math.pi, count) if j.type == "R"
                            else rng.uniform(-PRISMATIC_SPAN, PRISMATIC_SPAN, count) for j in robot.joints])


def scaled(robot: Robot, s: float) -> Robot:
    """The same robot with every length ×s, in any convention (a geometrically similar robot):
    a, d, the URDF placements' x, y, z, prismatic limits, base and tool."""
    joints = tuple(replace(j, a=j.a * s, d=j.d * s, x=j.x * s, y=j.y * s, z=j.z * s,
                           limits=j.limits if j.limits is None or j.type == "R" else (j.limits[0] * s, j.limits[1] * s))
                   for j in robot.joints)
    return replace(robot, joints=joints, base_xyz=tuple(v * s for v in robot.base_xyz),
                   tool_xyz=tuple(v * s for v in robot.tool_xyz))


MEASURES = {"position": 3, "pose": 6}  # rows per pose


def check_scaling(robot: Robot, big: Robot, Q, Qbig, s: float, measure: str) -> None:
    """big = robot with lengths ×s: length columns unchanged, the others (angles, gains) ×s in
    position rows and unchanged in rotation rows (rotation rows of length columns are zero).
    Rounding of the entries is ~eps × the lengths (≤ ~17 m): 1e-12 (×s) leaves a wide margin."""
    from kinident import jacobian

    k = MEASURES[measure]
    J = jacobian(robot, Q, measure).reshape(Q.shape[0], k, -1)
    Jb = jacobian(big, Qbig, measure).reshape(Q.shape[0], k, -1)
    assert robot.parameter_names == big.parameter_names
    atol = 1e-12 * max(s, 1.0)
    for c, p in enumerate(robot.active_parameters):
        factor = 1.0 if p.is_length else s
        np.testing.assert_allclose(Jb[:, :3, c], factor * J[:, :3, c], rtol=0, atol=atol, err_msg=p.name)
        if k == 6:
            np.testing.assert_allclose(Jb[:, 3:, c], J[:, 3:, c], rtol=0, atol=1e-12, err_msg=p.name)


def joint_scale(robot: Robot, s: float) -> np.ndarray:
    """(n,) the factor a joint value takes in the similar robot: 1 (revolute) or s (prismatic)."""
    return np.array([1.0 if j.type == "R" else s for j in robot.joints])


__all__ = ["AXES", "FAMILIES", "MEASURES", "ROBOTS", "check_scaling", "ROW_CONVENTIONS", "angles", "axes", "joint_scale", "lengths", "poses",
           "random_poses", "row_robots", "rpy", "scaled", "short", "small", "urdf_robots", "xyz"]
