"""Predicted accuracy: the tool-position error over the workspace after calibrating a set of
parameters at some poses, in three parts that add in quadrature.

1. Noise. Rows weighted by their noise (σ_length for length rows, σ_angle for angle rows); with
   A the weighted Jacobian of the estimated robot parameters and the method's unknowns at the
   nominal robot and Π the tolerance prior's precision on the estimated parameters (none where
   flat), the estimate's covariance is (AᵀA + Π)⁻¹: the maximum a posteriori fit the calibration
   runs (estimation/prior.py), to first order. Columns are scaled by `Unit.scale` before the
   inversion, for conditioning only.
2. The floor. The parameters the calibration holds at nominal (× ◎ ● and those absorbed for
   finite moves) are off by their prior δ_h ~ N(0, e²) in the real robot, and the fit answers
   with K·δ_h, K = (AᵀA + Π)⁻¹AᵀA_h: the estimated parameters take up what they can of the held
   ones' effect on the measurements. At a validation configuration the error left is
   (J_h − J_e·K)·δ_h. Known parameters (--fix, a rod) are taken as exact.
3. The robot's repeatability (`--repeatability`, or the robot file's `defaults: repeatability`):
   the RMS of its return error, which no model removes.

Over the workspace: V random configurations within the joint limits (uniform, the tool point of
the method's model), or given task poses; E‖e‖² per pose is exact at first order for parts 1 and
2, and the 95th percentile of ‖e‖ over poses comes from SAMPLES draws of all three. Methods that
observe joint readings only cannot see where the arm stands as a whole: their error is measured
up to a rigid motion, the 6 rigid-motion directions of the validation points projected out (a
rigid registration), as the Monte Carlo trials measure it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kinematics import random_configurations, tool_points
from ..methods import JointReadings
from ..model.parameters import unit_scales
from ..model.rotations import cross

SAMPLES = 400  # draws for the 95th percentile (±1% on its value for V = 1000 poses)
VALIDATION_POSES = 1000
COV_RTOL = 1e-10  # singular values below this (relative) count as not estimable: σ = ∞


@dataclass(frozen=True, kw_only=True)
class PredictedAccuracy:
    rms: float  # m, RMS tool-position error after calibration over the validation poses: all parts
    p95: float  # m, 95th percentile of the per-pose error
    per_pose: np.ndarray  # (V,) m, RMS error per validation pose (over noise, prior and repeatability)
    noise_rms: float  # m, the part of the measurement noise
    floor_rms: float  # m, the part of the parameters held at nominal, under the prior
    repeatability: float  # m, the robot's own
    noise: tuple  # (σ_length m, σ_angle rad)
    poses: int  # experiment poses
    validation_poses: int
    rigid: bool  # measured up to a rigid motion (joint-readings-only methods)
    held: tuple[str, ...] = ()  # the parameters of the floor
    floor_parts: tuple = ()  # (name, m): each held parameter's own share of the floor, largest first

    def to_dict(self) -> dict:
        return {"rms": self.rms, "p95": self.p95, "noise_rms": self.noise_rms, "floor_rms": self.floor_rms,
                "repeatability": self.repeatability, "noise_length": self.noise[0], "noise_angle": self.noise[1],
                "poses": self.poses, "validation_poses": self.validation_poses, "up_to_rigid_motion": self.rigid}


def workspace_poses(exp, count: int, seed: int) -> np.ndarray:
    """Where predicted accuracy is judged: the experiment's task poses (`--task-poses`), else
    `count` random configurations (validation_poses)."""
    return exp.task_poses if exp.task_poses is not None else validation_poses(exp.model, count, seed)


def validation_poses(model, count: int, seed: int) -> np.ndarray:
    """Random configurations within the limits, drawn with np.random.SeedSequence([seed, 4]);
    passive joints (a door's hinge) at 0 (Method.validation_model)."""
    Q = random_configurations(model, count, np.random.default_rng(np.random.SeedSequence([seed, 4])))
    Q[:, list(model.passive_joints)] = 0.0
    return Q


def _weighted(exp, names, noise, values=None, unknowns=None):
    """(A, column scales): the noise-weighted, column-scaled Jacobian of [names, unknowns]."""
    obs = exp.simulate(values, unknowns)
    MJ = exp.jacobian(obs, values, unknowns, names)
    w = np.where(MJ.row_is_length, 1.0 / noise[0], 1.0 / noise[1])
    col = unit_scales([exp.model.parameter(nm) for nm in names] + list(exp.unknowns), exp.model.reach)
    return np.hstack([MJ.robot, MJ.unknowns]) * w[:, None] * col[None, :], col, MJ, w


def _posterior(A: np.ndarray, precision: np.ndarray) -> np.ndarray:
    """(AᵀA + diag(precision))⁻¹, with the directions neither sees set to ∞ (scaled units)."""
    H = np.vstack([A, np.diag(np.sqrt(precision))]) if np.any(precision > 0) else A
    _, s, Vt = np.linalg.svd(H, full_matrices=False)
    keep = s > COV_RTOL * (s[0] if s.size else 0.0)
    cov = (Vt[keep].T / s[keep] ** 2) @ Vt[keep]
    if not keep.all():
        touched = np.abs(Vt[~keep]).max(axis=0) > 1e-6
        cov[touched, :] = np.inf
        cov[:, touched] = np.inf
    return cov


def parameter_covariance(exp, names, noise, values=None, unknowns=None, prior=None) -> np.ndarray:
    """cov (SI) of [robot parameters `names`, method unknowns] for noise (σ_length, σ_angle),
    with the prior sd of `names` (SI, inf where flat; None: no prior)."""
    A, col, _, _ = _weighted(exp, names, noise, values, unknowns)
    return _posterior(A, _precision(prior, col, len(names))) * np.outer(col, col)


def _precision(prior, col, p: int) -> np.ndarray:
    out = np.zeros(len(col))
    if prior is not None:
        e = np.asarray(prior, dtype=float)
        finite = np.isfinite(e) & (e > 0)
        out[:p][finite] = (col[:p][finite] / e[finite]) ** 2
    return out


def rigid_basis(points: np.ndarray) -> np.ndarray:
    """(3V, 6) orthonormal basis of the rigid motions of V points (translations, small turns)."""
    V = points.shape[0]
    G = np.zeros((V, 3, 6))
    G[:, :, :3] = np.eye(3)[None]
    for k in range(3):
        G[:, :, 3 + k] = cross(np.eye(3)[k][None, :], points)
    Q, _ = np.linalg.qr(G.reshape(3 * V, 6))
    return Q


def validation_jacobian(exp, names, QV, values=None) -> tuple[np.ndarray, np.ndarray]:
    """(tool points (V, 3), J (3V, p)) at the validation configurations, the user's tool point
    (Method.validation_model: a probe rod or a door handle taken off)."""
    model, values = exp.method.at_user_tool(exp, exp.model.values if values is None else values)
    p, Jp, _, _ = tool_points(model, QV, values, np.zeros(len(QV)), names=tuple(names))
    return p, Jp.reshape(-1, len(names))


@dataclass(frozen=True)
class Basis:
    """The weighted experiment Jacobian and the validation Jacobian of some parameters (and the
    method's unknowns), computed once for several predictions: each takes its columns."""

    names: tuple[str, ...]
    A: np.ndarray  # noise-weighted, column-scaled: [names, unknowns]
    col: np.ndarray  # the column scales, [names, unknowns]
    points: np.ndarray  # (V, 3) tool points at the validation poses
    Jv: np.ndarray  # (3V, len(names)) unscaled
    QV: np.ndarray
    m: int  # the method's unknowns

    def columns(self, names) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, col, points, Jv) of `names` (and the unknowns), as predict_accuracy computes them."""
        pos = {nm: k for k, nm in enumerate(self.names)}
        idx = np.array([pos[nm] for nm in names], dtype=int)
        both = np.r_[idx, len(self.names) + np.arange(self.m)]
        return self.A[:, both], self.col[both], self.points, self.Jv[:, idx]


def jacobian_basis(exp, noise, QV=None, names=None, seed: int = 0, count: int = VALIDATION_POSES) -> Basis:
    """The Jacobians every prediction on `exp` with this noise at the validation poses QV
    (default: those predict_accuracy judges at, workspace_poses) takes its columns from (default: all
    free parameters; the columns are computed one by one, so a subset is what the prediction
    would compute itself)."""
    names = tuple(p.name for p in exp.free) if names is None else tuple(names)
    QV = workspace_poses(exp, count, seed) if QV is None else QV
    A, col, _, _ = _weighted(exp, names, noise)
    pts, Jv = validation_jacobian(exp, names, QV)
    return Basis(names, A, col, pts, Jv, QV, len(exp.unknowns))


def held_parameters(exp, names) -> tuple[str, ...]:
    """The robot parameters a calibration of `names` holds at nominal that the prior gives a
    size: the experiment's free parameters less `names` and the measurement setup's."""
    env = exp.method.environment(exp)
    out = [p.name for p in exp.free if p.name not in names and p.name not in env]
    return tuple(nm for nm, e in zip(out, exp.prior_sd(out)) if np.isfinite(e))


def predict_accuracy(exp, names, noise, QV=None, seed: int = 0, count: int = VALIDATION_POSES,
                     samples: int = SAMPLES, prior=None, held=None, repeatability: float = 0.0,
                     basis: "Basis | None" = None) -> PredictedAccuracy:
    """The tool-position error over the workspace after calibrating `names` on `exp`'s poses
    with measurement noise (σ_length, σ_angle) (module docstring). `prior`: the sd (SI) of
    `names` (inf where flat); `held`: the parameters of the floor (default `held_parameters`),
    each with the experiment's prior. `basis`: the Jacobians of `jacobian_basis(exp, ...)`, shared
    by several predictions on the same experiment, noise and validation poses (its QV replaces QV);
    without one, the prediction makes its own of exactly its columns."""
    names = tuple(names)
    held = held_parameters(exp, names) if held is None else tuple(held)
    if basis is None:
        basis = jacobian_basis(exp, noise, QV, names + held, seed, count)
    QV = basis.QV
    V = len(QV)
    A, col, pts, Jv = basis.columns(names + held)
    k = len(names)
    m = len(exp.unknowns)
    cols_e = np.r_[np.arange(k), len(names + held) + np.arange(m)]
    Ae, Ah = A[:, cols_e], A[:, k:k + len(held)]
    cov = _posterior(Ae, _precision(prior, col[cols_e], k))
    rigid = exp.method.observes is JointReadings
    Jv = Jv * col[None, : k + len(held)]  # scaled columns, as cov and Ah
    if rigid:
        G = rigid_basis(pts)
        Jv = Jv - G @ (G.T @ Jv)
    noise_t = (float(noise[0]), float(noise[1]))
    if not np.all(np.isfinite(cov[:k, :k])):
        inf = np.full(V, np.inf)
        return PredictedAccuracy(rms=np.inf, p95=np.inf, per_pose=inf, noise_rms=np.inf, floor_rms=np.inf,
                                 repeatability=repeatability, noise=noise_t, poses=exp.n_poses, validation_poses=V,
                                 rigid=rigid, held=held)
    Je, Jh = Jv[:, :k], Jv[:, k:]
    C = cov[:k, :k]
    msq_noise = np.sum((Je @ C) * Je, axis=1).reshape(V, 3).sum(axis=1)
    sd_h = np.asarray(exp.prior_sd(held), dtype=float) / col[k:k + len(held)] if held else np.zeros(0)
    Mv = Jh - Je @ (cov[:k] @ (Ae.T @ Ah))  # the held parameters' effect left after the fit's answer
    Mh = Mv * sd_h[None, :]
    msq_floor = np.sum(Mh ** 2, axis=1).reshape(V, 3).sum(axis=1)
    share = np.sqrt(np.sum(Mh ** 2, axis=0) / V) if held else np.zeros(0)  # each held parameter's RMS
    parts = tuple(sorted(((nm, float(s)) for nm, s in zip(held, share)), key=lambda x: -x[1]))
    rep2 = repeatability ** 2
    per = np.sqrt(msq_noise + msq_floor + rep2)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 5]))
    evals, evecs = np.linalg.eigh(C)
    F = evecs * np.sqrt(np.clip(evals, 0.0, None))
    W = F @ rng.standard_normal((k, samples))
    Wh = rng.standard_normal((len(held), samples)) if held else None
    R = rng.standard_normal((V, 3, samples)) * (repeatability / np.sqrt(3.0)) if repeatability else None
    norms = _sample_norms(Je, W, Mh, Wh, R, V)
    return PredictedAccuracy(rms=float(np.sqrt(np.mean(per ** 2))), p95=percentile(norms, 95), per_pose=per,
                             noise_rms=float(np.sqrt(msq_noise.mean())), floor_rms=float(np.sqrt(msq_floor.mean())),
                             repeatability=float(repeatability), noise=noise_t, poses=exp.n_poses,
                             validation_poses=V, rigid=rigid, held=held, floor_parts=parts)


SAMPLE_CHUNK = 128  # validation poses per block of the draws: (3·128 × samples) stays in cache


def _sample_norms(Je, W, Mh, Wh, R, V: int) -> np.ndarray:
    """(V·samples,) ‖e‖ of the draws e = Je·W (+ Mh·Wh, + R) at each validation pose, block by
    block of poses, so that no (3V × samples) array is made: the same products, row by row."""
    S = W.shape[1]
    out = np.empty((V, S))
    for a in range(0, V, SAMPLE_CHUNK):
        b = min(V, a + SAMPLE_CHUNK)
        E = Je[3 * a:3 * b] @ W
        if Wh is not None:
            E += Mh[3 * a:3 * b] @ Wh
        E = E.reshape(b - a, 3, S)
        if R is not None:
            E += R[a:b]
        np.square(E, out=E)
        o = out[a:b]
        np.add(E[:, 0], E[:, 1], out=o)
        np.add(o, E[:, 2], out=o)
        np.sqrt(o, out=o)
    return out.reshape(-1)


def percentile(x: np.ndarray, q: float) -> float:
    """np.percentile(x, q) (linear) of a 1-D array it may reorder, from one partition at the lower
    of the two order statistics it interpolates (the upper is the least of the rest) and numpy's
    own interpolation: numpy's value to the bit, at a third of its cost on 400,000 draws."""
    n = x.size
    if n < 2:
        return float(np.percentile(x, q))
    h = np.float64(q) / 100.0 * (n - 1)  # numpy's virtual index, computed as numpy does
    lo = int(np.floor(h))
    if lo >= n - 1:
        return float(x.max())
    x.partition(lo)
    a, b, t = x[lo], x[lo + 1:].min(), h - lo
    d = b - a
    return float(b - d * (1.0 - t) if t >= 0.5 else a + d * t)  # numpy's _lerp, both branches


