"""Predicted accuracy before the experiment: from the covariance of the estimated parameters at
the chosen poses and a stated noise, the tool-position error over the workspace after calibration.

Covariance. The rows are weighted by their noise (σ_length for length rows, σ_angle for angle
rows); with A the weighted Jacobian of the estimated robot parameters and the method's unknowns
at the nominal robot, cov = (AᵀA)⁻¹ (first order: the estimate's error is the noise propagated
through the linearised fit). Columns are scaled as the fit scales them (lengths by the reach L,
compliances by 1/L: `Unit.scale`) before the inversion, for conditioning only.

Error over the workspace. At V random validation configurations within the joint limits
(uniform, the tool point of the method's model), the error is e = J_v·δφ with δφ ~ N(0, cov),
so E‖e‖² = tr(J_v cov J_vᵀ) per pose: the RMS over poses is exact at first order; the 95th
percentile of ‖e‖ over poses and noise comes from SAMPLES draws of δφ. Methods that observe
joint readings only cannot see where the arm stands as a whole (the base placement is ×): their
error is measured up to a rigid motion, i.e. with the 6 rigid-motion directions of the
validation points projected out (a rigid registration), and the Monte Carlo check measures it
the same way.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kinematics import random_configurations, tool_points
from ..methods import JointReadings
from ..model.parameters import unit_scales

SAMPLES = 400  # draws of δφ for the 95th percentile (±1% on its value for V = 1000 poses)
VALIDATION_POSES = 1000
COV_RTOL = 1e-10  # singular values below this (relative) count as not estimable: σ = ∞


@dataclass
class PredictedAccuracy:
    rms: float  # m, RMS tool-position error after calibration over the validation poses
    p95: float  # m, 95th percentile of the per-pose error
    per_pose: np.ndarray  # (V,) m, RMS error per validation pose (over the noise)
    noise: tuple  # (σ_length m, σ_angle rad)
    poses: int  # experiment poses
    validation_poses: int
    rigid: bool  # measured up to a rigid motion (joint-readings-only methods)

    def to_dict(self) -> dict:
        return {"rms": self.rms, "p95": self.p95, "noise_length": self.noise[0], "noise_angle": self.noise[1],
                "poses": self.poses, "validation_poses": self.validation_poses,
                "up_to_rigid_motion": self.rigid}


def validation_poses(model, count: int, seed: int) -> np.ndarray:
    """Random configurations within the limits, drawn with np.random.SeedSequence([seed, 4])."""
    return random_configurations(model, count, np.random.default_rng(np.random.SeedSequence([seed, 4])))


def parameter_covariance(exp, names, noise, values=None, unknowns=None, obs=None) -> np.ndarray:
    """cov (SI) of [robot parameters `names`, method unknowns] for noise (σ_length, σ_angle)."""
    obs = exp.simulate(values, unknowns) if obs is None else obs
    MJ = exp.jacobian(obs, values, unknowns, names)
    w = np.where(MJ.row_is_length, 1.0 / noise[0], 1.0 / noise[1])
    L = exp.model.reach
    col = unit_scales([exp.model.parameter(nm) for nm in names] + list(exp.unknowns), L)
    A = np.hstack([MJ.robot, MJ.unknowns]) * w[:, None] * col[None, :]
    _, s, Vt = np.linalg.svd(A, full_matrices=False)
    keep = s > COV_RTOL * (s[0] if s.size else 0.0)
    cov = (Vt[keep].T / s[keep] ** 2) @ Vt[keep]
    if not keep.all():
        touched = np.abs(Vt[~keep]).max(axis=0) > 1e-6
        cov[touched, :] = np.inf
        cov[:, touched] = np.inf
    return cov * np.outer(col, col)


def rigid_basis(points: np.ndarray) -> np.ndarray:
    """(3V, 6) orthonormal basis of the rigid motions of V points (translations, small turns)."""
    V = points.shape[0]
    G = np.zeros((V, 3, 6))
    G[:, :, :3] = np.eye(3)[None]
    for k in range(3):
        G[:, :, 3 + k] = np.cross(np.eye(3)[k][None, :], points)
    Q, _ = np.linalg.qr(G.reshape(3 * V, 6))
    return Q


def validation_jacobian(exp, names, QV, values=None) -> tuple[np.ndarray, np.ndarray]:
    """(tool points (V, 3), J (3V, p)) at the validation configurations."""
    values = exp.model.values if values is None else values
    p, Jp, _, _ = tool_points(exp.model, QV, values, np.zeros(len(QV)), names=tuple(names))
    return p, Jp.reshape(-1, len(names))


def predict_accuracy(exp, names, noise, QV=None, seed: int = 0, count: int = VALIDATION_POSES,
                     samples: int = SAMPLES) -> PredictedAccuracy:
    """The tool-position error over the workspace after calibrating `names` on `exp`'s poses
    with measurement noise (σ_length, σ_angle) (module docstring)."""
    names = tuple(names)
    QV = validation_poses(exp.model, count, seed) if QV is None else QV
    cov = parameter_covariance(exp, names, noise)[: len(names), : len(names)]
    rigid = exp.method.observes is JointReadings
    pts, Jv = validation_jacobian(exp, names, QV)
    if rigid:
        G = rigid_basis(pts)
        Jv = Jv - G @ (G.T @ Jv)
    V = len(QV)
    if not np.all(np.isfinite(cov)):
        inf = np.full(V, np.inf)
        return PredictedAccuracy(np.inf, np.inf, inf, tuple(noise), exp.n_poses, V, rigid)
    msq = np.sum((Jv @ cov) * Jv, axis=1).reshape(V, 3).sum(axis=1)
    evals, evecs = np.linalg.eigh(cov)
    F = evecs * np.sqrt(np.clip(evals, 0.0, None))
    z = np.random.default_rng(np.random.SeedSequence([seed, 5])).standard_normal((len(names), samples))
    E = (Jv @ (F @ z)).reshape(V, 3, samples)
    norms = np.linalg.norm(E, axis=1)
    return PredictedAccuracy(float(np.sqrt(msq.mean())), float(np.percentile(norms, 95)), np.sqrt(msq),
                             tuple(noise), exp.n_poses, V, rigid)


RANDOM_ACCURACY_SETS = 10  # random pose sets whose median predicted accuracy `identify poses` compares


def predicted_accuracy(exp, names, seed: int, noise) -> dict:
    """For chosen poses (`exp`): the predicted accuracy of calibrating `names` there and the
    median over RANDOM_ACCURACY_SETS random valid pose sets of the same count
    (SeedSequence([seed, 7])); flat, for the summary."""
    names = tuple(names)
    QV = validation_poses(exp.model, VALIDATION_POSES, seed)
    chosen = predict_accuracy(exp, names, noise, QV, seed)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 7]))
    rand = [predict_accuracy(exp.make_poses(exp.n_poses, rng), names, noise, QV, seed)
            for _ in range(RANDOM_ACCURACY_SETS)]
    return {"noise_length": noise[0], "noise_angle": noise[1], "validation_poses": len(QV),
            "up_to_rigid_motion": chosen.rigid, "chosen_rms": chosen.rms, "chosen_p95": chosen.p95,
            "random_sets": RANDOM_ACCURACY_SETS, "random_rms": float(np.median([r.rms for r in rand])),
            "random_p95": float(np.median([r.p95 for r in rand]))}


__all__ = ["PredictedAccuracy", "RANDOM_ACCURACY_SETS", "predicted_accuracy", "parameter_covariance", "predict_accuracy", "rigid_basis",
           "validation_jacobian", "validation_poses"]
