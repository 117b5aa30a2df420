"""Optimal pose selection from a set of candidate poses (docs/observability.md).

Everything works on the *joint* information matrix of the identifiable (base) robot columns and
the method's nuisance columns (unknown points, plane), scaled exactly as the analysis scales them
(`analysis.rank.scale_and_reduce`):

    M(set) = δI + Σ_{i in set} A_iᵀ A_i,       A_i = [B_i  C_i]  (k rows of pose i)

It is additive over poses, whereas the projected Jacobian is not (the nuisance couples poses).
The criterion is evaluated on the Schur complement S = M_rr − M_rn M_nn⁻¹ M_nr, which is the
information matrix of the projected Jacobian (S = J_redᵀ J_red, σ² = eig S), so that

    log det S = log det M − log det M_nn.

Adding pose i to a set changes both determinants by rank-k updates (matrix determinant lemma):
log det(M + A_iᵀA_i) − log det M = log det(I_k + A_i M⁻¹ A_iᵀ), evaluated for all candidates at
once (one d×d triangular inverse, one product, N small k×k Cholesky factorisations, no SVD per
candidate); the Schur complement itself changes by a rank-k term
S' = S + B̃_iᵀ (I + C_i M_nn⁻¹ C_iᵀ)⁻¹ B̃_i, B̃_i = B_i − C_i M_nn⁻¹ M_nr (Woodbury), which
serves the other criteria. δ is a tiny ridge (1e-10 of the mean per-pose diagonal) that keeps M
invertible while a set is still rank-deficient; reported indices never use it (they come from
an SVD of the chosen poses' projected Jacobian, as in the analysis).

Selection: greedy forward selection (log det S until the base set has full rank — this also
gives the smallest number of poses, `min_full_rank` — then the chosen criterion), then exchange
passes: for O1 DETMAX excursions (Mitchell 1974) and Fedorov exchange (Fedorov 1972, in Cook &
Nachtsheim's modified form), for O2..O5 the same exchange on that criterion (a first-order
eigenvalue estimate over all candidates, then the exact value on a shortlist). Because a single
pose on a new unknown point adds nothing until a second joins it, one-at-a-time moves cannot
open a new point; methods with nuisance unknowns therefore get a second start from the
continuous design's heaviest poses, and the better result is kept.
Continuous bound: Titterington's multiplicative algorithm for the D_s-optimal weights, which
also tells the O1 exchange where to search first (`search_pool`); a last pass over all
candidates decides the final local optimum.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_triangular

from ..analysis import rank
from ..blas import single_thread_blas
from ..errors import InputError
from .indices import NAMES, criterion_from_eigenvalues, logdet_pd, observability, observability_batch

CRITERIA = NAMES
RANDOM_SETS = 100
SHORTLIST = 24  # exact evaluations per step for O2..O5 (after the first-order estimate)
RIDGE = 1e-10
MAX_PASSES = 20
DESIGN_TOL = 1e-3  # stop the multiplicative algorithm when max d_i <= p·(1 + DESIGN_TOL)
DESIGN_MAXIT = 5000
PRUNE = 1e-7  # weights below this leave the working set of the multiplicative algorithm


@dataclass
class Candidates:
    """Candidate poses prepared for selection: scaled per-pose blocks and the base set."""

    setup: object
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


@dataclass
class Selection:
    """The chosen poses and the summary figures (all indices from the exact SVD)."""

    indices: np.ndarray  # chosen candidate indices, ascending
    setup: object  # the candidates' setup on the chosen poses
    criterion: str
    count: int
    n_candidates: int
    base_names: tuple[str, ...]
    sigma: np.ndarray  # singular values on the base set (chosen poses)
    rank: int
    indices_chosen: dict  # O1..O5 of the chosen set
    random_median: dict  # O1..O5: median over RANDOM_SETS random sets of the same size
    random_best: dict  # O1..O5: best over those sets (each index on its own)
    random_sets: int
    bound_logdet: float  # log det M* (base-parameter information of the optimal normalised design)
    bound_det: float
    bound_O1: float  # O1 of the continuous optimum: no m-pose set exceeds it
    bound_gap: float
    d_efficiency: float  # (det M_chosen / (m^p det M*))^(1/p)
    d_efficiency_certified: float  # a lower bound that also covers the continuous design's gap
    min_poses: int
    min_poses_lower: int
    seed: int = 0
    warnings: list = field(default_factory=list)


# --------------------------------------------------------------------------------------------
# BLAS threads


# --------------------------------------------------------------------------------------------
# Preparation and exact evaluation


def prepare_candidates(setup) -> Candidates:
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
    base = np.array([b for b in sorted(base) if names[b] not in setup.computed], dtype=int)
    if base.size == 0:
        raise InputError("no parameter is identifiable with these candidate poses; nothing to select for")
    Js = S.J_full[:, :p]
    Jn = S.J_full[:, p:]
    m = Jn.shape[1]
    if m:
        _, sv, Vt = np.linalg.svd(Jn, full_matrices=False)
        rn = rank.numerical_rank(sv)
        C = Jn @ Vt[:rn].T
    else:
        rn, C = 0, np.zeros((Mrows, 0))
    A = np.hstack([Js[:, base], C]).reshape(N, k, -1)
    c_min = 0
    if rn:
        sv_i = np.linalg.svd(C.reshape(N, k, rn), compute_uv=False)
        c_min = int(np.min(np.sum(sv_i > rank.RTOL * max(float(sv[0]), 1e-300), axis=1)))
    delta = RIDGE * max(float(np.einsum("nkd,nkd->", A, A)) / (N * A.shape[2]), 1e-300)
    return Candidates(setup, N, k, names, base, Js.reshape(N, k, p), Jn.reshape(N, k, m), A,
                      int(base.size), int(rn), delta, c_min)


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


def _info(cand: Candidates, idx) -> np.ndarray:
    Af = cand.A[np.asarray(idx, dtype=int)].reshape(-1, cand.d)
    return cand.delta * np.eye(cand.d) + Af.T @ Af


def _logdet_schur(cand: Candidates, M: np.ndarray) -> float:
    """log det S = log det M − log det M_nn."""
    ld = float(logdet_pd(M))
    if cand.rn:
        ld -= float(logdet_pd(M[cand.pb:, cand.pb:]))
    return ld


def _whiten(L: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Y with Y Yᵀ = X L⁻ᵀ L⁻¹ Xᵀ = X M⁻¹ Xᵀ, X (n, k, q), M = L Lᵀ (q, q)."""
    n, k, q = X.shape
    Linv = solve_triangular(L, np.eye(q), lower=True, check_finite=False)
    return (X.reshape(-1, q) @ Linv.T).reshape(n, k, q)


