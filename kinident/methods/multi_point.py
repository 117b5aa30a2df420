"""`multi-point`: several unknown points, each touched by the tip several times."""
from __future__ import annotations

from dataclasses import dataclass

from .contact import ROD_HELP, PointContact, rod_of
from .options import Options, length, option, points


@dataclass(frozen=True)
class MultiPointOptions(Options):
    points: tuple | None = option(help="the touched points as x,y,z;x,y,z;... in metres (default: the robot "
                                  "file's, else two derived from the robot's workspace)", parse=points,
                                  metavar="X,Y,Z;...")
    rod: float | None = option(help=ROD_HELP, parse=length, metavar="M")


class MultiPoint(PointContact):
    name = "multi-point"
    Options = MultiPointOptions
    min_poses = 2
    pose_columns = ("group",)
    point_option = "--points"

    def contacts(self, robot, options):
        pts = options.points or robot.defaults.get("points")
        rod, origin = rod_of(options, robot)
        return None if pts is None else [tuple(p) for p in pts], [rod], True, origin
