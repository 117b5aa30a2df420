"""Batched forward kinematics by walking a robot's elementary-transform sequence.

The frame is carried as its three axis columns and its origin, each an (N, 3) array (or (1, 3)
while no joint variable has been met, which keeps the base part free). A rotation about a local
axis mixes two columns; a translation adds a multiple of one column to the origin. There is no
Python loop over poses: the loop is over the ~30 steps, each a handful of vector operations.

Joint compliance under gravity (Family.COMPLIANCE, level 3 of Mooring, Roth & Driels' calibration levels). A revolute joint i
deflects by Δθ_i = c_i·τ_i, where τ_i = ĝ·(z_i × (p − o_i)) is the moment, about the joint
axis, of a unit force along gravity applied at the tool point p (metres: the lever), evaluated on
the undeflected chain; ĝ is −z of the robot's base frame (the frame after the base transform),
i.e. the robot stands upright. c_i (rad/m) lumps the joint's compliance and the weight it
carries. The deflection is first order in c (c·τ ≲ 1e-3 rad), which is what a stiff arm under
its own weight needs; the Jacobian (jacobian.py) is the exact derivative of this model.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Robot
from ..model.rotations import cross

_PAIRS = {0: (1, 2), 1: (2, 0), 2: (0, 1)}  # rotation about k turns column u towards column v


@dataclass
class Walk:
    """What a walk leaves behind: the tip frame and, per step, the world axis and origin
    *before* that step (all a Jacobian needs)."""

    axes: list  # the tip frame's x, y, z columns, each (N, 3)
    origin: np.ndarray  # (N, 3)
    step_axis: list  # per step: world direction of its axis, (N|1, 3)
    step_origin: list  # per step: world origin of the frame it acts in, (N|1, 3)
    joint_values: np.ndarray  # (N, n) the joint inputs used
    step_frame: list | None = None  # with frames=True: per step, the frame's three axes before it


def as_poses(robot: Robot, Q) -> np.ndarray:
    Q = np.asarray(Q, dtype=float)
    if Q.ndim == 1:
        Q = Q[None, :]
    if Q.ndim != 2 or Q.shape[1] != robot.n:
        raise ValueError(f"{robot.name}: expected joint values of shape (N, {robot.n}), got {Q.shape}")
    return Q


def walk(robot: Robot, Q, values: np.ndarray | None = None, record: bool = False, frames: bool = False) -> Walk:
    """Walk the chain for all poses at once. `values` overrides the nominal parameter vector
    (`robot.all_parameter_names` order): one vector (P,) for every pose, or one per pose
    (N, P), which lets many parameter sets be walked in one pass (stacked refits, trials).
    `frames=True` also records the full frame (x, y, z axes) before every step, which the
    complete error model needs (a 6-DOF error twist at each joint frame). Nonzero joint
    compliances add their gravity deflection (module docstring)."""
    Q, vals = _inputs(robot, Q, values)
    deflection = None
    if any(np.any(vals[s.stiff]) for s in robot.steps if s.stiff >= 0):
        deflection = deflections(robot, _walk(robot, Q, vals, True, None), vals)
    return _walk(robot, Q, vals, record, deflection, frames)


def _inputs(robot: Robot, Q, values):
    Q = as_poses(robot, Q)
    vals = robot.values if values is None else np.asarray(values, dtype=float)
    if vals.ndim == 2:
        if vals.shape[0] != Q.shape[0]:
            raise ValueError(f"values of shape {vals.shape} for {Q.shape[0]} poses")
        # rows of vals[param] are then per-pose amounts, each contiguous (read down a column of
        # the (N, P) array, every value was a cache line of its own: ~15% of a stacked walk)
        vals = np.ascontiguousarray(vals.T)
    return Q, vals


def gravity(robot: Robot, vals: np.ndarray) -> np.ndarray:
    """ĝ, (1|N, 3): −z of the robot's base frame Rz(yaw)·Ry(pitch)·Rx(roll), in the world."""
    r, p, y = (vals[robot.index(f"base_{a}")] for a in ("roll", "pitch", "yaw"))
    z = np.stack(np.broadcast_arrays(np.cos(y) * np.sin(p) * np.cos(r) + np.sin(y) * np.sin(r),
                                     np.sin(y) * np.sin(p) * np.cos(r) - np.cos(y) * np.sin(r),
                                     np.cos(p) * np.cos(r)), axis=-1)
    return -np.atleast_2d(z)


def levers(robot: Robot, w0: Walk, vals: np.ndarray) -> dict[int, np.ndarray]:
    """Step index -> τ (N,): the gravity lever ĝ·(z × (p − o)) of each revolute joint's step,
    from a recorded undeflected walk `w0`."""
    g = gravity(robot, vals)
    return {k: np.sum(g * cross(w0.step_axis[k], w0.origin - w0.step_origin[k]), axis=1)
            for k, s in enumerate(robot.steps) if s.stiff >= 0}


def deflections(robot: Robot, w0: Walk, vals: np.ndarray) -> dict[int, np.ndarray]:
    """Step index -> Δθ (N,) = c·τ for the compliant joints."""
    return {k: vals[robot.steps[k].stiff] * tau for k, tau in levers(robot, w0, vals).items()}


def _walk(robot: Robot, Q: np.ndarray, vals: np.ndarray, record: bool, deflection, frames: bool = False) -> Walk:
    cols = [np.eye(3)[k][None, :] for k in range(3)]
    origin = np.zeros((1, 3))
    s_axis, s_origin = [], []
    s_frame = [] if frames else None
    for k, s in enumerate(robot.steps):
        amount = s.const if s.param < 0 else vals[s.param]  # a constant step has no parameter
        if s.joint >= 0:
            qj = Q[:, s.joint]
            amount = amount + (qj if s.gain < 0 else vals[s.gain] * qj)
        if deflection is not None and k in deflection:
            amount = amount + deflection[k]
        if record or frames:
            s_axis.append(cols[s.axis])
            s_origin.append(origin)
        if frames:
            s_frame.append(tuple(cols))
        if np.ndim(amount) == 0 and amount == 0.0 or np.ndim(amount) and not amount.any():
            continue  # identity step: nothing to move, but it was recorded for the Jacobian
        if s.kind == "P":
            origin = origin + (amount[:, None] if np.ndim(amount) else amount) * cols[s.axis]
        else:
            u, v = _PAIRS[s.axis]
            c, sn = np.cos(amount), np.sin(amount)
            if np.ndim(amount):
                c, sn = c[:, None], sn[:, None]
            cu, cv = cols[u], cols[v]
            cols = list(cols)
            cols[u] = c * cu + sn * cv
            cols[v] = c * cv - sn * cu
    n = Q.shape[0]
    cols = [np.broadcast_to(c, (n, 3)) for c in cols]
    origin = np.broadcast_to(origin, (n, 3))
    return Walk(cols, origin, s_axis, s_origin, Q, s_frame)


def fk(robot: Robot, Q, values: np.ndarray | None = None) -> np.ndarray:
    """Base-to-tool transforms, (N, 4, 4)."""
    w = walk(robot, Q, values)
    return frames_to_matrix(w.axes, w.origin)


def frames_to_matrix(axes, origin) -> np.ndarray:
    n = origin.shape[0]
    T = np.zeros((n, 4, 4))
    for k in range(3):
        T[:, :3, k] = axes[k]
    T[:, :3, 3] = origin
    T[:, 3, 3] = 1.0
    return T


__all__ = ["Walk", "as_poses", "deflections", "fk", "frames_to_matrix", "gravity", "levers", "walk"]
