"""The identification Jacobian: derivatives of the measured tool pose with respect to the
kinematic parameters, from frame axes and cross products (no differencing).

For a step that rotates about world axis w through point o, the tool point p moves by
w × (p − o) and the tool frame turns by w; a translation along w moves p by w. A joint gain k
(θ = k·q + offset) has the column of its offset times q.
"""
from __future__ import annotations

import numpy as np

from ..model import Family, Robot
from ..model.rotations import cross, rotation_log
from .fk import _inputs, _walk, fk, gravity, levers

MEASURES = ("position", "pose")


def jacobian_blocks(robot: Robot, Q, values: np.ndarray | None = None, names=None, rotation: bool = True):
    """Return (p_tip (N,3), J_pos (N,3,p), J_rot (N,3,p) or None, walk) for the given parameter
    names (default `robot.parameter_names`)."""
    p, J, w = _stacked(robot, Q, values, names, rotation)
    return p, J[:, :3], (J[:, 3:] if rotation else None), w


def _stacked(robot: Robot, Q, values, names, rotation: bool):
    """(p_tip, J (N, 6, p) position rows then rotation rows, or (N, 3, p) without rotation,
    walk): one buffer, so that the pose Jacobian's (6N, p) rows are a reshape of it."""
    names = robot.parameter_names if names is None else tuple(names)
    Q, vals = _inputs(robot, Q, values)
    index = {nm: k for k, nm in enumerate(robot.all_parameter_names)}
    stiff = {s.stiff for s in robot.steps if s.stiff >= 0}
    compliant = any(np.any(vals[k]) for k in stiff) or any(index[nm] in stiff for nm in names)
    if not compliant:
        w = _walk(robot, Q, vals, True, None)
        return w.origin, _columns(robot, w, names, index, rotation), w
    # Compliant joints: Δθ_i = c_i·τ_i(φ) with τ from the undeflected walk w0 (fk.py). The
    # derivative is the deflected chain's column plus Σ_i (joint i's deflected column)·(c_i·∂τ_i
    # + τ_i for c_i itself).
    w0 = _walk(robot, Q, vals, True, None)
    tau = levers(robot, w0, vals)
    w = _walk(robot, Q, vals, True, {k: vals[robot.steps[k].stiff] * t for k, t in tau.items()})
    J = _columns(robot, w, names, index, True)
    Jp, Jr = J[:, :3], J[:, 3:]  # views: the deflection terms below are added into J
    Jp0 = _columns(robot, w0, names, index, False)
    g = gravity(robot, vals)
    p0 = w0.origin
    owners = _owners(robot)
    for k, t in tau.items():
        st = robot.steps[k]
        z, o = w0.step_axis[k], w0.step_origin[k]
        lever = cross(z, p0 - o)  # joint k's undeflected point column: τ = ĝ·lever
        zk = np.broadcast_to(w.step_axis[k], p0.shape)
        jp_k, jr_k = cross(zk, w.origin - w.step_origin[k]), zk  # deflected column of the joint
        c = vals[st.stiff]
        for col, nm in enumerate(names):
            at = index[nm]
            if at == st.stiff:
                dtau = t
            else:
                dtau = c * _dlever(robot, w0, g, lever, z, Jp0[:, :, col], owners.get(at), k)
            if np.ndim(dtau) == 0 and dtau == 0.0:
                continue
            Jp[:, :, col] += jp_k * np.reshape(dtau, (-1, 1))
            Jr[:, :, col] += jr_k * np.reshape(dtau, (-1, 1))
    return w.origin, (J if rotation else Jp), w


def _dlever(robot: Robot, w0, g, lever, z, dp0, owner, k: int):
    """∂τ/∂φ of joint step k's lever τ = ĝ·(z × (p − o)) for the parameter whose step (or gain)
    is `owner`. A step at or after k moves only p: z × ∂p. A step before k carries the whole
    subchain: a shift changes nothing, a turn turns the lever (w × lever) — and a base rotation
    turns ĝ with it, which cancels: ĝ·(w × l) + (w × ĝ)·l = 0."""
    if owner is None:  # a compliance: τ does not depend on it
        return 0.0
    st, scale = owner
    s = robot.steps[st]
    if st >= k:  # dp0 is the column itself (a gain's already carries its q)
        return np.sum(g * cross(z, dp0), axis=1)
    if s.kind == "P" or robot.parameters[s.param].family is Family.BASE:
        return 0.0
    d = np.sum(g * cross(w0.step_axis[st], lever), axis=1)
    return d if scale is None else d * w0.joint_values[:, s.joint]


