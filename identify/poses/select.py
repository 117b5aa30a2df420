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
once from one triangular solve; the Schur complement itself changes by a rank-k term
S' = S + B̃_iᵀ (I + C_i M_nn⁻¹ C_iᵀ)⁻¹ B̃_i, B̃_i = B_i − C_i M_nn⁻¹ M_nr (Woodbury), which
serves the other criteria. δ is a tiny ridge (1e-10 of the mean per-pose diagonal) that keeps M
invertible while a set is still rank-deficient; reported indices never use it (they come from
an SVD of the chosen poses' projected Jacobian, as in the analysis).

Selection: greedy forward selection (log det S until the base set has full rank — this also
gives the smallest number of poses, `min_full_rank` — then the chosen criterion), then exchange
passes: for O1 DETMAX excursions (Mitchell 1974) and Fedorov exchange (Fedorov 1972, in Cook &
Nachtsheim's modified form), for O2..O5 the same exchange on that criterion (a first-order
eigenvalue estimate over all candidates, then the exact value on a shortlist).
Continuous bound: Titterington's multiplicative algorithm for the D_s-optimal weights.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_triangular

from ..analysis import rank
from ..errors import InputError
from .indices import NAMES, criterion_from_eigenvalues, logdet_pd, observability, observability_batch

CRITERIA = NAMES
RANDOM_SETS = 100
SHORTLIST = 24  # exact evaluations per step for O2..O5 (after the first-order estimate)
RIDGE = 1e-10
MAX_PASSES = 20
DESIGN_TOL = 1e-4  # stop the multiplicative algorithm when max d_i <= p·(1 + DESIGN_TOL)
DESIGN_MAXIT = 5000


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
    return solve_triangular(L, X.reshape(-1, q).T, lower=True, check_finite=False).T.reshape(n, k, q)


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
    cand = setup_or_cand if isinstance(setup_or_cand, Candidates) else prepare_candidates(setup_or_cand)
    chosen, ok = _greedy_rank(cand, progress=progress)
    if not ok:  # cannot happen: the base set is defined on these candidates
        raise RuntimeError("the candidates do not reach full rank on their own base set")
    return MinRank(len(chosen), np.array(chosen, dtype=int), lower_bound(cand), cand.pb)


def _greedy_continue(cand: Candidates, chosen: list[int], count: int, crit: str, progress=None) -> list[int]:
    chosen = list(chosen)
    M = _info(cand, chosen)
    while len(chosen) < count:
        if crit == "O1":
            g = d_gains(cand, M)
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


def detmax(cand: Candidates, chosen: list[int], max_excursion: int = 3, max_iter: int = 200) -> list[int]:
    """Mitchell's DETMAX: excursions that add s poses greedily, then remove s (the ones whose
    removal costs least), kept when log det S grows; s = 1, then longer excursions after a
    failure, up to `max_excursion`."""
    chosen = list(chosen)
    best = _logdet_schur(cand, _info(cand, chosen))
    for _ in range(max_iter):
        improved = False
        for s in range(1, max_excursion + 1):
            trial = list(chosen)
            M = _info(cand, trial)
            for _ in range(s):
                g = d_gains(cand, M)
                g[trial] = -np.inf
                i = int(np.argmax(g))
                trial.append(i)
                M += cand.A[i].T @ cand.A[i]
            for _ in range(s):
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
            progress=None) -> list[int]:
    """Fedorov exchange in Cook & Nachtsheim's modified form: for each chosen pose in turn,
    the best swap with any candidate outside the set (all candidates scored at once: determinant
    lemma for O1, first-order estimate + exact shortlist otherwise); passes until none improves."""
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
                g = d_gains(cand, Mj)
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


