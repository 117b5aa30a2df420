"""The criterion against the number of poses, for the plots of `identify poses`: the greedy
forward selection's value at every count up to the chosen one (nested sets, one exact SVD
each), against random sets of the same sizes drawn from the same candidates (median and the
10-90 % band), and the chosen (exchanged) set's value at its count."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..blas import single_thread_blas
from .exchange import greedy_continue, greedy_rank, exact_sigma, exact_sigma_batch, prepare_candidates
from .indices import observability, observability_batch
from .select import RANDOM_SETS, Selection, random_sets

POINTS = 24  # counts on the curve at most (the random sets are the cost)


@dataclass(frozen=True)
class CriterionCurve:
    criterion: str
    counts: np.ndarray  # (K,)
    greedy: np.ndarray  # (K,) the greedy selection's first k poses
    random_median: np.ndarray  # (K,)
    random_low: np.ndarray  # (K,) 10th percentile
    random_high: np.ndarray  # (K,) 90th percentile
    chosen_count: int
    chosen_value: float
    random_sets: int


def criterion_curve(sel: Selection, n_random: int = RANDOM_SETS, seed: int = 0) -> CriterionCurve:
    """The curve for a selection (its candidates are `sel.candidates`)."""
    with single_thread_blas():
        cand = prepare_candidates(sel.candidates)
        prefix, _ = greedy_rank(cand)
        order = greedy_continue(cand, prefix, max(sel.count, len(prefix)), sel.criterion)
        lo = max(1, min(len(prefix), sel.count))
        counts = np.unique(np.linspace(lo, sel.count, min(POINTS, sel.count - lo + 1)).round().astype(int))
        greedy = np.array([observability(exact_sigma(cand, order[:k])[0], k)[sel.criterion] for k in counts])
        rng = np.random.default_rng(np.random.SeedSequence([seed, 2]))
        med, low, high = [], [], []
        for k in counts:
            vals = observability_batch(exact_sigma_batch(cand, random_sets(cand, int(k), n_random, rng)), int(k))
            v = vals[sel.criterion]
            med.append(np.median(v))
            low.append(np.percentile(v, 10))
            high.append(np.percentile(v, 90))
    return CriterionCurve(sel.criterion, counts, greedy, np.array(med), np.array(low), np.array(high), sel.count,
                          float(sel.indices_chosen[sel.criterion]), n_random)


__all__ = ["CriterionCurve", "criterion_curve"]
