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

from ..blas import single_thread_blas
from ..errors import InputError
from ..methods import Experiment, check_seed, experiment, only_experiment
from .continuous import DESIGN_TOL, Design, continuous_design
from .exchange import (MAX_PASSES, Candidates, MinRank, _full_rank, _greedy_continue, _greedy_rank, _tol,
                       d_gains, detmax, exact_sigma, exact_sigma_batch, fedorov, lower_bound, min_full_rank,
                       prepare_candidates)
from ..io.quantities import noise_sizes
from .accuracy import RANDOM_ACCURACY_SETS, predicted_accuracy
from .indices import NAMES, criterion_from_eigenvalues, observability, observability_batch

CRITERIA = NAMES
RANDOM_SETS = 100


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
    source: str = ""  # where the candidates came from
    candidates: object = field(default=None, repr=False)  # the candidates' experiment (for plots)
    accuracy: dict | None = None  # predicted accuracy after calibration (select_poses(noise=...)), flat

    @property
    def experiment(self) -> Experiment:
        """The experiment at the chosen poses."""
        return self.setup

    def to_dict(self) -> dict:
        """The summary as plain data (the JSON report; Markdown and CSV are drawn from it)."""
        e = self.setup
        return {
            "robot": e.robot.name,
            "model": e.model.name,
            "method": e.method.name,
            "candidates": self.source,
            "n_candidates": self.n_candidates,
            "count": self.count,
            "criterion": self.criterion,
            "seed": self.seed,
            "base_parameters": list(self.base_names),
            "rank": self.rank,
            "min_poses": self.min_poses,
            "min_poses_lower_bound": self.min_poses_lower,
            "chosen": [int(i) for i in self.indices],
            "indices": {k: self.indices_chosen[k] for k in CRITERIA},
            "random_sets": self.random_sets,
            "random_median": {k: self.random_median.get(k) for k in CRITERIA},
            "random_best": {k: self.random_best.get(k) for k in CRITERIA},
            "continuous_logdet": self.bound_logdet,
            "continuous_det": self.bound_det,
            "continuous_O1": self.bound_O1,
            "continuous_gap": self.bound_gap,
            "d_efficiency": self.d_efficiency,
            "d_efficiency_certified": self.d_efficiency_certified,
            "warnings": list(self.warnings),
            **({"predicted_accuracy": dict(self.accuracy)} if self.accuracy is not None else {}),
        }



# --------------------------------------------------------------------------------------------
# The whole selection


def random_sets(cand: Candidates, count: int, n_sets: int, rng: np.random.Generator) -> np.ndarray:
    return np.stack([np.sort(rng.choice(cand.N, size=count, replace=False)) for _ in range(n_sets)])


DEFAULT_CANDIDATES = 1000


def select_poses(robot, method=None, options=None, *, count: int | None = None, minimum: bool = False,
                 candidates: int | None = None, candidates_file=None, criterion: str = "O1", seed: int = 0,
                 fix=None, convention: str | None = None, gains: bool = False, n_random: int = RANDOM_SETS,
                 progress=None, design: bool = True, tip: str | None = None, root: str | None = None,
                 noise=None) -> Selection:
    """Choose `count` poses (default: the method's; `minimum`: the fewest that give full rank)
    for a measurement method from candidate poses, maximising `criterion` (O1..O5).

    `robot` and the experiment arguments go through `identify.experiment`: the candidates are
    `candidates` random valid poses (default 1,000) or the poses of `candidates_file`; `robot`
    may also be an `Experiment` whose poses are the candidates. `noise` ("20um", or
    "20um,0.005deg"): also predict the accuracy after calibration (design/accuracy.py) for the
    chosen poses and for random valid poses of the same count.
    """
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r}; choose from {', '.join(CRITERIA)}", "--criterion")
    if count is not None and minimum:
        raise InputError("give either a count or minimum, not both", "--min")
    if isinstance(robot, Experiment):
        only_experiment(method=method, options=options, candidates=candidates, candidates_file=candidates_file,
                        fix=fix, convention=convention, gains=gains or None, seed=seed or None, tip=tip, root=root)
        cands = robot
    else:
        if candidates_file is None:
            candidates = DEFAULT_CANDIDATES if candidates is None else candidates
            if isinstance(candidates, bool) or not isinstance(candidates, (int, np.integer)) or candidates < 1:
                raise InputError(f"must be a whole number of at least 1, got {candidates!r}", "--candidates")
            if progress:
                progress(f"making {candidates} candidate poses")
        elif candidates is not None:
            raise InputError("give either a candidate count or a candidates file, not both", "--candidates-file")
        cands = experiment(robot, method, options, fix=fix, poses=candidates, poses_file=candidates_file, seed=seed,
                           convention=convention, gains=gains, tip=tip, root=root)
    with single_thread_blas():
        if minimum:
            count = min_full_rank(cands, progress=progress).count
        elif count is None:
            count = cands.method.default_poses
        sel = choose(cands, count, criterion, cands.seed, n_random, progress, design)
        if noise is not None:
            if progress:
                progress("predicted accuracy")
            sel.accuracy = predicted_accuracy(sel, noise_sizes(noise, cands.model.reach))
    sel.source = cands.source
    return sel


def choose(setup: Experiment, count, criterion: str = "O1", seed: int = 0, n_random: int = RANDOM_SETS,
           progress=None, design: bool = True) -> Selection:
    """Choose `count` of the experiment's poses (the candidates) maximising `criterion`.

    Greedy forward selection, then exchange passes (DETMAX and Fedorov for O1, an exchange on
    the criterion otherwise); the summary figures (all five indices, `n_random` random sets of
    the same size, the continuous D-optimal bound) come with it. Deterministic: the selection
    does not use `seed`; the random sets draw from `np.random.SeedSequence([seed, 1])`.
    """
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
        sel = _select(setup, count, criterion, seed, n_random, progress, design)
    sel.candidates = setup
    return sel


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


__all__ = ["CRITERIA", "DEFAULT_CANDIDATES", "DESIGN_TOL", "Candidates", "Design", "MinRank", "Selection", "choose",
           "continuous_design", "d_gains", "detmax", "exact_sigma", "exact_sigma_batch", "fedorov", "lower_bound",
           "min_full_rank", "prepare_candidates", "search_pool", "select_poses"]

