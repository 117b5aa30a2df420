"""The measured point: the tool point, optionally extended by a per-pose rod along the tool's
z axis (the probe rods of the contact methods), with its Jacobian."""
from __future__ import annotations

import numpy as np

from ..model import Robot
from ..model.rotations import cross
from .fk import walk
from .jacobian import jacobian_blocks


def tool_pose(robot: Robot, Q: np.ndarray, values: np.ndarray, rod: np.ndarray):
    """Tool points (N, 3) with the per-pose rod extension, and the tool axes; no Jacobian."""
    w = walk(robot, Q, values)
    p = w.origin + rod[:, None] * w.axes[2] if np.any(rod) else w.origin
    return p, w.axes


def tool_points(robot: Robot, Q: np.ndarray, values: np.ndarray, rod: np.ndarray, rotation: bool = False,
                names=None):
    """Tool points with a per-pose rod extension along the tool z axis, and their Jacobian.

    The rod shifts the point by Δ·z; a rotation column w × (p − o) then gains Δ·(w × z), a
    translation column is unchanged. Returns (p (N,3), Jp (N,3,p), Jr (N,3,p)|None, walk), with
    columns `names` (default `robot.parameter_names`).
    """
    rodded = bool(np.any(rod))  # the rod's columns need the rotation ones; otherwise only when asked
    p, Jp, Jr, w = jacobian_blocks(robot, Q, values, names, rotation=rotation or rodded)
    if rodded:
        z = w.axes[2]
        p = p + rod[:, None] * z
        Jp = Jp + rod[:, None, None] * cross(Jr, z[:, :, None], axis=1)
    return p, Jp, (Jr if rotation else None), w


__all__ = ["tool_points", "tool_pose"]
