"""The result of a pose selection (`select.py`): the chosen poses in measuring order, the
indices of the chosen set against random sets and the continuous bound, the predicted accuracy,
the tour and the cell; `to_dict` is the JSON report, from which Markdown and CSV are drawn."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..io.text import plain
from ..methods import Experiment
from ..version import __version__
from .indices import NAMES as CRITERIA


@dataclass(frozen=True, kw_only=True)
class Selection:
    """The chosen poses and the summary figures (all indices from the exact SVD)."""

    indices: np.ndarray  # chosen candidate indices (in `candidates`), in measuring order (see `order`)
    experiment: Experiment  # the experiment at the chosen poses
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
    candidates: Experiment | None = field(default=None, repr=False)  # the candidates' experiment (for plots)
    accuracy: dict | None = None  # predicted accuracy after calibration (the experiment's noise), flat
    poses_file: str | None = None  # where the CLI wrote the chosen poses (the summary then points there)
    order: str = "tour"  # "tour": a short joint-space path from home; "selection": ascending candidate number
    tour: dict | None = None  # the metric, the home and the path lengths in both orders (tour.py)
    numbers: np.ndarray | None = None  # each candidate's number among those given (None: the same), when
    # candidates outside the cell were dropped
    cell_note: str | None = None  # what was dropped
    search: str = ""  # the starts the selection ran (select._best_of_starts)

    def candidate_numbers(self) -> np.ndarray:
        """The chosen poses' numbers (0-based) among the candidates as given."""
        return self.indices if self.numbers is None else self.numbers[self.indices]

    def poses(self) -> list[dict]:
        """The chosen poses as a poses file holds them (SI), with their candidate numbers."""
        cols = self.experiment.file_columns()
        joints = [c for c in cols if c.startswith("q")]
        out = []
        for k, i in enumerate(self.candidate_numbers()):
            row = {"candidate": int(i), "q": [float(cols[c][k]) + 0.0 for c in joints]}
            row.update({c: (int(v[k]) if c == "group" else float(v[k])) for c, v in cols.items() if c not in joints})
            out.append(row)
        return out

    def to_dict(self) -> dict:
        """The summary as plain data (the JSON report; Markdown and CSV are drawn from it)."""
        e = self.experiment
        joints = [j for j in e.model.joints if not j.passive]
        return {
            "tool": "identify",
            "version": __version__,
            "robot": e.robot.name,
            "model": e.model.name,
            "method": e.method.name,
            "options": plain(e.options.given()),
            "settings": plain(e.settings),
            "known": dict(e.known),
            "notes": list(e.notes),
            "candidates": self.source,
            "n_candidates": self.n_candidates,
            "count": self.count,
            "criterion": self.criterion,
            "seed": self.seed,
            "base_parameters": list(self.base_names),
            "rank": self.rank,
            "min_poses": self.min_poses,
            "min_poses_lower_bound": self.min_poses_lower,
            "chosen": [int(i) for i in self.candidate_numbers()],
            "order": self.order,
            "tour": dict(self.tour) if self.tour is not None else None,
            "cell": {**e.cell.to_dict(), "note": self.cell_note},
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
            "search": self.search,
            "warnings": list(self.warnings),
            **({"predicted_accuracy": dict(self.accuracy)} if self.accuracy is not None else {}),
            "joint_units": ["rad" if j.type == "R" else "m" for j in joints],
            "poses": self.poses(),
        }


__all__ = ["Selection"]
