"""Exact redundancy of the parameterisation: the ● parameters that are the same motion described
twice, not weak ones.

A ● parameter is dependent at first order only: its first-order relation leaves a residual
that grows like ε². When the finite-move check still cannot add it even alone (estimated.py),
another set of values reproduces its finite move exactly at the experiment's poses. Two cases
differ for the user:

- The absorbing refit changes the robot only where this method cannot look: it moves the
  method's unknowns (the touched point, the plane) or a common scale of the lengths (the PUMA
  one-point wrist: α5 is absorbed by D5 and a scale the rod pins at first order only). The
  robot differs; this method cannot tell. The parameter stays ●.
- The absorbing refit moves robot and setup parameters only, and the measured tool point (and
  the tool rotation, for a method that measures it) is the same at every configuration, not
  only at the experiment's poses. Then the parameterisation describes one motion twice (URDF
  placements: a turn θ1 about joint 1 is yaw2 with x2 and y2 turned; with the base free, it is
  base_yaw). The row becomes ◎ with the cause REDUNDANT: no poses and no method separate it.

"Every configuration" is checked at CHECK_POSES random configurations within the joint limits
(passive joints at 0, every rod the experiment uses): a dependency that holds at the
experiment's poses only (a joint that does not move there) leaves there a residual of the
order of the move (≥ 1e-6 of L for the smallest move), far above the tolerance.
"""
from __future__ import annotations

import numpy as np

from ..kinematics import random_configurations, tool_pose
from .finite import FLOOR, GAP
from .status import FiniteMoves

CHECK_POSES = 64
SEED = 20261221  # a fixed generator: the same input gives the same statuses
# Per coordinate RMS, in units of the reach L (lengths) and in radians (rotations): the
# finite-move checks' own line between "exact" and "clearly not" (finite.py: GAP·FLOOR).
TOLERANCE = GAP * FLOOR


def described_twice(exp, est, weak) -> dict[str, str]:
    """{● parameter: the parameter whose absorbed move shows it} for the `weak` (●) parameters of
    `est` (an EstimatedSet) that are the same motion described twice (module docstring): one
    absorbed even alone (itself), or one kept instead of a ◎/○ partner whose move it absorbs
    exactly (the partner, ties.py)."""
    if est is None:
        return {}
    unknowns = {p.name for p in exp.unknowns}
    shown = {w: (w, v) for w, v in est.weak_alone.items()}
    shown.update({s.kept: (s.dropped, s.dropped_verdict) for s in est.swaps if s.kept in weak})
    cands = {w: (by, v) for w, (by, v) in shown.items()
             if v.verdict is FiniteMoves.ABSORBED and v.solution and not v.scale
             and not unknowns.intersection(v.absorbed_by) and (by == w or w in v.absorbed_by)}
    if not cands:
        return {}
    model = exp.model
    Q = random_configurations(model, CHECK_POSES, np.random.default_rng(SEED))
    Q[:, list(model.passive_joints)] = 0.0
    rods = np.unique(np.asarray(exp.rod, dtype=float)) if len(exp.rod) else np.zeros(1)
    Q = np.tile(Q, (len(rods), 1))
    rod = np.repeat(rods, CHECK_POSES)
    rotation = _rotation(exp)
    p0, R0 = tool_pose(model, Q, model.values, rod)
    out = {}
    for w, (by, v) in cands.items():
        p, R = tool_pose(model, Q, np.asarray(v.solution[0], dtype=float), rod)
        err = np.sqrt(np.mean(((p - p0) / model.reach) ** 2))
        if rotation:
            err = max(err, np.sqrt(np.mean(_angles(R0, R) ** 2)))
        if err <= TOLERANCE:
            out[w] = by
    return out


def _rotation(exp) -> bool:
    """Does the method measure the tool's rotation (the pose method)?"""
    from ..methods import Poses

    return exp.method.observes is Poses


def _angles(axes0: list, axes: list) -> np.ndarray:
    """Rotation vector (rad, (N, 3)) taking the tool axes `axes0` (x, y, z columns, each (N, 3))
    to `axes`: ½ Σ a0 × a, exact to second order in the angle, which is all a test at 1e-10 needs."""
    return 0.5 * sum(np.cross(a0, a) for a0, a in zip(axes0, axes))


__all__ = ["CHECK_POSES", "TOLERANCE", "described_twice"]