def d_gains(cand: Candidates, M: np.ndarray, which=None, sign: float = 1.0) -> np.ndarray:
    """log det S(M ± A_iᵀA_i) − log det S(M) for candidates `which` (default all), by the
    matrix determinant lemma on M and on M_nn: log det(I ± A_i M⁻¹ A_iᵀ) − log det(I ± C_i M_nn⁻¹ C_iᵀ)."""
    A = cand.A if which is None else cand.A[np.asarray(which, dtype=int)]
    eye = np.eye(cand.k)
    Y = _whiten(np.linalg.cholesky(M), A)
    g = logdet_pd(eye + sign * (Y @ np.swapaxes(Y, 1, 2)))
    if cand.rn:
        pb = cand.pb
        Yc = _whiten(np.linalg.cholesky(M[pb:, pb:]), np.ascontiguousarray(A[:, :, pb:]))
        g = g - logdet_pd(eye + sign * (Yc @ np.swapaxes(Yc, 1, 2)))
    return g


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
    Yc = _whiten(np.linalg.cholesky(M[pb:, pb:]), C)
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
        return _logdet_schur(cand, M)
    S, _ = _schur(cand, M)
    return float(criterion_from_eigenvalues(np.linalg.eigvalsh(S), crit))


# --------------------------------------------------------------------------------------------
# Greedy, DETMAX, Fedorov


def _full_rank(cand: Candidates, idx) -> bool:
    return exact_sigma(cand, idx)[1] >= cand.pb


