"""The identification step: iterative least squares on the scaled problem r(x), x the scaled
corrections (problem.py states the scaling: lengths in units of the reach L, rows weighted by
the noise). Four solvers, one result type, one iteration log.

- `gn`: iterative least squares, Δx = −(CᵀC)⁻¹Cᵀr (solved as lstsq(C, −r)), x ← x + Δx, with no
  step control, the textbook iteration (Hollerbach & Wampler 1996).
- `lm`: Levenberg–Marquardt: scipy.optimize.least_squares, MINPACK's `lm` for the plain loss
  and `trf` (which takes robust losses) for huber / soft_l1.
- `sr-nakamura`: the singularity-robust inverse Δx = −(CᵀC + λI)⁻¹Cᵀr with
  λ = λ0·(1 − ω/ω0) while ω < ω0, else 0, ω = √det(CᵀC/M).
- `sr-kelmar`: the same with Kelmar & Khosla's normalisation (lengths divided by the largest
  |a| or |d|) and λ = λ0·(1 − ω/ω_K) while ω/ω_K < μ = 1/√10, else 0.

SR constants. CᵀC is formed per row (divided by the M rows), so its eigenvalues are the mean
information per measurement and do not grow with the number of poses; ω is then a product of
p such eigenvalues' roots and meaningful only relative to a reference, ω_s = ω at the starting
point (the nominal robot at the data's poses, where the analysis checked the rank). Over a
normal iteration from mm-level errors ω moves by some 10% (the product of ~30 slightly changed
σ's); a transient singularity sends one σ towards 0 and ω down by orders of magnitude. So
ω0 = NAKAMURA_OMEGA0·ω_s = ω_s/10 (Nakamura) and ω_K = ω_s with μ = 1/√10 (Kelmar: the damping
starts when ω falls below 32% of ω_s). λ0 = 0.1 × the smallest eigenvalue of CᵀC/M at the start:
where the iterate meets a transient singularity (an eigenvalue far below that) the step along it
is bounded; elsewhere the damping costs at most a factor 1/1.1 of the step along the weakest
direction, so convergence stays fast. (A λ0 scaled by the mean eigenvalue instead left 10⁴-
conditioned problems, the closed loop, converging by 1% per iteration.) With λ > 0 the fixed
point is unchanged (Δx = 0 ⇔ Cᵀr = 0): damping slows the iteration, it does not bias it.

Stopping (gn, sr): the cost changed by less than FTOL of itself (status 2), the step is below
XTOL·(XTOL + ‖x‖) (status 3; relative, as scipy's xtol: with corrections of ~1e-2 L the step is
then ~1e-10 L, 0.1 nm on a metre arm, far below any noise), the gradient
‖Cᵀr‖∞ is below GTOL·(cost at the start) (status 1), the iteration limit (0), or divergence:
a non-finite residual or a cost 1e8 times the starting one (−1). The same tolerances go to
scipy. Robust losses in gn/sr are iteratively reweighted (the weights of scipy's ρ).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SOLVERS = ("lm", "gn", "sr-nakamura", "sr-kelmar")
LOSSES = ("linear", "huber", "soft_l1")
FTOL = 1e-10
XTOL = 1e-8
GTOL = 1e-10
MAX_ITER = 200  # the SR rules converge linearly while damped: slow at the end (Nakamura & Hanafusa 1986)
DIVERGED = 1e8  # cost growth that counts as divergence
SR_LAMBDA0 = 0.1  # × the smallest eigenvalue of CᵀC/M at the start
NAKAMURA_OMEGA0 = 0.1  # ω0 = this × ω at the start: the singular region is 10× less information
KELMAR_MU = 1.0 / np.sqrt(10.0)

MESSAGES = {-1: "diverged (the cost grew without bound or became non-finite)",
            0: "stopped at the iteration limit",
            1: "the gradient fell below gtol",
            2: "the cost changed by less than ftol",
            3: "the step fell below xtol",
            4: "both ftol and xtol were met"}


@dataclass
class SolveResult:
    """Like scipy.optimize.OptimizeResult: the solution and how the iteration ended."""

    x: np.ndarray
    fun: np.ndarray  # residual at x (scaled, weighted rows)
    jac: np.ndarray  # Jacobian at x (scaled)
    cost: float  # ½ Σ ρ(r²)
    optimality: float  # ‖Jᵀ·ρ'·r‖∞, first-order optimality
    iterations: int
    nfev: int
    status: int
    solver: str
    loss: str = "linear"
    f_scale: float = 1.0
    log: list = field(default_factory=list)

    @property
    def message(self) -> str:
        return MESSAGES.get(self.status, "unknown status")

    @property
    def converged(self) -> bool:
        return self.status > 0


def loss_rho(z: np.ndarray, loss: str, f: float) -> tuple[np.ndarray, np.ndarray]:
    """scipy's ρ(r²) and its derivative ρ' (the IRLS weight), scaled by f."""
    if loss == "linear":
        return z, np.ones_like(z)
    u = z / (f * f)
    if loss == "huber":
        big = u > 1.0
        rho = np.where(big, 2.0 * np.sqrt(u) - 1.0, u)
        w = np.where(big, 1.0 / np.sqrt(np.maximum(u, 1.0)), 1.0)
    else:  # soft_l1
        s = np.sqrt(1.0 + u)
        rho, w = 2.0 * (s - 1.0), 1.0 / s
    return f * f * rho, w


def solve(fun, jac, x0: np.ndarray, solver: str = "lm", loss: str = "linear", f_scale: float = 1.0,
          kelmar: tuple[np.ndarray, np.ndarray] | None = None, max_iter: int = MAX_ITER, log=None) -> SolveResult:
    """Minimise ½ Σ ρ(r(x)²) from x0. `kelmar` = (row factors, column factors) that take the
    scaled problem into Kelmar's coordinates (sr-kelmar only). `log(line)` gets the iteration log."""
    if solver not in SOLVERS:
        raise ValueError(f"unknown solver {solver!r}; choose from {', '.join(SOLVERS)}")
    if loss not in LOSSES:
        raise ValueError(f"unknown loss {loss!r}; choose from {', '.join(LOSSES)}")
    lines: list[str] = []

    def emit(text: str) -> None:
        lines.append(text)
        if log is not None:
            log(text)

    if solver == "lm":
        return _scipy(fun, jac, x0, loss, f_scale, max_iter, emit, lines)
    return _iterate(fun, jac, x0, solver, loss, f_scale, kelmar, max_iter, emit, lines)


