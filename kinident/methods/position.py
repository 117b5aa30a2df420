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
from .options import Frame, Options, frame, length, option
from .pose import free_poses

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
    base: Frame | None = option(help="base (tracker) frame known (default) or free: 6 unknowns", parse=frame,
                              metavar="known|free")
    tool: Frame | None = option(help="tool point known (default) or free: 3 unknowns, the target on the flange",
                              parse=frame, metavar="known|free")
    rod: float | None = option(help="target offset along the last z axis, m (added to d_n, which stays free)",
                               parse=length, metavar="M")


class Position(Method):
    name = "position"
    measures = "the tool point's position in the base (or tracker) frame"
    observes = Points
    Options = PositionOptions
    rotation_rows = False
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        notes = []
        if options.base is Frame.FREE:
            robot = robot.with_families(Family.BASE)
            notes.append("The base frame is free: its 6 parameters (base_x .. base_yaw) join the unknowns.")
        if options.rod:
            robot = with_rod(robot, options.rod)
        if options.tool is Frame.FREE:
            robot = robot.with_families(Family.TOOL)
        settings = {"measure": list(options.measure or AXES), "base": (options.base or Frame.KNOWN).value,
                    "tool": (options.tool or Frame.KNOWN).value, "rod": options.rod or 0.0}
        xyz = ", ".join(f"{v:g}" for v in robot.tool_xyz)
        where = f"the tool point ({xyz}) m in the last frame" if any(robot.tool_xyz) else "the last frame's origin"
        if options.rod:
            where += f", with the offset {options.rod:g} m along the last joint axis (--rod)"
        settings["tip"] = where + (" — free: the marker is fitted (--tool free)" if options.tool is Frame.FREE else "")
        return MethodModel(robot, settings=settings, notes=tuple(notes))

    def environment(self, exp):
        """A free base is the tracker's frame, a free tool the marker on the flange."""
        free = {f for f, key in ((Family.BASE, "base"), (Family.TOOL, "tool")) if exp.settings[key] == "free"}
        return {p.name for p in exp.model.active_parameters if p.family in free}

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
        rows = self._rows(exp)
        J = Jp if rows == [0, 1, 2] else Jp[:, rows, :]  # x, y, z: Jp itself, not a copy
        return J.reshape(J.shape[0] * J.shape[1], -1)
