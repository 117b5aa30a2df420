"""Simulated experiments: a perturbed ("true") robot measured with noise, in the data formats
that `identify calibrate` reads.

The truth. Every free parameter of the method's model (not the known ones, not the computed
hinge angle) gets an error drawn from N(0, e²), e the size given for its unit kind
(`--errors 1mm,0.1deg[,gain][,compliance]`; a kind without a size stays nominal).

The data.
- position / pose: the method's valid poses (uniform within the limits) measured on the true
  robot, plus N(0, σ²) on each coordinate, and for a pose a rotation exp([ε]) with ε ~ N(0, σ_a²).
- joint readings only (contact, plane, loop): the method's valid poses of the nominal robot are
  carried onto the true robot's constraint by Gauss–Newton on the sensed joints, so that the
  true robot's residual equals ε, ε ~ N(0, σ²) per length row (σ_a per angle row): the tip
  misses the point (the plane, the loop) by the measurement noise. Where a constraint has as
  many rows as the joints (a one-degree-of-freedom loop such as a four-bar), the first joint is
  the driven one and stays; the others close the loop in the least-squares sense, realising the
  part of ε they can — a perturbed spatial four-bar cannot close exactly, as a real one closes
  only by deforming. A pose that does not converge or leaves the limits is
  replaced by another valid pose.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..methods import JointReadings, Points, Poses
from ..model import Unit
from ..model.rotations import skew
from ..io.quantities import Sizes

PROJECT_ITER = 30
PROJECT_TOL = 1e-12  # m or rad: the constraint is met to this (a few hundred ulps of a metre arm)
ROUNDS = 6


def perturb(exp, errors: Sizes, rng: np.random.Generator) -> np.ndarray:
    """True model values: the free parameters perturbed (module docstring)."""
    v = exp.model.values
    for p in exp.free:
        e = errors.of(p.unit)
        if e:
            v[exp.model.index(p.name)] += e * rng.standard_normal()
    return v


def _rotvec_matrix(r: np.ndarray) -> np.ndarray:
    th = np.linalg.norm(r, axis=1)
    K = skew(r / np.where(th > 0, th, 1.0)[:, None])
    s, c = np.sin(th)[:, None, None], (1 - np.cos(th))[:, None, None]
    return np.eye(3)[None] + s * K + c * (K @ K)


def measure(exp, values, unknowns, noise, rng) -> object:
    """The observation of a robot at `values` at the experiment's poses, with noise."""
    obs = exp.simulate(values, unknowns)
    sl, sa = noise
    if isinstance(obs, Points):
        return Points(obs.xyz + sl * rng.standard_normal(obs.xyz.shape))
    if isinstance(obs, Poses):
        T = obs.T.copy()
        T[:, :3, 3] += sl * rng.standard_normal((len(T), 3))
        T[:, :3, :3] = _rotvec_matrix(sa * rng.standard_normal((len(T), 3))) @ T[:, :3, :3]
        return Poses(T)
    return obs


def project(exp, values, unknowns, target: np.ndarray):
    """Joint readings near exp.Q at which a robot at `values` has residual `target` (M,), by
    Gauss–Newton on the sensed joints (minimum-norm steps). Returns (Q, converged per pose)."""
    m = exp.model
    sensed = np.array([not j.passive for j in m.joints])
    if exp.rows_per_pose >= sensed.sum() and sensed.sum() > 1:  # an overconstrained loop (a four-bar):
        sensed[np.flatnonzero(sensed)[0]] = False  # its first joint is the driven one, as in make_poses
    names = [m.joint_variable(i).name for i in range(m.n) if sensed[i]]
    gain = np.array([_gain(m, values, i) for i in range(m.n) if sensed[i]])  # ∂amount/∂q = k
    k = exp.rows_per_pose
    obs = JointReadings()
    e = exp
    lim = m.limits[sensed]
    for it in range(PROJECT_ITER + 1):
        r = (e.residual(obs, values, unknowns) - target).reshape(-1, k)
        J = e.jacobian(obs, values, unknowns, names).robot.reshape(e.n_poses, k, -1) * gain[None, None, :]
        dq = -np.einsum("nij,nj->ni", np.linalg.pinv(J, rcond=1e-10), r)
        q = e.Q[:, sensed]
        stuck = ((q <= lim[:, 0]) & (dq < 0)) | ((q >= lim[:, 1]) & (dq > 0))
        if stuck.any():  # a joint at its limit stays there; the others take its share
            dq = -np.einsum("nij,nj->ni", np.linalg.pinv(J * ~stuck[:, None, :], rcond=1e-10), r)
        if it == PROJECT_ITER or np.abs(dq).max(initial=0.0) < PROJECT_TOL:
            break
        Q = e.Q.copy()
        Q[:, sensed] = np.clip(q + np.clip(dq, -0.5, 0.5), lim[:, 0], lim[:, 1])  # ≤ 0.5 rad (or m) a step
        e = replace(e, Q=Q)
    return e.Q, np.abs(dq).max(axis=1) < 1e3 * PROJECT_TOL


def _gain(m, values, i: int) -> float:
    st = next((s for s in m.steps if s.joint == i), None)
    return float(values[st.gain]) if st is not None and st.gain >= 0 else 1.0


def simulate(exp, values, noise, rng: np.random.Generator, fixed_poses: bool = False):
    """(experiment at the data's poses, observation) measured on a robot at `values`.
    `fixed_poses`: keep exp's poses (a poses file); else replace failures by new valid poses."""
    unknowns = exp.unknown_values
    if exp.method.observes is not JointReadings:
        return exp, measure(exp, values, unknowns, noise, rng)
    sl, sa = noise
    per_row = np.where(np.array([u is Unit.LENGTH for u in exp.row_units]), sl, sa)
    need = exp.n_poses
    parts = []
    cur = exp
    for _ in range(ROUNDS):
        eps = (rng.standard_normal((cur.n_poses, len(per_row))) * per_row).reshape(-1)
        Q, ok = project(cur, values, unknowns, eps)
        good = np.flatnonzero(ok)
        parts.append(replace(cur, Q=Q).subset(good))
        need -= len(good)
        if need <= 0:
            break
        if fixed_poses:
            bad = np.flatnonzero(~ok)
            raise InputError(f"{len(bad)} of the given poses cannot be carried onto the perturbed robot "
                             f"(first: pose {bad[0] + 1}); use smaller --errors", "--poses-file")
        cur = exp.make_poses(max(need, 8), rng)
    else:
        raise InputError("the perturbed robot cannot reach enough valid poses; use smaller --errors", "--errors")
    Q = np.concatenate([p.Q for p in parts])[: exp.n_poses]
    g = np.concatenate([p.group for p in parts])[: exp.n_poses]
    r = np.concatenate([p.rod for p in parts])[: exp.n_poses]
    out = replace(exp, Q=Q, group=g, rod=r)
    return out, JointReadings()


__all__ = ["measure", "perturb", "project", "simulate"]
