"""The poses the finite-move checks refit on (finite.py, docs/analysis.md "The estimated set").

The refits' cost grows with the rows they fit, and every row beyond what makes the problem
well posed only repeats information. So the checks run on a D-optimal subset of the poses:
greedy forward selection on log det of the estimated set's information, with the method's
unknowns projected out (doptimal.py, the pose selection's own criterion), until the set has
full first-order rank, then on to MARGIN times as many poses. Candidates: all poses, or at most
SPREAD_POSES spread over each group beyond that.

Why a subset is sound. An exact solution for all poses is one for any subset, so a parameter
identified on the subset is identified on all poses; an absorbed verdict is confirmed on all
poses (finite._exact_on_all). A test the subset leaves undecided is run again on the spread
candidates (what the checks used before), so a subset can cost a second run, never a verdict.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import rank
from .doptimal import RIDGE, greedy, pose_blocks

SPREAD_POSES = 512  # candidates for the subset, spread over each group beyond that
MARGIN = 2.0  # the subset has twice the poses that give the estimated set full first-order rank


@dataclass(frozen=True)
class RefitPoses:
    """The refits' experiment, and what it is drawn from."""

    exp: object  # the experiment on the chosen poses
    partial: bool  # fewer poses than the experiment's: absorbed verdicts need confirming on all
    full_rank: int  # the poses that gave the estimated set full rank (before the margin)
    spread: object = None  # the spread candidates, if more than the chosen: for undecided tests

    @property
    def count(self) -> int:
        return self.exp.n_poses


def spread_poses(exp, limit: int = SPREAD_POSES):
    """At most `limit` poses, spread over each group (all poses when there are fewer)."""
    n = exp.n_poses
    if n <= limit:
        return np.arange(n)
    groups = np.unique(exp.group)
    per = max(1, limit // len(groups))
    rows = []
    for g in groups:
        idx = np.flatnonzero(exp.group == g)
        rows.append(idx[np.unique(np.linspace(0, len(idx) - 1, min(per, len(idx))).astype(int))])
    return np.sort(np.concatenate(rows))


def refit_poses(exp, names) -> RefitPoses:
    """The D-optimal subset for refits of the free parameters `names` (the estimated set)."""
    rows = spread_poses(exp)
    cand = exp.subset(rows) if rows.size < exp.n_poses else exp
    pos = {nm: k for k, nm in enumerate(exp.names)}
    times: dict[int, int] = {}  # column -> how often `names` gives it (finite.run: once per test)
    for nm in names:
        if nm in pos:
            times[pos[nm]] = times.get(pos[nm], 0) + 1
    base = np.array(sorted(times), dtype=int)
    if cand.n_poses == 0 or base.size + len(exp.unknowns) == 0:
        return RefitPoses(cand, rows.size < exp.n_poses, cand.n_poses)
    S = rank.scale_and_reduce(cand)
    A, rn, _ = pose_blocks(S.J_full, base, len(exp.names), cand.n_poses)
    c = np.array([times[b] for b in base], dtype=float)
    # A column given c times is taken c times, as it always was: the same per-pose Gram matrices
    # come from the column once, scaled by √c, with the ridge of the repeated columns (their
    # mean square), so the criterion is the same at a c-th of the width (10 ties × 104 columns
    # were 9 s of the 30-joint analysis)
    A[:, :, : base.size] *= np.sqrt(c)
    delta = RIDGE * max(float(np.einsum("nkd,nkd->", A, A)) / (A.shape[0] * (c.sum() + rn)), 1e-300)
    chosen, full = greedy(A, base.size, rn, MARGIN, delta=delta)
    if len(chosen) >= cand.n_poses:
        return RefitPoses(cand, rows.size < exp.n_poses, full)
    keep = rows[np.sort(np.asarray(chosen, dtype=int))]
    return RefitPoses(exp.subset(keep), True, full, spread=cand)


__all__ = ["MARGIN", "RefitPoses", "SPREAD_POSES", "refit_poses", "spread_poses"]
