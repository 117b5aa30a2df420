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
passes: for O1 DETMAX excursions (Mitchell 1974) and Fedorov exchange (Fedorov 1972; in its
original steepest form and in Cook & Nachtsheim's modified form, `fedorov.py`), for O2..O5 the
modified exchange on that criterion (a first-order eigenvalue estimate over all candidates,
then the exact value on a shortlist). For O1 several starts are run and the best kept
(`_best_of_starts`): the greedy on the search pool, the plain algorithm (greedy on all
candidates, then the steepest exchange), the continuous design's heaviest poses for methods
with nuisance unknowns (one pose on a new point adds nothing until a second joins it, so
one-at-a-time moves cannot open a new point), and kicks of the best set.
Continuous bound: Titterington's multiplicative algorithm for the D_s-optimal weights, which
also tells the O1 exchange where to search first (`search_pool`); a last pass over all
candidates decides the final local optimum.

Candidates that leave the cell (--limits, --workspace; given ones: drawn ones never do) are
dropped first, with a note. The chosen set is then put in measuring order, a short joint-space
tour from home (`tour.py`; order="selection" keeps the candidates' order); every figure of the
set (indices, bound, D-efficiency, predicted accuracy) is computed before, on the set.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..blas import single_thread_blas
from ..errors import InputError
from ..methods import Experiment, as_experiment, attach_poses, check_seed, plan, split_setup
from ..methods.cell import drop_outside
from .continuous import DESIGN_TOL, Design, continuous_design
from .exchange import (MAX_PASSES, Candidates, MinRank, d_gains, detmax, exact_sigma, exact_sigma_batch,
                       greedy_continue, greedy_rank, is_full_rank, lower_bound, min_full_rank, prepare_candidates,
                       value_tolerance)
from ..io.poses_file import check_candidates_differ
from .accuracy import predicted_accuracy
from .fedorov import fedorov, steepest_fedorov
from .indices import NAMES, criterion_from_eigenvalues, observability, observability_batch
from .memory import check_candidates_memory
from .selection import Selection
from .tour import measuring_order

CRITERIA = NAMES
RANDOM_SETS = 100
RESTARTS = 2  # kicks of the best set (iterated local search, O1), besides the fixed starts
# The other starts are skipped when the first one's certified D-efficiency (against the
# continuous bound plus its gap, which no exact design of the same size exceeds) is at least
# this: they could then gain at most 0.5 % in D-efficiency, and at 10^4-10^5 candidates they
# cost 2-3x the first (issue 16). The report's search line says which happened.
GOOD_ENOUGH = 0.995
RESTART_SEED = 0  # the selection is deterministic and does not depend on --seed
ORDERS = ("tour", "selection")  # the chosen poses' order: a short joint-space tour, or the candidates' own


# --------------------------------------------------------------------------------------------
# The whole selection


def random_sets(cand: Candidates, count: int, n_sets: int, rng: np.random.Generator) -> np.ndarray:
    if n_sets < 1:
        return np.zeros((0, count), dtype=int)
    return np.stack([np.sort(rng.choice(cand.N, size=count, replace=False)) for _ in range(n_sets)])


DEFAULT_CANDIDATES = 1000


def select_poses(exp, method=None, options=None, *, count: int | None = None, minimum: bool = False,
                 criterion: str = "O1", n_random: int = RANDOM_SETS, design: bool = True, order: str = "tour",
                 progress=None, **setup) -> Selection:
    """Choose `count` poses (default: the method's; `minimum`: the fewest that give full rank)
    among the experiment's poses, the candidates, maximising `criterion` (O1..O5), and put
    them in `order` ("tour": a short joint-space path from home; "selection": the candidates'
    order). Candidates outside the experiment's cell (--limits, --workspace) are dropped.

    `exp`: an `Experiment` whose poses are the candidates; or, for convenience, a robot built
    into one with `method`, `options` and `setup` (the keywords of `kinident.experiment`), the
    candidates then `poses` random valid poses (default DEFAULT_CANDIDATES) or those of
    `poses_file`; a count the machine has not the memory for is refused before any is made.
    With the experiment's `noise` stated, also the predicted accuracy after calibration
    (design/accuracy.py) for the chosen poses and for random valid poses of the same count.
    """
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose from {', '.join(CRITERIA)}", "--criterion")
    if count is not None and minimum:
        raise InputError("give either a count or minimum, not both", "--min")
    _check_order(order)
    if isinstance(exp, Experiment):
        cands = as_experiment(exp, method, options, setup)
    else:
        plan_kw, pose_kw = split_setup({**setup, "progress": progress})
        base = plan(exp, method, options, **plan_kw)
        if pose_kw.get("poses_file") is None:
            n = DEFAULT_CANDIDATES if pose_kw.get("poses") is None else pose_kw["poses"]
            if isinstance(n, (int, np.integer)) and not isinstance(n, bool):
                if n < 1:
                    raise InputError(f"must be a whole number of at least 1, got {n!r}", "--candidates")
                _check_memory(base, int(n), "--candidates")
                if progress:
                    progress(f"making {n:,} candidate poses")
            pose_kw["poses"] = n
        cands = attach_poses(base, **pose_kw, cell_check=False)
    where = setup.get("poses_file") or "candidates"
    cands, numbers, note = drop_outside(cands, where)
    _check_memory(cands, cands.n_poses, setup.get("poses_file") or "--candidates")
    check_candidates_differ(cands.Q, where)
    with single_thread_blas():
        if minimum:
            count = min_full_rank(cands, progress=progress).count
        elif count is None:
            count = cands.method.default_poses
        sel = choose(cands, count, criterion, cands.seed, n_random, progress, design, order)
    return replace(sel, numbers=numbers, cell_note=note) if note else sel


def _check_order(order) -> None:
    if order not in ORDERS:
        raise InputError(f"expected one of {', '.join(ORDERS)}, got {order!r}", "--order")


def _check_memory(exp: Experiment, n: int, where: str) -> None:
    check_candidates_memory(n, exp.rows_per_pose, len(exp.names), len(exp.unknowns), where)


def choose(setup: Experiment, count, criterion: str = "O1", seed: int = 0, n_random: int = RANDOM_SETS,
           progress=None, design: bool = True, order: str = "tour") -> Selection:
    """Choose `count` of the experiment's poses (the candidates) maximising `criterion`.

    Greedy forward selection, then exchange passes (DETMAX and Fedorov for O1, an exchange on
    the criterion otherwise); the summary figures (all five indices, `n_random` random sets of
    the same size, the continuous D-optimal bound) come with it. Deterministic: the selection
    does not use `seed`; the random sets draw from `np.random.SeedSequence([seed, 1])`.
    The chosen poses come in `order` (ORDERS).
    """
    _check_order(order)
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose from {', '.join(CRITERIA)}", "--criterion")
    seed = check_seed(seed)
    N = setup.n_poses
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise InputError(f"must be a whole number of at least 1, got {count!r}", "--count")
    count = int(count)
    if count > N:
        raise InputError(f"{count} poses cannot be chosen from {N} candidates; give more candidates "
                         "or a smaller --count", "--count")
    if count < setup.method.min_poses:
        raise InputError(f"too few poses: {count}; the {setup.method.name} method needs at least "
                         f"{setup.method.min_poses}", "--count")
    with single_thread_blas():
        return _select(setup, count, criterion, seed, n_random, progress, design, order)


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


def _best_of_starts(cand: Candidates, prefix: list[int], count: int, criterion: str, des, pool,
                    progress) -> tuple[list[int], str]:
    """(the best local optimum over several starts (restarts, issue 8), each polished by the
    exchange passes, kept by the exact criterion of the chosen poses; what the search did).
    After start 1, for O1 the others are skipped when start 1 is certified within GOOD_ENOUGH
    of the continuous bound:

    1. greedy on the search pool, then DETMAX and Fedorov passes (pool, then all candidates);
    2. (O1) the plain algorithm: greedy on all candidates, then Fedorov's exchange in its
       original steepest form (the best swap over all pairs at each step), then the passes of 1.
       So the selection is never worse than plain greedy + Fedorov from the same start;
    3. (nuisance unknowns) the continuous design's heaviest poses: a single pose on a new
       unknown point adds nothing until a second joins it, so one-at-a-time moves cannot open a
       new group; a start from the continuous design can;
    4. (O1) iterated local search: RESTARTS kicks of the best set so far (a sixth of its poses
       replaced by draws from the continuous design's weights), each followed by the exchange
       on the search pool, then on all candidates; a kick is kept when it ends higher. Other local optima than the greedy ones are found
       this way (a plain algorithm from another start can land on one).
    """
    found = [_improve(cand, greedy_continue(cand, prefix, count, criterion, progress, pool=pool), criterion, True,
                      progress, pool=pool)]
    first = _certified_efficiency(cand, found[0], des, count) if criterion == "O1" else None
    if first is not None and first >= GOOD_ENOUGH:
        return found[0], (f"the first start (greedy and exchange on the search pool, then on all candidates) is "
                          f"certified within {100 * (1 - first):.2g}% of the continuous bound (D-efficiency ≥ "
                          f"{first:.4f} ≥ {GOOD_ENOUGH}): the other starts and kicks were skipped")
    if criterion == "O1":
        if progress:
            progress("exchange from the plain start")
        plain = steepest_fedorov(cand, greedy_continue(cand, prefix, count, criterion, progress), progress=progress)
        found.append(_improve(cand, plain, criterion, True, progress))  # a local optimum over all already
    if des is not None and cand.rn:
        if progress:
            progress("exchange from the continuous design")
        start = [int(i) for i in np.argsort(-des.weights, kind="stable")[:count]]
        found.append(_improve(cand, start, criterion, is_full_rank(cand, start), progress, pool=pool))
    values = [_exact_value(cand, chosen, criterion) for chosen in found]
    best = 0
    for k in range(1, len(found)):  # the first of equal values: deterministic
        if values[k] > values[best] + value_tolerance(values[best]):
            best = k
    chosen, value = found[best], values[best]
    if des is not None and criterion == "O1" and cand.N > count:
        rng = np.random.default_rng(RESTART_SEED)
        p = _spread(des.weights / des.weights.sum())
        kick = min(max(2, count // 6), cand.N - count, count)  # no more than the set holds (--min may give 1)
        for r in range(RESTARTS):
            if progress:
                progress(f"exchange from kick {r + 1} of {RESTARTS}")
            start = list(chosen)
            free = np.setdiff1d(np.arange(cand.N), start)
            new = rng.choice(free, size=kick, replace=False, p=p[free] / p[free].sum())
            for pos, i in zip(rng.choice(count, size=kick, replace=False), new):
                start[int(pos)] = int(i)
            trial = steepest_fedorov(cand, start, progress=progress, pool=np.union1d(pool, start))
            trial = _improve(cand, trial, criterion, True, progress, pool=pool)
            v = _exact_value(cand, trial, criterion)
            if v > value + value_tolerance(value):
                chosen, value = trial, v
    n_kicks = RESTARTS if des is not None and criterion == "O1" and cand.N > count else 0
    return chosen, (f"the best of {len(found)} start{'s' if len(found) > 1 else ''}"
                    + (f" and {n_kicks} kicks" if n_kicks else "")
                    + (f" (the first start was certified at D-efficiency ≥ {first:.4f}, below {GOOD_ENOUGH})"
                       if first is not None else ""))


def _certified_efficiency(cand: Candidates, idx, des, count: int) -> float | None:
    """A lower bound on the D-efficiency of the poses `idx` (d_efficiency), or None without a
    design."""
    if des is None:
        return None
    sigma, r = exact_sigma(cand, idx)
    return d_efficiency(cand, sigma, r, count, des)[1]


def d_efficiency(cand: Candidates, sigma: np.ndarray, r: int, count: int, des: Design) -> tuple[float, float, float]:
    """(the D-efficiency of `count` poses with singular values `sigma` (rank r) on the base set,
    its certified lower bound, log det M* used): (det M / det M*)^(1/p) of the normalised
    information, M* the best normalised design known (the algorithm's, or these poses with
    equal weights should they be better: the algorithm stops within its tolerance); the
    certified bound divides by the equivalence-theorem bound log det M* + gap instead."""
    if r < cand.pb:
        return 0.0, 0.0, des.logdet
    ld = 2.0 * float(np.sum(np.log(sigma))) - cand.pb * np.log(count)  # normalised
    best = max(des.logdet, ld)
    upper = des.logdet + des.gap  # ≥ log det M* of the true optimum (equivalence theorem)
    return float(np.exp((ld - best) / cand.pb)), float(np.exp((ld - max(upper, best)) / cand.pb)), best


def _spread(w: np.ndarray) -> np.ndarray:
    """Sampling probabilities from design weights, with a little uniform mass so that every
    candidate can be drawn."""
    p = 0.9 * w + 0.1 / w.size
    return p / p.sum()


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


def _select(setup, count, criterion, seed, n_random, progress, design, order) -> Selection:
    N = setup.n_poses
    cand = prepare_candidates(setup)
    warnings = []
    des = None
    if design or cand.rn:
        if progress:
            progress("continuous design")
        des = continuous_design(cand, progress=progress)
    prefix, _ = greedy_rank(cand, progress=progress)
    n_min = len(prefix)
    full = count >= n_min
    if not full:
        warnings.append(f"{count} poses cannot give the {cand.pb} identifiable parameters full rank: "
                        f"at least {n_min} are needed (found by greedy selection; no fewer than "
                        f"{lower_bound(cand)} can)")
        chosen = prefix[:count]
    pool = search_pool(cand, des, count, prefix) if des is not None and criterion == "O1" else None
    search = "greedy, then the exchange passes (fewer poses than full rank needs)"
    if full:
        chosen, search = _best_of_starts(cand, prefix, count, criterion, des, pool, progress)
    else:
        chosen = _improve(cand, chosen, criterion, full, progress, pool=pool)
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
        b_gap = des.gap
        eff, eff_cert, b_ld = d_efficiency(cand, sigma, r, count, des)
    chosen_exp, dropped = setup.subset(idx).without_untouched_points()
    if dropped:
        pts = setup.settings["points"]
        kept = ";".join(",".join(f"{v:g}" for v in p) for g, p in enumerate(pts) if g + 1 not in dropped)
        warnings.append(f"the chosen poses touch no point {', '.join(map(str, dropped))} of the {len(pts)} given: the "
                        f"optimal poses do not use {'it' if len(dropped) == 1 else 'them'}; the poses file and this summary "
                        f"leave {'it' if len(dropped) == 1 else 'them'} out (analyse them with --points '{kept}')")
    accuracy = None
    if setup.noise is not None:
        if progress:
            progress("predicted accuracy")
        accuracy = predicted_accuracy(chosen_exp, cand.base_names, seed, setup.noise)
    perm, tour_info = measuring_order(chosen_exp, order)
    idx, chosen_exp = idx[perm], chosen_exp.subset(perm)
    return Selection(indices=idx, experiment=chosen_exp, order=order, tour=tour_info, criterion=criterion, count=count, n_candidates=N,
                     base_names=cand.base_names, sigma=sigma, rank=r, indices_chosen=ind, random_median=med,
                     random_best=best, random_sets=n_random, bound_logdet=b_ld, bound_det=float(np.exp(b_ld)),
                     bound_O1=float(np.exp(b_ld / (2 * cand.pb))), bound_gap=b_gap, d_efficiency=eff,
                     d_efficiency_certified=eff_cert, min_poses=n_min, min_poses_lower=lower_bound(cand), seed=seed,
                     warnings=warnings, source=setup.source, candidates=setup, accuracy=accuracy, search=search)


__all__ = ["CRITERIA", "DEFAULT_CANDIDATES", "DESIGN_TOL", "Candidates", "Design", "MinRank", "Selection", "choose",
           "continuous_design", "d_gains", "detmax", "exact_sigma", "exact_sigma_batch", "fedorov", "lower_bound",
           "min_full_rank", "prepare_candidates", "search_pool", "select_poses",
           "steepest_fedorov", "ORDERS"]

