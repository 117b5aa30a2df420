"""Settings a joint-readings experiment needs, chosen by the truth on the nominal arm (and passed
to `identify` as options, so the tool derives nothing): a touched point, a plane, a hinge
placement. Each is chosen among random candidates by how often the truth's IK reaches it from
random starts within the limits, so that the poses spread over the arm's redundancy.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from . import ik
from .methods import loop_closure, loop_frame

CANDIDATES = 6  # candidate settings tried
ATTEMPTS = 24  # IK starts per candidate
MIN_RATE = 0.1  # a hinge placement is searched further until its loop closes this often from random starts


def _rate(f, arm, rng, active=None) -> float:
    Q, err = ik.newton(f, arm.random_q(ATTEMPTS, rng), active)
    return float(np.mean((err < ik.TOL) & ik.within(Q, arm.limits)))


def choose_point(arm, rng: np.random.Generator, rods=(0.1,), avoid=None) -> np.ndarray:
    """A point the tip reaches with every rod in `rods` from most random starts (at least
    0.25 m from `avoid`, for a second point)."""
    cand = arm.tip(arm.random_q(400, rng), rods[0])
    dist = np.linalg.norm(cand, axis=1)
    lo, hi = np.quantile(dist, [0.35, 0.65])  # mid-reach tips: reachable in many orientations
    cand = cand[(dist > lo) & (dist < hi)][:CANDIDATES]
    if avoid is not None and np.any(np.linalg.norm(cand - avoid, axis=1) > 0.25):
        cand = cand[np.linalg.norm(cand - avoid, axis=1) > 0.25]
    best, best_rate = None, -1.0
    for P in cand:
        rate = min(_rate(contact_residual(arm, rods[0], np.full(ATTEMPTS, r), np.tile(P, (ATTEMPTS, 1))), arm, rng)
                   for r in rods)
        if rate > best_rate:
            best, best_rate = P, rate
    return best


def contact_residual(arm, r0: float, rods: np.ndarray, targets: np.ndarray):
    """f(Q, idx): tip (first rod r0 on d_n, pose k's rod rods[k] along the tool z) − target."""
    return lambda Q, idx: arm.tip(Q, r0, rods[idx] - r0) - targets[idx]


def choose_plane(arm, rng: np.random.Generator, rod: float, tilt_deg: float = 30.0) -> tuple:
    """A plane (nx, ny, nz, h) through the median tip, its normal tilted from the base z axis by
    up to `tilt_deg` in a random direction."""
    tips = arm.tip(arm.random_q(2000, rng), rod)
    t = np.radians(rng.uniform(0, tilt_deg))
    phi = rng.uniform(0, 2 * np.pi)
    n = np.array([np.sin(t) * np.cos(phi), np.sin(t) * np.sin(phi), np.cos(t)])
    return (*n.tolist(), float(np.median(tips @ n)))


def placement_at(arm, handle: float, rod: float, Q: np.ndarray) -> tuple[float, float, float, float]:
    """The placement (α0, a0, θ1, d1) that closes the loop at Q (q1 = 0 there), given that the
    hinge axis meets the common normal of axis 1 and itself at the handle's origin (module
    docstring of methods.py; the condition `placement_gap` = 0)."""
    o, u = _handle_axis(arm, handle, rod, Q)
    d1 = -o[2]
    th1 = float(np.arctan2(o[1], -o[0]))
    a0 = float(np.hypot(o[0], o[1]))
    al0 = float(np.arctan2(u[0] * np.sin(th1) + u[1] * np.cos(th1), u[2]))
    return al0, a0, th1, float(d1)


def _handle_axis(arm, handle, rod, Q):
    """The handle's origin o and hinge axis u in frame 1 (after Rz(θ1 + q1)·Tz(d1)) at Q."""
    s = {"placement": (0.0, 0.0, 0.0, 0.0), "rod": rod, "handle": handle, "hinge_alpha": 0.0, "hinge_d": 0.0}
    bare = _without_base(arm)
    M = loop_frame(bare, s, np.atleast_2d(Q) * np.r_[0.0, np.ones(arm.n - 1)])[0]
    return M[:3, 3], M[:3, 2]


def _without_base(arm):
    return dataclasses.replace(arm, base_xyz=np.zeros(3), base_rpy=np.zeros(3))


def placement_gap(arm, handle, rod, Q) -> float:
    o, u = _handle_axis(arm, handle, rod, Q)
    return float(u[0] * o[0] + u[1] * o[1])


def choose_placement(arm, rng: np.random.Generator, handle: float, rod: float) -> tuple[tuple, np.ndarray]:
    """(placement, the configuration q* it closes at): among CANDIDATES random configurations,
    each moved along one joint until `placement_gap` = 0 (bisection), the one whose loop the IK
    closes most often from random starts."""
    if np.any(arm.base_xyz) or np.any(arm.base_rpy):
        raise ValueError("the truth's hinge placement assumes the arm's base frame is its row-1 frame")
    best = (None, None, -1.0)
    for _ in range(CANDIDATES * 4):
        q = arm.random_q(1, rng)[0]
        q[0] = 0.0
        j = int(rng.integers(1, arm.n - 1))
        grid = np.linspace(arm.limits[j, 0], arm.limits[j, 1], 49)
        g = []
        for v in grid:
            q[j] = v
            g.append(placement_gap(arm, handle, rod, q))
        flips = np.flatnonzero(np.sign(g[:-1]) != np.sign(g[1:]))
        if flips.size == 0:
            continue
        lo, hi = grid[flips[0]], grid[flips[0] + 1]
        glo = g[flips[0]]
        for _ in range(60):
            q[j] = 0.5 * (lo + hi)
            gm = placement_gap(arm, handle, rod, q)
            if np.sign(gm) == np.sign(glo):
                lo, glo = q[j], gm
            else:
                hi = q[j]
        pl = placement_at(arm, handle, rod, q)
        s = loop_settings(pl, handle, rod)
        rate = _rate(loop_problem(arm, s, rng, ATTEMPTS), arm, rng)
        if rate > best[2]:
            best = (pl, q.copy(), rate)
        if _ >= CANDIDATES and best[2] >= MIN_RATE:
            break
    if best[0] is None:
        raise RuntimeError("the truth found no hinge placement")
    return best[0], best[1]


def loop_settings(placement, handle: float, rod: float, hinge_alpha: float = 0.0, hinge_d: float = 0.0) -> dict:
    return {"placement": tuple(float(v) for v in placement), "handle": handle, "rod": rod,
            "hinge_alpha": hinge_alpha, "hinge_d": hinge_d}


def loop_problem(arm, s: dict, rng, k: int, eps=None):
    """f(Q, idx) for k loop closures at hinge angles uniform in (−π, π) (as the method's own
    poses), each missing by eps (k, 5) (origin, then the z axis' x and y). From random starts
    the IK finds the closures on every branch of the loop."""
    hinge = rng.uniform(-np.pi, np.pi, k)
    e = np.zeros((k, 6)) if eps is None else np.c_[eps, np.zeros(k)]
    return lambda Q, idx: loop_closure(arm, s, Q, hinge[idx]) - e[idx]


__all__ = ["choose_placement", "choose_plane", "choose_point", "contact_residual", "loop_problem", "loop_settings",
           "placement_at", "placement_gap"]
