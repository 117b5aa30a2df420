"""One fit: closed-form starts (initial.py), the scaled problem (problem.py), a solver
(solvers.py), then the covariance and the outlier test at the solution.

Robust losses. huber and soft_l1 need the residual scale f at which they stop trusting a row:
f = HUBER_K·σ, Huber's 95%-efficiency constant 1.345 (for both losses), with σ the stated noise
or, without one, the robust scale 1.4826·median|r| of a plain fit (exact for Gaussian rows and
untouched by a minority of outliers).

The prior (prior.py). With prior sizes, each estimated robot parameter gets a prior row; its
weight needs the noise σ: the stated one, or, unstated, the one a fit without the prior leaves
(s below), which is what the data say of themselves. The robust losses act on the prior rows
too, which is harmless: they stay below the loss's scale unless a correction is far beyond its
prior (prior.BEYOND), which the report names anyway.

Covariance. cov = (JᵀWJ/s² + Π)⁻¹ at the solution, in scaled units, with J the data rows,
s² = Σ w·r²/(M − q) the noise estimated from the residual (W the robust weights, 1 for the plain
loss) and Π the prior's precision (none without a prior); σ in SI is col·√diag. Directions with a singular value below COV_RTOL·σ_max (a ● parameter estimated with
--include-weak can come close) get σ = ∞ rather than a rounding-noise figure.

Outliers. A pose is an outlier when the RMS of its weighted rows exceeds k·σ_robust, σ_robust
= 1.4826·median|r| over all rows after the fit: the median, not the RMS, so the outliers do not
hide themselves by inflating σ.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Unit
from .initial import start
from .problem import Problem
from .solvers import SolveResult, loss_rho, solve

HUBER_K = 1.345
MAD = 1.4826  # σ per median |r| of a normal distribution
COV_RTOL = 1e-10
CORRELATION = 0.95  # |ρ| above which a pair is listed


@dataclass(frozen=True, kw_only=True)
class Fit:
    problem: Problem
    solution: SolveResult
    values: np.ndarray  # model values at the solution (SI)
    unknowns: np.ndarray  # method unknowns at the solution (SI)
    notes: list
    sigma_length: float | None = None  # m: the noise the prior rows were weighed with (None: no prior)

    @property
    def exp(self):
        return self.problem.exp

    @property
    def residual(self) -> np.ndarray:
        """The data rows of the solution's residual (scaled; the prior rows left out)."""
        return self.solution.fun[: self.problem.M]

    @property
    def length_rms(self) -> float:
        """m: the RMS of the residual's length rows per coordinate (what the data say the noise
        is; 0 for a method without length rows)."""
        exp = self.exp
        r = self.residual[np.tile([u is Unit.LENGTH for u in exp.row_units], exp.n_poses)]
        return float(np.sqrt(np.mean(r ** 2))) * exp.model.reach if r.size else 0.0


def robust_scale(r: np.ndarray) -> float:
    return MAD * float(np.median(np.abs(r))) if r.size else 0.0


def hold(exp, values: np.ndarray, est) -> np.ndarray:
    """Start values with every held parameter back at its nominal (or known) value: what a
    closed-form start put into a ◎ parameter (the Kabsch registration's z and yaw in base_z,
    base_yaw) moves onto its carriers along the regrouping (D1 + base_z, θ1 + base_yaw), so the
    held parameters mean what the report says and the fit does not depend on the start's split."""
    v = values.copy()
    nominal = exp.model.values
    for g in est.regroupings:
        c = exp.model.index(g.carrier.name)
        for p, b in g.carried:
            k = exp.model.index(p.name)
            v[c] += b * (v[k] - nominal[k])
    names = set(est.names)
    for p in exp.model.active_parameters:
        if p.name not in names:
            v[exp.model.index(p.name)] = nominal[exp.model.index(p.name)]
    return v


