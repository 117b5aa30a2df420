"""`multi-rod`: rods of known, different lengths touch the same unknown point.

The known difference of the rod lengths fixes the scale, so no length has to be fixed.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .contact import PointContact
from .options import Options, lengths, option, vector



@dataclass(frozen=True)
class MultiRodOptions(Options):
    point: tuple | None = option(help="the touched point x,y,z in metres (default: the robot file's, else derived "
                                 "from the robot's workspace)", parse=vector(3), metavar="X,Y,Z")
    rods: tuple | None = option(help="known rod lengths, comma-separated, m (default: the robot file's "
                                "`defaults: rods`; no rods are assumed)", parse=lengths, metavar="L1,L2,...")

    def check(self) -> None:
        if self.rods is not None and (len(self.rods) < 2 or len(set(self.rods)) != len(self.rods)):
            raise InputError("give at least two different rod lengths", "--rods")


class MultiRod(PointContact):
    name = "multi-rod"
    Options = MultiRodOptions
    min_poses = 2
    pose_columns = ("rod",)
    default_poses = 64  # the reference tables' 32 angle sets per rod

    def contacts(self, robot, options):
        point = options.point or robot.defaults.get("point")
        if options.rods:
            rods, origin = options.rods, "--rods"
        elif robot.defaults.get("rods"):
            rods, origin = robot.defaults["rods"], "the robot file"
        else:  # the method is rods of known lengths: they are never assumed
            raise InputError(f"multi-rod needs the known lengths of its rods: give them (e.g. --rods 0.1,0.07), or "
                             f"declare `defaults: rods` in {robot.name}'s robot file", "--rods")
        return None if point is None else [tuple(point)], list(rods), False, origin

    def labels(self, exp, group, rod, at=lambda k: f"row {k + 1}"):
        if rod is not None and np.unique(np.asarray(rod, dtype=float)).size < 2:
            raise InputError("the rod column holds one length only; multi-rod needs at least two different "
                             "rod lengths", "rod")
        return super().labels(exp, group, rod, at)
