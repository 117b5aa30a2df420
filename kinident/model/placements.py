"""URDF joint placements (convention "urdf") and their exact conversion to and from MDH and
Hayati rows.

A "urdf" robot places joint i at (x_i, y_i, z_i) in link i−1's frame, turned by the URDF
origin's constant rotation F_i and by the parameters Rz(yaw_i)·Ry(pitch_i)·Rx(roll_i) about
the joint frame's own axes (0 as read), and turns it (or slides it) along its unit `axis` by
q_i + θ_i (or q_i + d_i): seven parameters per joint, the "full parameter" set of URDF-based
calibration tools. The rotation parameters are small turns about the frame's own axes rather
than the origin's rpy itself, which at pitch ±90° (UR's shoulder and wrist) would lose a
rank to gimbal lock. Most of the seven are redundant; the analysis says which combinations
are identifiable.

Placements -> rows (`urdf_to_rows`) works on the joint-axis geometry at q = 0 (offsets
included), as a textbook does by hand:

* frame 0 has z along axis 1, its origin at the root origin's projection onto axis 1 and x
  along the root's x (projected), so the base frame is as simple as the robot allows;
* frame i (1 <= i < n) has z along axis i and x along the common normal to axis i+1, its
  origin at the normal's foot on axis i (a_i is the normal's signed length);
* exactly parallel consecutive axes (|sin| < PARALLEL_TOL = 1e-9: a smaller tilt is taken as
  none, which moves the FK by at most |sin|·L, a nanometre on a metre arm) have no unique
  common normal: MDH
  takes the one through the previous x axis (d_i = 0), which puts a run's offsets into its
  last axis, as the published UR table does; Hayati (`target="hayati"`) replaces such a row
  (revolute, within NEAR_PARALLEL of parallel) by Rx(α)·Ry(β)·Tx(a)·Rz(θ), whose x axis runs
  from axis i−1 to frame i's origin in the plane perpendicular to axis i (frames are then
  placed from the tip back, so a run's offsets go into its first axis, as
  `conventions.mdh_to_hayati` does);
* frame n has x along x_{n−1} (θ_n = 0) and its origin at the tip's projection onto axis n;
  the base and tool frames take what is left, so the FK is the same at every q;
* the sign of every x axis keeps θ_i within ±90° (a_i may then be negative, as in UR's table).

Rows -> placements (`rows_to_urdf`): each MDH row Rx(α)·Tx(a)·Rz(θ)·Tz(d) is the placement
Rx(α)·Tx(a)·Tz(d) with offset θ (a prismatic row: Rx(α)·Tx(a)·Rz(θ), offset d), a Hayati row
Rx(α)·Ry(β)·Tx(a) with offset θ; the base and tool are unchanged.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .robot import Joint, Robot
from .rotations import frame_matrix, rot3, rpy_from_rotation

PARALLEL_TOL = 1e-9
"""|sin| between consecutive axes below which they are parallel (the common normal is not
unique), as in `conventions.PARALLEL_TOL`."""

NEAR_PARALLEL = math.radians(5.0)
"""To Hayati, revolute rows whose axis is within this angle of the previous one get β. MDH's
common normal runs off like a/sin γ for two axes at angle γ (UR5's a2 = 0.425 m puts it 4.9 m
away at 5°), and the conditioning of its d and α columns degrades like 1/sin γ (11x at 5°);
Hayati's row has neither problem for any axes that are not near perpendicular."""

_TINY = 1e-12  # relative to the reach: a distance below TINY·L is zero (coincident points)
_EX, _EY = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])


# -- placements at q = 0 ------------------------------------------------------------------
def placement_matrix(j: Joint) -> np.ndarray:
    """The 4×4 origin of a "urdf" joint: Txyz·F·Rz(yaw)·Ry(pitch)·Rx(roll), F = `frame_rpy`."""
    return frame_matrix((j.x, j.y, j.z), j.frame_rpy) @ frame_matrix((0.0, 0.0, 0.0), (j.roll, j.pitch, j.yaw))


