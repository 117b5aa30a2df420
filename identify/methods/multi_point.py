"""`multi-point`: several unknown points, each touched by the tip several times."""
from __future__ import annotations

from dataclasses import dataclass

from .contact import NOTES_POINT, NOTES_ROD, PointContact
from .options import Options, length, option, points

NOTES_POINTS = (NOTES_POINT, (0.5, 0.3, -0.2))  # the reference tables' two points, metres


@dataclass(frozen=True)
class MultiPointOptions(Options):
    points: tuple | None = option(help="the touched points as x,y,z;x,y,z;... in metres (default: the robot's, "
                                  "else 0.6,-0.4,0.3;0.5,0.3,-0.2)", parse=points, metavar="X,Y,Z;...")
    rod: float | None = option(help=f"probe rod length along the last z axis, m (default {NOTES_ROD}); "
                               "known: it is the length reference", parse=length, metavar="M")


class MultiPoint(PointContact):
    name = "multi-point"
    Options = MultiPointOptions
    min_poses = 2
    pose_columns = ("group",)

    def contacts(self, robot, options):
        pts = options.points or robot.defaults.get("points") or NOTES_POINTS
        rod = NOTES_ROD if options.rod is None else options.rod
        return [tuple(p) for p in pts], [rod], True
