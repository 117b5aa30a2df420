"""The experiment at nominal-consistent poses: where the calibration decides what it estimates.

What a calibration estimates must come from the structure of the experiment, not from the noise
or the robot's errors. The analysis judges the nominal robot on data it would give itself (zero
residual). For external measurements that is `exp.simulate()` at the data's poses. Joint
readings are the data themselves and do not meet the nominal constraint (by the very errors
calibrated); away from zero residual, exact dependencies look identifiable (the scale of a
loop), and a constraint fitted to the readings carries the errors into the structure (a plane
fitted through the nominal tips is tilted by them, and through that tilt A1 and D2 of a UR arm
touching a horizontal plane look identifiable, with σ of metres). So the readings are carried
onto the nominal constraint (simulate.project, a move of the size of the errors):

- touched points: each at the mean of its nominal tips (a point's place is no structure);
- a plane: the experiment's normal (given, or derived), at the mean height of the nominal tips;
- a door loop: the hinge placement as given (or derived); a closed mechanism: as it is.

Poses the projection cannot carry (it did not converge) are left out; when fewer than
MIN_CARRIED of them are carried, the constraint fitted to the readings is used instead (the
closed-form starts), and the report says so.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..kinematics import tool_pose
from ..methods import JointReadings
from ..methods.contact import PointContact
from ..methods.plane import Plane
from .initial import start
from .simulate import project
from .validation import at_values

MIN_CARRIED = 0.5  # of the data's poses: fewer carried means the data are far from the nominal constraint


def nominal_consistent(exp, obs) -> tuple[object, list[str]]:
    """(the experiment at nominal-consistent poses, notes) for data `obs` at `exp`'s poses."""
    if not isinstance(obs, JointReadings):
        return exp, []
    e, notes = _nominal_constraint(exp, obs), []
    carried = _carry(e)
    if carried is None:
        e0, v0, u0, _ = start(exp, obs)
        carried = _carry(at_values(replace(e0, unknown_values=u0), v0))
        notes.append("the data's poses are far from the nominal constraint: what is estimated is decided on the "
                     "constraint fitted to them")
    if carried is None:
        raise InputError(f"the nominal {exp.model.name} cannot be carried onto its constraint at most of the data's "
                         "poses: are these data of this robot, method and setting?", "--data")
    if carried.n_poses < exp.n_poses:
        notes.append(f"what is estimated is decided at {carried.n_poses} of the {exp.n_poses} poses carried onto "
                     "the nominal constraint")
    return carried, notes


def _nominal_constraint(exp, obs):
    """`exp` with the method's unknowns where the nominal constraint puts them (module docstring)."""
    m = exp.method
    if isinstance(m, PointContact):
        _, _, u0, _ = start(exp, obs)
        return replace(exp, unknown_values=u0)
    if isinstance(m, Plane) and not exp.settings["plane_known"]:
        tips, _ = tool_pose(exp.model, exp.Q, exp.model.values, exp.rod)
        n0 = np.array(exp.settings["plane"][:3])
        h = float(np.mean(tips @ n0))
        return replace(exp, settings={**exp.settings, "plane": [*map(float, n0), h]},
                       unknown_values=np.array([0.0, 0.0, h]))
    return exp


def _carry(e):
    Q, ok = project(e, e.model.values, e.unknown_values, np.zeros(e.n_poses * e.rows_per_pose))
    if ok.sum() < max(e.method.min_poses, MIN_CARRIED * e.n_poses, 1):
        return None
    return replace(e, Q=Q).subset(np.flatnonzero(ok))


__all__ = ["MIN_CARRIED", "nominal_consistent"]