def fit(exp, obs, names, solver: str = "lm", loss: str = "linear", noise=None, log=None,
        max_iter: int | None = None, at=None, est=None, prior=None) -> Fit:
    """Fit the robot parameters `names` and the method's unknowns to `obs`. `noise` is
    (σ_length, σ_angle) when stated (it weights the angle rows and sets the robust scale).
    `at` = (model values, unknowns) starts there instead of at the closed-form starts; `est`
    (the FitParameters `names` come from) puts the held parameters back (`hold`). `prior`:
    (p,) prior sd (SI) of `names`, inf where flat (prior.py); None: no prior."""
    if at is None:
        exp, v0, u0, notes = start(exp, obs)
        if est is not None:
            v0 = hold(exp, v0, est)
    else:
        v0, u0, notes = np.array(at[0], dtype=float), np.array(at[1], dtype=float), []
    ratio = 1.0 if noise is None else noise[0] / (noise[1] * exp.model.reach)
    P = Problem(exp, obs, tuple(names), v0, u0, ratio)
    kw = {} if max_iter is None else {"max_iter": max_iter}
    sigma_length = None
    if prior is not None and np.any(np.isfinite(prior)):
        L = exp.model.reach
        if noise is not None:
            sigma_length = float(noise[0])
        else:  # what the data say of their own noise: a fit without the prior
            pre = solve(P.fun, P.jac, np.zeros(P.size), solver, "linear", kelmar=P.kelmar_factors(), log=log, **kw)
            s2 = float(pre.fun @ pre.fun) / max(len(pre.fun) - P.size, 1)
            sigma_length = max(float(np.sqrt(s2)) * L, 1e-12 * L)  # an exact fit: rounding, not zero
        e = np.r_[np.asarray(prior, dtype=float), np.full(len(u0), np.inf)]
        w = np.where(np.isfinite(e), (sigma_length / L) * P.col / np.where(np.isfinite(e), e, 1.0), 0.0)
        center = np.zeros(P.size)
        nominal = exp.model.values
        center[: len(names)] = (nominal[P.idx] - v0[P.idx]) / P.col[: len(names)]
        P = Problem(exp, obs, tuple(names), v0, u0, ratio, prior=w, center=center)
    x0 = np.zeros(P.size)
    f_scale = 1.0
    if loss != "linear":
        if noise is not None:
            sigma = noise[0] / exp.model.reach  # a length row's noise in weighted units
        else:
            pre = solve(P.fun, P.jac, x0, solver, "linear", kelmar=P.kelmar_factors(), log=log, **kw)
            x0, sigma = pre.x, robust_scale(pre.fun[: P.M])
        f_scale = HUBER_K * sigma if sigma > 0 else 1.0
    sol = solve(P.fun, P.jac, x0, solver, loss, f_scale, kelmar=P.kelmar_factors(), log=log, **kw)
    v, u = P.unpack(sol.x)
    return Fit(problem=P, solution=sol, values=v, unknowns=u, notes=notes, sigma_length=sigma_length)


def covariance(f: Fit) -> tuple[np.ndarray, float]:
    """(covariance of [robot parameters, unknowns] in SI, s² in weighted units)."""
    P, sol = f.problem, f.solution
    r, J = sol.fun[: P.M], sol.jac[: P.M]
    w = np.ones_like(r)
    if sol.loss != "linear":
        w = loss_rho(r * r, sol.loss, sol.f_scale)[1]
    dof = max(len(r) - P.size, 1)
    s2 = float(np.sum(w * r * r)) / dof
    A = J * np.sqrt(w)[:, None]
    if P.prior is not None and f.sigma_length:  # the prior's precision, in units of s² (module docstring)
        k = np.flatnonzero(P.prior > 0)
        scale = np.sqrt(s2) * P.prior[k] / (f.sigma_length / P.L)
        extra = np.zeros((k.size, P.size))
        extra[np.arange(k.size), k] = scale
        A = np.vstack([A, extra])
    U, sv, Vt = np.linalg.svd(A, full_matrices=False)
    keep = sv > COV_RTOL * (sv[0] if sv.size else 0.0)
    inv = np.where(keep, 1.0 / np.where(keep, sv, 1.0) ** 2, np.inf)
    cov = (Vt.T * inv) @ Vt if np.all(keep) else _inf_cov(Vt, inv)
    cov = cov * s2 * np.outer(P.col, P.col)
    return cov, s2


def _inf_cov(Vt, inv):
    finite = np.isfinite(inv)
    cov = (Vt[finite].T * inv[finite]) @ Vt[finite]
    weak = np.abs(Vt[~finite]).max(axis=0) > 1e-6  # parameters touched by a singular direction
    cov[weak, :] = np.inf
    cov[:, weak] = np.inf
    return cov


def correlations(cov: np.ndarray, names: list[str], above: float = CORRELATION) -> list[tuple[str, str, float]]:
    """Pairs with |ρ| > `above`, strongest first."""
    sd = np.sqrt(np.diag(cov))
    out = []
    ok = np.isfinite(sd) & (sd > 0)
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            if ok[i] and ok[j]:
                rho = cov[i, j] / (sd[i] * sd[j])
                if abs(rho) > above:
                    out.append((names[i], names[j], float(rho)))
    return sorted(out, key=lambda t: -abs(t[2]))


def per_pose(exp, r: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Per-pose norms of the residual's length rows (m) and angle rows (rad; None if none)."""
    units = exp.row_units
    R = r.reshape(exp.n_poses, len(units))
    length = np.array([u is Unit.LENGTH for u in units])
    lnorm = np.linalg.norm(R[:, length], axis=1)
    anorm = np.linalg.norm(R[:, ~length], axis=1) if (~length).any() else None
    return lnorm, anorm


def outliers(f: Fit, k: float) -> np.ndarray:
    """Indices of the fit's poses whose weighted RMS exceeds k·σ_robust."""
    r = f.residual
    sigma = robust_scale(r)
    if sigma <= 0:
        return np.zeros(0, dtype=int)
    per = r.reshape(f.exp.n_poses, -1)
    rms = np.sqrt(np.mean(per ** 2, axis=1))
    return np.flatnonzero(rms > k * sigma)


__all__ = ["CORRELATION", "Fit", "HUBER_K", "correlations", "covariance", "fit", "outliers", "per_pose",
           "robust_scale"]
