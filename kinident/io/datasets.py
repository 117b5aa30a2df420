"""Public measurement data sets, read from wherever the user keeps them, as examples of the
column mapping (data_map.py) that reads any instrument's CSV.

No data ships with the package. The UR5 laser-tracker set (Jacobi 2025, MIT licence) comes
from https://github.com/pauljac7700/serial_robots_datasets (folder UR5); see the README. Its
experiment file is docs/examples/ur5-tracker.yaml (the same mapping as UR5_TRACKER).
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from .data_map import DataSpec, read_mapped

UR5_FILES = {"grid": "3D_UR5_uncalibrated_grid_cleaned.csv", "random": "3D_UR5_uncalibrated_random_cleaned.csv"}
UR5_TOOL = (0.0, 0.0, 0.031)  # m: the SMR's position in the flange frame (the set's notes)
# Joints in degrees; the measured point is the target plus the tracker's difference, in mm.
UR5_TRACKER = DataSpec(joints=tuple(f"joint_{i}" for i in range(1, 7)),
                       position=("x_t + x_dif", "y_t + y_dif", "z_t + z_dif"),
                       units={"joints": "deg", "position": "mm"}, where="ur5_lasertracker")


def ur5_lasertracker_file(folder, which: str = "grid") -> Path:
    """The path of the grid (1,000 poses) or random (20 poses) file inside `folder`."""
    if which not in UR5_FILES:
        raise ValueError(f"which must be one of {sorted(UR5_FILES)}")
    return Path(folder) / UR5_FILES[which]


def ur5_lasertracker(path) -> dict[str, np.ndarray]:
    """One file of the UR5 laser-tracker set, in SI, read through UR5_TRACKER.

    Returns Q (N, 6) joint readings in radians, `target` (N, 3) the commanded positions (the
    nominal FK with the tool at UR5_TOOL) and `measured` (N, 3) = target + dif, metres.
    """
    def xyz(spec):
        Q, cols, _ = read_mapped(spec.with_file(path), 6, measured=("x", "y", "z"), revolute=tuple(range(6)))
        return Q, np.stack([cols[c] for c in "xyz"], axis=1)

    Q, measured = xyz(UR5_TRACKER)
    _, target = xyz(replace(UR5_TRACKER, position=("x_t", "y_t", "z_t")))
    return {"Q": Q, "target": target, "measured": measured}


__all__ = ["UR5_FILES", "UR5_TOOL", "UR5_TRACKER", "ur5_lasertracker", "ur5_lasertracker_file"]
