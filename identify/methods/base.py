"""The common interface of measurement methods.

A method says what it measures (`measures`, `observes`), which options it takes (`Options`, a
frozen dataclass), how it models the robot and which unknowns it adds (`model`: a rod, a hinge
row, an unknown point or plane), how many rows each pose gives and in which units
(`row_units`), its residual e(φ, ν; data) — zero when model and data agree — and the exact
Jacobian of that residual (`jacobian`), and how it makes valid poses on the nominal model
(`make_poses`). Everything the analysis, pose selection and calibration need goes through
these; none of them has method-specific code.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model import Parameter, Robot, Unit
from .observations import JointReadings
from .options import Options


@dataclass(frozen=True, eq=False)
class MethodModel:
    """How a method models an experiment on a robot."""

    robot: Robot  # the method's model: rod added to d_n, hinge row added, families switched on
    unknowns: tuple[Parameter, ...] = ()  # the method's own unknowns (points, plane)
    unknown_values: np.ndarray = field(default_factory=lambda: np.zeros(0))  # their nominal values
    known: dict = field(default_factory=dict)  # parameters the method takes as known (the rod): SI
    computed: tuple[str, ...] = ()  # parameters the method computes (a passive joint's angle)
    settings: dict = field(default_factory=dict)  # the resolved settings (point, rods, plane), SI
    notes: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class MethodJacobian:
    """The Jacobian of a method's residual at some parameter values."""

    robot: np.ndarray  # (M, p): columns of the requested robot parameters
    unknowns: np.ndarray  # (M, m): columns of the method's unknowns
    row_units: tuple[Unit, ...]  # the unit of each row of one pose (pose-major rows)

    @property
    def rows(self) -> int:
        return self.robot.shape[0]

    @property
    def row_is_length(self) -> np.ndarray:
        """(M,) True for rows in metres (the others are angles)."""
        per_pose = np.array([u is Unit.LENGTH for u in self.row_units], dtype=bool)
        return np.tile(per_pose, self.rows // max(len(per_pose), 1))


class Method:
    """Base class. Subclasses set the class attributes and implement the methods below."""

    name: str = ""
    measures: str = ""  # one line: what is measured
    observes: type = JointReadings  # the observation type its residual takes
    Options: type[Options] = Options
    min_poses: int = 1  # below this the equations cannot even be formed meaningfully
    default_poses: int = 32  # the notes' 32 angle sets
    pose_columns: tuple[str, ...] = ()  # extra poses-file columns ("group", "rod")

    def model(self, robot: Robot, options: Options) -> MethodModel:
        """The method's model of the robot, its unknowns, known and computed parameters."""
        raise NotImplementedError

    def row_units(self, exp) -> tuple[Unit, ...]:
        """The units of the rows one pose gives (their number is the rows per pose)."""
        raise NotImplementedError

    def make_poses(self, exp, count: int, rng: np.random.Generator):
        """`count` valid random poses on the nominal model: (Q, group, rod)."""
        raise NotImplementedError

    def simulate(self, exp, values: np.ndarray, unknowns: np.ndarray):
        """The data a robot with these parameter values would give at the experiment's poses."""
        return JointReadings()

    def residual(self, exp, obs, values: np.ndarray, unknowns: np.ndarray) -> np.ndarray:
        """(M,) model minus data, pose-major, at the model parameter values `values`
        (`exp.model.all_parameter_names` order) and the method unknowns `unknowns`."""
        raise NotImplementedError

    def jacobian(self, exp, obs, values: np.ndarray, unknowns: np.ndarray, names) -> MethodJacobian:
        """The exact derivative of `residual` with respect to the robot parameters `names`
        and to the method's unknowns."""
        raise NotImplementedError

    # -- poses-file labels: the group/rod columns as the file holds them ------------------
    def labels(self, exp, group, rod) -> tuple[np.ndarray, np.ndarray]:
        """Internal (group, rod) arrays from the file's or caller's columns (None: absent)."""
        N = exp.Q.shape[0]
        return (np.zeros(N, dtype=int) if group is None else np.asarray(group, dtype=int),
                np.zeros(N) if rod is None else np.asarray(rod, dtype=float))

    def file_labels(self, exp) -> dict[str, np.ndarray]:
        """The group/rod columns a poses file holds for the experiment's poses."""
        return {c: getattr(exp, c) for c in self.pose_columns}


__all__ = ["Method", "MethodJacobian", "MethodModel"]
