"""Greedy D-optimal choice of poses from per-pose blocks of the scaled Jacobian.

The small core of the pose selection (design/, docs/observability.md), kept here, below it,
so that the analysis can choose the poses its finite-move checks run on (finite.py) with the
same criterion; design/exchange.py builds its searches on these functions.

Per pose i the block A_i = [B_i  C_i] (k rows): B_i the base (identifiable) robot columns,
C_i independent combinations of the method's unknowns' columns. The joint information matrix
M = δI + Σ A_iᵀA_i is additive over poses; the criterion is log det S of its Schur complement
S = M_rr − M_rn M_nn⁻¹ M_nr (the information of the projected Jacobian), and adding pose i
changes it by log det(I + A_i M⁻¹ A_iᵀ) − log det(I + C_i M_nn⁻¹ C_iᵀ) (matrix determinant
lemma), for all candidates at once.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg import solve_triangular

from . import rank

RIDGE = 1e-10  # δ relative to the mean per-pose diagonal: keeps M invertible while rank-deficient
SMALL = 8  # logdet_pd factors stacks of matrices up to this size column by column


def pose_blocks(J_full: np.ndarray, base: np.ndarray, p: int, N: int):
    """(A (N, k, pb + rn), rn, c_min) from the scaled [robot (p) | unknowns] columns of N poses:
    the base robot columns, then the unknowns' independent combinations (rank rn), and the
    smallest nuisance rank of a single pose."""
    Mrows = J_full.shape[0]
    k = Mrows // N
    Js, Jn = J_full[:, :p], J_full[:, p:]
    if Jn.shape[1]:
        _, sv, Vt = np.linalg.svd(Jn, full_matrices=False)
        rn = rank.numerical_rank(sv)
        C = Jn @ Vt[:rn].T
    else:
        sv, rn, C = np.zeros(0), 0, np.zeros((Mrows, 0))
    A = np.hstack([Js[:, base], C]).reshape(N, k, -1)
    c_min = 0
    if rn:
        sv_i = np.linalg.svd(C.reshape(N, k, rn), compute_uv=False)
        c_min = int(np.min(np.sum(sv_i > rank.RTOL * max(float(sv[0]), 1e-300), axis=1)))
    return A, int(rn), c_min


def ridge(A: np.ndarray) -> float:
    N, _, d = A.shape
    return RIDGE * max(float(np.einsum("nkd,nkd->", A, A)) / (N * d), 1e-300)


def logdet_pd(G: np.ndarray) -> np.ndarray:
    """log det of a stack of symmetric positive definite matrices (..., k, k), by Cholesky.
    Entries that are not numerically positive definite give -inf.

    Small matrices (k <= SMALL, the rank-k updates of one pose) are factored by a Cholesky
    vectorised over the stack: a loop over the k columns, each step one numpy operation on all
    matrices, twice as fast as numpy's per-matrix routine."""
    G = np.asarray(G, dtype=float)
    k = G.shape[-1]
    if 0 < k <= SMALL and G.ndim >= 2:
        return _logdet_columns(G)
    try:
        L = np.linalg.cholesky(G)
        return 2.0 * np.sum(np.log(np.diagonal(L, axis1=-2, axis2=-1)), axis=-1)
    except np.linalg.LinAlgError:
        sign, ld = np.linalg.slogdet(G)
        return np.where(sign > 0, ld, -np.inf)


def _logdet_columns(G: np.ndarray) -> np.ndarray:
    shape, k = G.shape[:-2], G.shape[-1]
    # (k, k, n): each entry a contiguous vector over the stack (a strided view, and the L made
    # like it, read every value from its own cache line: 2-3x slower)
    Gt = np.ascontiguousarray(np.moveaxis(G.reshape(-1, k, k), 0, -1))
    L = np.zeros_like(Gt)
    out = np.zeros(Gt.shape[2])
    ok = np.ones(Gt.shape[2], dtype=bool)
    for j in range(k):
        s = Gt[j, j] - np.sum(L[j, :j] ** 2, axis=0)
        ok &= s > 0
        ljj = np.sqrt(np.where(s > 0, s, 1.0))
        L[j, j] = ljj
        out += np.log(ljj)
        for i in range(j + 1, k):
            L[i, j] = (Gt[i, j] - np.sum(L[i, :j] * L[j, :j], axis=0)) / ljj
    return np.where(ok, 2.0 * out, -np.inf).reshape(shape)


def whiten(L: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Y with Y Yᵀ = X L⁻ᵀ L⁻¹ Xᵀ = X M⁻¹ Xᵀ, X (n, k, q), M = L Lᵀ (q, q)."""
    n, k, q = X.shape
    Linv = solve_triangular(L, np.eye(q), lower=True, check_finite=False)
    return (X.reshape(-1, q) @ Linv.T).reshape(n, k, q)


def gains(A: np.ndarray, pb: int, rn: int, M: np.ndarray, sign: float = 1.0) -> np.ndarray:
    """log det S(M ± A_iᵀA_i) − log det S(M) for the blocks A (n, k, pb + rn)."""
    eye = np.eye(A.shape[1])
    Y = whiten(np.linalg.cholesky(M), A)
    g = logdet_pd(eye + sign * (Y @ np.swapaxes(Y, 1, 2)))
    if rn:
        Yc = whiten(np.linalg.cholesky(M[pb:, pb:]), np.ascontiguousarray(A[:, :, pb:]))
        g = g - logdet_pd(eye + sign * (Yc @ np.swapaxes(Yc, 1, 2)))
    return g


def greedy(A: np.ndarray, pb: int, rn: int, margin: float = 2.0, delta: float | None = None) -> tuple[list[int], int]:
    """Greedy forward selection on log det S (ridged) until the stacked blocks have the rank of
    all of them, then on to `margin` times that many poses (at most all): (chosen, in the order
    chosen; the number that reached the rank). Ties go to the first candidate: deterministic.
    `delta`: the ridge, if not ridge(A)."""
    N, k, d = A.shape
    target = rank.numerical_rank(np.linalg.svd(A.reshape(-1, d), compute_uv=False))
    M = (ridge(A) if delta is None else delta) * np.eye(d)
    chosen: list[int] = []
    full = None
    while len(chosen) < N and (full is None or len(chosen) < min(N, int(np.ceil(margin * full)))):
        g = gains(A, pb, rn, M)
        g[chosen] = -np.inf
        i = int(np.argmax(g))
        chosen.append(i)
        M += A[i].T @ A[i]
        if full is None and len(chosen) * k >= target:
            s = np.linalg.svd(A[chosen].reshape(-1, d), compute_uv=False)
            if rank.numerical_rank(s) >= target:
                full = len(chosen)
    return chosen, full if full is not None else len(chosen)


__all__ = ["RIDGE", "gains", "greedy", "logdet_pd", "pose_blocks", "ridge", "whiten"]
