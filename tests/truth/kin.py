"""Plain-numpy kinematics for the truth, written from the textbook definitions and sharing no
code with kinident: batched 4×4 elementary transforms, MDH and DH chains, the URDF rpy
convention, quaternions, and a rigid (Kabsch) registration.

Conventions (README.md "Robot files"):
- MDH (Craig): T_{i-1}^i = Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i)·Tz(d_i), a row of a file holds
  (α_{i-1}, a_{i-1}, θ_i, d_i);
- DH (Paul): T_{i-1}^i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i);
- a revolute joint adds q_i to θ_i, a prismatic one to d_i (the file's value is the offset);
- base and tool: Txyz·Rz(yaw)·Ry(pitch)·Rx(roll), rpy = (roll, pitch, yaw).
"""
from __future__ import annotations

import numpy as np


def _batch(t) -> np.ndarray:
    return np.atleast_1d(np.asarray(t, dtype=float))


def rot(axis: int, t) -> np.ndarray:
    """(N, 4, 4) rotations by angles t about local axis 0, 1 or 2."""
    t = _batch(t)
    c, s = np.cos(t), np.sin(t)
    T = np.zeros((t.size, 4, 4))
    T[:, 3, 3] = 1.0
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T[:, axis, axis] = 1.0
    T[:, i, i], T[:, i, j], T[:, j, i], T[:, j, j] = c, -s, s, c
    return T


def trans(axis: int, t) -> np.ndarray:
    """(N, 4, 4) translations by t along local axis 0, 1 or 2."""
    t = _batch(t)
    T = np.tile(np.eye(4), (t.size, 1, 1))
    T[:, axis, 3] = t
    return T


def rpy_matrix(rpy) -> np.ndarray:
    """3×3 R = Rz(yaw)·Ry(pitch)·Rx(roll)."""
    r, p, y = rpy
    return (rot(2, y) @ rot(1, p) @ rot(0, r))[0, :3, :3]


def frame(xyz, rpy=None) -> np.ndarray:
    """4×4 Txyz·R(rpy) (rpy None: no rotation)."""
    T = np.eye(4)
    T[:3, 3] = xyz
    if rpy is not None:
        T[:3, :3] = rpy_matrix(rpy)
    return T


def matrix_rpy(R: np.ndarray) -> tuple[float, float, float]:
    """rpy of a 3×3 rotation, the inverse of rpy_matrix away from pitch = ±90°."""
    pitch = float(np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0])))
    return float(np.arctan2(R[2, 1], R[2, 2])), pitch, float(np.arctan2(R[1, 0], R[0, 0]))


def mdh_link(alpha, a, theta, d) -> np.ndarray:
    """Craig's Rx(α)·Tx(a)·Rz(θ)·Tz(d), batched over the arrays' common length."""
    return rot(0, alpha) @ trans(0, a) @ rot(2, theta) @ trans(2, d)


def dh_link(alpha, a, theta, d) -> np.ndarray:
    """Paul's Rz(θ)·Tz(d)·Tx(a)·Rx(α), batched."""
    return rot(2, theta) @ trans(2, d) @ trans(0, a) @ rot(0, alpha)