def motion_matrix(j: Joint, amount: float) -> np.ndarray:
    """The joint's motion by `amount` along its axis: a rotation (Rodrigues) or a translation."""
    u = np.asarray(j.axis, dtype=float)
    T = np.eye(4)
    if j.type == "P":
        T[:3, 3] = amount * u
        return T
    K = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    T[:3, :3] = np.eye(3) + math.sin(amount) * K + (1.0 - math.cos(amount)) * (K @ K)
    return T


def zero_geometry(robot: Robot):
    """Joint axes as lines (point, unit direction) in the root frame at q = 0, and the tip
    frame there (root to tool, the base frame left out)."""
    _require(robot, "urdf")
    T = np.eye(4)
    lines = []
    for j in robot.joints:
        O = T @ placement_matrix(j)
        lines.append((O[:3, 3].copy(), O[:3, :3] @ np.asarray(j.axis, dtype=float)))
        T = O @ motion_matrix(j, j.theta if j.type == "R" else j.d)
    return lines, T @ frame_matrix(robot.tool_xyz, robot.tool_rpy)


def link_frames(robot: Robot) -> tuple[list[np.ndarray], np.ndarray]:
    """A "urdf" robot's link frames at q = 0 (root frame, base left out; offsets included) and
    its tip frame."""
    _require(robot, "urdf")
    T, out = np.eye(4), []
    for j in robot.joints:
        T = T @ placement_matrix(j) @ motion_matrix(j, j.theta if j.type == "R" else j.d)
        out.append(T)
    return out, T @ frame_matrix(robot.tool_xyz, robot.tool_rpy)


def axis_frames(robot: Robot) -> tuple[list[np.ndarray], np.ndarray]:
    """A DH, MDH or Hayati robot at q = 0: for each joint, the frame after its motion step and
    after the steps of its row along or about the same axis that follow (Tz(d_i)): rigid with
    link i, with z along axis i and the origin on it, as a URDF joint frame is (MDH's and
    Hayati's frame i; DH's frame i−1 turned by θ_i and moved by d_i). Also the tip frame."""
    T, out = np.eye(4), [np.eye(4)] * robot.n
    vals, params = robot.values, robot.parameters
    current = None  # the 0-based joint whose axis frame is being followed
    for s in robot.steps:
        amount = s.const if s.param < 0 else float(vals[s.param])
        M = np.eye(4)
        if s.kind == "P":
            M[s.axis, 3] = amount
        else:
            M[:3, :3] = rot3(s.axis, amount)
        T = T @ M
        if s.joint >= 0:
            current = s.joint
            out[current] = T
        elif current is not None and s.axis == 2 and s.param >= 0 and params[s.param].joint == current + 1:
            out[current] = T
        else:
            current = None
    return out, T


def rows_to_placements(nominal: Robot, nominal_rows: Robot, rows: Robot) -> Robot:
    """The placements of `nominal` (a "urdf" robot) moved as `rows` moves against
    `nominal_rows` (the same robot in DH, MDH or Hayati rows, e.g. a calibrated one against
    its nominal conversion): each URDF link frame stays rigid with the rows' frame on its joint
    axis (`axis_frames`), so the URDF link geometry follows the rows' joint axes. The result has
    the same FK as `rows`, its offsets and rotation parameters 0 (folded into the placements),
    and as its base the frame that takes the nominal root to where `rows`' base puts it. (Its
    tool changes with the tool parameters, and for DH also with a_n and α_n, which follow the
    last joint's axis frame.)"""
    _require(nominal, "urdf")
    if rows.n != nominal.n or nominal_rows.n != nominal.n:
        raise ValueError("rows_to_placements: the robots have different numbers of joints")
    links, _ = link_frames(nominal)
    mot0, _ = axis_frames(nominal_rows)
    mot1, tip1 = axis_frames(rows)
    base0 = frame_matrix(nominal_rows.base_xyz, nominal_rows.base_rpy)
    base1 = frame_matrix(rows.base_xyz, rows.base_rpy)
    world0 = frame_matrix(nominal.base_xyz, nominal.base_rpy)  # nominal world -> root
    root1 = base1 @ np.linalg.solve(base0, world0)  # calibrated world -> root
    # K_i: from the rows' frame i to URDF link i (nominal, constant)
    cal = [np.linalg.solve(root1, m1 @ np.linalg.solve(m0, world0 @ L)) for m0, m1, L in zip(mot0, mot1, links)]
    joints, prev = [], np.eye(4)
    for j, L in zip(nominal.joints, cal):
        P = np.linalg.solve(prev, L)
        joints.append(replace(j, x=float(P[0, 3]) + 0.0, y=float(P[1, 3]) + 0.0, z=float(P[2, 3]) + 0.0,
                              roll=0.0, pitch=0.0, yaw=0.0, theta=0.0, d=0.0, frame_rpy=rpy_from_rotation(P[:3, :3])))
        prev = L
    tool = np.linalg.solve(root1 @ prev, tip1)
    return replace(nominal, joints=tuple(joints), base_xyz=tuple(float(v) + 0.0 for v in root1[:3, 3]),
                   base_rpy=rpy_from_rotation(root1[:3, :3]), tool_xyz=tuple(float(v) + 0.0 for v in tool[:3, 3]),
                   tool_rpy=rpy_from_rotation(tool[:3, :3]))