def _scipy(fun, jac, x0, loss, f_scale, max_iter, emit, lines) -> SolveResult:
    from scipy.optimize import least_squares  # ~0.4 s to import: only when a fit runs

    seen: dict = {}
    count = [0]

    def f(x):
        r = fun(x)
        seen.clear()
        seen[x.tobytes()] = r
        return r

    def J(x):  # MINPACK and trf evaluate the Jacobian once per iteration: log there
        r = seen.get(x.tobytes())
        r = fun(x) if r is None else r
        A = jac(x)
        rho, w = loss_rho(r * r, loss, f_scale)
        emit(f"{'lm':>11} iter {count[0]:3d}  cost {0.5 * rho.sum():.6e}  "
             f"optimality {np.abs(A.T @ (w * r)).max(initial=0.0):.3e}")
        count[0] += 1
        return A

    method = "lm" if loss == "linear" and len(fun(x0)) >= len(x0) else "trf"
    sol = least_squares(f, x0, jac=J, method=method, loss=loss, f_scale=f_scale, x_scale=1.0, ftol=FTOL,
                        xtol=XTOL, gtol=GTOL, max_nfev=max_iter * (1 if method == "trf" else 4))
    r = fun(sol.x)
    A = jac(sol.x)
    rho, w = loss_rho(r * r, loss, f_scale)
    status = 0 if sol.status == 0 else int(sol.status)
    emit(f"{'lm':>11} done: {sol.message} ({sol.nfev} evaluations)")
    return SolveResult(sol.x, r, A, 0.5 * float(rho.sum()), float(np.abs(A.T @ (w * r)).max(initial=0.0)),
                       max(count[0] - 1, 0), int(sol.nfev), status, "lm", loss, f_scale, lines)


