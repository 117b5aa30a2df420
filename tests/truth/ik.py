"""Inverse kinematics for the truth: batched damped Newton on any constraint residual, with a
central-difference Jacobian (independent of kinident's analytic one), and random-start
sampling of valid solutions within the joint limits.

A residual is `f(Q, idx) -> (len(idx), m)`: the constraint rows of poses `idx` (each pose has
its own target, e.g. its own noise) at joint values Q (len(idx), n); zero when met.
"""
from __future__ import annotations

import numpy as np

TOL = 1e-13  # m or rad: a constraint met to this is exact for 10 µm noise (1e-8 of it)
FD_STEP = 1e-6  # rad (m): central differences, truncation ~1e-12 relative; Newton still converges to TOL
MAX_STEP = 0.3  # rad (m) per iteration: keeps the linearisation honest far from the solution
ITERATIONS = 50  # a start that has not converged by then is discarded


def jacobian(f, Q: np.ndarray, idx: np.ndarray, active: np.ndarray) -> np.ndarray:
    """(N, m, k) central-difference derivative of f at Q with respect to the active joints
    (all 2k shifted copies of the poses in one call of f)."""
    cols = np.flatnonzero(active)
    N, k = Q.shape[0], cols.size
    shift = np.zeros((2 * k, 1, Q.shape[1]))
    shift[np.arange(k), 0, cols] = FD_STEP
    shift[k + np.arange(k), 0, cols] = -FD_STEP
    r = f((Q[None] + shift).reshape(2 * k * N, -1), np.tile(idx, 2 * k)).reshape(2 * k, N, -1)
    return np.moveaxis((r[:k] - r[k:]) / (2 * FD_STEP), 0, 2)


def newton(f, Q0: np.ndarray, active=None, iterations: int = ITERATIONS) -> tuple[np.ndarray, np.ndarray]:
    """Minimum-norm damped Newton steps from Q0 (N, n) until every row of f is below TOL.
    Returns (Q, max |f| per pose). Redundant joints move as little as they must, so a random
    start lands on a nearby solution (which spreads the poses over the redundancy)."""
    Q = np.array(Q0, dtype=float)
    N, n = Q.shape
    active = np.ones(n, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    err = np.full(N, np.inf)
    todo = np.arange(N)
    for _ in range(iterations):
        r = f(Q[todo], todo)
        err[todo] = np.abs(r).max(axis=1)
        still = err[todo] >= TOL
        todo_next = todo[still]
        if todo_next.size == 0:
            break
        sub = todo[still]
        r = r[still]
        J = jacobian(f, Q[sub], sub, active)
        JJt = J @ np.swapaxes(J, 1, 2)
        lam = 1e-10 * (1.0 + np.trace(JJt, axis1=1, axis2=2))[:, None, None]
        y = np.linalg.solve(JJt + lam * np.eye(JJt.shape[1]), -r[:, :, None])
        dq = (np.swapaxes(J, 1, 2) @ y)[:, :, 0]
        scale = np.maximum(1.0, np.abs(dq).max(axis=1) / MAX_STEP)[:, None]
        Q[np.ix_(sub, np.flatnonzero(active))] += dq / scale
        todo = sub
    else:
        err[todo] = np.abs(f(Q[todo], todo)).max(axis=1)
    return Q, err


def within(Q: np.ndarray, limits: np.ndarray) -> np.ndarray:
    return np.all((Q >= limits[:, 0]) & (Q <= limits[:, 1]), axis=1)


def sample(make_f, arm, count: int, rng: np.random.Generator, active=None, rounds: int = 40,
           jitter: float = 0.3) -> tuple[np.ndarray, np.ndarray]:
    """`count` solutions within the limits, and their targets. `make_f(k)` draws k new targets
    and returns (their residual f(Q, idx), the targets (k, t)); each round tries a batch of
    starts against fresh targets and keeps the converged ones inside the limits. Starts are
    random within the limits; once some solutions are found, half of them are found solutions
    moved by N(0, jitter²) per joint (a hard target's solution set is then explored from
    inside, not only found by chance)."""
    found, targets, got = [], [], 0
    batch = max(32, 2 * count)
    for _ in range(rounds):
        f, T = make_f(batch)
        Q0 = arm.random_q(batch, rng)
        if got:
            pool = np.concatenate(found)
            half = batch // 2
            Q0[:half] = pool[rng.integers(0, len(pool), half)] + rng.normal(0.0, jitter, (half, arm.n))
        Q, err = newton(f, Q0, active)
        ok = (err < TOL) & within(Q, arm.limits)
        found.append(Q[ok])
        targets.append(T[ok])
        got += int(ok.sum())
        if got >= count:
            return np.concatenate(found)[:count], np.concatenate(targets)[:count]
    raise RuntimeError(f"the truth's IK found {got} of {count} solutions in {rounds} rounds of {batch} starts")


__all__ = ["TOL", "jacobian", "newton", "sample", "within"]
