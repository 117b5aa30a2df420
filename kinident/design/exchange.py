"""Candidates prepared for selection, rank-k updates on the joint information matrix, and the
discrete searches: greedy forward selection and DETMAX (Mitchell 1974); Fedorov's exchange
is in `fedorov.py`. The reasoning is in `select.py`'s docstring and docs/observability.md."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ..analysis import rank
from ..analysis.doptimal import gains, logdet_pd, pose_blocks, ridge, whiten
from ..blas import single_thread_blas
from ..errors import InputError
from ..methods import Experiment
from .indices import criterion_from_eigenvalues

SHORTLIST = 24  # exact evaluations per step for O2..O5 (after the first-order estimate)
MAX_PASSES = 20


@dataclass(kw_only=True)
class Candidates:
    """Candidate poses prepared for selection: scaled per-pose blocks and the base set."""

    experiment: Experiment  # the candidates
    N: int
    k: int  # rows per pose
    names: tuple[str, ...]
    base: np.ndarray  # indices into names: the identifiable (○) parameters
    Js: np.ndarray  # (N, k, p) scaled robot columns (all parameters)
    Jn: np.ndarray  # (N, k, m) scaled nuisance columns (as the method gives them)
    A: np.ndarray  # (N, k, pb + rn): base robot columns, then independent nuisance combinations
    pb: int
    rn: int
    delta: float
    c_min: int  # the smallest nuisance rank of a single pose (for the lower bound on poses)
    packed: tuple | None = None  # (F, index pairs): see `packed_information`

    @property
    def d(self) -> int:
        return self.pb + self.rn

    @property
    def base_names(self) -> tuple[str, ...]:
        return tuple(self.names[b] for b in self.base)


@dataclass
class MinRank:
    count: int  # poses found (greedy) that give the base set full rank
    indices: np.ndarray  # those poses (candidate indices, in the order chosen)
    lower: int  # no set of fewer poses can have full rank (a counting bound)
    n_base: int


# --------------------------------------------------------------------------------------------
# Preparation and exact evaluation


def prepare_candidates(setup: Experiment) -> Candidates:
    """Scale the candidates' Jacobian as the analysis does and find the base set on them."""
    N = setup.n_poses
    if N < 1:
        raise InputError("no candidate poses", "--candidates")
    S = rank.scale_and_reduce(setup)
    Mrows, p = S.J.shape
    if Mrows % N:
        raise ValueError(f"{Mrows} Jacobian rows for {N} poses: not a whole number per pose")
    k = Mrows // N
    names = tuple(setup.names)
    R = rank.triangular_factor(S.J)
    s = rank.singular_values(R)
    smax = float(s[0]) if s.size else 0.0
    _, base = rank.incremental_rank(R, list(range(p)), smax)
    base = np.array(sorted(base), dtype=int)
    if base.size == 0:
        raise InputError("no parameter is identifiable with these candidate poses; nothing to select for")
    A, rn, c_min = pose_blocks(S.J_full, base, p, N)
    Js, Jn = S.J_full[:, :p], S.J_full[:, p:]
    m = Jn.shape[1]
    delta = ridge(A)
    return Candidates(experiment=setup, N=N, k=k, names=names, base=base, Js=Js.reshape(N, k, p),
                      Jn=Jn.reshape(N, k, m), A=A, pb=int(base.size), rn=int(rn), delta=delta, c_min=c_min)


def exact_sigma(cand: Candidates, idx) -> tuple[np.ndarray, int]:
    """Singular values on the base columns of the projected, scaled Jacobian of poses `idx`,
    and the numerical rank (RTOL against σ_max of all columns, as the analysis counts it)."""
    idx = np.asarray(idx, dtype=int)
    p, m = cand.Js.shape[2], cand.Jn.shape[2]
    Js = cand.Js[idx].reshape(idx.size * cand.k, p)
    Jn = cand.Jn[idx].reshape(idx.size * cand.k, m)
    Qn = rank.orthonormal_basis(Jn)
    Jred = Js - Qn @ (Qn.T @ Js) if Qn.shape[1] else Js
    s_all = np.linalg.svd(Jred, compute_uv=False)
    s = np.linalg.svd(Jred[:, cand.base], compute_uv=False)
    ref = float(s_all[0]) if s_all.size else 0.0
    return s, rank.numerical_rank(s, ref)


def exact_sigma_batch(cand: Candidates, sets: np.ndarray) -> np.ndarray:
    """`exact_sigma` for many sets of the same size at once: (K, m) -> (K, pb)."""
    K, msize = sets.shape
    p, m = cand.Js.shape[2], cand.Jn.shape[2]
    Js = cand.Js[sets].reshape(K, msize * cand.k, p)[:, :, cand.base]
    if m:
        Jn = cand.Jn[sets].reshape(K, msize * cand.k, m)
        U, sv, _ = np.linalg.svd(Jn, full_matrices=False)
        keep = sv > rank.RTOL * np.maximum(sv[:, :1], 1e-300)
        U = U * keep[:, None, :]
        Js = Js - U @ (np.swapaxes(U, 1, 2) @ Js)
    return np.linalg.svd(Js, compute_uv=False)


