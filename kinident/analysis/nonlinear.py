"""Higher-order test: does a first-order dependency hold exactly (◎), or only to first order (●)?

Step along the relation v (scaled coordinates) by ε, evaluate the residual change Δe(ε), remove
what first-order changes of the relation's own parameters (the parameter and its partners) and
of the method's unknowns (points, plane) can absorb — the projection onto their scaled columns —
and look at what is left. Other parameters are not allowed to absorb it: that is what makes ●
differ from ◎, as in the reference tables. In the PUMA one-point case, stepping α5 with D5
shortens the probe by D6·(1 − cos ε); a first-order move of all the other lengths (the scale)
could absorb that, which is the estimated-set question (finite.py), not this one.

The leftover is compared with an absolute floor of FLOOR·√M in scaled units (FLOOR = 1e-10:
1e-10·L per row, i.e. 0.1 nm on a 1 m robot; rounding of residuals of size ~L is ~1e-16·L per
row, while a genuine second-order term at ε = 1e-2 is ~1e-4·L). Above the floor the dependency
is only first-order (●); the growth of the leftover between ε = 1e-3 and 1e-2 gives its order
(2 for ε², 3 for ε³). At the floor for every ε, the dependency is exact (◎), or, for a
parameter with no first-order effect, it has no effect at all (×).

Memory: the residual changes of every relation at every ε are computed chunk by chunk of poses
(all relations stacked in one walk, each pose repeated per relation) and folded, with the chunk's
Jacobian, into one triangular factor (factor.py); the projections are then taken in that small
space. Nothing of size (rows × columns) is held.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import factor as fac
from .rank import orthonormal_basis

EPS = (1e-3, 1e-2)
FLOOR = 1e-10


@dataclass
class HigherOrder:
    exact: bool
    order: int | None  # 2 for ε², 3 for ε³, ...; None when exact
    leftover: tuple[float, ...]  # per ε, scaled units


def free_index(setup) -> np.ndarray:
    """Positions of the experiment's free parameters in the model's full value vector."""
    return np.array([setup.model.index(p.name) for p in setup.free], dtype=int)


def higher_order_all(setup, vectors: list[np.ndarray], progress=None) -> list[HigherOrder]:
    """The higher-order verdict of every relation vector (scaled coordinates, one per entry)."""
    if not vectors:
        return []
    L, col, ncol = fac.scales(setup)
    idx = free_index(setup)
    nominal = setup.model.values
    V = np.array([nominal + 0.0 for _ in range(len(vectors) * len(EPS))])
    for i, v in enumerate(vectors):
        for j, eps in enumerate(EPS):
            V[i * len(EPS) + j, idx] += eps * v * col
    K = V.shape[0]

    def columns(sub, row):
        obs = sub.simulate()
        MJ = sub.jacobian(obs)
        n = sub.n_poses
        e0 = sub.residual(obs)
        rows = np.tile(np.arange(n), K)
        stacked = sub.subset(rows)
        e = stacked.residual(obs.subset(rows), np.repeat(V, n, axis=0)).reshape(K, -1)
        DE = ((e - e0[None, :]) * row[None, :]).T
        return MJ.unknowns * row[:, None] * ncol[None, :], MJ.robot * row[:, None] * col[None, :], DE

    F = _accumulate_small(setup, columns, K, progress)
    m, p = F.m, F.p
    floor = FLOOR * np.sqrt(F.rows)
    out = []
    for i, v in enumerate(vectors):
        involved = np.flatnonzero(v)
        U = orthonormal_basis(F.R[:, np.r_[np.arange(m), m + involved]])
        left = []
        for j in range(len(EPS)):
            c = F.R[:, m + p + i * len(EPS) + j]
            left.append(float(np.linalg.norm(c - U @ (U.T @ c))))
        if max(left) <= floor:
            out.append(HigherOrder(True, None, tuple(left)))
        else:
            order = np.log(max(left[1], 1e-300) / max(left[0], 1e-300)) / np.log(EPS[1] / EPS[0])
            out.append(HigherOrder(False, int(round(order)), tuple(left)))
    return out


def _accumulate_small(setup, columns, K: int, progress):
    """`factor.accumulate` with chunks shrunk so that K stacked copies of a chunk stay small."""
    rows = max(setup.rows_per_pose, fac.CHUNK_ROWS // max(1, K // 4))
    return fac.accumulate(setup, columns, progress, "higher-order tests", chunk_rows=rows)


__all__ = ["EPS", "FLOOR", "HigherOrder", "free_index", "higher_order_all"]
