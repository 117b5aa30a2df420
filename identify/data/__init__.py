"""Data sets shipped with the package (each folder has its own README and LICENSE)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

HERE = Path(__file__).parent
UR5_FILES = {"grid": "3D_UR5_uncalibrated_grid_cleaned.csv", "random": "3D_UR5_uncalibrated_random_cleaned.csv"}
UR5_TOOL = (0.0, 0.0, 0.031)  # m: the SMR's position in the flange frame (NOTES.md)


def ur5_lasertracker(which: str = "grid") -> dict[str, np.ndarray]:
    """The UR5 laser-tracker measurements (Jacobi 2025, MIT licence), in SI.

    Returns Q (N, 6) joint readings in radians, `target` (N, 3) the commanded positions (the
    nominal FK with the tool at UR5_TOOL) and `measured` (N, 3) = target + dif, metres.
    """
    if which not in UR5_FILES:
        raise ValueError(f"which must be one of {sorted(UR5_FILES)}")
    with open(HERE / "ur5-lasertracker" / UR5_FILES[which], newline="") as fh:
        rows = list(csv.DictReader(fh))
    Q = np.radians([[float(r[f"joint_{i}"]) for i in range(1, 7)] for r in rows])
    target = 1e-3 * np.array([[float(r[c]) for c in ("x_t", "y_t", "z_t")] for r in rows])
    dif = 1e-3 * np.array([[float(r[c]) for c in ("x_dif", "y_dif", "z_dif")] for r in rows])
    return {"Q": Q, "target": target, "measured": target + dif}
