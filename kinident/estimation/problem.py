"""The calibration as a scaled least-squares problem r(x) (solvers.py minimises it).

Scaling (stated once, used by every solver and by the covariance):
- columns: x holds corrections in scaled units, SI = start + x·col, col by the one rule of the
  analysis and the design, `Unit.scale` (L, the robot's reach, for lengths; 1 for angles and
  gains; 1/L for compliances). Every column of the Jacobian is then an arc or a displacement at
  the scale of the arm, so the same step tolerances mean the same thing on a SCARA and on a crane;
- rows: residuals are divided by their noise: length rows by σ_length, angle rows by σ_angle.
  Without a stated noise, σ_angle = σ_length / L (the analysis's own weighting). Only the ratio
  matters to the estimate; the rows are further multiplied by σ_length / L, so that a residual
  of one scaled unit is a miss of one reach.
Prior rows (estimation/prior.py): with `prior` set, x_j·col_j/e_j for every estimated robot
parameter with a finite prior size e_j, times σ_length/L so that they weigh like a data row of
noise σ_length: ½‖r‖² is then the negative log posterior. The data rows come first (`M` of them).
Kelmar & Khosla's coordinates (sr-kelmar) divide the length parameters by L_K, the largest |a|
or |d| of the model, instead of by L: `kelmar_factors` gives the column factors between the two.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..methods import Experiment, Observation
from ..model import Unit
from ..model.parameters import unit_scales


@dataclass(eq=False)
class Problem:
    exp: Experiment  # the experiment at the fit poses
    obs: Observation  # its observation
    names: tuple  # robot parameters estimated (model names)
    v0: np.ndarray  # start values of every model parameter (SI, all_parameter_names order)
    u0: np.ndarray  # start values of the method's unknowns (SI)
    angle_ratio: float = 1.0  # σ_length / (σ_angle·L): weight of the angle rows relative to lengths
    prior: np.ndarray | None = None  # (q,) weight of each column's prior row (0: none), see the module docstring
    center: np.ndarray | None = None  # (q,) x at which each prior row is zero (the nominal value)

    @cached_property
    def L(self) -> float:
        return self.exp.model.reach

    @cached_property
    def idx(self) -> np.ndarray:
        return np.array([self.exp.model.index(nm) for nm in self.names], dtype=int)

    @cached_property
    def col(self) -> np.ndarray:
        return unit_scales([self.exp.model.parameter(nm) for nm in self.names] + list(self.exp.unknowns), self.L)

    @cached_property
    def row(self) -> np.ndarray:
        per_pose = np.array([1.0 / self.L if u is Unit.LENGTH else self.angle_ratio for u in self.exp.row_units])
        return np.tile(per_pose, self.exp.n_poses)

    @property
    def size(self) -> int:
        return len(self.names) + len(self.u0)

    @cached_property
    def M(self) -> int:
        """The number of data rows (the prior's rows follow them)."""
        return self.exp.n_poses * self.exp.rows_per_pose

    @cached_property
    def _prior_rows(self) -> np.ndarray:
        return np.zeros(0, dtype=int) if self.prior is None else np.flatnonzero(self.prior > 0)

    def unpack(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        si = x * self.col
        v = self.v0.copy()
        v[self.idx] += si[:len(self.names)]
        return v, self.u0 + si[len(self.names):]

    def pack(self, values: np.ndarray, unknowns: np.ndarray) -> np.ndarray:
        """x of model values and unknowns (the inverse of `unpack` on the estimated columns)."""
        si = np.r_[values[self.idx] - self.v0[self.idx], unknowns - self.u0]
        return si / self.col

    def fun(self, x: np.ndarray) -> np.ndarray:
        v, u = self.unpack(x)
        r = self.exp.residual(self.obs, v, u) * self.row
        k = self._prior_rows
        return np.concatenate([r, self.prior[k] * (x[k] - self.center[k])]) if k.size else r

    def jac(self, x: np.ndarray) -> np.ndarray:
        v, u = self.unpack(x)
        MJ = self.exp.jacobian(self.obs, v, u, self.names)
        J = np.hstack([MJ.robot, MJ.unknowns]) * self.row[:, None] * self.col[None, :]
        k = self._prior_rows
        if not k.size:
            return J
        P = np.zeros((k.size, self.size))
        P[np.arange(k.size), k] = self.prior[k]
        return np.vstack([J, P])

    def kelmar_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """(row, column) factors from these scaled units to Kelmar's (lengths / L_K). The rows
        keep their weights (factor 1): every solver minimises the same cost, and only the
        coordinates in which sr-kelmar forms ω and its damping change."""
        LK = max((max(abs(j.a), abs(j.d)) for j in self.exp.model.joints), default=0.0) or self.L
        units = [self.exp.model.parameter(nm).unit for nm in self.names] + [p.unit for p in self.exp.unknowns]
        f = self.L / LK
        cols = np.array([f if u is Unit.LENGTH else (1.0 / f if u is Unit.COMPLIANCE else 1.0) for u in units])
        return np.ones(self.M + self._prior_rows.size), cols


__all__ = ["Problem"]
