"""Fedorov exchange on the joint information matrix, in both forms: the original (steepest:
the best swap over all pairs at each step, the plain algorithm the selection must never lose
to) and Cook & Nachtsheim's modified form (the best swap for each chosen pose in turn). The
swaps of many chosen poses are tabled at once (`_Swaps`): bounded for all pairs by one
product, then evaluated exactly where the bound allows a gain."""
from __future__ import annotations

import numpy as np
from scipy.linalg import solve_triangular

from .exchange import MAX_PASSES, Candidates, information, logdet_schur, value_tolerance, whiten, criterion_of, criterion_values, \
    packed_information
from .indices import logdet_pd


class _Swaps:
    """The swaps out of one design M (chosen pose j out, candidate c in), tabled for many j
    at once. Built once per accepted swap.

    Exact: with Y = A L⁻ᵀ (M = L Lᵀ), P_c = Y_c Y_cᵀ, X_cj = Y_c Y_jᵀ and W_j = (I − P_j)⁻¹,
    Woodbury gives A_c (M − A_jᵀA_j)⁻¹ A_cᵀ = P_c + X_cj W_j X_cjᵀ and the swap multiplies
    det M by det(I − P_j)·det(I + P_c + X_cj W_j X_cjᵀ); the same on M_nn for the nuisance part,
    which is subtracted. A swap is accepted only after an exact evaluation of the new M, so
    the rounding of the downdate (large when pose j alone carries a direction) can cost a
    swap, never a wrong one.

    Bound, for all pairs in one product: log det(I + P_c + Z) ≤ log det(I + P_c) + tr Z for
    Z ⪰ 0 (concavity of log det, and (I + P_c)⁻¹ ⪯ I), and tr Z = tr(A_cᵀA_c K_j) with
    K_j = M⁻¹A_jᵀW_jA_jM⁻¹, an inner product of the packed per-candidate information F_c
    (fixed) with a packed d×d matrix per j; log det(I + P_c) is one batch per M. The
    nuisance term is at least its downdate plus its gain on the undiminished M_nn (adding to a
    smaller matrix gains more). Only the pairs whose bound beats the floor are evaluated
    exactly."""

    def __init__(self, cand: Candidates, M: np.ndarray, pool=None) -> None:
        pb = cand.pb
        self.cand, self.M = cand, M
        self.cols = np.arange(cand.N) if pool is None else np.asarray(pool, dtype=int)
        F, self.iu = packed_information(cand)
        self.F = F if pool is None else F[self.cols]
        self.weight = np.where(self.iu[0] == self.iu[1], 1.0, 2.0)
        self.L = np.linalg.cholesky(M)
        self.Li = solve_triangular(self.L, np.eye(cand.d), lower=True, check_finite=False)
        A = cand.A if pool is None else cand.A[self.cols]
        Y = whiten(self.L, A)
        self.base = logdet_pd(np.eye(cand.k) + Y @ np.swapaxes(Y, 1, 2))  # the gain of adding c to M
        self.Ln = self.base_n = None
        if cand.rn:  # the nuisance gains log det(I + Pn_c) on M_nn: the lower bound of its term
            self.Ln = np.linalg.cholesky(M[pb:, pb:])
            Yn = whiten(self.Ln, np.ascontiguousarray(A[:, :, pb:]))
            self.base_n = logdet_pd(np.eye(cand.k) + Yn @ np.swapaxes(Yn, 1, 2))

    @staticmethod
    def _leaving(L, A):
        """Whitened blocks of leaving poses (m, k, q), log det(I − P_j) and W_j."""
        Yj = whiten(L, np.ascontiguousarray(A))
        D = np.eye(A.shape[1]) - Yj @ np.swapaxes(Yj, 1, 2)
        lam, V = np.linalg.eigh(D)
        ok = lam[:, 0] > 0
        inv = np.where(ok[:, None], 1.0 / np.where(lam > 0, lam, 1.0), 0.0)
        W = (V * inv[:, None, :]) @ np.swapaxes(V, 1, 2)
        down = np.where(ok, np.sum(np.log(np.where(lam > 0, lam, 1.0)), axis=1), -np.inf)
        return Yj, down, W

    @staticmethod
    def _exact(L, A_c, Yj, W) -> np.ndarray:
        """log det(I + P_c + X_cj W_j X_cjᵀ) for pairs (candidate blocks A_c, leaving Yj, W)."""
        Yc = whiten(L, np.ascontiguousarray(A_c))
        X = Yc @ np.swapaxes(Yj, 1, 2)
        k = X.shape[1]
        return logdet_pd(np.eye(k) + Yc @ np.swapaxes(Yc, 1, 2) + (X @ W) @ np.swapaxes(X, 1, 2))

    def table(self, chosen: list[int], floor: float, rows=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact Δ log det S of the swaps (chosen position j out, pool candidate c in) that can
        gain more than `floor`: (js, cs, Δ); `rows`: the positions j (default all)."""
        cand, pb = self.cand, self.cand.pb
        rows = np.arange(len(chosen)) if rows is None else np.asarray(list(rows), dtype=int)
        sub = np.array([chosen[r] for r in rows], dtype=int)
        Yj, down, W = self._leaving(self.L, cand.A[sub])
        K = self.Li.T @ (np.swapaxes(Yj, 1, 2) @ W @ Yj) @ self.Li  # K_j = M⁻¹A_jᵀW_jA_jM⁻¹
        ub = down[None, :] + self.base[:, None] + self.F @ (K[:, self.iu[0], self.iu[1]] * self.weight).T  # (n, m)
        if cand.rn:
            Yn, down_n, W_n = self._leaving(self.Ln, cand.A[sub][:, :, pb:])
            ub = ub - down_n[None, :] - self.base_n[:, None]
        ub[np.isin(self.cols, chosen)] = -np.inf
        ci, js = np.nonzero(np.where(np.isfinite(ub), ub, -np.inf) > floor)
        if js.size == 0:
            return js, ci, np.zeros(0)
        cs = self.cols[ci]
        delta = down[js] + self._exact(self.L, cand.A[cs], Yj[js], W[js])
        if cand.rn:
            delta = delta - down_n[js] - self._exact(self.Ln, cand.A[cs][:, :, pb:], Yn[js], W_n[js])
        return rows[js], cs, np.where(np.isfinite(delta), delta, -np.inf)


def steepest_fedorov(cand: Candidates, chosen: list[int], max_swaps: int = 10_000, progress=None,
                     pool=None) -> list[int]:
    """Fedorov's exchange in its original form (log det S): each step makes the best swap over
    all pairs (chosen pose out, candidate in); until none improves. This is the plain algorithm
    the selection must never lose to (issue 8); `_Swaps.table` finds each step's best pair.
    `pool`: the candidates that may enter (default all)."""
    chosen = list(chosen)
    M = information(cand, chosen)
    current = logdet_schur(cand, M)
    for it in range(max_swaps):
        js, cs, delta = _Swaps(cand, M, pool).table(chosen, floor=value_tolerance(current))
        if delta.size == 0 or not delta.max() > value_tolerance(current):
            break
        t = int(np.argmax(delta))
        j, i = int(js[t]), int(cs[t])
        trial = M - cand.A[chosen[j]].T @ cand.A[chosen[j]] + cand.A[i].T @ cand.A[i]
        value = logdet_schur(cand, trial)  # exact: the block formula only proposes
        if not value > current + value_tolerance(current):
            break
        chosen[j], M, current = i, trial, value
        if progress:
            progress(f"exchange: swap {it + 1}")
    return chosen


def fedorov(cand: Candidates, chosen: list[int], crit: str = "O1", max_passes: int = MAX_PASSES,
            progress=None, pool=None) -> list[int]:
    """Fedorov exchange in Cook & Nachtsheim's modified form: for each chosen pose in turn,
    the best swap with any candidate outside the set; passes until none improves. For O1 the
    swaps of every remaining position are tabled at once (`_Swaps.table`: bounded, then
    exact) and tabled again only after a swap, since until then M is the same; otherwise a
    first-order estimate and an exact shortlist per position. `pool` (O1 only): the
    candidates that may enter (default all)."""
    chosen = list(chosen)
    for pas in range(max_passes):
        M = information(cand, chosen)
        current = criterion_of(cand, M, crit)
        swapped = False
        table = None
        for pos in range(len(chosen)):
            out = chosen[pos]
            others = chosen[:pos] + chosen[pos + 1:]
            if crit == "O1":
                if table is None:  # the positions from here on, under the current M
                    table = _Swaps(cand, M, pool).table(chosen, value_tolerance(current), rows=range(pos, len(chosen)))
                js, cs, delta = table
                mine = js == pos
                if not mine.any() or not delta[mine].max() > value_tolerance(current):
                    continue
                i = int(cs[mine][int(np.argmax(delta[mine]))])
            else:
                Mj = M - cand.A[out].T @ cand.A[out]
                i, value = criterion_values(cand, Mj, crit, exclude=others)
                if i < 0 or i == out or value <= current + value_tolerance(current):
                    continue
            trial = M - cand.A[out].T @ cand.A[out] + cand.A[i].T @ cand.A[i]
            value = criterion_of(cand, trial, crit)  # exact: the estimate only proposes
            if value > current + value_tolerance(current):
                chosen[pos], M, current, swapped, table = i, trial, value, True, None
        if progress:
            progress(f"exchange pass {pas + 1}")
        if not swapped:
            break
    return chosen


__all__ = ["fedorov", "steepest_fedorov"]
