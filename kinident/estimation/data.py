"""Measured data as columns: what each observation type reads and writes.

| observation | columns besides q1..qn and the method's group/rod |
|---|---|
| Points (position) | x, y, z in metres (only the coordinates `--measure` names are required) |
| Poses (pose) | x, y, z, qx, qy, qz, qw (a unit quaternion, scalar last, Hamilton) |
| JointReadings | none: the joint readings are the data |

The plane method takes one plane: a `plane` column, if present, must hold one value.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from ..io import data_csv, read_data
from ..methods import Experiment, JointReadings, Observation, Points, Poses, attach_file_rows
from ..methods.plane import Plane
from ..model import rotation_log

QUAT = ("qx", "qy", "qz", "qw")
XYZ = ("x", "y", "z")


def measured_columns(method, settings: dict) -> tuple[str, ...]:
    """The measured columns a data file for `method` (with its resolved settings) must have."""
    obs = method.observes
    if obs is Points:
        return tuple(settings.get("measure") or XYZ)
    if obs is Poses:
        return XYZ + QUAT
    return ()


def quaternion_to_matrix(q: np.ndarray) -> np.ndarray:
    """(N, 4) qx, qy, qz, qw (normalised here) -> (N, 3, 3)."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    x, y, z, w = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=1),
                     np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=1),
                     np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1)], axis=1)


def matrix_to_quaternion(R: np.ndarray) -> np.ndarray:
    """(N, 3, 3) -> (N, 4) qx, qy, qz, qw with qw >= 0 (from the rotation vector, stable everywhere)."""
    r = rotation_log(R)
    th = np.linalg.norm(r, axis=1)
    s = np.where(th > 1e-12, np.sin(th / 2) / np.where(th > 1e-12, th, 1.0), 0.5)
    return np.concatenate([r * s[:, None], np.cos(th / 2)[:, None]], axis=1)


def observation_from_columns(exp, cols: dict, where: str):
    """The typed observation from the columns read (measured values checked)."""
    obs = exp.method.observes
    N = exp.n_poses
    if obs is Points:
        xyz = np.full((N, 3), np.nan)  # coordinates not measured are never read (the residual skips them)
        for c in measured_columns(exp.method, exp.settings):
            xyz[:, XYZ.index(c)] = cols[c]
        return Points(xyz)
    if obs is Poses:
        q = np.stack([cols[c] for c in QUAT], axis=1)
        norm = np.linalg.norm(q, axis=1)
        bad = np.flatnonzero(np.abs(norm - 1.0) > 1e-3)  # a unit quaternion, to 4 written digits
        if bad.size:
            raise InputError(f"qx, qy, qz, qw is not a unit quaternion (norm {norm[bad[0]]:.6g})",
                             f"{where}: row {bad[0] + 2}")
        T = np.zeros((N, 4, 4))
        T[:, :3, :3] = quaternion_to_matrix(q)
        T[:, :3, 3] = np.stack([cols[c] for c in XYZ], axis=1)
        T[:, 3, 3] = 1.0
        return Poses(T)
    return JointReadings()


def read_columns(method, model, settings: dict, path, angles: str = "rad"):
    """(Q, columns, a note naming the skipped columns or None) of a data file for a method whose
    model of the robot is `model`."""
    plane = isinstance(method, Plane)
    Q, cols, skipped = read_data(path, model.n, tuple(method.pose_columns), measured_columns(method, settings),
                                 model.passive_joints, model.revolute_joints, angles, allowed=("plane",) if plane else ())
    if plane and "plane" in cols:
        values = np.unique(cols.pop("plane"))
        if values.size > 1:
            listed = ", ".join(f"{v:g}" for v in values[:4])
            raise InputError(f"the plane column holds {values.size} planes ({listed}); the plane method "
                             "calibrates on one plane", f"{path}: plane")
    note = None
    if skipped:
        names = ", ".join(skipped[:8]) + (", …" if len(skipped) > 8 else "")
        note = (f"{path}: column{'s' if len(skipped) > 1 else ''} {names} not used by the {method.name} method "
                "(skipped).")
    return Q, cols, note


@dataclass(frozen=True, kw_only=True)
class Measurements:
    """Measured data: the experiment at the measured poses and what was measured there."""

    experiment: Experiment
    observation: Observation
    rows: np.ndarray  # the data file's row of each pose (header = row 1), or pose numbers from 1
    source: str  # the data file, or a description ("arrays")

    @classmethod
    def of(cls, exp: Experiment, observation, source: str = "arrays") -> "Measurements":
        """What was measured at an experiment's own poses (poses numbered from 1)."""
        if not isinstance(observation, exp.method.observes):
            raise InputError(f"the {exp.method.name} method observes {exp.method.observes.__name__}, not "
                             f"{type(observation).__name__}", "observation")
        return cls(experiment=exp, observation=observation, rows=np.arange(exp.n_poses) + 1, source=source)

    @property
    def n_poses(self) -> int:
        return self.experiment.n_poses

    def subset(self, idx) -> "Measurements":
        idx = np.asarray(idx, dtype=int)
        return replace(self, experiment=self.experiment.subset(idx), observation=self.observation.subset(idx),
                       rows=self.rows[idx])


def load_data(exp: Experiment, path, angles: str = "rad") -> Measurements:
    """The measurements of a data file for the experiment `exp` (its plan, or any experiment
    of the same setup: the file's poses replace its own). The columns are those of the
    method's model of the robot; the poses go through the front door (errors name the file's
    rows); the skipped columns are named among the experiment's notes."""
    Q, cols, note = read_columns(exp.method, exp.model, exp.settings, path, angles)
    at = with_note(attach_file_rows(exp, Q, cols.get("group"), cols.get("rod"), path), note)
    return Measurements(experiment=at, observation=observation_from_columns(at, cols, str(path)),
                        rows=np.arange(at.n_poses) + 2, source=str(path))


def measurements(exp: Experiment, data, angles: str = "rad") -> Measurements:
    """`data` as Measurements: a data file (read for `exp`), an observation at `exp`'s own poses,
    or Measurements already."""
    if isinstance(data, Measurements):
        return data
    if isinstance(data, Observation):
        return Measurements.of(exp, data)
    if data is None:
        raise InputError("give the measured data (a data file)", "--data")
    return load_data(exp, data, angles)


def with_note(exp, note: str | None):
    """`exp` with `note` (read_columns' skipped columns) among its notes, if there is one."""
    return replace(exp, notes=(*exp.notes, note)) if note else exp


def data_columns(exp, obs) -> dict:
    """The columns of a data file for `exp` and its observation (the inverse of read)."""
    cols = dict(exp.file_columns())
    if isinstance(obs, Points):
        for c in measured_columns(exp.method, exp.settings):
            cols[c] = obs.xyz[:, XYZ.index(c)]
    elif isinstance(obs, Poses):
        for k, c in enumerate(XYZ):
            cols[c] = obs.T[:, k, 3]
        q = matrix_to_quaternion(obs.T[:, :3, :3])
        for k, c in enumerate(QUAT):
            cols[c] = q[:, k]
    return cols


def data_text(exp, obs, angles: str = "rad") -> str:
    """The data file's text; `angles="deg"`: the revolute joint columns in degrees (q1_deg)."""
    return data_csv(data_columns(exp, obs), exp.angle_columns() if angles == "deg" else ())


__all__ = ["QUAT", "XYZ", "data_columns", "data_text", "matrix_to_quaternion", "measured_columns",
           "Measurements", "load_data", "measurements", "observation_from_columns", "quaternion_to_matrix", "read_columns",
           "with_note"]
