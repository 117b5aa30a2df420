"""The measurement methods as physics, for the truth: what each one measures of a robot, written
from the method's definition (README.md "Methods", docs/calibration.md, the method modules'
docstrings), not from kinident's code.

- position: the tool point in the measuring frame (the robot's base transform is that frame).
- pose: the tool frame (Txyz·R(rpy) after the flange; no rpy given: the flange's axes).
- fixed-point / multi-point / multi-rod: the tip — the tool point with the probe rod added to
  d_n, further rods along the tool's z axis — on an unknown point per group.
- plane: the tip on the plane n·p = h (Zhong & Lewis).
- closed-loop (door hinge, kinident/methods/closed_loop.py): the world frame is the hinge frame
  W; the arm stands on an MDH row Rx(α0)·Tx(a0)·Rz(θ1 + q1)·Tz(d1) (the placement, which
  replaces the arm's own θ1, d1 and, for an MDH arm, its a0, α0), its rows 2..n follow with the
  rod on d_n, then the handle row Rx(α_h)·Tx(a_h)·Rz(q_h)·Tz(d_h), q_h the passive hinge. The loop
  closes when that frame is a pure rotation about W's z axis: origin 0 and z = e_z.

Noise is what a real experiment would see: 10 µm on each measured coordinate; for the joint-
readings methods the true tip misses its point (plane, loop) by ε ~ N(0, σ²) per length row
(the loop's axis tilt by N(0, σ_a²)), which is how `identify simulate` defines it too.
"""
from __future__ import annotations

import numpy as np

from . import kin

def loop_frame(arm, settings: dict, Q: np.ndarray) -> np.ndarray:
    """(N, 4, 4) W → the handle frame before the hinge rotation, for the arm's joints Q (N, n)."""
    a0, l0, t1, d1 = settings["placement"]
    rows = arm.rows.copy()
    rows[0, 2], rows[0, 3] = t1, d1
    if arm.convention == "mdh":
        rows[0, 0], rows[0, 1] = l0, a0
        first = np.eye(4)
    else:  # Paul's row 1 starts at frame 0, on axis 1: the placement's Rx(α0)·Tx(a0) comes first
        first = (kin.rot(0, a0) @ kin.trans(0, l0))[0]
    extra = np.zeros(arm.n)
    extra[-1] = settings["rod"]
    T = kin.chain(arm.convention, rows, arm.types, Q, extra)
    handle = (kin.rot(0, settings["hinge_alpha"]) @ kin.trans(0, settings["handle"]))[0]
    base = kin.frame(arm.base_xyz, arm.base_rpy)
    return base[None] @ first[None] @ T @ handle[None]


def loop_closure(arm, settings: dict, Q: np.ndarray, hinge: np.ndarray) -> np.ndarray:
    """(N, 6) the loop's rows at hinge angles `hinge`: the closing frame's origin (3), its z
    axis' x and y (2), and its x axis' y (pins the hinge angle, for the IK only)."""
    M = loop_frame(arm, settings, Q) @ kin.rot(2, hinge) @ kin.trans(2, np.full(len(Q), settings["hinge_d"]))
    return np.concatenate([M[:, :3, 3], M[:, :2, 2], M[:, 1:2, 0]], axis=1)


def contact_tips(arm, settings: dict, Q: np.ndarray, rods: np.ndarray) -> np.ndarray:
    """(N, 3) the tips of the point-contact methods with the rod `rods[k]` (absolute) of pose k:
    the first rod on d_n, the difference along the tool z axis (the methods' definition)."""
    r0 = settings["rods"][0]
    return arm.tip(Q, r0, rods - r0)


def true_residual(setup, Q: np.ndarray, columns: dict, arm=None) -> np.ndarray:
    """(N, rows) the method's residual of `arm` (default the true robot) at the data: measured
    minus model for position/pose, the constraint's rows for the joint-readings methods. On
    the true robot this is the noise, which the sanity checks assert."""
    arm = setup.true if arm is None else arm
    m, s = setup.method, setup.settings
    if m == "position":
        return np.stack([columns[c] for c in "xyz"], axis=1) - arm.tip(Q)
    if m == "pose":
        T = arm.fk(Q)
        meas_p = np.stack([columns[c] for c in "xyz"], axis=1)
        R_meas = quaternion_matrix(np.stack([columns[c] for c in ("qx", "qy", "qz", "qw")], axis=1))
        dR = R_meas @ np.swapaxes(T[:, :3, :3], 1, 2)
        ang = np.stack([dR[:, 2, 1] - dR[:, 1, 2], dR[:, 0, 2] - dR[:, 2, 0], dR[:, 1, 0] - dR[:, 0, 1]], 1) / 2
        return np.concatenate([meas_p - T[:, :3, 3], ang], axis=1)
    if m in ("fixed-point", "multi-point", "multi-rod"):
        rods = columns.get("rod", np.full(len(Q), s["rods"][0]))
        group = columns.get("group", np.zeros(len(Q), dtype=int)).astype(int)
        return contact_tips(arm, s, Q, rods) - np.asarray(s["points"])[group]
    if m == "plane":
        n, h = np.asarray(s["plane"][:3]), s["plane"][3]
        return (arm.tip(Q, s["rod"]) @ n - h)[:, None]
    if m == "closed-loop":
        M = loop_frame(arm, s, Q)
        hinge = -np.arctan2(M[:, 1, 0], M[:, 0, 0])  # the passive joint takes whatever closes best
        return loop_closure(arm, s, Q, hinge)[:, :5]
    raise ValueError(m)


def quaternion_matrix(q: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations of unit quaternions (x, y, z, w)."""
    x, y, z, w = (q / np.linalg.norm(q, axis=1)[:, None]).T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
                     np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
                     np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1)], 1)


__all__ = ["contact_tips", "loop_closure", "loop_frame", "quaternion_matrix", "true_residual"]