def lower_bound(cand: Candidates) -> int:
    """Each pose adds at most k rows and the nuisance takes at least c_min of them."""
    return max(1, -(-(cand.pb + cand.c_min) // cand.k))


def _greedy_rank(cand: Candidates, limit: int | None = None, progress=None) -> tuple[list[int], bool]:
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
        if len(chosen) >= lo and _full_rank(cand, chosen):
            return chosen, True
    return chosen, _full_rank(cand, chosen) if chosen else False


def min_full_rank(setup_or_cand, progress=None) -> MinRank:
    """The smallest number of poses (found by greedy selection) giving the base set full rank,
    with a counting lower bound; equal numbers prove the minimum."""
    with single_thread_blas():
        cand = setup_or_cand if isinstance(setup_or_cand, Candidates) else prepare_candidates(setup_or_cand)
        chosen, ok = _greedy_rank(cand, progress=progress)
    if not ok:  # cannot happen: the base set is defined on these candidates
        raise RuntimeError("the candidates do not reach full rank on their own base set")
    return MinRank(len(chosen), np.array(chosen, dtype=int), lower_bound(cand), cand.pb)


def _greedy_continue(cand: Candidates, chosen: list[int], count: int, crit: str, progress=None,
                     pool=None) -> list[int]:
    chosen = list(chosen)
    M = _info(cand, chosen)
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


def _tol(value: float) -> float:
    return 1e-10 * max(1.0, abs(value))


def detmax(cand: Candidates, chosen: list[int], max_excursion: int = 3, max_iter: int = 200,
           pool=None) -> list[int]:
    """Mitchell's DETMAX: excursions that add s poses greedily, then remove s (the ones whose
    removal costs least), kept when log det S grows; s = 1, then longer excursions after a
    failure, up to `max_excursion`. `pool`: the candidates that may enter (default all)."""
    chosen = list(chosen)
    best = _logdet_schur(cand, _info(cand, chosen))
    for _ in range(max_iter):
        improved = False
        for s in range(1, max_excursion + 1):
            trial = list(chosen)
            M = _info(cand, trial)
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
            value = _logdet_schur(cand, _info(cand, trial))
            if value > best + _tol(best) and sorted(trial) != sorted(chosen):
                chosen, best, improved = trial, value, True
                break
        if not improved:
            break
    return chosen


def fedorov(cand: Candidates, chosen: list[int], crit: str = "O1", max_passes: int = MAX_PASSES,
            progress=None, pool=None) -> list[int]:
    """Fedorov exchange in Cook & Nachtsheim's modified form: for each chosen pose in turn,
    the best swap with any candidate outside the set (all candidates scored at once: determinant
    lemma for O1, first-order estimate + exact shortlist otherwise); passes until none improves.
    `pool` (O1 only): the candidates that may enter (default all)."""
    chosen = list(chosen)
    for pas in range(max_passes):
        M = _info(cand, chosen)
        current = criterion_of(cand, M, crit)
        swapped = False
        for pos in range(len(chosen)):
            out = chosen[pos]
            Mj = M - cand.A[out].T @ cand.A[out]
            others = chosen[:pos] + chosen[pos + 1:]
            if crit == "O1":
                g = _add_gains(cand, Mj, pool)
                g[others] = -np.inf
                i = int(np.argmax(g))
                value = _logdet_schur(cand, Mj) + float(g[i])
            else:
                i, value = criterion_values(cand, Mj, crit, exclude=others)
            if i >= 0 and i != out and value > current + _tol(current):
                chosen[pos] = i
                M = Mj + cand.A[i].T @ cand.A[i]
                current = criterion_of(cand, M, crit)
                swapped = True
        if progress:
            progress(f"exchange pass {pas + 1}")
        if not swapped:
            break
    return chosen


# --------------------------------------------------------------------------------------------
# Continuous (approximate) design


def _packed_information(cand: Candidates):
    """Per-candidate information matrices A_iᵀA_i, upper triangles packed: (N, d(d+1)/2),
    with the index pairs, so that M(w) = unpack(Fᵀw) and tr(A_iᵀA_i X) = F_i · pack2(X)."""
    d = cand.d
    iu = np.triu_indices(d)
    info = np.einsum("nka,nkb->nab", cand.A, cand.A)
    return np.ascontiguousarray(info[:, iu[0], iu[1]]), iu


def _design_eval(cand: Candidates, iu, m_packed: np.ndarray) -> tuple[float, np.ndarray]:
    """From M(w) packed: log det S(w) and x with d_i = F_i · x = tr(A_iᵀA_i (M⁻¹ − [0, M_nn⁻¹]))."""
    d, pb = cand.d, cand.pb
    M = np.zeros((d, d))
    M[iu] = m_packed
    M = M + np.triu(M, 1).T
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
    increases, halved at each decrease (λ = 1 is the classical step). Weights below PRUNE
    leave the working set; every `check_every` iterations d_i is evaluated on all
    candidates, poses with d_i > p re-enter, and the iteration stops once max_i d_i ≤ p(1 + tol):
    by the equivalence theorem (concavity of log det S) log det S* ≤ log det S(w) + (max_i d_i − p),
    so the bound is certified on all candidates, not only on the working set.
    """
    N, pb = cand.N, cand.pb
    F, iu = _packed_information(cand)
    active = np.arange(N)
    wa, Fa = np.full(N, 1.0 / N), F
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
            active, wa, Fa = active[keep], wa[keep] / wa[keep].sum(), Fa[keep]
        if progress and it % 100 == 0:
            progress(f"continuous design: iteration {it}, gap {gap:.2g}")
    w = np.zeros(N)
    w[active] = wa
    return Design(w, ld, max(gap, 0.0), it)


# --------------------------------------------------------------------------------------------
# The whole selection


def random_sets(cand: Candidates, count: int, n_sets: int, rng: np.random.Generator) -> np.ndarray:
    return np.stack([np.sort(rng.choice(cand.N, size=count, replace=False)) for _ in range(n_sets)])


def select_poses(setup, count: int, criterion: str = "O1", seed: int = 0, n_random: int = RANDOM_SETS,
                 progress=None, design: bool = True) -> Selection:
    """Choose `count` of the setup's poses (the candidates) maximising `criterion` (O1..O5).

    Greedy forward selection, then exchange passes (DETMAX and Fedorov for O1, an exchange on
    the criterion otherwise); the summary figures (all five indices, `n_random` random sets of
    the same size, the continuous D-optimal bound) come with it. Deterministic: the selection
    does not use `seed`; the random sets draw from `np.random.SeedSequence([seed, 1])`.
    """
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose from {', '.join(CRITERIA)}", "--criterion")
    N = setup.n_poses
    count = int(count)
    if count < 1:
        raise InputError(f"must be at least 1, got {count}", "--count")
    if count > N:
        raise InputError(f"{count} poses cannot be chosen from {N} candidates; give more candidates "
                         "or a smaller --count", "--count")
    need = getattr(setup.method, "min_poses", 1)
    if count < need:
        raise InputError(f"too few poses: {count}; the {setup.method.name} method needs at least {need}", "--count")
    if seed < 0:
        raise InputError(f"must be >= 0, got {seed}", "--seed")
    with single_thread_blas():
        return _select(setup, count, criterion, seed, n_random, progress, design)


def _improve(cand: Candidates, chosen: list[int], criterion: str, full_rank: bool, progress=None,
             pool=None) -> list[int]:
    """Exchange passes from `chosen`. With a `pool` (O1), first among the pool's candidates,
    then among all of them, so the result is a local optimum over every candidate."""
    if criterion == "O1" or not full_rank:
        for where in ([pool, None] if pool is not None else [None]):
            for _ in range(MAX_PASSES):  # alternate until neither finds an improvement
                before = sorted(chosen)
                chosen = detmax(cand, chosen, pool=where)
                chosen = fedorov(cand, chosen, "O1", progress=progress, pool=where)
                if sorted(chosen) == before:
                    break
        return chosen
    return fedorov(cand, chosen, criterion, progress=progress)


def _exact_value(cand: Candidates, idx, criterion: str) -> float:
    sigma, _ = exact_sigma(cand, idx)
    return float(criterion_from_eigenvalues(sigma ** 2, criterion))


def search_pool(cand: Candidates, des: Design, count: int, prefix) -> np.ndarray:
    """The candidates the continuous D-optimal design gives weight (at least 2·count + 4), plus
    `prefix`: the O1 exchange searches these first (fewer evaluations), then all candidates,
    which decides the final local optimum."""
    least = min(cand.N, 2 * count + 4)  # room for DETMAX's excursions
    pool = np.flatnonzero(des.weights > 0)
    if pool.size < least:
        pool = np.argsort(-des.weights, kind="stable")[:least]
    return np.union1d(pool, np.asarray(prefix, dtype=int))


def _select(setup, count, criterion, seed, n_random, progress, design) -> Selection:
    N = setup.n_poses
    cand = prepare_candidates(setup)
    warnings = []
    des = None
    if design or cand.rn:
        if progress:
            progress("continuous design")
        des = continuous_design(cand, progress=progress)
    prefix, _ = _greedy_rank(cand, progress=progress)
    n_min = len(prefix)
    full = count >= n_min
    if not full:
        warnings.append(f"{count} poses cannot give the {cand.pb} identifiable parameters full rank: "
                        f"at least {n_min} are needed (found by greedy selection; no fewer than "
                        f"{lower_bound(cand)} can)")
        chosen = prefix[:count]
    pool = search_pool(cand, des, count, prefix) if des is not None and criterion == "O1" else None
    if full:
        chosen = _greedy_continue(cand, prefix, count, criterion, progress, pool=pool)
    chosen = _improve(cand, chosen, criterion, full, progress, pool=pool)
    if des is not None and cand.rn and full:
        # The nuisance couples poses: a single pose on a new point (or plane) adds nothing until a
        # second joins it, so one-at-a-time moves cannot open a new group. A second start from the
        # continuous design's heaviest poses can; the better of the two is kept.
        other = [int(i) for i in np.argsort(-des.weights, kind="stable")[:count]]
        other = _improve(cand, other, criterion, _full_rank(cand, other), progress, pool=pool)
        if _exact_value(cand, other, criterion) > _exact_value(cand, chosen, criterion) + \
                _tol(_exact_value(cand, chosen, criterion)):
            chosen = other
    idx = np.array(sorted(chosen), dtype=int)
    sigma, r = exact_sigma(cand, idx)
    ind = observability(sigma, count)

    if progress:
        progress(f"{n_random} random sets")
    rng = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    sets = random_sets(cand, count, n_random, rng)
    rs = observability_batch(exact_sigma_batch(cand, sets), count) if n_random else {}
    med = {k: float(np.median(v)) for k, v in rs.items()}
    best = {k: float(np.max(v)) for k, v in rs.items()}

    nan = float("nan")
    b_ld, b_gap, eff, eff_cert = nan, nan, nan, nan
    if des is not None and design:
        b_ld, b_gap = des.logdet, des.gap
        if r >= cand.pb:
            ld_chosen = 2.0 * float(np.sum(np.log(sigma))) - cand.pb * np.log(count)  # normalised
            # M* is the best normalised design known: the algorithm's, or the chosen poses with
            # equal weights should they be better (the algorithm stops within its tolerance).
            b_ld = max(b_ld, ld_chosen)
            upper = des.logdet + b_gap  # ≥ log det M* of the true optimum (equivalence theorem)
            eff = float(np.exp((ld_chosen - b_ld) / cand.pb))
            eff_cert = float(np.exp((ld_chosen - max(upper, b_ld)) / cand.pb))
        else:
            eff = eff_cert = 0.0
    return Selection(idx, setup.subset(idx), criterion, count, N, cand.base_names, sigma, r, ind, med, best,
                     n_random, b_ld, float(np.exp(b_ld)), float(np.exp(b_ld / (2 * cand.pb))), b_gap, eff,
                     eff_cert, n_min, lower_bound(cand), seed, warnings)


__all__ = ["CRITERIA", "Candidates", "Design", "MinRank", "Selection", "continuous_design", "d_gains",
           "detmax", "exact_sigma", "exact_sigma_batch", "fedorov", "lower_bound", "min_full_rank",
           "prepare_candidates", "search_pool", "select_poses", "single_thread_blas"]
