#!/usr/bin/env python3
"""Regenerate the committed example reports: `python reports/generate.py` (from anywhere).

`tests/test_reports.py` runs the same list into a temporary folder and fails if a committed
report differs, so a change in the analysis cannot leave these stale.
"""
from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

# file name -> command-line arguments of `identify analyze`
REPORTS = {
    "puma560-fixed-point.md": ["puma560", "--method", "fixed-point"],
    "puma560-multi-point.md": ["puma560", "--method", "multi-point"],
    "puma560-multi-point-few-poses.md": ["puma560", "--method", "multi-point", "--poses", "6"],
    "puma560-multi-rod.md": ["puma560", "--method", "multi-rod"],
    "puma560-closed-loop.md": ["puma560", "--method", "closed-loop"],
    "puma560-closed-loop-no-handle.md": ["puma560", "--method", "closed-loop", "--handle", "0"],
    "puma560-position.md": ["puma560", "--method", "position", "--rod", "0.1"],
    "puma560-pose.md": ["puma560", "--method", "pose"],
    "ur5-position.md": ["ur5", "--method", "position", "--rod", "0.1"],
    "ur5-position-hayati.md": ["ur5", "--method", "position", "--rod", "0.1", "--convention", "hayati"],
    "fourbar-closed-loop.md": ["fourbar", "--method", "closed-loop"],
    # Real poses: the 1,000 grid poses of the UR5 laser-tracker data set (identify/data), with
    # the tracker's frame (base) and the reflector's position on the flange (tool) free.
    "ur5-lasertracker-grid.md": ["ur5", "--method", "position", "--base", "free", "--tool", "free",
                                 "--poses-file", "{folder}/ur5-lasertracker-grid-poses.csv"],
}
UR5_POSES = "ur5-lasertracker-grid-poses.csv"


def generate(folder: Path) -> list[Path]:
    from identify.cli import main

    from identify.data import ur5_lasertracker
    from identify.poses.files import poses_csv

    poses = folder / UR5_POSES
    poses.write_text(poses_csv(ur5_lasertracker("grid")["Q"]))
    out = [poses]
    for name, args in REPORTS.items():
        path = folder / name
        args = [a.replace("{folder}", str(folder)) for a in args]
        code = main(["analyze", *args, "--output", str(path)])
        if code != 0:
            raise SystemExit(f"identify analyze {' '.join(args)} failed with exit {code}")
        out.append(path)
    return out


if __name__ == "__main__":
    for p in generate(HERE):
        print(p.relative_to(HERE.parent))
