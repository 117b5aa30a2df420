"""Converting a robot between conventions: standard DH (Paul), modified DH (Craig) and Hayati.

Every conversion is exact: the converted robot has the same forward kinematics as the original
at every joint value (to rounding, ~1e-15 relative). Joint types, limits, passive flags, gains,
parameter families, configurations and the closed-loop flag carry over; the parameter names
follow the target convention (`Robot` derives them from the convention).

Conventions (see `kinident.robot`)::

    dh      Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)                      row i holds a_i, α_i
    mdh     Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)              row i holds a_{i-1}, α_{i-1}
    hayati  Rx(α_{i-1}) Ry(β_{i-1}) Tx(a_{i-1}) Rz(θ_i)          rows with beta not None; no d_i

base = Txyz·Rz(yaw)·Ry(pitch)·Rx(roll), tool likewise (a point tool has no rotation).

* DH -> MDH regroups the product (Tx and Rx commute): MDH row i takes a_{i-1}, α_{i-1} of DH row
  i-1, row 1 gets a_0 = α_0 = 0 and Tx(a_n)·Rx(α_n) is prepended to the tool (a point tool becomes
  a frame when α_n ≠ 0).
* MDH -> DH: the base absorbs Rx(α_0)·Tx(a_0); DH row i takes a_i, α_i of MDH row i+1 and
  row n gets a_n = α_n = 0.
* MDH -> Hayati: a revolute row i whose axis is parallel to axis i-1 (|sin α_{i-1}| < `tol`)
  gets β_{i-1} = 0 and loses d_i, which moves into d_{i-1} (as cos α_{i-1}·d_i). Any other row a
  caller names (`joints=`) is re-derived exactly: the Hayati x-axis runs from axis i-1 to the
  origin of frame i perpendicular to axis i, which sets d_{i-1}, α_{i-1}, β_{i-1}, a_{i-1} and
  shifts the offsets θ_{i-1}, θ_i. Rows are handled from the last to the first, so a run of
  parallel axes (UR joints 2-3-4) pushes every d back to the first axis of the run.
* Hayati -> MDH: a row with β = 0 is an MDH row with d_i = 0. A row with β ≠ 0 is re-derived
  exactly through the common normal of axes i-1 and i (new d_{i-1}, d_i, α_{i-1}, a_{i-1},
  θ offsets). For nearly parallel axes (small β) MDH is ill-conditioned by nature: d grows like
  a/β and so does the rounding error of the conversion.

For row 1 the role of "d_0, θ_0" is played by the base frame, which absorbs the shift.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .placements import rows_to_urdf, urdf_to_rows
from .robot import CONVENTIONS, Robot
from .rotations import frame_matrix, rot3, rpy_from_rotation

PARALLEL_TOL = 1e-9
"""MDH -> Hayati picks the revolute rows i >= 2 with |sin α_{i-1}| < PARALLEL_TOL (parallel axes)."""

_EXACT_SIN = 1e-15  # |sin α| below this is "exactly" parallel (sin(π) is 1.2e-16 in floating point)
_ZERO_LENGTH = 1e-200  # m: below this a length is zero (denormal arithmetic keeps only a few bits)
_PERP_COS = 1e-6  # MDH -> Hayati needs axis i not perpendicular to axis i-1: |cos| above this

_EX = np.array([1.0, 0.0, 0.0])


# -- small transform helpers -------------------------------------------------------------
def _R(axis: int, angle: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rot3(axis, angle)
    return T


def _T(axis: int, amount: float) -> np.ndarray:
    T = np.eye(4)
    T[axis, 3] = amount
    return T


def _chain(*mats: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    for m in mats:
        out = out @ m
    return out


def _wrap(x: float) -> float:
    """x reduced to [-π, π]."""
    return math.remainder(x, 2.0 * math.pi)


def _near(value: float, ref: float) -> float:
    """The angle equal to `value` (mod 2π) closest to `ref`, so offsets keep their writing."""
    return ref + _wrap(value - ref) + 0.0


def _z_angle(K: np.ndarray) -> float:
    """Angle of a rotation about z (given as a 3x3 matrix that should be one)."""
    return math.atan2(K[1, 0] - K[0, 1], K[0, 0] + K[1, 1])


def _base_kw(robot: Robot, post: np.ndarray) -> dict:
    """Robot fields for the base frame base·post."""
    T = frame_matrix(robot.base_xyz, robot.base_rpy) @ post
    return {"base_xyz": tuple(float(v) + 0.0 for v in T[:3, 3]), "base_rpy": rpy_from_rotation(T[:3, :3])}


def _tool_kw(robot: Robot, pre: np.ndarray) -> dict:
    """Robot fields for the tool pre·tool; a point tool stays a point if pre has no rotation."""
    T = pre @ frame_matrix(robot.tool_xyz, robot.tool_rpy)
    xyz = tuple(float(v) + 0.0 for v in T[:3, 3])
    if robot.tool_rpy is None and np.max(np.abs(T[:3, :3] - np.eye(3))) <= 1e-15:
        return {"tool_xyz": xyz, "tool_rpy": None}
    return {"tool_xyz": xyz, "tool_rpy": rpy_from_rotation(T[:3, :3])}


def _expect(robot: Robot, conv: str, fn: str) -> None:
    if robot.convention != conv:
        raise ValueError(f"{fn}: {robot.name} is in {robot.convention!r}, expected {conv!r} "
                         f"(use kinident.conventions.convert)")


# -- DH <-> MDH --------------------------------------------------------------------------
def dh_to_mdh(robot: Robot) -> Robot:
    """Standard DH -> modified DH, same FK. Tx(a_n)·Rx(α_n) of the last row goes into the tool."""
    _expect(robot, "dh", "dh_to_mdh")
    js = robot.joints
    if not js:
        return replace(robot, convention="mdh")
    rows = [replace(j, a=js[k - 1].a if k else 0.0, alpha=js[k - 1].alpha if k else 0.0)
            for k, j in enumerate(js)]
    last = js[-1]
    kw = {}
    if last.a != 0.0 or last.alpha != 0.0:
        kw = _tool_kw(robot, _R(0, last.alpha) @ _T(0, last.a))
    return replace(robot, convention="mdh", joints=tuple(rows), **kw)


def mdh_to_dh(robot: Robot) -> Robot:
    """Modified DH -> standard DH, same FK. Rx(α_0)·Tx(a_0) of the first row goes into the base."""
    _expect(robot, "mdh", "mdh_to_dh")
    js = robot.joints
    if not js:
        return replace(robot, convention="dh")
    if any(j.beta is not None for j in js):
        raise ValueError(f"mdh_to_dh: {robot.name} has Hayati rows")
    n = len(js)
    rows = [replace(j, a=js[k + 1].a if k + 1 < n else 0.0, alpha=js[k + 1].alpha if k + 1 < n else 0.0)
            for k, j in enumerate(js)]
    first = js[0]
    kw = {}
    if first.a != 0.0 or first.alpha != 0.0:
        kw = _base_kw(robot, _R(0, first.alpha) @ _T(0, first.a))
    return replace(robot, convention="dh", joints=tuple(rows), **kw)


# -- MDH <-> Hayati ----------------------------------------------------------------------
def _mdh_row_to_hayati(d_prev: float, alpha: float, a: float, theta: float, d: float):
    """Rewrite Tz(d_prev)·Rx(α)Tx(a)Rz(θ)Tz(d) as Rz(φ)Tz(d_prev')·Rx(α')Ry(β')Tx(a')Rz(θ').

    Returns (φ, d_prev', α', β', a', θ'). Closed form (relative accuracy even for nearly parallel
    axes): with s, c = sin α, cos α, the frame origin p = (a, -s·d, d_prev + c·d) and axis
    u = (0, -s, c); the plane through p perpendicular to u meets axis i-1 at d_prev + d/c, and
    the Hayati x-axis runs from there to p: r = (a, -s·d, -s²·d/c), |r| = hypot(a, s·d/c).
    """
    s, c = math.sin(alpha), math.cos(alpha)
    if abs(s) <= _EXACT_SIN:  # parallel axes: Rx(α)·Tx·Rz·Tz(d) = Tz(cos α·d)·Rx(α)·Tx·Rz
        return 0.0, d_prev + c * d, alpha, 0.0, a, theta
    if abs(c) < _PERP_COS:
        raise ValueError(f"axis is perpendicular to the previous one (alpha = {math.degrees(alpha):g} deg): "
                         "no Hayati row")
    sd_c = s * d / c
    nr = math.hypot(a, sd_c)
    z0 = d_prev + d / c
    if nr < _ZERO_LENGTH:  # the frame origin is on axis i-1: the MDH x-axis will do (β = 0)
        return 0.0, z0 + 0.0, alpha, 0.0, 0.0, theta
    sg = -1.0 if a < 0.0 else 1.0  # x-axis sign: keeps the θ_{i-1} shift φ within ±90°
    ac = abs(c)
    K = math.hypot(sd_c, c * a)  # |y_xy|·|r|, y = u × x
    phi = math.atan2(-sg * s * d / ac, sg * ac * a)
    al = math.atan2(sg * s * a, math.copysign(K, c))
    be = math.atan2(sg * s * s * d / ac, ac * nr)
    psi = math.atan2(sg * sd_c, sg * a)  # θ_i' - θ_i
    return phi + 0.0, z0 + 0.0, _near(al, alpha), be + 0.0, sg * nr + 0.0, theta + psi + 0.0


def _hayati_row_to_mdh(d_prev: float, alpha: float, beta: float, a: float, theta: float):
    """Rewrite Tz(d_prev)·Rx(α)Ry(β)Tx(a)Rz(θ) as Rz(φ)Tz(d_prev')·Rx(α')Tx(a')Rz(θ')Tz(d').

    Returns (φ, d_prev', α', a', θ', d'). Closed form through the common normal of axis i-1 (z)
    and axis i (u = (sin β, -sin α cos β, cos α cos β)), whose direction is z × u and whose
    length squared is nc² = sin²β + sin²α·cos²β.
    """
    if beta == 0.0:
        return 0.0, d_prev, alpha, a, theta, 0.0
    sa, ca, sb, cb = math.sin(alpha), math.cos(alpha), math.sin(beta), math.cos(beta)
    nc = math.hypot(sb, sa * cb)
    if nc < 1e-150:  # parallel (β = ±π with α = 0 or π): the normal through the origin, d' = 0
        M = _chain(_T(2, d_prev), _R(0, alpha), _R(1, beta), _T(0, a), _R(2, theta))
        p, Rm = M[:3, 3], M[:3, :3]
        nD = math.hypot(p[0], p[1])
        n = np.array([p[0], p[1], 0.0]) / nD if nD > 0.0 else _EX.copy()
        if n[0] < 0.0 or (n[0] == 0.0 and n[1] < 0.0):
            n = -n
        phi = math.atan2(n[1], n[0])
        al = _near(math.atan2(0.0, M[2, 2]), alpha)
        K = (rot3(2, phi) @ rot3(0, al)).T @ Rm
        return phi + 0.0, float(p[2]) + 0.0, al, float(p[:2] @ n[:2]) + 0.0, _near(_z_angle(K), theta), 0.0
    x, y = sa * cb, sb  # z × u
    sg = -1.0 if (x < 0.0 or (x == 0.0 and y < 0.0)) else 1.0  # normal with n_x >= 0: small φ
    phi = math.atan2(sg * y, sg * x)
    al = _near(math.atan2(sg * nc, ca * cb), alpha)
    a_new = sg * a * sa / nc
    d_new = a * sb * cb * ca * ca / (nc * nc)
    d_prev_new = d_prev - a * ca * sb / (nc * nc)
    psi = math.atan2(-sg * sb * ca, sg * sa)  # θ_i' - θ_i
    return phi + 0.0, d_prev_new + 0.0, al, a_new + 0.0, _near(theta + psi, theta), d_new + 0.0


def parallel_rows(robot: Robot, tol: float = PARALLEL_TOL) -> list[int]:
    """1-based rows i >= 2 (revolute, not yet Hayati) whose axis is parallel to axis i-1."""
    if robot.convention == "dh":
        robot = dh_to_mdh(robot)
    return [i for i, j in enumerate(robot.joints, start=1)
            if i >= 2 and j.type == "R" and j.beta is None and abs(math.sin(j.alpha)) < tol]


def mdh_to_hayati(robot: Robot, joints=None, tol: float = PARALLEL_TOL) -> Robot:
    """Modified DH -> Hayati, same FK.

    `joints`: 1-based rows to turn into Hayati rows (revolute, axis not perpendicular to the
    previous one). Default: every revolute row i >= 2 with |sin α_{i-1}| < `tol` (parallel to
    the previous axis; PARALLEL_TOL = 1e-9). Those get β_{i-1} = 0 and d_{i-1} += cos α_{i-1}·d_i
    (exactly parallel) or the exact re-derivation (nearly parallel or named rows). A DH robot is
    converted to MDH first.
    """
    if robot.convention == "dh":
        robot = dh_to_mdh(robot)
    _expect(robot, "mdh", "mdh_to_hayati")
    n = robot.n
    if joints is None:
        rows = parallel_rows(robot, tol)
    else:
        rows = sorted({int(i) for i in joints})
        for i in rows:
            if not 1 <= i <= n:
                raise ValueError(f"mdh_to_hayati: row {i} out of range 1..{n}")
            if robot.joints[i - 1].type != "R":
                raise ValueError(f"mdh_to_hayati: row {i} is prismatic; a Hayati row must be revolute")
    js = list(robot.joints)
    base = np.eye(4)
    for i in reversed(rows):  # last first: each row pushes its d_i into row i-1
        j = js[i - 1]
        d_prev = js[i - 2].d if i >= 2 else 0.0
        try:
            phi, d_prev, al, be, a, th = _mdh_row_to_hayati(d_prev, j.alpha, j.a, j.theta, j.d)
        except ValueError as exc:
            raise ValueError(f"mdh_to_hayati: {robot.name} row {i}: {exc}") from None
        if i >= 2:
            js[i - 2] = replace(js[i - 2], theta=js[i - 2].theta + phi, d=d_prev)
        else:
            base = base @ _R(2, phi) @ _T(2, d_prev)
        js[i - 1] = replace(j, alpha=al, beta=be, a=a, theta=th, d=0.0)
    kw = {} if np.array_equal(base, np.eye(4)) else _base_kw(robot, base)
    return replace(robot, convention="hayati", joints=tuple(js), **kw)


def hayati_to_mdh(robot: Robot) -> Robot:
    """Hayati -> modified DH, same FK. β = 0 rows become MDH rows with d_i = 0; β ≠ 0 rows are
    re-derived through the common normal (exact, but ill-conditioned for small β)."""
    _expect(robot, "hayati", "hayati_to_mdh")
    js = list(robot.joints)
    base = np.eye(4)
    for i in range(1, len(js) + 1):  # first first: row i-1 must already have its d
        j = js[i - 1]
        if j.beta is None:
            continue
        d_prev = js[i - 2].d if i >= 2 else 0.0
        phi, d_prev, al, a, th, d = _hayati_row_to_mdh(d_prev, j.alpha, j.beta, j.a, j.theta)
        if i >= 2:
            js[i - 2] = replace(js[i - 2], theta=js[i - 2].theta + phi, d=d_prev)
        elif phi != 0.0 or d_prev != 0.0:
            base = base @ _R(2, phi) @ _T(2, d_prev)
        js[i - 1] = replace(j, alpha=al, beta=None, a=a, theta=th, d=d)
    kw = {} if np.array_equal(base, np.eye(4)) else _base_kw(robot, base)
    return replace(robot, convention="mdh", joints=tuple(js), **kw)


def convert(robot: Robot, target: str) -> Robot:
    """The same robot (same FK) in convention `target` ('dh', 'mdh', 'hayati' or 'urdf').

    To Hayati, the rows with axes parallel to the previous one become Hayati rows (see
    `mdh_to_hayati`; from URDF placements, axes within `placements.NEAR_PARALLEL`). To and
    from 'urdf' (joint placements) see `placements`. A robot already in `target` is returned
    unchanged.
    """
    if target not in CONVENTIONS:
        raise ValueError(f"unknown convention {target!r} (use {', '.join(CONVENTIONS)})")
    if robot.convention == target:
        return robot
    if robot.convention == "urdf":  # through the joint-axis geometry
        rows = urdf_to_rows(robot, "hayati" if target == "hayati" else "mdh")
        return mdh_to_dh(rows) if target == "dh" else rows
    if target == "urdf":
        return rows_to_urdf(dh_to_mdh(robot) if robot.convention == "dh" else robot)
    if robot.convention == "dh":
        mdh = dh_to_mdh(robot)
    elif robot.convention == "hayati":
        mdh = hayati_to_mdh(robot)
    else:
        mdh = robot
    if target == "mdh":
        return mdh
    if target == "dh":
        return mdh_to_dh(mdh)
    return mdh_to_hayati(mdh)


__all__ = ["PARALLEL_TOL", "convert", "dh_to_mdh", "frame_matrix", "hayati_to_mdh", "mdh_to_dh",
           "mdh_to_hayati", "parallel_rows", "rpy_from_rotation"]
