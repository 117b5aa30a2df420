"""Scaled identification Jacobian, its SVD, numerical rank and the incremental rank of the reference tables
(docs/reference-tables.md).

Column scaling: the one rule, `Unit.scale` (kinident/model/parameters.py): lengths in units of
the reach L, angles as arcs of radius L, gains as they are, compliances in units of 1/L; rows
divided likewise (length rows by L). Every entry is dimensionless, so a file in mm and one in
m give the same scaled matrix.

Rank tolerance. A singular value counts if σ > RTOL·σ_max with RTOL = 1e-8. Structural
dependencies leave σ at rounding level (~√M·eps·σ_max ≈ 1e-14 for M = 10⁴ rows); a ratio of
1e-8 would turn 1 µm of noise into 100 m (or rad) of parameter error, unidentifiable in any
practical sense. Anything below counts as rank-deficient.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.parameters import unit_scales

RTOL = 1e-8


@dataclass
class Scaled:
    """The reduced, scaled Jacobian and what it takes to go back to SI."""

    J: np.ndarray  # (M, p) robot columns, nuisance projected out, scaled
    J_full: np.ndarray  # (M, p + m) robot and nuisance columns, scaled (not projected)
    Qn: np.ndarray  # (M, r_n) orthonormal basis of the nuisance columns
    col_scale: np.ndarray  # (p,) SI parameter = scaled parameter · col_scale
    nuis_scale: np.ndarray  # (m,)
    row_scale: np.ndarray  # (M,) scaled residual = residual · row_scale
    L: float


def scale_and_reduce(exp, obs=None, values=None, unknowns=None) -> Scaled:
    """The experiment's Jacobian at `values` (default nominal, on the data a nominal robot
    gives), scaled by the reach L, with the method's unknowns projected out."""
    obs = exp.simulate() if obs is None else obs
    MJ = exp.jacobian(obs, values, unknowns)
    L = exp.model.reach
    row = MJ.row_scale(L)
    col, ncol = unit_scales(exp.free, L), unit_scales(exp.unknowns, L)
    Js = MJ.robot * row[:, None] * col[None, :]
    Jns = MJ.unknowns * row[:, None] * ncol[None, :]
    Qn = orthonormal_basis(Jns)
    Jred = Js - Qn @ (Qn.T @ Js) if Qn.shape[1] else Js
    return Scaled(Jred, np.hstack([Js, Jns]), Qn, col, ncol, row, L)


def orthonormal_basis(A: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the column space of A (rank by RTOL)."""
    if A.shape[1] == 0:
        return A
    U, s, _ = np.linalg.svd(A, full_matrices=False)
    r = int(np.sum(s > RTOL * s[0])) if s.size and s[0] > 0 else 0
    return U[:, :r]


def triangular_factor(J: np.ndarray) -> np.ndarray:
    """R of J = QR: (p, p), same singular values and column dependencies as J, at p² size."""
    if J.shape[0] >= J.shape[1]:
        return np.linalg.qr(J, mode="r")
    return J


def singular_values(R: np.ndarray) -> np.ndarray:
    return np.linalg.svd(R, compute_uv=False) if R.size else np.zeros(0)


def numerical_rank(s: np.ndarray, ref: float | None = None) -> int:
    ref = (s[0] if s.size else 0.0) if ref is None else ref
    return int(np.sum(s > RTOL * ref)) if ref > 0 else 0


def incremental_rank(R: np.ndarray, order: list[int], ref: float) -> tuple[list[int], list[int]]:
    """Rank after adding each column in `order`; also the columns that raised it (the base set).

    Uses the tolerance RTOL relative to `ref` (σ_max of the whole matrix), so every prefix is
    judged on the same scale as the full rank.
    """
    ranks, base = [], []
    for k in range(len(order)):
        cols = order[: k + 1]
        s = singular_values(R[:, cols])
        r = numerical_rank(s, ref)
        if r > (ranks[-1] if ranks else 0):
            base.append(order[k])
        ranks.append(r)
    return ranks, base


def relation(R: np.ndarray, k: int, base: list[int]) -> np.ndarray:
    """Coefficients b (scaled units) with column k ≈ Σ b_j column j over the base columns."""
    if not base:
        return np.zeros(0)
    b, *_ = np.linalg.lstsq(R[:, base], R[:, k], rcond=None)
    return b
