"""The continuous bound: the D_s-optimal approximate design on the candidates by Titterington's
multiplicative algorithm (see `continuous_design`)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_triangular

from .exchange import Candidates, packed_information

DESIGN_TOL = 1e-3  # stop the multiplicative algorithm when max d_i <= p·(1 + DESIGN_TOL)
DESIGN_MAXIT = 5000
PRUNE = 1e-6  # weights below this leave the working set of the multiplicative algorithm
SCREEN = 1000  # the working set starts with the candidates of the largest d_i at uniform weights


@dataclass
class Design:
    """The optimal approximate (continuous) design on the candidates."""

    weights: np.ndarray  # (N,), sum 1
    logdet: float  # log det S(w*) of the normalised design
    gap: float  # max_i d_i(w) − p ≥ log det S* − log det S(w): the equivalence-theorem bound
    iterations: int

    @property
    def det(self) -> float:
        return float(np.exp(self.logdet))


# --------------------------------------------------------------------------------------------
# Continuous (approximate) design


def _design_eval(cand: Candidates, iu, m_packed: np.ndarray) -> tuple[float, np.ndarray]:
    """From M(w) packed: log det S(w) and x with d_i = F_i · x = tr(A_iᵀA_i (M⁻¹ − [0, M_nn⁻¹]))."""
    d, pb = cand.d, cand.pb
    M = np.zeros((d, d))
    M[iu] = m_packed
    # The selection's ridge δ (RIDGE of the mean per-pose diagonal) keeps M positive definite
    # when a nuisance group (an unknown point) has lost all its weight: its block is then δI
    # in M and in M_nn alike, so it cancels in log det S and adds nothing to d_i.
    M = M + np.triu(M, 1).T + cand.delta * np.eye(d)
    L = np.linalg.cholesky(M)
    Li = solve_triangular(L, np.eye(d), lower=True, check_finite=False)
    X = Li.T @ Li
    ld = 2.0 * float(np.sum(np.log(np.diag(L))))
    if cand.rn:
        Ln = np.linalg.cholesky(M[pb:, pb:])
        Lni = solve_triangular(Ln, np.eye(d - pb), lower=True, check_finite=False)
        X[pb:, pb:] -= Lni.T @ Lni
        ld -= 2.0 * float(np.sum(np.log(np.diag(Ln))))
    return ld, np.where(iu[0] == iu[1], 1.0, 2.0) * X[iu]


def continuous_design(cand: Candidates, tol: float = DESIGN_TOL, maxit: int = DESIGN_MAXIT,
                      check_every: int = 20, progress=None) -> Design:
    """D_s-optimal weights on the candidates by Titterington's multiplicative algorithm.

    w_i ← w_i · (d_i(w)/p)^λ, d_i = tr(A_i M⁻¹ A_iᵀ) − tr(C_i M_nn⁻¹ C_iᵀ) (the variance
    function of the base parameters; Σ w_i d_i = p). λ = 4 (over-relaxed) while log det S
    increases, halved at each decrease (λ = 1 is the classical step). The working set starts
    with the SCREEN candidates of the largest d_i at uniform weights; weights below PRUNE
    leave it; every `check_every` iterations d_i is evaluated on all candidates, poses with
    d_i > p (re-)enter, and the iteration stops once max_i d_i ≤ p(1 + tol):
    by the equivalence theorem (concavity of log det S) log det S* ≤ log det S(w) + (max_i d_i − p),
    so the bound is certified on all candidates, not only on the working set.
    """
    N, pb = cand.N, cand.pb
    F, iu = packed_information(cand)
    active = np.arange(N)
    if N > SCREEN:  # start on the most informative candidates; the full checks let others back in
        _, x = _design_eval(cand, iu, F.mean(axis=0))
        active = np.sort(np.argsort(-(F @ x), kind="stable")[:SCREEN])
    wa, Fa = np.full(active.size, 1.0 / active.size), F[active]
    lam, prev_ld, prev = 4.0, -np.inf, None
    ld, gap, it = -np.inf, np.inf, 0
    while it < maxit:
        it += 1
        full = it % check_every == 1
        ld, x = _design_eval(cand, iu, wa @ Fa)
        if lam > 0.125 and ld < prev_ld - 1e-13 * max(1.0, abs(prev_ld)):
            (active, wa, Fa), lam, prev_ld = prev, lam / 2.0, -np.inf  # overshot: halve λ
            continue
        if full:
            dv = np.maximum(F @ x, 0.0)
            gap = float(dv.max()) - pb
            if gap <= tol * pb:
                break
            out = np.ones(N, dtype=bool)
            out[active] = False
            back = np.flatnonzero(out & (dv > pb))
            if back.size:  # dropped too early: re-enter with a small weight
                w = np.zeros(N)
                w[active], w[back] = wa, 100.0 * PRUNE
                active = np.flatnonzero(w > 0)
                wa, Fa, prev_ld = w[active] / w.sum(), F[active], -np.inf
                continue
            da = dv[active]
        else:
            da = np.maximum(Fa @ x, 0.0)
        prev, prev_ld = (active, wa, Fa), ld
        wa = wa * (da / pb) ** lam
        wa /= wa.sum()
        keep = wa >= PRUNE
        if not keep.all():
            rows = np.flatnonzero(keep)  # take: the same rows, copied ~1.8x faster than by the mask
            active, wa, Fa = active[rows], wa[rows] / wa[rows].sum(), Fa.take(rows, axis=0)
        if progress and it % 100 == 0:
            progress(f"continuous design: iteration {it}, gap {gap:.2g}")
    w = np.zeros(N)
    w[active] = wa
    return Design(w, ld, max(gap, 0.0), it)