RANDOM_ACCURACY_SETS = 10  # random pose sets whose median predicted accuracy `identify poses` compares


def predicted_accuracy(exp, names, seed: int, noise) -> dict:
    """For chosen poses (`exp`): the predicted accuracy of calibrating `names` there (with the
    experiment's prior and repeatability) and the median over RANDOM_ACCURACY_SETS random valid
    pose sets of the same count (SeedSequence([seed, 7])); flat, for the summary. The total is
    `chosen_rms`, its parts beside it."""
    names = tuple(names)
    QV = workspace_poses(exp, VALIDATION_POSES, seed)
    kw = dict(prior=exp.prior_sd(names), repeatability=exp.repeatability)
    chosen = predict_accuracy(exp, names, noise, QV, seed, **kw)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7]))
    rand = [predict_accuracy(exp.make_poses(exp.n_poses, rng), names, noise, QV, seed, **kw)
            for _ in range(RANDOM_ACCURACY_SETS)]
    return {"noise_length": noise[0], "noise_angle": noise[1], "validation_poses": len(QV),
            "task_poses": exp.task_source or None,
            "up_to_rigid_motion": chosen.rigid, "chosen_rms": chosen.rms, "chosen_p95": chosen.p95,
            "chosen_noise_rms": chosen.noise_rms, "chosen_floor_rms": chosen.floor_rms,
            "repeatability": chosen.repeatability, "held": list(chosen.held),
            "random_sets": RANDOM_ACCURACY_SETS, "random_rms": float(np.median([r.rms for r in rand])),
            "random_p95": float(np.median([r.p95 for r in rand]))}


__all__ = ["Basis", "PredictedAccuracy", "RANDOM_ACCURACY_SETS", "held_parameters", "jacobian_basis", "parameter_covariance",
           "percentile", "predict_accuracy", "predicted_accuracy", "rigid_basis", "validation_jacobian", "validation_poses",
           "workspace_poses"]
