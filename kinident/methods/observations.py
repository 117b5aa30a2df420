"""What a method observes: the typed measured data its residual compares the model with.

- `Points`: tool points (N, 3), metres, in the measuring frame (position).
- `Poses`: tool frames (N, 4, 4) (pose).
- `JointReadings`: nothing besides the joint readings (fixed-point, multi-point, multi-rod,
  plane, closed-loop). The experiment's poses, with their `group` and `rod` labels, are the data.

The analysis uses the data a perfect nominal robot would give (`Method.simulate`); calibration
passes the measured data. Nothing else changes between the two.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Points:
    xyz: np.ndarray  # (N, 3)

    def __post_init__(self) -> None:
        xyz = np.asarray(self.xyz, dtype=float)
        if xyz.ndim != 2 or xyz.shape[1] != 3:
            raise ValueError(f"points must have shape (N, 3), got {xyz.shape}")
        object.__setattr__(self, "xyz", xyz)

    def __len__(self) -> int:
        return self.xyz.shape[0]

    def subset(self, rows) -> "Points":
        return Points(self.xyz[rows])


@dataclass(frozen=True, eq=False)
class Poses:
    T: np.ndarray  # (N, 4, 4)

    def __post_init__(self) -> None:
        T = np.asarray(self.T, dtype=float)
        if T.ndim != 3 or T.shape[1:] != (4, 4):
            raise ValueError(f"poses must have shape (N, 4, 4), got {T.shape}")
        object.__setattr__(self, "T", T)

    def __len__(self) -> int:
        return self.T.shape[0]

    def subset(self, rows) -> "Poses":
        return Poses(self.T[rows])


@dataclass(frozen=True, eq=False)
class JointReadings:
    def subset(self, rows) -> "JointReadings":
        return self


Observation = Points | Poses | JointReadings

__all__ = ["JointReadings", "Observation", "Points", "Poses"]
