"""Rounding of nominal values: a structure that holds at α = π/2 also holds, to the user, at
α = 1.5708.

Structural values. An angle parameter (α, θ, β, base and tool angles) within ROUND_ANGLE = 1e-4
rad of a multiple of π/2 is taken as that multiple, and a length within ROUND_LENGTH = 1e-4·L of
zero (L, the reach) as zero. Values written to 4 decimals (1.5708 for π/2, 0.0001 m for 0) are
within that, while any deliberate geometry is far outside it: a tilt of 1e-4 rad moves a 1 m link
by 0.1 mm, the size of the rounding itself. Exactly structural values are left alone.

When some value is snapped, the analysis runs on the snapped robot, and the poses are moved onto
its constraint (the touched point, plane or closed loop) by a few Gauss–Newton steps on the sensed
joint readings and the method's unknowns, through the method's own residual and Jacobian (the
joint columns are those of the joint-variable parameters): readings that touched the point on
the rounded model touch it on the snapped one. Free-space methods (position, pose) need nothing:
their data are simulated from the model. The report lists the values taken as structural, and
each row whose status holds only within that rounding says so (api.py).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..methods import experiment
from ..model import Family, Unit

ROUND_ANGLE = 1e-4  # rad
ROUND_LENGTH = 1e-4  # × the reach L
REPROJECT_ITERS = 12
REPROJECT_RTOL = 1e-13  # × L per residual row: the constraint holds to rounding


def snapped_values(robot) -> dict[str, float]:
    """name -> structural value, for the nominal values within rounding of one (not equal to it)."""
    out = {}
    L = robot.reach
    nominal = robot.nominal()
    for p in robot.parameters:
        if p.family in (Family.GAIN, Family.METHOD):
            continue
        v = nominal[p.name]
        if p.unit is Unit.ANGLE:
            s = round(v / (np.pi / 2)) * (np.pi / 2)
            if 0.0 < abs(v - s) <= ROUND_ANGLE:
                out[p.name] = float(s)
        elif p.unit is Unit.LENGTH and 0.0 < abs(v) <= ROUND_LENGTH * L:
            out[p.name] = 0.0
    return out


def describe(robot, snaps: dict) -> str:
    nominal = robot.nominal()
    parts = []
    for nm, s in snaps.items():
        p = robot.parameter(nm)
        if p.unit is Unit.ANGLE:
            k = round(s / (np.pi / 2))
            target = {0: "0", 1: "π/2", -1: "−π/2", 2: "π", -2: "−π"}.get(k, f"{k}·π/2")
            parts.append(f"{p.symbol} = {nominal[nm]:.6g} rad as {target}")
        else:
            parts.append(f"{p.symbol} = {nominal[nm]:.3g} m as 0")
    return ("Nominal values within rounding of a structural value were taken as it (angles within "
            f"{ROUND_ANGLE:g} rad of a multiple of π/2, lengths within {ROUND_LENGTH:g}·L of 0; docs/analysis.md): "
            + ", ".join(parts) + ".")


def snapped_experiment(exp):
    """(the experiment on the snapped robot with its poses moved onto the constraint, the
    snapped values), or (exp, {}) when nothing is within rounding of a structural value."""
    snaps = snapped_values(exp.robot)
    if not snaps:
        return exp, {}
    labels = exp.method.file_labels(exp)
    robot = exp.robot.with_values(snaps)
    new = experiment(robot, exp.method.name, exp.options, fix=dict(exp.fixed) or None, poses=exp.Q,
                     group=labels.get("group"), rod=labels.get("rod"), seed=exp.seed)
    return reproject(replace(new, source=exp.source)), snaps


def reproject(exp):
    """The experiment with its sensed joint readings (and method unknowns) moved so that the
    method's residual vanishes at the nominal values; unchanged for free-space methods."""
    L = exp.model.reach
    obs = exp.simulate()
    e = exp.residual(obs)
    rpp = exp.rows_per_pose
    if e.size == 0 or np.sqrt(np.mean(e ** 2)) <= REPROJECT_RTOL * L:
        return exp
    sensed = [i for i, j in enumerate(exp.model.joints) if not j.passive]
    names = [exp.model.joint_variable(i).name for i in sensed]
    gain = np.array([exp.model.joints[i].gain for i in sensed])
    Q, nu = exp.Q.copy(), exp.unknown_values.copy()
    cur = exp
    for _ in range(REPROJECT_ITERS):
        cur = replace(exp, Q=Q, unknown_values=nu)
        e = cur.residual(obs, None, nu)
        if np.sqrt(np.mean(e ** 2)) <= REPROJECT_RTOL * L:
            break
        MJ = cur.jacobian(obs, None, nu, names=names)
        if MJ.unknowns.shape[1]:
            dnu, *_ = np.linalg.lstsq(MJ.unknowns, -e, rcond=None)
            nu = nu + dnu
            e = e + MJ.unknowns @ dnu
        J = (MJ.robot * gain[None, :]).reshape(exp.n_poses, rpp, len(sensed))
        r = e.reshape(exp.n_poses, rpp, 1)
        JJt = J @ np.swapaxes(J, 1, 2)
        lam = 1e-12 * (1.0 + np.trace(JJt, axis1=1, axis2=2))[:, None, None]
        dq = -(np.swapaxes(J, 1, 2) @ np.linalg.solve(JJt + lam * np.eye(rpp), r))[:, :, 0]
        Q[:, sensed] += dq
    return replace(exp, Q=Q, unknown_values=nu)


__all__ = ["ROUND_ANGLE", "ROUND_LENGTH", "describe", "reproject", "snapped_experiment", "snapped_values"]
