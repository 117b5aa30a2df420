"""The scaled Jacobian as a triangular factor accumulated over chunks of poses.

The analysis never holds the (rows × columns) Jacobian of all poses at once. For each chunk of
poses it computes the chunk's scaled columns A_c and folds them into the triangular factor,
R ← qr([R; A_c]). R is (c × c) for c columns and RᵀR = AᵀA for the whole stacked A, so R keeps
every inner product of the columns: their singular values, ranks, least-squares relations and
projections are those of A (Householder QR is column-wise backward stable, so each column's
own accuracy is kept). Memory beyond the poses themselves is O(c²) plus one chunk.

Columns are ordered [method unknowns | free robot parameters | extra], each scaled by the one
rule, `Unit.scale` (length rows divided by the reach L, length columns multiplied by L). The method's
unknowns are projected out in the small space (`Factor.reduced`), which is exactly the
projection of the tall matrix: R is an isometric image of A.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.parameters import unit_scales
from .rank import RTOL, orthonormal_basis

CHUNK_ROWS = 12_000  # residual rows per chunk: 12,000 × ~60 columns ≈ 6 MB of float64 per chunk


@dataclass
class Factor:
    """R with RᵀR = AᵀA for the scaled columns A = [unknowns (m) | robot (p) | extra (q)]."""

    R: np.ndarray
    m: int
    p: int
    rows: int  # the number of residual rows M behind it
    col_scale: np.ndarray  # (p,) SI robot parameter = scaled · col_scale
    nuis_scale: np.ndarray  # (m,)
    L: float

    @property
    def q(self) -> int:
        return self.R.shape[1] - self.m - self.p

    def nuisance_basis(self) -> np.ndarray:
        """Orthonormal basis (small space) of the unknowns' columns."""
        return orthonormal_basis(self.R[:, : self.m])

    def reduced(self, columns=None) -> np.ndarray:
        """Triangular factor of the columns after `m` (default all) with the method's unknowns
        projected out: the same singular values and relations as the projected tall matrix."""
        B = self.R[:, self.m:] if columns is None else self.R[:, self.m + np.asarray(columns, dtype=int)]
        Un = self.nuisance_basis()
        if Un.shape[1]:
            B = B - Un @ (Un.T @ B)
        return triangular(B)


def triangular(B: np.ndarray) -> np.ndarray:
    """R of B = QR (same Gram matrix), at most as many rows as columns."""
    if B.shape[0] > B.shape[1]:
        return np.linalg.qr(B, mode="r")
    return B


def fold(R: np.ndarray | None, block: np.ndarray) -> np.ndarray:
    """The triangular factor of [R; block]."""
    stacked = block if R is None else np.vstack([R, block])
    return triangular(stacked)


def pose_chunks(n_poses: int, rows_per_pose: int, chunk_rows: int = CHUNK_ROWS):
    """Slices of pose indices, each giving at most ~`chunk_rows` residual rows."""
    step = max(1, chunk_rows // max(rows_per_pose, 1))
    for start in range(0, n_poses, step):
        yield slice(start, min(n_poses, start + step))


def scales(exp) -> tuple[float, np.ndarray, np.ndarray]:
    """(L, column scales of the free robot parameters, column scales of the unknowns)."""
    L = exp.model.reach
    return L, unit_scales(exp.free, L), unit_scales(exp.unknowns, L)


def row_scale(exp, rows: int, L: float) -> np.ndarray:
    per_pose = 1.0 / unit_scales(exp.row_units, L)
    return np.tile(per_pose, rows // max(len(per_pose), 1))


def accumulate(exp, columns, progress=None, what: str = "first-order factor",
               chunk_rows: int = CHUNK_ROWS) -> Factor:
    """Fold `columns(sub_experiment, rows_scale) -> (unknown cols, robot cols, extra cols)`
    (scaled, one chunk of poses) into one Factor over all the experiment's poses."""
    L, col, ncol = scales(exp)
    R, rows, m, p = None, 0, len(exp.unknowns), len(exp.free)
    N = exp.n_poses
    for k, sl in enumerate(pose_chunks(N, exp.rows_per_pose, chunk_rows)):
        sub = exp.subset(np.arange(sl.start, sl.stop))
        Jn, J, X = columns(sub, row_scale(exp, (sl.stop - sl.start) * exp.rows_per_pose, L))
        R = fold(R, np.hstack([Jn, J, X]))
        rows += J.shape[0]
        if progress is not None and N > 20_000 and k % 8 == 0:
            progress(f"{what}: {sl.stop:,} of {N:,} poses")
    if R is None:
        R = np.zeros((0, m + p))
    return Factor(R, m, p, rows, col, ncol, L)


def robot_columns(exp, extra=None, also=()):
    """The chunk function for the plain first-order factor: the method's Jacobian, scaled;
    `extra(sub, obs, rows_scale)` may add columns (the complete model's error twists), and
    `also` names parameters (known ones) whose scaled columns follow those, from the same walk."""
    L, col, ncol = scales(exp)
    also = tuple(also)
    acol = unit_scales([exp.model.parameter(nm) for nm in also], L)
    p = len(exp.free)

    def columns(sub, row):
        obs = sub.simulate()
        MJ = sub.jacobian(obs, names=sub.names + also)
        X = np.zeros((MJ.rows, 0)) if extra is None else extra(sub, obs, row)
        J = MJ.robot * row[:, None]
        if also:
            X = np.hstack([X, J[:, p:] * acol[None, :]])
        return MJ.unknowns * row[:, None] * ncol[None, :], J[:, :p] * col[None, :], X

    return columns


def select(F: Factor, exp, columns: list[int]) -> Factor:
    """The factor of another experiment on the same poses whose free columns are `columns` of
    F's non-unknown columns (for the known parameters' if-unknown rows: no second pass)."""
    L, col, ncol = scales(exp)
    R = F.R[:, np.r_[np.arange(F.m), F.m + np.asarray(columns, dtype=int)]]
    return Factor(R, F.m, len(columns), F.rows, col, ncol, L)


def rank_tolerance(s: np.ndarray) -> float:
    return RTOL * (float(s[0]) if s.size else 0.0)


__all__ = ["CHUNK_ROWS", "Factor", "accumulate", "fold", "pose_chunks", "rank_tolerance", "robot_columns",
           "row_scale", "scales", "select", "triangular"]
