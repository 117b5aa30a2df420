"""`fixed-point`: the tool tip is taught to one unknown point m times (docs/reference-tables.md).

Only joint readings are used. The unknown point is a method unknown; eliminating it by least
squares is the same as the differences r_1 − r_i = (J_1 − J_i)·Δφ (it projects the rows
onto the complement of a common translation), but it does not single out pose 1.
`multi-point` and `multi-rod` are the same equations with more points or several rods
(`contact.py` holds what the three share).
"""
from __future__ import annotations

from dataclasses import dataclass

from .contact import ROD_HELP, PointContact, rod_of
from .options import Options, length, option, vector


@dataclass(frozen=True)
class FixedPointOptions(Options):
    point: tuple | None = option(help="the touched point x,y,z in metres (default: the robot file's, else derived "
                                 "from the robot's workspace); unknown to the calibration, it is only used to "
                                 "make poses", parse=vector(3), metavar="X,Y,Z")
    rod: float | None = option(help=ROD_HELP, parse=length, metavar="M")


class FixedPoint(PointContact):
    name = "fixed-point"
    Options = FixedPointOptions
    min_poses = 2

    def contacts(self, robot, options):
        point = options.point or robot.defaults.get("point")
        rod, origin = rod_of(options, robot)
        return None if point is None else [tuple(point)], [rod], True, origin
