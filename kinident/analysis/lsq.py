"""A batched, bounded Levenberg–Marquardt for the finite-move refits.

Many small zero-residual problems (every parameter's refit, at two sizes, two signs and several
starts) are solved together: one evaluation walks the chain once for all of them (problems ×
poses, see finite.py), and each iteration solves one damped p×p system per problem. Each problem
has its own damping λ (Marquardt's diagonal scaling), its own box (steps are clipped to it),
its own mask of free columns, and its own termination, reported as scipy's OptimizeResult
reports it (status, message, iterations).

Why not scipy.optimize.least_squares: it solves one problem at a time (a Python-level loop of
small numpy calls per problem was what made the old profile checks slow), takes an SVD of the
full M×p Jacobian every iteration, and importing scipy.optimize costs ~0.4 s of start-up.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# Termination statuses, as scipy.optimize's OptimizeResult names them (< 0: still running).
RUNNING, MAX_ITERATIONS, REACHED_FLOOR, SMALL_STEP, NO_DESCENT, STALLED = -1, 0, 1, 2, 3, 4
MESSAGES = {MAX_ITERATIONS: "stopped at the iteration limit",
            REACHED_FLOOR: "the residual fell to the rounding floor",
            SMALL_STEP: "converged: an accepted step lowered the cost by less than ftol",
            NO_DESCENT: "converged: no step lowers the cost any more (damping exhausted)",
            STALLED: "converged: the cost fell by less than 1e-4 of itself over the last 10 iterations"}
STALL_WINDOW, STALL_RTOL = 10, 1e-4  # an ill-conditioned valley: 0.01% in 10 steps, far above the floor
LAMBDA0, LAMBDA_MAX = 1e-3, 1e12  # initial damping; beyond LAMBDA_MAX the step is ~0: no descent


@dataclass
class BatchResult:
    x: np.ndarray  # (B, u) solutions
    cost: np.ndarray  # (B,) ½‖r‖² at x
    cost0: np.ndarray  # (B,) ½‖r‖² at the start
    iterations: np.ndarray  # (B,)
    status: np.ndarray  # (B,) one of the statuses above

    def message(self, b: int) -> str:
        return MESSAGES[int(self.status[b])]

    def converged(self, b: int) -> bool:
        return int(self.status[b]) != MAX_ITERATIONS


def batched_lm(evaluate, x0: np.ndarray, lower: np.ndarray, upper: np.ndarray, free: np.ndarray,
               floor_cost: np.ndarray | float, max_iter: int = 60, ftol: float = 1e-8) -> BatchResult:
    """Minimise ½‖r_b(x_b)‖² for every problem b, lower ≤ x_b ≤ upper, over the columns `free`.

    `evaluate(x, rows)` returns (cost (k,), H = JᵀJ (k, u, u), g = Jᵀr (k, u)) for the problems
    `rows` at x (k, u). A problem stops when its cost reaches `floor_cost` (rounding level: an
    exact solution), when an accepted step lowers the cost (or the damped linear model promises to
    lower it) by less than `ftol` of it (a minimum above the floor; ftol = 1e-8 knows that
    minimum to ~1e-8 relative, plenty to tell it from the floor, which is many orders lower),
    when no damping gives descent, or after `max_iter` iterations.
    """
    free = np.asarray(free, dtype=bool)
    x = np.where(free, np.clip(x0, lower, upper), 0.0)
    B = x.shape[0]
    rows = np.arange(B)
    cost, H, g = evaluate(x, rows)
    cost0 = cost.copy()
    floor = np.broadcast_to(np.asarray(floor_cost, dtype=float), (B,))
    lam = np.full(B, LAMBDA0)
    nu = np.full(B, 2.0)
    status = np.full(B, RUNNING)
    iters = np.zeros(B, dtype=int)
    pinned = (~free).astype(float)
    history = [cost.copy()]
    for _ in range(max_iter):
        status[(status == RUNNING) & (cost <= floor)] = REACHED_FLOOR
        act = np.flatnonzero(status == RUNNING)
        if act.size == 0:
            break
        Ha, ga = H[act], g[act] * free[act]
        d = np.einsum("bii->bi", Ha).copy()
        d[d <= 0] = 1.0
        A = Ha + (lam[act, None] * d + pinned[act])[:, :, None] * np.eye(Ha.shape[1])[None]
        try:
            step = np.linalg.solve(A, -ga[:, :, None])[:, :, 0]
        except np.linalg.LinAlgError:  # a singular damped system: fall back to least squares
            step = np.stack([np.linalg.lstsq(A[k], -ga[k], rcond=None)[0] for k in range(act.size)])
        xt = np.where(free[act], np.clip(x[act] + step, lower[act], upper[act]), 0.0)
        dx = xt - x[act]
        pred = -(np.einsum("bi,bi->b", ga, dx) + 0.5 * np.einsum("bi,bij,bj->b", dx, Ha, dx))
        flat = pred <= ftol * cost[act]  # the model promises nothing more: a minimum
        status[act[flat & (cost[act] > floor[act])]] = SMALL_STEP
        keep = ~flat
        act, xt, ga, Ha, pred = act[keep], xt[keep], ga[keep], Ha[keep], pred[keep]
        if act.size == 0:
            continue
        ct, Ht, gt = evaluate(xt, act)
        iters[act] += 1
        better = ct < cost[act]
        acc = act[better]
        small = better & (cost[act] - ct <= ftol * cost[act])
        # Nielsen's damping update (gain ratio ρ = actual / predicted decrease): no accept/reject
        # zig-zag of λ·10, λ/10, which crawls in ill-conditioned valleys.
        rho = (cost[acc] - ct[better]) / np.maximum(pred[better], 1e-300)
        x[acc], H[acc], g[acc] = xt[better], Ht[better], gt[better]
        cost[acc] = ct[better]
        lam[acc] = np.maximum(lam[acc] * np.maximum(1.0 / 3.0, 1.0 - (2.0 * np.clip(rho, 0, 1) - 1.0) ** 3), 1e-15)
        nu[acc] = 2.0
        rej = act[~better]
        lam[rej] *= nu[rej]
        nu[rej] *= 2.0
        status[rej[lam[rej] > LAMBDA_MAX]] = NO_DESCENT
        status[act[small]] = SMALL_STEP
        history.append(cost.copy())
        if len(history) > STALL_WINDOW:
            old = history[-1 - STALL_WINDOW]
            stalled = (status == RUNNING) & (old - cost <= STALL_RTOL * cost) & (cost > floor)
            status[stalled] = STALLED
    status[(status == RUNNING) & (cost <= floor)] = REACHED_FLOOR
    status[status == RUNNING] = MAX_ITERATIONS
    return BatchResult(x, cost, cost0, iters, status)


__all__ = ["BatchResult", "MESSAGES", "batched_lm"]
