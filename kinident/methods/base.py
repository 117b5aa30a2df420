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
from typing import TYPE_CHECKING

import numpy as np

from ..kinematics import tool_points
from ..model import Parameter, Robot, Unit
from ..model.parameters import unit_scales
from .observations import JointReadings, Observation
from .options import Options

if TYPE_CHECKING:  # the experiment holds its method; a method's functions take the experiment
    from .experiment import Experiment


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

    def row_scale(self, L: float) -> np.ndarray:
        """(M,) the factor each row is multiplied by in scaled units: 1 / `Unit.scale` (length
        rows divided by the reach L, angle rows as they are)."""
        per_pose = 1.0 / unit_scales(self.row_units, L)
        return np.tile(per_pose, self.rows // max(len(per_pose), 1))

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
    default_poses: int = 32  # the reference tables' 32 angle sets (docs/reference-tables.md)
    pose_columns: tuple[str, ...] = ()  # extra poses-file columns ("group", "rod")
    rotation_rows: bool = True  # tool_rows reads the rotation columns Jr (False: the point's Jp only)

    def model(self, robot: Robot, options: Options) -> MethodModel:
        """The method's model of the robot, its unknowns, known and computed parameters."""
        raise NotImplementedError

    def row_units(self, exp: Experiment) -> tuple[Unit, ...]:
        """The units of the rows one pose gives (their number is the rows per pose)."""
        raise NotImplementedError

    def make_poses(self, exp: Experiment, count: int, rng: np.random.Generator):
        """`count` valid random poses on the nominal model: (Q, group, rod)."""
        raise NotImplementedError

    def check_poses(self, exp: Experiment, source: str, strict: bool = True) -> list[str]:
        """Given poses (a file or an array, named by `source`) against the method's constraint
        on the nominal model: warnings for a small mismatch, an InputError for a gross one when
        `strict` (`checks.py` has the thresholds). Free-space methods have nothing to check."""
        return []

    def simulate(self, exp: Experiment, values: np.ndarray, unknowns: np.ndarray):
        """The data a robot with these parameter values would give at the experiment's poses."""
        return JointReadings()

    def residual(self, exp: Experiment, obs: Observation, values: np.ndarray, unknowns: np.ndarray) -> np.ndarray:
        """(M,) model minus data, pose-major, at the model parameter values `values`
        (`exp.model.all_parameter_names` order) and the method unknowns `unknowns`."""
        raise NotImplementedError

    def readings(self, exp: Experiment) -> np.ndarray:
        """The joint values the model is evaluated at (the closed loop zeroes its hinge)."""
        return exp.Q

    def tool_rows(self, exp: Experiment, obs: Observation, values, unknowns, Jp: np.ndarray, Jr: np.ndarray,
                  walk) -> np.ndarray:
        """The residual rows (M, q) of any q columns given as derivatives of the measured
        point, Jp (N, 3, q), and of the tool frame's rotation (world angular velocity),
        Jr (N, 3, q), at `values`; `walk` is the kinematic walk at those values. This is how
        every column — a robot parameter, or an error twist of the complete model — enters
        the method's equations."""
        raise NotImplementedError

    def unknown_columns(self, exp: Experiment, obs: Observation, values, unknowns, point: np.ndarray) -> np.ndarray:
        """The residual's derivative (M, m) with respect to the method's own unknowns."""
        return np.zeros((exp.Q.shape[0] * len(self.row_units(exp)), 0))

    def jacobian(self, exp: Experiment, obs: Observation, values: np.ndarray, unknowns: np.ndarray,
                 names) -> MethodJacobian:
        """The exact derivative of `residual` with respect to the robot parameters `names`
        and to the method's unknowns."""
        p, Jp, Jr, w = tool_points(exp.model, self.readings(exp), values, exp.rod, rotation=self.rotation_rows,
                                   names=names)
        rows = self.tool_rows(exp, obs, values, unknowns, Jp, Jr, w)
        return MethodJacobian(rows, self.unknown_columns(exp, obs, values, unknowns, p), self.row_units(exp))

    def tip(self, exp: Experiment) -> str:
        """Where the measured point (or the contact tip) is, in one line: reports state it first."""
        if exp.settings.get("tip"):
            return exp.settings["tip"]
        m = exp.model
        xyz = ", ".join(f"{v:g}" for v in m.tool_xyz)
        if m.tool_rpy is None:
            return f"the tool point ({xyz}) m in the last frame" if any(m.tool_xyz) else "the last frame's origin"
        rpy = ", ".join(f"{np.degrees(v):g}" for v in m.tool_rpy)
        return f"the tool frame at ({xyz}) m, rpy ({rpy})° in the last frame"

    def validation_model(self, exp: Experiment) -> Robot:
        """The method's model with its tool point where the user's robot has its own (a probe rod
        or a door handle taken off again), in the model's parameters: accuracy is judged there, at
        the point the calibrated robot will be used with (the predicted accuracy, the Monte Carlo
        trials); the passive joints of its configurations are at 0."""
        return exp.model

    def at_user_tool(self, exp: Experiment, values: np.ndarray) -> tuple[Robot, np.ndarray]:
        """(validation_model, `values` moved to it): model values (any, e.g. calibrated) with the
        user's tool point in place of the method's."""
        model = self.validation_model(exp)
        return model, np.asarray(values, dtype=float) + (model.values - exp.model.values)

    def environment(self, exp: Experiment) -> set[str]:
        """The model parameters that describe the measurement setup, not the robot (a tracker
        frame, a marker, a door's hinge): a calibration puts no tolerance prior on them."""
        return set()

    def user_robot(self, exp: Experiment, values: np.ndarray) -> Robot:
        """The user's robot (`exp.robot`) carrying the model parameter values `values`
        (`exp.model.all_parameter_names` order): what the method added to the robot is taken
        off again (a rod on d_n), what it switched on (a free base or tool) is kept."""
        added = self.model(exp.robot, exp.options).robot.nominal()  # the method's model before --fix
        own = exp.robot.nominal()
        out = {nm: float(v) - (added[nm] - own[nm])
               for nm, v in zip(exp.model.all_parameter_names, values) if nm in own}
        return exp.robot.with_values(out)

    # -- poses-file labels: the group/rod columns as the file holds them ------------------
    def labels(self, exp: Experiment, group, rod, at=lambda k: f"row {k + 1}") -> tuple[np.ndarray, np.ndarray]:
        """Internal (group, rod) arrays from the file's or caller's columns (None: absent);
        `at(k)` names pose k in error messages."""
        N = exp.Q.shape[0]
        return (np.zeros(N, dtype=int) if group is None else np.asarray(group, dtype=int),
                np.zeros(N) if rod is None else np.asarray(rod, dtype=float))

    def file_labels(self, exp: Experiment) -> dict[str, np.ndarray]:
        """The group/rod columns a poses file holds for the experiment's poses."""
        return {c: getattr(exp, c) for c in self.pose_columns}


__all__ = ["Method", "MethodJacobian", "MethodModel"]
