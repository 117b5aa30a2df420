"""`pose`: the full tool pose is measured, 6 rows per pose: the position error, then the
rotation error log(R·R_measuredᵀ) as a rotation vector in the base frame."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..kinematics import fk, random_configurations
from ..model import Family, Unit
from ..model.rotations import left_jacobian_inverse, rotation_log
from .base import Method, MethodModel
from .observations import Poses
from .options import Frame, Options, frame, option


@dataclass(frozen=True)
class PoseOptions(Options):
    base: Frame | None = option(help="base (measuring) frame known (default) or free: 6 unknowns", parse=frame,
                              metavar="known|free")


def free_poses(exp, count: int, rng):
    """Uniform random joint values within the limits (free-space methods need nothing else)."""
    return random_configurations(exp.model, count, rng), np.zeros(count, dtype=int), np.zeros(count)


class Pose(Method):
    name = "pose"
    measures = "the tool frame's full pose (position and orientation)"
    observes = Poses
    Options = PoseOptions
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        if robot.tool_rpy is None:  # a pose needs a tool frame, not just a point
            robot = replace(robot, tool_rpy=(0.0, 0.0, 0.0))
        notes = ()
        if options.base is Frame.FREE:
            robot = robot.with_families(Family.BASE)
            notes = ("The base frame is free: its 6 parameters (base_x .. base_yaw) join the unknowns.",)
        return MethodModel(robot, settings={"base": (options.base or Frame.KNOWN).value}, notes=notes)

    def environment(self, exp):
        """A free base is the measuring system's frame."""
        if exp.settings["base"] != "free":
            return set()
        return {p.name for p in exp.model.active_parameters if p.family is Family.BASE}

    def row_units(self, exp):
        return (Unit.LENGTH,) * 3 + (Unit.ANGLE,) * 3

    def make_poses(self, exp, count: int, rng):
        return free_poses(exp, count, rng)

    def simulate(self, exp, values, unknowns):
        return Poses(fk(exp.model, exp.Q, values))

    def residual(self, exp, obs, values, unknowns):
        T = fk(exp.model, exp.Q, values)
        rot = rotation_log(T[:, :3, :3] @ np.swapaxes(obs.T[:, :3, :3], 1, 2))
        return np.concatenate([T[:, :3, 3] - obs.T[:, :3, 3], rot], axis=1).reshape(-1)

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        # d log(R·R0ᵀ) = J_l⁻¹(log(R·R0ᵀ))·ω: exact also away from zero residual.
        R = np.stack(walk.axes, axis=2)
        Jl = left_jacobian_inverse(rotation_log(R @ np.swapaxes(obs.T[:, :3, :3], 1, 2)))
        J = np.concatenate([Jp, Jl @ Jr], axis=1)
        return J.reshape(6 * J.shape[0], -1)
