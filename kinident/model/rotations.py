"""Rotations: elementary rotations, URDF-style frames (xyz + rpy), and SO(3)'s logarithm with
the inverse of its left Jacobian, batched over poses.

Frames follow URDF: T = Txyz · Rz(yaw) · Ry(pitch) · Rx(roll).
"""
from __future__ import annotations

import math

import numpy as np

# Below this rotation angle (rad) the series forms are used: their truncation error is
# ~θ⁴ ≈ 1e-16, the closed forms there lose digits to cancellation.
_SMALL = 1e-4


def rot3(axis: int, angle: float) -> np.ndarray:
    """3×3 rotation about x (0), y (1) or z (2)."""
    c, s = math.cos(angle), math.sin(angle)
    if axis == 0:
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == 1:
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def cross(a, b, axis: int = -1) -> np.ndarray:
    """np.cross(a, b, axis=axis) of 3-vectors: numpy's operations in numpy's order, so the same
    bits, without the copies of both inputs np.cross makes (5-7x faster on (N, 3) arrays, which
    the Jacobian takes one per parameter)."""
    a, b = np.asarray(a), np.asarray(b)
    if axis != -1:
        a, b = np.moveaxis(a, axis, -1), np.moveaxis(b, axis, -1)
    out = np.empty(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]) + (3,), np.result_type(a, b))
    tmp = np.empty(out.shape[:-1], out.dtype)
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):  # out_i = a_j·b_k − a_k·b_j
        o = out[..., i]
        np.multiply(a[..., j], b[..., k], out=o)
        np.multiply(a[..., k], b[..., j], out=tmp)
        o -= tmp
    return out if axis == -1 else np.moveaxis(out, -1, axis)


def frame_matrix(xyz, rpy=None) -> np.ndarray:
    """4×4 of Txyz·Rz(yaw)·Ry(pitch)·Rx(roll), rpy = (roll, pitch, yaw); None: no rotation."""
    T = np.eye(4)
    T[:3, 3] = xyz
    if rpy is not None:
        roll, pitch, yaw = rpy
        T[:3, :3] = rot3(2, yaw) @ rot3(1, pitch) @ rot3(0, roll)
    return T


def rpy_from_rotation(R: np.ndarray) -> tuple[float, float, float]:
    """(roll, pitch, yaw) with R = Rz(yaw)·Ry(pitch)·Rx(roll), pitch in [-π/2, π/2].

    Robust at gimbal lock: yaw and pitch come from the first column, roll from what is left,
    so an ill-defined yaw is compensated by roll and the product reproduces R to rounding.
    """
    R = np.asarray(R, dtype=float)
    yaw = math.atan2(R[1, 0], R[0, 0])
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    rest = rot3(1, pitch).T @ rot3(2, yaw).T @ R  # = Rx(roll)
    roll = math.atan2(rest[2, 1] - rest[1, 2], rest[1, 1] + rest[2, 2])
    return (roll + 0.0, pitch + 0.0, yaw + 0.0)


def skew(v: np.ndarray) -> np.ndarray:
    """[v]× for vectors (..., 3) -> (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rotation_log(R: np.ndarray) -> np.ndarray:
    """Rotation vectors of rotation matrices (N, 3, 3) -> (N, 3), angle in [0, π].

    Through the unit quaternion by Shepperd's method (the largest of w², x², y², z² picks the
    stable formula), so it is accurate near 0 and near π alike.
    """
    R = np.asarray(R, dtype=float)
    tr = R[:, 0, 0] + R[:, 1, 1] + R[:, 2, 2]
    cand = np.stack([tr, R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], axis=1)
    k = np.argmax(cand, axis=1)
    q = np.empty((R.shape[0], 4))  # w, x, y, z
    for case in range(4):
        m = k == case
        if not m.any():
            continue
        Rm = R[m]
        if case == 0:
            s = 2.0 * np.sqrt(1.0 + tr[m])
            q[m] = np.stack([0.25 * s, (Rm[:, 2, 1] - Rm[:, 1, 2]) / s, (Rm[:, 0, 2] - Rm[:, 2, 0]) / s,
                             (Rm[:, 1, 0] - Rm[:, 0, 1]) / s], axis=1)
        else:
            i = case - 1
            j, l = (i + 1) % 3, (i + 2) % 3
            s = 2.0 * np.sqrt(np.maximum(1.0 + Rm[:, i, i] - Rm[:, j, j] - Rm[:, l, l], 0.0))
            qq = np.empty((Rm.shape[0], 4))
            qq[:, 0] = (Rm[:, l, j] - Rm[:, j, l]) / s
            qq[:, 1 + i] = 0.25 * s
            qq[:, 1 + j] = (Rm[:, j, i] + Rm[:, i, j]) / s
            qq[:, 1 + l] = (Rm[:, l, i] + Rm[:, i, l]) / s
            q[m] = qq
    q *= np.where(q[:, :1] < 0.0, -1.0, 1.0)  # w >= 0: angle in [0, π]
    w, v = q[:, 0], q[:, 1:]
    n = np.linalg.norm(v, axis=1)
    small = n < 0.5 * _SMALL
    safe_n = np.where(small, 1.0, n)
    factor = np.where(small, 2.0 / np.maximum(w, 1e-300) * (1.0 - n * n / (3.0 * w * w)),
                      2.0 * np.arctan2(n, w) / safe_n)
    return v * factor[:, None]


def left_jacobian_inverse(r: np.ndarray) -> np.ndarray:
    """J_l⁻¹(r) for rotation vectors (N, 3) -> (N, 3, 3).

    With R = exp([r]), log(exp([δ])·R) = r + J_l⁻¹(r)·δ + O(δ²): the derivative of a rotation
    residual log(R·R0ᵀ) under a world-frame rotation δ of R. J_l⁻¹ = I − ½[r] + c(θ)[r]², with
    c = (1 − (θ/2)·cot(θ/2))/θ² (series 1/12 + θ²/720 + θ⁴/30240 below _SMALL).
    """
    r = np.asarray(r, dtype=float)
    th = np.linalg.norm(r, axis=1)
    small = th < _SMALL
    t = np.where(small, 1.0, th)
    half = 0.5 * t
    c = np.where(small, 1.0 / 12.0 + th ** 2 / 720.0 + th ** 4 / 30240.0,
                 (1.0 - half * np.cos(half) / np.sin(np.where(small, 1.0, half))) / (t * t))
    K = skew(r)
    return np.eye(3)[None] - 0.5 * K + c[:, None, None] * (K @ K)


__all__ = ["cross", "frame_matrix", "left_jacobian_inverse", "rot3", "rotation_log", "rpy_from_rotation", "skew"]
