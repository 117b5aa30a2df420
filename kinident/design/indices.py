"""Observability indices of a set of poses (docs/observability.md has the sources).

All five are functions of σ, the singular values of the scaled identification Jacobian
restricted to the identifiable (base) parameters after the method's nuisance unknowns are
projected out (the same scaling as `analysis.rank.scale_and_reduce`), with p = len(σ) and
m = the number of poses:

    O1 = (σ1···σp)^(1/p) / √m     Borm & Menq 1991          D-optimality (volume)
    O2 = σmin / σmax              Driels & Pathre 1990      inverse condition number
    O3 = σmin                     Nahvi, Hollerbach & Hayward 1994   E-optimality
    O4 = σmin² / σmax             Nahvi & Hollerbach 1996   noise amplification index
    O5 = 1 / Σ 1/σi               Sun & Hollerbach 2008     A-optimality-like

All are "larger is better" and zero for a rank-deficient set (σmin ≤ RTOL·σmax, as the
analysis counts rank). Selection works with the information matrix S = JᵀJ (σ² = its
eigenvalues), so the helpers below accept eigenvalues too.
"""
from __future__ import annotations

import numpy as np

from ..analysis.doptimal import logdet_pd  # noqa: F401  (one log det for the selection and the analysis)
from ..analysis.rank import RTOL

NAMES = ("O1", "O2", "O3", "O4", "O5")
# What each index is and who proposed it (docs/observability.md has the references).
SOURCES = {
    "O1": "(σ1···σp)^(1/p)/√m: volume, D-optimality (Borm & Menq 1991)",
    "O2": "σmin/σmax: inverse condition number (Driels & Pathre 1990)",
    "O3": "σmin: worst direction, E-optimality (Nahvi, Hollerbach & Hayward 1994)",
    "O4": "σmin²/σmax: noise amplification index (Nahvi & Hollerbach 1996)",
    "O5": "1/Σ(1/σi): A-optimality-like (Sun & Hollerbach 2008)",
}


def observability(sigma, m: int, rtol: float = RTOL) -> dict[str, float]:
    """The five indices from singular values `sigma` (any order) of a set of `m` poses.

    A σ at or below rtol·σmax (the analysis' rank tolerance) counts as zero: the set is then
    rank-deficient on these parameters and every index is 0.
    """
    s = np.sort(np.abs(np.asarray(sigma, dtype=float)))[::-1]
    if s.size == 0 or m < 1:
        return {k: 0.0 for k in NAMES}
    smax, smin = float(s[0]), float(s[-1])
    if not smin > rtol * smax or not np.isfinite(smin):
        return {k: 0.0 for k in NAMES}
    return {
        "O1": float(np.exp(np.mean(np.log(s))) / np.sqrt(m)),
        "O2": smin / smax,
        "O3": smin,
        "O4": smin * smin / smax,
        "O5": float(1.0 / np.sum(1.0 / s)),
    }


def observability_batch(sigma: np.ndarray, m: int, rtol: float = RTOL) -> dict[str, np.ndarray]:
    """`observability` for a stack of singular-value vectors (K, p), any order along p."""
    s = np.sort(np.abs(np.asarray(sigma, dtype=float)), axis=-1)[..., ::-1]
    smax, smin = s[..., 0], s[..., -1]
    ok = smin > rtol * smax
    with np.errstate(divide="ignore", invalid="ignore"):
        out = {
            "O1": np.where(ok, np.exp(np.mean(np.log(np.where(ok[..., None], s, 1.0)), axis=-1)) / np.sqrt(m), 0.0),
            "O2": np.where(ok, smin / smax, 0.0),
            "O3": np.where(ok, smin, 0.0),
            "O4": np.where(ok, smin * smin / smax, 0.0),
            "O5": np.where(ok, 1.0 / np.sum(1.0 / np.where(ok[..., None], s, 1.0), axis=-1), 0.0),
        }
    return out


def criterion_from_eigenvalues(lam: np.ndarray, criterion: str) -> np.ndarray:
    """A monotone transform of index `criterion` from eigenvalues of S = JᵀJ (..., p).

    For a fixed number of poses the ordering is that of the index itself: O1 is replaced by
    log det S (= 2p·log O1 + p·log m), the others are exact. Non-positive eigenvalues give the
    worst value (-inf for O1, 0 otherwise).
    """
    lam = np.asarray(lam, dtype=float)
    lmin = lam.min(axis=-1)
    lmax = lam.max(axis=-1)
    ok = lmin > 0
    safe = np.where(ok[..., None], lam, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        if criterion == "O1":
            return np.where(ok, np.sum(np.log(safe), axis=-1), -np.inf)
        if criterion == "O2":
            return np.where(ok, np.sqrt(lmin / lmax), 0.0)
        if criterion == "O3":
            return np.where(ok, np.sqrt(np.maximum(lmin, 0.0)), 0.0)
        if criterion == "O4":
            return np.where(ok, lmin / np.sqrt(lmax), 0.0)
        if criterion == "O5":
            return np.where(ok, 1.0 / np.sum(1.0 / np.sqrt(safe), axis=-1), 0.0)
    raise ValueError(f"unknown criterion {criterion!r}")


__all__ = ["NAMES", "SOURCES", "observability", "observability_batch", "criterion_from_eigenvalues",
           "logdet_pd"]
