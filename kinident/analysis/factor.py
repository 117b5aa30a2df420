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
from scipy.linalg import lapack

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


FOLD_BLOCK = 8  # LAPACK tpqrt's inner block size: measured fastest for 12,000 × 30..60 chunks


def fold(R: np.ndarray | None, block: np.ndarray) -> np.ndarray:
    """The triangular factor of [R; block]. A square R is folded by LAPACK's triangular-
    pentagonal QR (tpqrt: Householder reflections that keep R's zeros, blocked; ~3x faster
    than a QR of the stacked matrix on tall chunks, the same backward stability)."""
    if R is None:
        return triangular(block)
    c = R.shape[1]
    if R.shape[0] != c or block.shape[0] == 0 or c == 0:
        return triangular(np.vstack([R, block]))
    out = lapack.dtpqrt(0, min(FOLD_BLOCK, c), np.asfortranarray(R), np.asfortranarray(block),
                        overwrite_a=1, overwrite_b=1)
    if out[-1] != 0:  # cannot happen for finite input; the plain QR is the safe path
        return triangular(np.vstack([R, block]))
    return np.triu(out[0])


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
    return accumulate_many([(exp, columns)], progress, what, chunk_rows)[0]


def accumulate_many(jobs, progress=None, what: str = "first-order factor", chunk_rows: int = CHUNK_ROWS) -> list[Factor]:
    """`accumulate` for several experiments on the same poses (other conventions of one
    experiment: `jobs` = [(experiment, columns)]) in one pass over the chunks of poses."""
    exp0 = jobs[0][0]
    N, per = exp0.n_poses, max(e.rows_per_pose for e, _ in jobs)
    Rs, rows = [None] * len(jobs), [0] * len(jobs)
    for k, sl in enumerate(pose_chunks(N, per, chunk_rows)):
        at = np.arange(sl.start, sl.stop)
        for i, (exp, columns) in enumerate(jobs):
            sub = exp.subset(at)
            Jn, J, X = columns(sub, row_scale(exp, (sl.stop - sl.start) * exp.rows_per_pose, exp.model.reach))
            Rs[i] = fold(Rs[i], np.hstack([Jn, J, X]))
            rows[i] += J.shape[0]
        if progress is not None and N > 20_000 and k % 8 == 0:
            progress(f"{what}: {sl.stop:,} of {N:,} poses")
    out = []
    for (exp, _), R, M in zip(jobs, Rs, rows):
        L, col, ncol = scales(exp)
        m, p = len(exp.unknowns), len(exp.free)
        out.append(Factor(np.zeros((0, m + p)) if R is None else R, m, p, M, col, ncol, L))
    return out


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


__all__ = ["CHUNK_ROWS", "Factor", "accumulate", "accumulate_many", "fold", "pose_chunks", "rank_tolerance", "robot_columns",
           "row_scale", "scales", "select", "triangular"]
