"""`multi-point`: several unknown points, each touched by the tip several times."""
from __future__ import annotations

from .base import Setup, parse_vector
from .fixed_point import NOTES_POINT, NOTES_ROD, PointContact

NOTES_POINTS = (NOTES_POINT, (0.5, 0.3, -0.2))  # the notes' two points, metres


class MultiPoint(PointContact):
    name = "multi-point"
    min_poses = 2
    needs_columns = ("group",)

    def add_options(self, parser) -> None:
        parser.add_argument("--points", help="the points as x,y,z;x,y,z;... in metres "
                            "(default 0.6,-0.4,0.3;0.5,0.3,-0.2)")
        parser.add_argument("--rod", type=float, help="probe rod length along the last z axis, m (default 0.1)")

    def prepare(self, robot, options: dict) -> Setup:
        pts = NOTES_POINTS
        if options.get("points"):
            pts = [parse_vector(t, "--points") for t in str(options["points"]).split(";")]
        rod = NOTES_ROD if options.get("rod") is None else float(options["rod"])
        return self._build(robot, pts, [rod], fix_rod=True)