def _iterate(fun, jac, x0, solver, loss, f_scale, kelmar, max_iter, emit, lines) -> SolveResult:
    x = np.array(x0, dtype=float)
    r = fun(x)
    A = jac(x)
    rho, w = loss_rho(r * r, loss, f_scale)
    cost = cost0 = 0.5 * float(rho.sum())
    M = max(len(r), 1)
    rows, cols = kelmar if (solver == "sr-kelmar" and kelmar is not None) else (np.ones(len(r)), np.ones(len(x)))
    omega_ref = lam0 = None
    status, it, nfev = 0, 0, 1
    for it in range(1, max_iter + 1):
        sw = np.sqrt(w)
        Aw, rw = A * sw[:, None], r * sw
        g = Aw.T @ rw
        if np.abs(g).max(initial=0.0) <= GTOL * max(cost0, 1e-300):
            status, it = 1, it - 1
            break
        lam, omega = 0.0, None
        if solver == "gn":
            dx = -np.linalg.lstsq(Aw, rw, rcond=None)[0]
        else:
            C = (Aw * rows[:, None]) / cols[None, :]  # into the rule's coordinates
            H = C.T @ C / M
            sign, logdet = np.linalg.slogdet(H)
            log_omega = 0.5 * logdet if sign > 0 else -np.inf
            if omega_ref is None:
                omega_ref, lam0 = log_omega, SR_LAMBDA0 * float(max(np.linalg.eigvalsh(H)[0], 0.0))
            ratio = float(np.exp(log_omega - omega_ref)) if np.isfinite(log_omega) else 0.0
            if solver == "sr-nakamura" and ratio < NAKAMURA_OMEGA0:
                lam = lam0 * (1.0 - ratio / NAKAMURA_OMEGA0)
            elif solver == "sr-kelmar" and ratio < KELMAR_MU:
                lam = lam0 * (1.0 - ratio)
            omega = ratio
            b = C.T @ (rw * rows) / M
            try:
                dxs = -np.linalg.solve(H + lam * np.eye(len(x)), b)
            except np.linalg.LinAlgError:
                dxs = -np.linalg.lstsq(H + lam * np.eye(len(x)), b, rcond=None)[0]
            dx = dxs / cols
        xn = x + dx
        rn = fun(xn)
        nfev += 1
        if not np.all(np.isfinite(rn)):
            status = -1
            break
        rho_n, w_n = loss_rho(rn * rn, loss, f_scale)
        cost_n = 0.5 * float(rho_n.sum())
        step = float(np.linalg.norm(dx))
        extra = f"  ω/ω0 {omega:.3g}  λ {lam:.3g}" if omega is not None else ""
        emit(f"{solver:>11} iter {it:3d}  cost {cost_n:.6e}  step {step:.3e}{extra}")
        if cost_n > DIVERGED * max(cost0, 1e-300):
            x, r, cost, status = xn, rn, cost_n, -1
            break
        small_f = abs(cost - cost_n) <= FTOL * max(cost, 1e-300)
        small_x = step <= XTOL * (XTOL + float(np.linalg.norm(xn)))
        x, r, w, cost = xn, rn, w_n, cost_n
        A = jac(x)
        if small_f or small_x:
            status = 4 if small_f and small_x else (2 if small_f else 3)
            break
    rho, w = loss_rho(r * r, loss, f_scale)
    emit(f"{solver:>11} done: {MESSAGES[status]} ({it} iterations)")
    return SolveResult(x, r, A, 0.5 * float(rho.sum()), float(np.abs(A.T @ (w * r)).max(initial=0.0)), it, nfev,
                       status, solver, loss, f_scale, lines)


__all__ = ["FTOL", "GTOL", "KELMAR_MU", "LOSSES", "MAX_ITER", "NAKAMURA_OMEGA0", "loss_rho", "SOLVERS", "SR_LAMBDA0", "SolveResult", "XTOL",
           "solve"]
