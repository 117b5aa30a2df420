"""`fixed-point`: the tool tip is taught to one unknown point m times (docs/reference-tables.md).

Only joint readings are used. The unknown point is a method unknown; eliminating it by least
squares is the same as the differences r_1 − r_i = (J_1 − J_i)·Δφ (it projects the rows
onto the complement of a common translation), but it does not single out pose 1.
`multi-point` and `multi-rod` are the same equations with more points or several rods
(`contact.py` holds what the three share).
"""
from __future__ import annotations

from dataclasses import dataclass

from .contact import NOTES_ROD, PointContact
from .options import Options, length, option, vector


@dataclass(frozen=True)
class FixedPointOptions(Options):
    point: tuple | None = option(help="the touched point x,y,z in metres (default: the robot file's, else derived "
                                 "from the robot's workspace); unknown to the calibration, it is only used to "
                                 "make poses", parse=vector(3), metavar="X,Y,Z")
    rod: float | None = option(help=f"probe rod length along the last z axis, m (default {NOTES_ROD}); "
                               "known (a known length can fix the scale)", parse=length, metavar="M")


class FixedPoint(PointContact):
    name = "fixed-point"
    Options = FixedPointOptions
    min_poses = 2

    def contacts(self, robot, options):
        point = options.point or robot.defaults.get("point")
        rod = options.rod if options.rod is not None else robot.defaults.get("rod", NOTES_ROD)
        return None if point is None else [tuple(point)], [rod], True
