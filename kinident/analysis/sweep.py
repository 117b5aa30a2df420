"""Rank against the number of poses: the first-order rank of the experiment's first k poses for
each k of a sweep (nested sets, so the curve never falls), with the analysis' scaling and
tolerance (`rank.scale_and_reduce`, RTOL against each set's own σ_max)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from . import rank


@dataclass(frozen=True)
class RankSweep:
    counts: np.ndarray  # (K,) numbers of poses, ascending
    ranks: np.ndarray  # (K,) first-order rank of the first `count` poses
    unknowns: int  # the free robot parameters: the rank's ceiling

    def text(self) -> str:
        pairs = ", ".join(f"{c} → {r}" for c, r in zip(self.counts.tolist(), self.ranks.tolist()))
        return f"Rank against the number of poses (the first k poses of these): {pairs} (of {self.unknowns} unknowns)."


def parse_counts(value, where: str = "--sweep") -> tuple[int, ...]:
    """'4,8,16' (or a sequence) -> ascending distinct whole numbers >= 1."""
    items = [t.strip() for t in value.split(",")] if isinstance(value, str) else list(value)
    try:
        counts = sorted({int(t) for t in items if str(t) != ""})
    except (TypeError, ValueError):
        raise InputError(f"expected comma-separated pose counts, got {value!r}", where) from None
    if not counts or counts[0] < 1 or any(str(t).strip() != str(int(t)) for t in items if str(t) != ""):
        raise InputError(f"expected comma-separated whole numbers of at least 1, got {value!r}", where)
    return tuple(counts)


def rank_sweep(exp, counts) -> RankSweep:
    """The first-order rank of poses [0, k) of `exp` for each k in `counts` (each <= its poses)."""
    counts = np.array(parse_counts(counts), dtype=int)
    if counts[-1] > exp.n_poses:
        raise InputError(f"a sweep to {counts[-1]} poses needs at least that many; the experiment has "
                         f"{exp.n_poses}", "--sweep")
    ranks = []
    for k in counts:
        sub = exp.subset(np.arange(k))
        S = rank.scale_and_reduce(sub)
        ranks.append(rank.numerical_rank(rank.singular_values(rank.triangular_factor(S.J))))
    return RankSweep(counts, np.array(ranks, dtype=int), len(exp.free))


__all__ = ["RankSweep", "parse_counts", "rank_sweep"]