def _owners(robot: Robot) -> dict:
    """Parameter position -> (its step, None), or (the step it multiplies q in, "q") for a gain."""
    out = {s.gain: (st, "q") for st, s in enumerate(robot.steps) if s.gain >= 0}
    out.update({s.param: (st, None) for st, s in enumerate(robot.steps) if s.param >= 0})
    return out


BLOCK_BYTES = 1 << 22  # the Jacobian is filled a block of poses at a time, the block in cache: a column
# written down all N poses at once touches a cache line per value (PUMA, 10^5 poses: 1.5x slower)


def _columns(robot: Robot, w, names, index, rotation: bool):
    """The columns of `names` from the recorded walk `w`, holding any deflection fixed:
    (N, 6, p), position rows then rotation rows, or (N, 3, p) without rotation. Filled block
    by block of poses (BLOCK_BYTES), each value computed as for all poses at once."""
    owner = {s.param: k for k, s in enumerate(robot.steps) if s.param >= 0}  # constant steps have no column
    gain_of = {s.gain: k for k, s in enumerate(robot.steps) if s.gain >= 0}
    N = w.origin.shape[0]
    J = np.empty((N, 6 if rotation else 3, len(names)))
    plan = []  # per column: (its step, the joint whose q scales it, or -1), or None for a compliance
    for nm in names:
        k = index[nm]
        if k in owner:
            plan.append((owner[k], -1))
        elif k in gain_of:  # a gain: the column of the step it multiplies, times q
            plan.append((gain_of[k], robot.steps[gain_of[k]].joint))
        else:  # a compliance: no step of its own (its column comes from the deflection)
            plan.append(None)
    rows = max(256, BLOCK_BYTES // max(1, J.shape[1] * J.shape[2] * 8))
    for a in range(0, N, rows):
        _fill(robot, w, J[a:a + rows], plan, a, min(N, a + rows), rotation)
    return J


def _rows(x: np.ndarray, a: int, b: int) -> np.ndarray:
    """Poses a..b of a walk's array: (N, 3), or (1, 3) when the same for every pose."""
    return x if x.shape[0] == 1 else x[a:b]


def _fill(robot: Robot, w, J: np.ndarray, plan, a: int, b: int, rotation: bool) -> None:
    """Poses a..b of _columns' J (the block J)."""
    Jp = J[:, :3]
    Jr = J[:, 3:] if rotation else None
    p = w.origin[a:b]
    of_step: dict = {}  # step -> (position column, rotation column): a gain's step is its joint angle's
    for c, spec in enumerate(plan):
        if spec is None:
            Jp[:, :, c] = 0.0
            if rotation:
                Jr[:, :, c] = 0.0
            continue
        st, joint = spec
        if st not in of_step:
            axis = _rows(w.step_axis[st], a, b)
            of_step[st] = (axis, 0.0) if robot.steps[st].kind == "P" else \
                (cross(axis, p - _rows(w.step_origin[st], a, b)), axis)
        col_p, col_r = of_step[st]
        if joint >= 0:
            q = w.joint_values[a:b, joint][:, None]
            col_p, col_r = col_p * q, col_r * q
        Jp[:, :, c] = col_p
        if rotation:
            Jr[:, :, c] = col_r


def jacobian(robot: Robot, Q, measure: str = "position", values: np.ndarray | None = None,
             names=None) -> np.ndarray:
    """Identification Jacobian, (N·k, p): rows pose-major (x, y, z per pose; for "pose", six
    per pose: position then a small world-frame rotation vector), columns in
    `robot.parameter_names` order, derivatives with respect to SI values."""
    if measure not in MEASURES:
        raise ValueError(f"unknown measure {measure!r}; choose from {', '.join(MEASURES)}")
    _, J, _ = _stacked(robot, Q, values, names, rotation=measure == "pose")
    return J.reshape(-1, J.shape[2])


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
