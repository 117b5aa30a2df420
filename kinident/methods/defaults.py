"""Defaults that fit the robot: the touched point, the plane and the hinge placement.

A method setting the user does not give comes from the robot file's `defaults:` section
(puma560 declares the reference tables' point (0.6, −0.4, 0.3) m there), else it is derived
here from the robot's sampled workspace, so that every constrained method runs on every robot:

- a point: the tips of CANDIDATES random configurations (reachable by construction) are tried
  with ATTEMPTS IK starts each; the one most starts reach wins (a large self-motion set within
  the joint limits, hence well-spread poses);
- a plane: normals along the principal axes of the sampled tips, offsets at their 30, 50 and
  70 % quantiles along each; the plane whose targets (as `plane` samples them) most IK
  attempts reach wins;
- a hinge placement (closed-loop): from sampled arm configurations, the row-1 placement
  (α0, a0, θ1, d1) that puts the hinge axis on the handle's axis there (see `hinge_placement`);
  the one whose loop most IK attempts close wins.

Everything uses a fixed random stream (DERIVE_SEED), so a derived default is a property of
the robot and does not change with --seed; results are cached per robot.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..kinematics import random_configurations, tool_pose
from ..kinematics.ik import ik_attempts

DERIVE_SEED = 20_240_611
CANDIDATES = 48  # candidate points tried
ATTEMPTS = 32  # IK starts per candidate
SAMPLES = 4000  # configurations sampling the workspace
MIN_RATE = 0.2  # a point must be reached by this share of IK starts (making poses needs ~4 %)
LOOSE_RATE = 0.1  # a plane or a loop: targets spread over it, so fewer starts succeed
SNAP = 0.05  # rad (2.9°): a derived plane normal this close to a base axis is that axis
FLAT = 1e-6  # a principal direction whose spread is below FLAT of the largest is one the tip
             # never leaves (a planar arm's own plane): a plane across it is no constraint


def derived_note(what: str, robot_name: str, option: str, plural: bool = False) -> str:
    """The report's note for a default derived here: "WHAT is derived from ROBOT's workspace:
    neither OPTION nor the robot file gives one"."""
    return (f"{what} {'are' if plural else 'is'} derived from {robot_name}'s workspace: neither {option} nor the "
            f"robot file gives {'them' if plural else 'one'}.")


def _rng() -> np.random.Generator:
    return np.random.default_rng(DERIVE_SEED)


def workspace(model, rod: float = 0.0, rng=None, count: int = SAMPLES) -> np.ndarray:
    """Tips (count, 3) of random configurations within the joint limits."""
    rng = _rng() if rng is None else rng
    Q = random_configurations(model, count, rng)
    p, _ = tool_pose(model, Q, model.values, np.full(count, rod))
    return p


def _best(scores: np.ndarray) -> int:
    """The first of the best (deterministic)."""
    return int(np.argmax(scores))


def _point_rates(model, rods: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
    """CANDIDATES sampled tips (with the first rod) and, for each, the smallest fraction of
    ATTEMPTS IK starts that reach it over the rods (extensions beyond the model's d_n)."""
    rng = _rng()
    tips = np.round(workspace(model, rng=rng, count=CANDIDATES), 3) + 0.0  # tried as they will be printed
    targets = np.tile(np.repeat(tips, ATTEMPTS, axis=0), (len(rods), 1))
    rod = np.repeat(np.asarray(rods, dtype=float), CANDIDATES * ATTEMPTS)
    Q0 = random_configurations(model, targets.shape[0], rng)
    _, ok = ik_attempts(model, targets, None, Q0, rod)
    return tips, ok.reshape(len(rods), CANDIDATES, ATTEMPTS).mean(axis=2).min(axis=0)


@lru_cache(maxsize=64)
def point_for(model, rods: tuple[float, ...] = (0.0,)) -> tuple[float, float, float] | None:
    """A point the tip of `model` (its rod included; `rods`: extensions of it, all of which
    must reach the point) reaches from the most IK starts, or None."""
    tips, rate = _point_rates(model, rods)
    k = _best(rate)
    if rate[k] < MIN_RATE:
        return None
    return tuple(float(v) for v in tips[k])


@lru_cache(maxsize=64)
def points_for(model, count: int = 2) -> tuple[tuple[float, float, float], ...] | None:
    """`count` well-reachable points, the best first, each next one the farthest from those
    before among the points at least half as reachable as the best."""
    tips, rate = _point_rates(model, (0.0,))
    good = np.flatnonzero(rate >= max(0.5 * rate.max(), MIN_RATE))
    if good.size < count:
        return None
    chosen = [int(good[np.argmax(rate[good])])]
    while len(chosen) < count:  # farthest from those chosen: the points should differ
        d = np.min(np.linalg.norm(tips[good][:, None, :] - tips[chosen][None, :, :], axis=2), axis=1)
        chosen.append(int(good[np.argmax(d)]))
    return tuple(tuple(float(v) for v in tips[k]) for k in chosen)


@lru_cache(maxsize=64)
def plane_for(model, targets) -> tuple[float, float, float, float] | None:
    """A well-reachable plane (nx, ny, nz, h) for the tip of `model`; `targets(model, n, h, k,
    rng)` samples the method's target points on a plane."""
    rng = _rng()
    tips = workspace(model, rng=rng)
    c = tips.mean(axis=0)
    _, sv, Vt = np.linalg.svd(tips - c, full_matrices=False)
    planes = []
    for n, spread in zip(Vt, sv):  # largest spread first
        if spread <= FLAT * sv[0]:
            continue
        axis = int(np.argmax(np.abs(n)))
        if np.arccos(min(1.0, abs(n[axis]))) < SNAP:
            n = np.eye(3)[axis]
        n = n * (1.0 if n[np.argmax(np.abs(n))] > 0 else -1.0)
        for q in (0.5, 0.3, 0.7):
            planes.append((*(round(float(v), 6) + 0.0 for v in n), round(float(np.quantile(tips @ n, q)), 3) + 0.0))
    normals = [np.array(pl[:3]) / np.linalg.norm(pl[:3]) for pl in planes]
    k_each = ATTEMPTS * 4
    p_t = np.concatenate([targets(model, n, pl[3], k_each, rng) for n, pl in zip(normals, planes)])
    Q0 = random_configurations(model, p_t.shape[0], rng)
    _, ok = ik_attempts(model, p_t, None, Q0, np.zeros(p_t.shape[0]))  # all planes in one batch
    rates = ok.reshape(len(planes), k_each).mean(axis=1)
    k = _best(rates)
    return planes[k] if rates[k] >= LOOSE_RATE else None


__all__ = ["ATTEMPTS", "CANDIDATES", "DERIVE_SEED", "SAMPLES", "derived_note", "plane_for", "point_for", "points_for", "workspace"]