# --------------------------------------------------------------------------------------------
# Rank-k updates on the joint information matrix


def information(cand: Candidates, idx) -> np.ndarray:
    Af = cand.A[np.asarray(idx, dtype=int)].reshape(-1, cand.d)
    return cand.delta * np.eye(cand.d) + Af.T @ Af


def logdet_schur(cand: Candidates, M: np.ndarray) -> float:
    """log det S = log det M − log det M_nn."""
    ld = float(logdet_pd(M))
    if cand.rn:
        ld -= float(logdet_pd(M[cand.pb:, cand.pb:]))
    return ld


def d_gains(cand: Candidates, M: np.ndarray, which=None, sign: float = 1.0) -> np.ndarray:
    """log det S(M ± A_iᵀA_i) − log det S(M) for candidates `which` (default all), by the
    matrix determinant lemma on M and on M_nn (analysis/doptimal.py)."""
    A = cand.A if which is None else cand.A[np.asarray(which, dtype=int)]
    return gains(A, cand.pb, cand.rn, M, sign)


def _add_gains(cand: Candidates, M: np.ndarray, pool=None) -> np.ndarray:
    """`d_gains` for all candidates, or only for `pool` (the rest -inf)."""
    if pool is None:
        return d_gains(cand, M)
    g = np.full(cand.N, -np.inf)
    g[pool] = d_gains(cand, M, which=pool)
    return g


def _schur(cand: Candidates, M: np.ndarray):
    pb = cand.pb
    if not cand.rn:
        return M.copy(), None
    K = np.linalg.solve(M[pb:, pb:], M[pb:, :pb])
    return M[:pb, :pb] - M[:pb, pb:] @ K, K


def _schur_updates(cand: Candidates, M: np.ndarray, which=None):
    """For candidates `which`: B̃_i (n, k, pb) and the k×k matrices I + C_i M_nn⁻¹ C_iᵀ, with
    S(M + A_iᵀA_i) = S(M) + B̃_iᵀ (I + C_i M_nn⁻¹ C_iᵀ)⁻¹ B̃_i."""
    A = cand.A if which is None else cand.A[np.asarray(which, dtype=int)]
    pb = cand.pb
    S, K = _schur(cand, M)
    B = A[:, :, :pb]
    if K is None:
        return S, B, None
    C = np.ascontiguousarray(A[:, :, pb:])
    Bt = B - C @ K
    Yc = whiten(np.linalg.cholesky(M[pb:, pb:]), C)
    Cm = np.eye(cand.k) + Yc @ np.swapaxes(Yc, 1, 2)
    return S, Bt, Cm


def criterion_values(cand: Candidates, M: np.ndarray, crit: str, exclude=(), shortlist: int = SHORTLIST):
    """(best candidate, its exact criterion value) for adding one candidate to M.

    All candidates are scored by a first-order estimate (the diagonal of Vᵀ S' V in the
    eigenbasis V of S: eigenvalue λ_j + ‖rank-k update along v_j‖²); the best `shortlist`
    are then evaluated exactly (eigenvalues of S + B̃ᵀ(I + C M_nn⁻¹ Cᵀ)⁻¹B̃).
    """
    S, Bt, Cm = _schur_updates(cand, M)
    lam, V = np.linalg.eigh(S)
    n, k, pb = Bt.shape
    X = (Bt.reshape(-1, pb) @ V).reshape(n, k, pb)
    Y = X if Cm is None else np.linalg.solve(Cm, X)
    est = criterion_from_eigenvalues(lam + np.sum(X * Y, axis=1), crit)
    ex = np.asarray(list(exclude), dtype=int)
    if ex.size:
        est[ex] = -np.inf
    order = np.argsort(-est, kind="stable")[:shortlist]
    if ex.size:
        order = order[~np.isin(order, ex)]
    if order.size == 0:
        return -1, -np.inf
    Bs = Bt[order]
    Ys = Bs if Cm is None else np.linalg.solve(Cm[order], Bs)
    Snew = S[None] + np.swapaxes(Bs, 1, 2) @ Ys
    vals = criterion_from_eigenvalues(np.linalg.eigvalsh(Snew), crit)
    j = int(np.argmax(vals))  # first of equal values: the lower-ranked estimate, deterministic
    return int(order[j]), float(vals[j])


def criterion_of(cand: Candidates, M: np.ndarray, crit: str) -> float:
    if crit == "O1":
        return logdet_schur(cand, M)
    S, _ = _schur(cand, M)
    return float(criterion_from_eigenvalues(np.linalg.eigvalsh(S), crit))


# --------------------------------------------------------------------------------------------
# Greedy, DETMAX, Fedorov