def link_matrix(convention: str, alpha: float, a: float, theta: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(N, 4, 4) the same products written out (Craig eq. 3.6; Paul), for speed: the chain's
    hot loop. `sanity` checks them against mdh_link/dh_link."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    T = np.zeros((theta.size, 4, 4))
    T[:, 3, 3] = 1.0
    if convention == "mdh":
        T[:, 0, 0], T[:, 0, 1], T[:, 0, 3] = ct, -st, a
        T[:, 1, 0], T[:, 1, 1], T[:, 1, 2], T[:, 1, 3] = st * ca, ct * ca, -sa, -sa * d
        T[:, 2, 0], T[:, 2, 1], T[:, 2, 2], T[:, 2, 3] = st * sa, ct * sa, ca, ca * d
    else:
        T[:, 0, 0], T[:, 0, 1], T[:, 0, 2], T[:, 0, 3] = ct, -st * ca, st * sa, a * ct
        T[:, 1, 0], T[:, 1, 1], T[:, 1, 2], T[:, 1, 3] = st, ct * ca, -ct * sa, a * st
        T[:, 2, 1], T[:, 2, 2], T[:, 2, 3] = sa, ca, d
    return T


def chain(convention: str, rows: np.ndarray, types, Q: np.ndarray, extra_d=None) -> np.ndarray:
    """(N, 4, 4) product of the link transforms of `rows` (n, 4) = (a, alpha, theta, d) per row
    at joint values Q (N, n). `extra_d` (n,) is added to the d column (a probe rod on d_n)."""
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    N, n = Q.shape
    if n != len(rows):
        raise ValueError(f"{n} joint values for {len(rows)} rows")
    if convention not in ("mdh", "dh"):
        raise ValueError(convention)
    extra = np.zeros(n) if extra_d is None else np.asarray(extra_d, dtype=float)
    T = None
    for i, ((a, alpha, theta, d), kind) in enumerate(zip(rows, types)):
        th = theta + (Q[:, i] if kind == "R" else np.zeros(N))
        dd = d + extra[i] + (Q[:, i] if kind == "P" else np.zeros(N))
        L = link_matrix(convention, alpha, a, th, dd)
        T = L if T is None else T @ L
    return T


def quaternion(R: np.ndarray) -> np.ndarray:
    """(N, 4) unit quaternions (x, y, z, w), scalar last, w ≥ 0, of rotations (N, 3, 3)
    (Shepperd's method: the largest of the four squares is taken first, for accuracy)."""
    R = np.asarray(R, dtype=float)
    out = np.empty((len(R), 4))
    for k, m in enumerate(R):
        tr = np.trace(m)
        sq = [1 + tr, 1 + 2 * m[0, 0] - tr, 1 + 2 * m[1, 1] - tr, 1 + 2 * m[2, 2] - tr]
        big = int(np.argmax(sq))
        s = 2.0 * np.sqrt(sq[big])
        if big == 0:
            q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, s / 4]
        elif big == 1:
            q = [s / 4, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
        elif big == 2:
            q = [(m[0, 1] + m[1, 0]) / s, s / 4, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
        else:
            q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, s / 4, (m[1, 0] - m[0, 1]) / s]
        q = np.array(q)
        out[k] = q if q[3] >= 0 else -q
    return out


def rotvec_matrix(r: np.ndarray) -> np.ndarray:
    """(N, 3, 3) exp([r]) by Rodrigues' formula."""
    r = np.atleast_2d(r)
    out = np.empty((len(r), 3, 3))
    for k, v in enumerate(r):
        th = np.linalg.norm(v)
        if th == 0:
            out[k] = np.eye(3)
            continue
        u = v / th
        K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        out[k] = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
    return out


def kabsch(src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(R, t) minimising Σ‖R·src + t − dst‖² over rotations (no scale, no reflection)."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    H = (src - cs).T @ (dst - cd)
    U, _, Vt = np.linalg.svd(H)
    D = np.diag([1.0, 1.0, np.sign(np.linalg.det(Vt.T @ U.T))])
    R = Vt.T @ D @ U.T
    return R, cd - R @ cs


def registered(src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """`src` points moved by the rigid motion that best fits them onto `dst`."""
    R, t = kabsch(src, dst)
    return src @ R.T + t


def rms(e: np.ndarray) -> float:
    """RMS of the per-point distance, √(mean ‖e_k‖²), for e (N, 3)."""
    return float(np.sqrt(np.mean(np.sum(e * e, axis=1))))


__all__ = ["chain", "dh_link", "frame", "kabsch", "link_matrix", "matrix_rpy", "mdh_link", "quaternion", "registered",
           "rms", "rot", "rotvec_matrix", "rpy_matrix", "trans"]