def continuous_design(cand: Candidates, start=None, tol: float = DESIGN_TOL, maxit: int = DESIGN_MAXIT,
                      progress=None) -> Design:
    """D_s-optimal weights on the candidates by Titterington's multiplicative algorithm:
    w_i ← w_i · d_i(w) / p, d_i = tr(A_i M⁻¹ A_iᵀ) − tr(C_i M_nn⁻¹ C_iᵀ) (the variance function
    of the base parameters, Σ w_i d_i = p). Stops when max_i d_i ≤ p(1 + tol); by the
    equivalence theorem log det S* ≤ log det S(w) + (max_i d_i − p)."""
    N, k, d, pb = cand.N, cand.k, cand.d, cand.pb
    Af = cand.A.reshape(-1, d)
    w = np.full(N, 1.0 / N) if start is None else np.asarray(start, dtype=float) / np.sum(start)
    logdet, gap, it = -np.inf, np.inf, 0
    for it in range(1, maxit + 1):
        wr = np.repeat(w, k)
        M = (Af * wr[:, None]).T @ Af
        L = np.linalg.cholesky(M)
        Y = solve_triangular(L, Af.T, lower=True, check_finite=False)
        dv = np.sum(Y * Y, axis=0).reshape(N, k).sum(axis=1)
        logdet = 2.0 * float(np.sum(np.log(np.diag(L))))
        if cand.rn:
            Ln = np.linalg.cholesky(M[pb:, pb:])
            Yc = solve_triangular(Ln, Af[:, pb:].T, lower=True, check_finite=False)
            dv = dv - np.sum(Yc * Yc, axis=0).reshape(N, k).sum(axis=1)
            logdet -= 2.0 * float(np.sum(np.log(np.diag(Ln))))
        dv = np.maximum(dv, 0.0)
        gap = float(dv.max()) - pb
        if gap <= tol * pb:
            break
        w = w * dv / pb
        w /= w.sum()
        if progress and it % 50 == 0:
            progress(f"continuous design: iteration {it}, gap {gap:.2g}")
    return Design(w, logdet, max(gap, 0.0), it)


# --------------------------------------------------------------------------------------------
# The whole selection


def random_sets(cand: Candidates, count: int, n_sets: int, rng: np.random.Generator) -> np.ndarray:
    return np.stack([np.sort(rng.choice(cand.N, size=count, replace=False)) for _ in range(n_sets)])


def select_poses(setup, count: int, criterion: str = "O1", seed: int = 0, n_random: int = RANDOM_SETS,
                 progress=None, design: bool = True) -> Selection:
    """Choose `count` of the setup's poses (the candidates) maximising `criterion`."""
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose from {', '.join(CRITERIA)}", "--criterion")
    N = setup.n_poses
    count = int(count)
    if count < 1:
        raise InputError(f"must be at least 1, got {count}", "--count")
    if count > N:
        raise InputError(f"{count} poses cannot be chosen from {N} candidates", "--count")
    if seed < 0:
        raise InputError(f"must be >= 0, got {seed}", "--seed")
    cand = prepare_candidates(setup)
    warnings = []
    prefix, _ = _greedy_rank(cand, progress=progress)
    n_min = len(prefix)
    if count < n_min:
        warnings.append(f"{count} poses cannot give the {cand.pb} identifiable parameters full rank: "
                        f"at least {n_min} are needed (greedy; no fewer than {lower_bound(cand)} can)")
        chosen = prefix[:count]
    else:
        chosen = _greedy_continue(cand, prefix, count, criterion, progress)
    rank_ok = count >= n_min
    if criterion == "O1" or not rank_ok:
        for _ in range(MAX_PASSES):  # alternate until neither finds an improvement
            before = sorted(chosen)
            chosen = detmax(cand, chosen)
            chosen = fedorov(cand, chosen, "O1", progress=progress)
            if sorted(chosen) == before:
                break
    else:
        chosen = fedorov(cand, chosen, criterion, progress=progress)
    idx = np.array(sorted(chosen), dtype=int)
    sigma, r = exact_sigma(cand, idx)
    ind = observability(sigma, count)

    rng = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    sets = random_sets(cand, count, n_random, rng)
    rs = observability_batch(exact_sigma_batch(cand, sets), count)
    med = {k: float(np.median(v)) for k, v in rs.items()}
    best = {k: float(np.max(v)) for k, v in rs.items()}

    if design:
        if progress:
            progress("continuous design")
        des = continuous_design(cand, progress=progress)
        ld_chosen = 2.0 * float(np.sum(np.log(sigma))) if np.all(sigma > 0) else -np.inf
        eff = float(np.exp((ld_chosen - cand.pb * np.log(count) - des.logdet) / cand.pb))
        eff_cert = eff * float(np.exp(-des.gap / cand.pb))
        b_ld, b_gap = des.logdet, des.gap
    else:
        b_ld, b_gap, eff, eff_cert = float("nan"), float("nan"), float("nan"), float("nan")
    return Selection(idx, setup.subset(idx), criterion, count, N, cand.base_names, sigma, r, ind, med, best,
                     n_random, b_ld, float(np.exp(b_ld)), float(np.exp(b_ld / (2 * cand.pb))), b_gap, eff,
                     eff_cert, n_min, lower_bound(cand), seed, warnings)


__all__ = ["CRITERIA", "Candidates", "Design", "MinRank", "Selection", "continuous_design", "d_gains",
           "detmax", "exact_sigma", "fedorov", "min_full_rank", "prepare_candidates", "select_poses"]
