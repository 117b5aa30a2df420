"""Checking given poses against their method: do the joint readings meet the method's
constraint on the nominal model?

Poses made by the tool meet it to rounding (IK to 1e-12 m). Real joint readings never meet
the nominal model exactly — the model's errors are what a calibration finds — so a small
mismatch is a warning that gives it in mm (or mrad). A gross one means the poses belong to
another method, point, plane or robot: the analysis would quietly describe a different
experiment, so it is refused naming the file. The thresholds, relative to the robot's reach
L for lengths and absolute for angles (never mixed):

- QUIET = 1e-9·L (a nanometre on a metre-sized arm) and 1e-9 rad: at or below, the readings are
  the nominal model's own (simulated or chosen by `identify poses`): nothing to say.
- GROSS = 0.1·L and 0.1 rad (5.7°): no kinematic model of this robot is that far off — a
  factory PUMA is about 1 cm off at the tip (docs/reference-tables.md), a wrong rod length a
  few cm; poses of another point or method are tens of cm off.

A poses file (what a user measured) is refused beyond GROSS. An array given to the Python API
gets a warning instead: a program may study the equations off the constraint on purpose (the
method contract test does).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError

QUIET = 1e-9  # × L (lengths) or rad
GROSS = 0.1  # × L (lengths) or rad


def mismatch(exp, source: str, length: float, angle: float = 0.0, what: str = "", hint: str = "",
             strict: bool = True) -> list[str]:
    """A warning, nothing, or (`strict`) an InputError for a largest length mismatch `length`
    (m) and angle mismatch `angle` (rad) of the poses from `source` against the constraint."""
    L = exp.model.reach
    if length > GROSS * L or angle > GROSS:
        size = f"{1e3 * length:.4g} mm" + (f" and {1e3 * angle:.4g} mrad" if angle else "")
        text = (f"{what}: off by up to {size} on the nominal model, more than 0.1·L = {100 * L:.4g} mm or 0.1 rad; "
                f"{hint or 'are these poses of another method or robot?'}")
        if strict:
            raise InputError(text, source)
        return [f"{source}: {text}"]
    if length <= QUIET * L and angle <= QUIET:
        return []
    size = f"{1e3 * length:.3g} mm" + (f" and {1e3 * angle:.3g} mrad" if angle > QUIET else "")
    return [f"{source}: {what}: off by up to {size} on the nominal model (real readings never meet it exactly; "
            f"the analysis uses the readings as given)"]


def point_spread(tips: np.ndarray, group: np.ndarray, n_groups: int) -> np.ndarray:
    """(n_groups,) the largest distance of a group's tips from their mean (0 for < 2 tips)."""
    out = np.zeros(n_groups)
    for g in range(n_groups):  # a loop over the few points, not over poses
        P = tips[group == g]
        if P.shape[0] > 1:
            out[g] = float(np.max(np.linalg.norm(P - P.mean(axis=0), axis=1)))
    return out


def plane_fit(tips: np.ndarray) -> tuple[np.ndarray, float, float]:
    """The least-squares plane through the tips: (unit normal, h with n·p = h, largest distance)."""
    c = tips.mean(axis=0)
    if tips.shape[0] < 3:
        return np.array([0.0, 0.0, 1.0]), float(c[2]), 0.0
    _, _, Vt = np.linalg.svd(tips - c, full_matrices=False)
    n = Vt[-1]
    dist = (tips - c) @ n
    return n, float(n @ c), float(np.max(np.abs(dist)))


__all__ = ["GROSS", "QUIET", "mismatch", "plane_fit", "point_spread"]