def is_full_rank(cand: Candidates, idx) -> bool:
    return exact_sigma(cand, idx)[1] >= cand.pb


def lower_bound(cand: Candidates) -> int:
    """Each pose adds at most k rows and the nuisance takes at least c_min of them."""
    return max(1, -(-(cand.pb + cand.c_min) // cand.k))


def greedy_rank(cand: Candidates, limit: int | None = None, progress=None) -> tuple[list[int], bool]:
    """Greedy log det S (ridged) until the base set has full rank or `limit` poses."""
    chosen: list[int] = []
    M = cand.delta * np.eye(cand.d)
    lo = lower_bound(cand)
    limit = cand.N if limit is None else min(limit, cand.N)
    while len(chosen) < limit:
        g = d_gains(cand, M)
        g[chosen] = -np.inf
        i = int(np.argmax(g))
        chosen.append(i)
        M += cand.A[i].T @ cand.A[i]
        if progress:
            progress(f"greedy {len(chosen)}")
        if len(chosen) >= lo and is_full_rank(cand, chosen):
            return chosen, True
    return chosen, is_full_rank(cand, chosen) if chosen else False


def min_full_rank(setup_or_cand, progress=None) -> MinRank:
    """The smallest number of poses (found by greedy selection) giving the base set full rank,
    with a counting lower bound; equal numbers prove the minimum."""
    with single_thread_blas():
        cand = setup_or_cand if isinstance(setup_or_cand, Candidates) else prepare_candidates(setup_or_cand)
        chosen, ok = greedy_rank(cand, progress=progress)
    if not ok:  # cannot happen: the base set is defined on these candidates
        raise RuntimeError("the candidates do not reach full rank on their own base set")
    return MinRank(len(chosen), np.array(chosen, dtype=int), lower_bound(cand), cand.pb)


def greedy_continue(cand: Candidates, chosen: list[int], count: int, crit: str, progress=None,
                     pool=None) -> list[int]:
    chosen = list(chosen)
    M = information(cand, chosen)
    while len(chosen) < count:
        if crit == "O1":
            g = _add_gains(cand, M, pool)
            g[chosen] = -np.inf
            i = int(np.argmax(g))
        else:
            i, _ = criterion_values(cand, M, crit, exclude=chosen)
        chosen.append(i)
        M += cand.A[i].T @ cand.A[i]
        if progress:
            progress(f"greedy {len(chosen)}/{count}")
    return chosen


def value_tolerance(value: float) -> float:
    return 1e-10 * max(1.0, abs(value))


def detmax(cand: Candidates, chosen: list[int], max_excursion: int = 3, max_iter: int = 200,
           pool=None) -> list[int]:
    """Mitchell's DETMAX: excursions that add s poses greedily, then remove s (the ones whose
    removal costs least), kept when log det S grows; s = 1, then longer excursions after a
    failure, up to `max_excursion`. `pool`: the candidates that may enter (default all)."""
    chosen = list(chosen)
    best = logdet_schur(cand, information(cand, chosen))
    for _ in range(max_iter):
        improved = False
        for s in range(1, max_excursion + 1):
            trial = list(chosen)
            M = information(cand, trial)
            for _ in range(s):
                g = _add_gains(cand, M, pool)
                g[trial] = -np.inf
                i = int(np.argmax(g))
                if not np.isfinite(g[i]):
                    break  # no candidate left to add
                trial.append(i)
                M += cand.A[i].T @ cand.A[i]
            while len(trial) > len(chosen):
                loss = d_gains(cand, M, which=trial, sign=-1.0)
                j = int(np.argmax(loss))
                i = trial.pop(j)
                M -= cand.A[i].T @ cand.A[i]
            value = logdet_schur(cand, information(cand, trial))
            if value > best + value_tolerance(best) and sorted(trial) != sorted(chosen):
                chosen, best, improved = trial, value, True
                break
        if not improved:
            break
    return chosen


def packed_information(cand: Candidates):
    """Per-candidate information matrices A_iᵀA_i, upper triangles packed: (N, d(d+1)/2),
    with the index pairs, so that M(w) = unpack(Fᵀw) and tr(A_iᵀA_i X) = F_i · pack2(X).
    Computed once per candidate set (the continuous design and the exchange share it)."""
    if cand.packed is None:
        iu = np.triu_indices(cand.d)
        F = np.empty((cand.N, iu[0].size))
        for a in range(0, cand.N, PACK_CHUNK):  # the full (N, d, d) products were twice F's memory
            A = cand.A[a:a + PACK_CHUNK]
            F[a:a + PACK_CHUNK] = np.einsum("nka,nkb->nab", A, A)[:, iu[0], iu[1]]
        cand.packed = (F, iu)
    return cand.packed


PACK_CHUNK = 4096  # candidates per block of packed_information: (4096, d, d) products, ~24 MB at d = 27
