"""`multi-rod`: rods of known, different lengths touch the same unknown point.

The known difference of the rod lengths fixes the scale, so no length has to be fixed.
"""
from __future__ import annotations

from ..errors import InputError
from .base import Setup, parse_vector
from .fixed_point import NOTES_POINT, PointContact

NOTES_RODS = (0.1, 0.07)  # the notes' two rods, metres


class MultiRod(PointContact):
    name = "multi-rod"
    min_poses = 2
    needs_columns = ("rod",)
    default_poses = 64  # the notes' 32 angle sets per rod

    def add_options(self, parser) -> None:
        parser.add_argument("--point", help="the touched point x,y,z in metres (default 0.6,-0.4,0.3)")
        parser.add_argument("--rods", help="known rod lengths, comma-separated, m (default 0.1,0.07)")

    def prepare(self, robot, options: dict) -> Setup:
        point = parse_vector(options["point"], "--point") if options.get("point") else NOTES_POINT
        rods = NOTES_RODS
        if options.get("rods"):
            text = str(options["rods"])
            rods = parse_vector(text, "--rods", n=len(text.split(",")))
        if len(rods) < 2 or len(set(rods)) != len(rods) or min(rods) < 0:
            raise InputError("give at least two different, non-negative rod lengths", "--rods")
        return self._build(robot, [point], list(rods), fix_rod=False)