def axis_angles(robot: Robot) -> list[float]:
    """Angle (rad, in [0, π/2]) between each pair of consecutive joint axes, as lines."""
    lines, _ = zero_geometry(robot)
    return [math.asin(min(1.0, float(np.linalg.norm(np.cross(u, v))))) for (_, u), (_, v) in zip(lines, lines[1:])]


# -- vector helpers --------------------------------------------------------------------
def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _perp(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """v without its component along the unit vector u."""
    return v - (v @ u) * u


def _project(point: np.ndarray, p: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The foot of `point` on the line (p, u)."""
    return p + ((point - p) @ u) * u


def _feet(p1, u1, p2, u2):
    """The closest points of two non-parallel lines (through the cross product, which keeps
    its relative accuracy for nearly parallel lines where 1 − (u1·u2)² loses it)."""
    c = np.cross(u1, u2)
    cc = c @ c
    w = p2 - p1
    return p1 + ((np.cross(w, u2) @ c) / cc) * u1, p2 + ((np.cross(w, u1) @ c) / cc) * u2


def _frame(o, x, z) -> np.ndarray:
    F = np.eye(4)
    F[:3, 0], F[:3, 1], F[:3, 2], F[:3, 3] = x, np.cross(z, x), z, o
    return F


def _first_frame(lines) -> tuple[np.ndarray, np.ndarray]:
    """Frame 0: on axis 1 at the root origin's projection, x the root's x (or y) projected."""
    p, u = lines[0]
    o = _project(np.zeros(3), p, u)
    x = _perp(_EX, u)
    if np.linalg.norm(x) < 1e-6:  # axis 1 along the root's x: take its y
        x = _perp(_EY, u)
    return o, _unit(x)


# -- placements -> MDH / Hayati ------------------------------------------------------------
def _mdh_frames(lines, tip, L) -> list[np.ndarray]:
    """Frames 0..n for MDH rows, from the base out."""
    o, x = _first_frame(lines)
    frames = [(o, x, lines[0][1])]
    for i in range(1, len(lines)):
        (p, u), (pn, un) = lines[i - 1], lines[i]
        o_prev, x_prev, _ = frames[-1]
        c = np.cross(u, un)
        s = float(np.linalg.norm(c))
        if s > PARALLEL_TOL:
            o, _ = _feet(p, u, pn, un)
            x = c / s
        else:  # parallel: the normal through the previous x axis (d_i = 0)
            o = _feet(p, u, o_prev, x_prev)[0] if i > 1 else o_prev
            v = _perp(pn - o, u)
            x = _unit(v) if np.linalg.norm(v) > _TINY * L else _unit(_perp(x_prev, u))
        if x @ x_prev < 0.0:
            x = -x
        frames.append((o, x, u))
    p, u = lines[-1]
    frames.append((_project(tip[:3, 3], p, u), _unit(_perp(frames[-1][1], u)), u))
    return [_frame(*f) for f in frames]


def _hayati_frames(lines, tip, hayati: set, L) -> list[np.ndarray]:
    """Frames 0..n where the 1-based rows in `hayati` are Hayati rows: origins from the tip
    back (a Hayati row places frame i−1 from frame i's origin), then x signs from the base out."""
    n = len(lines)
    o: list = [None] * (n + 1)
    x: list = [None] * (n + 1)
    o[n] = _project(tip[:3, 3], *lines[n - 1])
    for i in range(n - 1, 0, -1):
        (p, u), (pn, un) = lines[i - 1], lines[i]
        c = np.cross(u, un)
        s = float(np.linalg.norm(c))
        if i + 1 in hayati:  # frame i from frame i+1's origin, in the plane ⊥ axis i+1
            o[i] = p + (((o[i + 1] - p) @ un) / (u @ un)) * u
            r = o[i + 1] - o[i]
            if np.linalg.norm(r) > _TINY * L:
                x[i] = _unit(np.cross(np.cross(un, _unit(r)), u))
        elif s > PARALLEL_TOL:
            o[i] = _feet(p, u, pn, un)[0]
            x[i] = c / s
        else:  # parallel but not a Hayati row (prismatic): the normal through frame i+1's origin
            o[i] = _project(o[i + 1], p, u)
            r = o[i + 1] - o[i]
            x[i] = _unit(r) if np.linalg.norm(r) > _TINY * L else None
    o[0], x[0] = _first_frame(lines)
    for i in range(1, n + 1):
        u = lines[i - 1][1]
        if x[i] is None or i == n:
            x[i] = _unit(_perp(x[i - 1], u))
        if x[i] @ x[i - 1] < 0.0:
            x[i] = -x[i]
    return [_frame(o[i], x[i], lines[max(i, 1) - 1][1]) for i in range(n + 1)]


def _near(value: float, ref: float) -> float:
    """The angle equal to `value` (mod 2π) closest to `ref`."""
    return ref + math.remainder(value - ref, 2.0 * math.pi) + 0.0


def _mdh_row(rel: np.ndarray, j: Joint) -> Joint:
    """Rx(α)·Tx(a)·Rz(θ)·Tz(d) = rel (at q = 0)."""
    R, t = rel[:3, :3], rel[:3, 3]
    al = math.atan2(-R[1, 2], R[2, 2])
    th = math.atan2(-R[0, 1], R[0, 0])
    d = float(-math.sin(al) * t[1] + math.cos(al) * t[2])
    return Joint(j.type, float(t[0]) + 0.0, d + 0.0, al + 0.0, th + 0.0, None, j.limits, j.passive, j.gain,
                 j.compliance, **j.labels())


def _hayati_row(rel: np.ndarray, j: Joint) -> Joint:
    """Rx(α)·Ry(β)·Tx(a)·Rz(θ) = rel (at q = 0)."""
    R, t = rel[:3, :3], rel[:3, 3]
    al = math.atan2(-R[1, 2], R[2, 2])
    be = math.atan2(R[0, 2], math.hypot(R[1, 2], R[2, 2]))
    M = rot3(0, al) @ rot3(1, be)
    K = M.T @ R
    th = math.atan2(K[1, 0], K[0, 0])
    return Joint("R", float(t @ M[:, 0]) + 0.0, 0.0, al + 0.0, th + 0.0, be + 0.0, j.limits, j.passive, j.gain,
                 j.compliance, **j.labels())


def hayati_candidates(robot: Robot, tol: float = NEAR_PARALLEL) -> list[int]:
    """1-based rows i >= 2 of a "urdf" robot that become Hayati rows: revolute, with axis i
    within `tol` of parallel to axis i−1."""
    angles = axis_angles(robot)
    return [i for i in range(2, robot.n + 1) if robot.joints[i - 1].type == "R" and angles[i - 2] < tol]


def urdf_to_rows(robot: Robot, target: str = "mdh", tol: float = NEAR_PARALLEL) -> Robot:
    """The same robot (same FK at every q) as MDH rows, or as Hayati rows where consecutive
    axes are within `tol` of parallel (`target="hayati"`), through the joint-axis geometry."""
    _require(robot, "urdf")
    if target not in ("mdh", "hayati"):
        raise ValueError(f"urdf_to_rows: target must be mdh or hayati, not {target!r}")
    lines, tip = zero_geometry(robot)
    L = robot.reach
    hayati = set(hayati_candidates(robot, tol)) if target == "hayati" else set()
    frames = _hayati_frames(lines, tip, hayati, L) if hayati else _mdh_frames(lines, tip, L)
    joints = []
    for i, j in enumerate(robot.joints, start=1):
        rel = np.linalg.solve(frames[i - 1], frames[i])
        row = _hayati_row(rel, j) if i in hayati else _mdh_row(rel, j)
        if i == 1:
            row = replace(row, a=0.0, alpha=0.0)  # frame 0 shares axis 1 (exactly, not to rounding)
        joints.append(row)
    base = frame_matrix(robot.base_xyz, robot.base_rpy) @ frames[0]
    tool = np.linalg.solve(frames[-1], tip)
    point = robot.tool_rpy is None and np.max(np.abs(tool[:3, :3] - np.eye(3))) <= 1e-15  # as conventions do
    kw = {"tool_xyz": tuple(float(v) + 0.0 for v in tool[:3, 3]),
          "tool_rpy": None if point else rpy_from_rotation(tool[:3, :3])}
    return replace(robot, convention="hayati" if hayati else "mdh", joints=tuple(joints),
                   base_xyz=tuple(float(v) + 0.0 for v in base[:3, 3]), base_rpy=rpy_from_rotation(base[:3, :3]),
                   **kw)


# -- MDH / Hayati -> placements ------------------------------------------------------------
def rows_to_urdf(robot: Robot) -> Robot:
    """An MDH or Hayati robot as joint placements (same FK): see the module docstring."""
    if robot.convention not in ("mdh", "hayati"):
        raise ValueError(f"rows_to_urdf: {robot.name} is in {robot.convention!r}, expected mdh or hayati")
    joints = []
    for i, j in enumerate(robot.joints, start=1):
        if j.beta is not None:  # Hayati: Rx(α)·Ry(β)·Tx(a), offset θ
            M = np.eye(4)
            M[:3, :3] = rot3(0, j.alpha) @ rot3(1, j.beta)
            M[:3, 3] = j.a * M[:3, 0]
            offset = {"theta": j.theta, "d": 0.0}
        elif j.type == "R":  # Rx(α)·Tx(a)·Tz(d), offset θ
            M = frame_matrix((0, 0, 0), (j.alpha, 0.0, 0.0))
            M[:3, 3] = (j.a, -math.sin(j.alpha) * j.d, math.cos(j.alpha) * j.d)
            offset = {"theta": j.theta, "d": 0.0}
        else:  # prismatic: Rx(α)·Tx(a)·Rz(θ), offset d
            M = np.eye(4)
            M[:3, :3] = rot3(0, j.alpha) @ rot3(2, j.theta)
            M[:3, 3] = (j.a, 0.0, 0.0)
            offset = {"theta": 0.0, "d": j.d}
        xyz = tuple(float(v) + 0.0 for v in M[:3, 3])
        rpy = rpy_from_rotation(M[:3, :3])
        joints.append(Joint(j.type, 0.0, offset["d"], 0.0, offset["theta"], None, j.limits, j.passive, j.gain,
                            j.compliance, *xyz, 0.0, 0.0, 0.0, rpy, (0.0, 0.0, 1.0),
                            **{**j.labels(), "name": j.name or f"joint{i}"}))
    return replace(robot, convention="urdf", joints=tuple(joints))


def _require(robot: Robot, conv: str) -> None:
    if robot.convention != conv:
        raise ValueError(f"{robot.name} is in {robot.convention!r}, expected {conv!r}")


__all__ = ["NEAR_PARALLEL", "PARALLEL_TOL", "axis_angles", "hayati_candidates", "axis_frames", "link_frames",
           "motion_matrix", "placement_matrix", "rows_to_placements", "rows_to_urdf", "urdf_to_rows", "zero_geometry"]
