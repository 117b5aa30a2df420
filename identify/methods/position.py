"""`position`: a 3-D point is measured (laser tracker, CMM, theodolites), 3 rows per pose.

`--measure x,y,z` keeps a subset of the coordinates (partial pose information). The base frame
is known by default; `--base free` adds its 6 parameters, as a tracker in its own frame needs.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import Method, Setup, empty_setup, tool_points, tool_pose
from .pose import random_poses

AXES = "xyz"


class Position(Method):
    name = "position"
    measures = "the tool point's position in the base (or tracker) frame"
    rows_per_pose = 3
    min_poses = 1
    default_poses = 32

    def add_options(self, parser) -> None:
        parser.add_argument("--measure", help="measured coordinates, a subset of x,y,z (default x,y,z)")
        parser.add_argument("--base", choices=["known", "free"], help="base frame known (default) or free "
                            "(6 unknowns, for a tracker in its own frame)")
        parser.add_argument("--rod", type=float, help="probe rod / target offset along the last z axis, m")
        parser.add_argument("--tool", choices=["known", "free"], help="tool point known (default) or free "
                            "(3 unknowns: the target's position on the flange)")

    def prepare(self, robot, options: dict) -> Setup:
        text = options.get("measure") or "x,y,z"
        coords = [c.strip() for c in str(text).split(",")]
        if not coords or any(c not in AXES for c in coords) or len(set(coords)) != len(coords):
            raise InputError(f"expected a subset of x,y,z, got {text!r}", "--measure")
        if options.get("base") == "free":
            robot = robot.with_families("base")
        if options.get("rod"):
            from .fixed_point import with_rod

            robot = with_rod(robot, float(options["rod"]))
        if options.get("tool") == "free":
            robot = robot.with_families("tool")
        rows = tuple(AXES.index(c) for c in coords)
        setup = empty_setup(self, robot, options={"rows": rows})
        if options.get("base") == "free":
            setup.notes.append("The base frame is free: 6 base parameters join the unknowns.")
        return setup

    def make_poses(self, setup: Setup, count: int, rng) -> Setup:
        return self.with_poses(setup, random_poses(setup.robot, count, rng))

    def residual(self, setup: Setup, values, nuisance):
        p, _ = tool_pose(setup.robot, setup.Q, values, setup.rod)
        ref = p_nominal(setup) if setup.target is None else setup.target
        return (p - ref)[:, list(setup.options["rows"])].reshape(-1)

    def jacobian(self, setup: Setup, values, nuisance):
        _, Jp, _, _ = tool_points(setup.robot, setup.Q, values, setup.rod)
        J = Jp[:, list(setup.options["rows"]), :]
        return J.reshape(-1, J.shape[2]), np.zeros((J.shape[0] * J.shape[1], 0)), np.ones(J.shape[0] * J.shape[1], bool)


def p_nominal(setup: Setup) -> np.ndarray:
    """Simulated data: the nominal model's tool points (what a perfect robot would measure)."""
    p, _ = tool_pose(setup.robot, setup.Q, setup.robot.values, setup.rod)
    return p
