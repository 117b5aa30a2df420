"""A small bounded Levenberg–Marquardt for the profile refits.

Why not scipy.optimize.least_squares: its 'trf' method takes an SVD of the full M×p Jacobian
every iteration (multi-threaded BLAS made that 24× slower on this 2-core machine), and
importing scipy.optimize alone costs ~0.4 s of the CLI's start-up. Here each iteration forms
the p×p normal matrix (O(M·p²), linear in the number of poses) and solves a damped system
(Marquardt's diagonal scaling); steps are clipped to the box. The refits are zero-residual
problems started next to the solution, where this converges quickly.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


# Termination statuses, as scipy.optimize's OptimizeResult names them.
MAX_ITERATIONS, REACHED_FLOOR, SMALL_STEP, NO_DESCENT = 0, 1, 2, 3
MESSAGES = {MAX_ITERATIONS: "stopped at the iteration limit",
            REACHED_FLOOR: "the cost fell to rounding level",
            SMALL_STEP: "an accepted step lowered the cost by less than ftol",
            NO_DESCENT: "no step lowered the cost (damping exhausted)"}


@dataclass
class LSQResult:
    x: np.ndarray
    fun: np.ndarray
    cost: float  # ½‖fun‖²
    nfev: int
    iterations: int
    status: int = MAX_ITERATIONS

    @property
    def message(self) -> str:
        return MESSAGES[self.status]

    @property
    def converged(self) -> bool:
        return self.status != MAX_ITERATIONS


def bounded_lm(fun, jac, x0: np.ndarray, lower: np.ndarray, upper: np.ndarray, max_iter: int = 50,
               ftol: float = 1e-12) -> LSQResult:
    """Minimise ½‖fun(x)‖² for lower ≤ x ≤ upper, from x0.

    Stops after `max_iter` iterations, when the cost falls below (1e-14)²·initial (the refit has
    reached rounding level), or when an accepted step lowers the cost by less than `ftol` of it.
    """
    x = np.clip(np.asarray(x0, dtype=float), lower, upper)
    r = fun(x)
    cost = 0.5 * float(r @ r)
    cost0 = cost
    nfev, lam, it, status = 1, 1e-3, 0, MAX_ITERATIONS
    for it in range(1, max_iter + 1):
        if cost <= 1e-28 * cost0:
            status = REACHED_FLOOR
            break
        J = jac(x)
        g = J.T @ r
        H = J.T @ J
        d = np.diag(H).copy()
        d[d <= 0] = 1.0
        accepted = False
        for _ in range(12):
            try:
                step = np.linalg.solve(H + lam * np.diag(d), -g)
            except np.linalg.LinAlgError:
                step = np.linalg.lstsq(H + lam * np.diag(d), -g, rcond=None)[0]
            xn = np.clip(x + step, lower, upper)
            rn = fun(xn)
            nfev += 1
            cn = 0.5 * float(rn @ rn)
            if cn < cost:
                accepted = True
                small = cost - cn <= ftol * cost
                x, r, cost = xn, rn, cn
                lam = max(lam / 10.0, 1e-15)
                break
            lam *= 10.0
        if not accepted or small:
            status = SMALL_STEP if accepted else NO_DESCENT
            break
    else:
        if cost <= 1e-28 * cost0:
            status = REACHED_FLOOR
    return LSQResult(x, r, cost, nfev, it, status)
