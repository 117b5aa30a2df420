"""The identification Jacobian: derivatives of the measured tool pose with respect to the
kinematic parameters, from frame axes and cross products (no differencing).

For a step that rotates about world axis w through point o, the tool point p moves by
w × (p − o) and the tool frame turns by w; a translation along w moves p by w. A joint gain k
(θ = k·q + offset) has the column of its offset times q.
"""
from __future__ import annotations

import numpy as np

from ..model import Robot
from ..model.rotations import rotation_log
from .fk import fk, walk

MEASURES = ("position", "pose")


def jacobian_blocks(robot: Robot, Q, values: np.ndarray | None = None, names=None, rotation: bool = True):
    """Return (p_tip (N,3), J_pos (N,3,p), J_rot (N,3,p) or None, walk) for the given parameter
    names (default `robot.parameter_names`)."""
    w = walk(robot, Q, values, record=True)
    names = robot.parameter_names if names is None else names
    index = {nm: k for k, nm in enumerate(robot.all_parameter_names)}
    owner = {s.param: k for k, s in enumerate(robot.steps) if s.param >= 0}  # constant steps have no column
    gain_of = {s.gain: k for k, s in enumerate(robot.steps) if s.gain >= 0}
    N = w.origin.shape[0]
    p = w.origin
    Jp = np.empty((N, 3, len(names)))
    Jr = np.empty((N, 3, len(names))) if rotation else None
    for c, nm in enumerate(names):
        k = index[nm]
        if k in owner:
            st, scale = owner[k], None
        else:  # a gain: the column of the step it multiplies, times q
            st = gain_of[k]
            scale = w.joint_values[:, robot.steps[st].joint][:, None]
        s = robot.steps[st]
        axis = w.step_axis[st]
        if s.kind == "P":
            col_p, col_r = axis, 0.0
        else:
            col_p, col_r = np.cross(axis, p - w.step_origin[st]), axis
        if scale is not None:
            col_p, col_r = col_p * scale, col_r * scale
        Jp[:, :, c] = col_p
        if rotation:
            Jr[:, :, c] = col_r
    return p, Jp, Jr, w


def jacobian(robot: Robot, Q, measure: str = "position", values: np.ndarray | None = None,
             names=None) -> np.ndarray:
    """Identification Jacobian, (N·k, p): rows pose-major (x, y, z per pose; for "pose", six
    per pose: position then a small world-frame rotation vector), columns in
    `robot.parameter_names` order, derivatives with respect to SI values."""
    if measure not in MEASURES:
        raise ValueError(f"unknown measure {measure!r}; choose from {', '.join(MEASURES)}")
    _, Jp, Jr, _ = jacobian_blocks(robot, Q, values, names, rotation=measure == "pose")
    if measure == "position":
        return Jp.reshape(-1, Jp.shape[2])
    return np.concatenate([Jp, Jr], axis=1).reshape(-1, Jp.shape[2])


def numeric_jacobian(robot: Robot, Q, measure: str = "position", values: np.ndarray | None = None,
                     names=None, h: float = 1e-6) -> np.ndarray:
    """Central-difference reference Jacobian (for tests and benchmarks only).

    h = 1e-6 (SI) balances truncation (~h²·|f'''|, ~1e-12 for metre-sized arms) against
    rounding (~eps/h ~ 1e-10): the result is good to ~1e-9 relative.
    """
    vals = robot.values if values is None else np.asarray(values, dtype=float)
    names = robot.parameter_names if names is None else names
    index = {nm: k for k, nm in enumerate(robot.all_parameter_names)}
    cols = []
    for nm in names:
        vp, vm = vals.copy(), vals.copy()
        vp[index[nm]] += h
        vm[index[nm]] -= h
        Tp, Tm = fk(robot, Q, vp), fk(robot, Q, vm)
        dp = (Tp[:, :3, 3] - Tm[:, :3, 3]) / (2 * h)
        if measure == "position":
            cols.append(dp.reshape(-1))
        else:
            dr = rotation_log(Tp[:, :3, :3] @ np.swapaxes(Tm[:, :3, :3], 1, 2)) / (2 * h)
            cols.append(np.concatenate([dp, dr], axis=1).reshape(-1))
    return np.stack(cols, axis=1)
