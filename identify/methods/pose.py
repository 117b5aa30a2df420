"""`pose`: the full tool pose is measured, 6 rows per pose (position, then a small rotation
vector in the base frame)."""
from __future__ import annotations

import numpy as np

from .base import Method, Setup, empty_setup, tool_points, tool_pose


def random_poses(robot, count: int, rng) -> np.ndarray:
    """Uniform random joint values within the limits (free-space methods need nothing else)."""
    from ..poses.ik import random_configurations

    return random_configurations(robot, count, rng)


class Pose(Method):
    name = "pose"
    measures = "the tool frame's full pose (position and orientation)"
    rows_per_pose = 6
    min_poses = 1
    default_poses = 32

    def add_options(self, parser) -> None:
        parser.add_argument("--base", choices=["known", "free"], help="base frame known (default) or free")

    def prepare(self, robot, options: dict) -> Setup:
        if robot.tool_rpy is None:  # a pose needs a tool frame, not just a point
            from dataclasses import replace

            robot = replace(robot, tool_rpy=(0.0, 0.0, 0.0))
        if options.get("base") == "free":
            robot = robot.with_families("base")
        return empty_setup(self, robot)

    def make_poses(self, setup: Setup, count: int, rng) -> Setup:
        return self.with_poses(setup, random_poses(setup.robot, count, rng))

    def _frames(self, setup, values):
        p, Jp, Jr, w = tool_points(setup.robot, setup.Q, values, setup.rod, rotation=True)
        return p, np.stack(w.axes, axis=2), Jp, Jr

    def residual(self, setup: Setup, values, nuisance):
        p, axes = tool_pose(setup.robot, setup.Q, values, setup.rod)
        R = np.stack(axes, axis=2)
        if setup.target is None:
            p0, axes0 = tool_pose(setup.robot, setup.Q, setup.robot.values, setup.rod)
            R0 = np.stack(axes0, axis=2)
        else:
            p0, R0 = setup.target[:, :3, 3], setup.target[:, :3, :3]
        from ..kinematics import rotation_log

        rot = rotation_log(R @ np.swapaxes(R0, 1, 2))
        return np.concatenate([p - p0, rot], axis=1).reshape(-1)

    def jacobian(self, setup: Setup, values, nuisance):
        _, _, Jp, Jr = self._frames(setup, values)
        J = np.concatenate([Jp, Jr], axis=1)
        N = setup.n_poses
        rows_len = np.tile(np.array([True] * 3 + [False] * 3), N)
        return J.reshape(6 * N, -1), np.zeros((6 * N, 0)), rows_len
