"""Loaders for public measurement data sets, read from wherever the user keeps them.

No data ships with the package. The UR5 laser-tracker set (Jacobi 2025, MIT licence) comes
from https://github.com/pauljac7700/serial_robots_datasets (folder UR5); see the README.
"""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..errors import InputError

UR5_FILES = {"grid": "3D_UR5_uncalibrated_grid_cleaned.csv", "random": "3D_UR5_uncalibrated_random_cleaned.csv"}
UR5_TOOL = (0.0, 0.0, 0.031)  # m: the SMR's position in the flange frame (the set's notes)
_UR5_COLUMNS = [f"joint_{i}" for i in range(1, 7)] + ["x_t", "y_t", "z_t", "x_dif", "y_dif", "z_dif"]


def ur5_lasertracker_file(folder, which: str = "grid") -> Path:
    """The path of the grid (1,000 poses) or random (20 poses) file inside `folder`."""
    if which not in UR5_FILES:
        raise ValueError(f"which must be one of {sorted(UR5_FILES)}")
    return Path(folder) / UR5_FILES[which]


def ur5_lasertracker(path) -> dict[str, np.ndarray]:
    """One file of the UR5 laser-tracker set, in SI.

    Returns Q (N, 6) joint readings in radians, `target` (N, 3) the commanded positions (the
    nominal FK with the tool at UR5_TOOL) and `measured` (N, 3) = target + dif, metres.
    """
    label = str(path)
    try:
        with open(path, newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read ({getattr(exc, 'strerror', None) or exc})", label) from None
    if not rows or any(c not in rows[0] for c in _UR5_COLUMNS):
        raise InputError(f"not a UR5 laser-tracker file (needs columns {', '.join(_UR5_COLUMNS)})", label)
    try:
        data = np.array([[float(r[c]) for c in _UR5_COLUMNS] for r in rows])
    except (TypeError, ValueError):
        raise InputError("a value is not a number", label) from None
    Q = np.radians(data[:, :6])
    target = 1e-3 * data[:, 6:9]
    return {"Q": Q, "target": target, "measured": target + 1e-3 * data[:, 9:12]}


__all__ = ["UR5_FILES", "UR5_TOOL", "ur5_lasertracker", "ur5_lasertracker_file"]
