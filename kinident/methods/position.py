"""`position`: a 3-D point is measured (laser tracker, CMM, theodolites), 3 rows per pose.

`--measure x,y` keeps a subset of the coordinates (partial pose information). The base frame
is known by default; `--base free` adds its 6 parameters, as a tracker in its own frame needs;
`--tool free` adds the target's 3 coordinates on the flange.
"""
from __future__ import annotations

from dataclasses import dataclass


from ..errors import InputError
from ..kinematics import tool_pose
from ..model import Family, Unit
from .base import Method, MethodModel
from .contact import with_rod
from .observations import Points
from .options import Options, length, option
from .pose import FRAME, free_poses

AXES = "xyz"


def _axes(value, where: str) -> tuple[str, ...]:
    items = value.split(",") if isinstance(value, str) else list(value)
    coords = tuple(str(c).strip() for c in items)
    if not coords or any(c not in AXES for c in coords) or len(set(coords)) != len(coords):
        raise InputError(f"expected a subset of x,y,z, got {value!r}", where)
    return coords


@dataclass(frozen=True)
class PositionOptions(Options):
    measure: tuple | None = option(help="measured coordinates, a subset of x,y,z (default x,y,z)", parse=_axes,
                                   metavar="x,y,z")
    base: str | None = option(help="base (tracker) frame known (default) or free: 6 unknowns", parse=FRAME,
                              metavar="known|free")
    tool: str | None = option(help="tool point known (default) or free: 3 unknowns, the target on the flange",
                              parse=FRAME, metavar="known|free")
    rod: float | None = option(help="target offset along the last z axis, m (added to d_n, which stays free)",
                               parse=length, metavar="M")


class Position(Method):
    name = "position"
    measures = "the tool point's position in the base (or tracker) frame"
    observes = Points
    Options = PositionOptions
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        notes = []
        if options.base == "free":
            robot = robot.with_families(Family.BASE)
            notes.append("The base frame is free: its 6 parameters (base_x .. base_yaw) join the unknowns.")
        if options.rod:
            robot = with_rod(robot, options.rod)
        if options.tool == "free":
            robot = robot.with_families(Family.TOOL)
        settings = {"measure": list(options.measure or AXES), "base": options.base or "known",
                    "tool": options.tool or "known", "rod": options.rod or 0.0}
        return MethodModel(robot, settings=settings, notes=tuple(notes))

    def _rows(self, exp) -> list[int]:
        return [AXES.index(c) for c in exp.settings["measure"]]

    def row_units(self, exp):
        return (Unit.LENGTH,) * len(exp.settings["measure"])

    def make_poses(self, exp, count: int, rng):
        return free_poses(exp, count, rng)

    def simulate(self, exp, values, unknowns):
        return Points(tool_pose(exp.model, exp.Q, values, exp.rod)[0])

    def residual(self, exp, obs, values, unknowns):
        p, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        return (p - obs.xyz)[:, self._rows(exp)].reshape(-1)

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        J = Jp[:, self._rows(exp), :]
        return J.reshape(J.shape[0] * J.shape[1], -1)
