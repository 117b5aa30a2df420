"""Accuracy on poses the fit did not see, and the structure of what the fit leaves.

- External measurement (position, pose): the calibrated robot's tool-point error on held-out
  (or separately measured) poses, metres; before = the starting model (nominal, with the
  registered frames), after = the calibrated one.
- Joint readings only (contact, plane, loop): there is nothing external to compare with, so the
  held-out figure is the method's own residual on the held-out poses with the method's unknowns
  refitted to those poses alone (the robot held at its calibrated values): the spread of the
  predicted contact points about their own point, their distance from their own plane, or the
  loop-closure error (no unknowns).
- Structure: the per-pose residual after the fit against reach (horizontal distance of the tool
  from the base axis), gravity load (the largest joint lever of the tool's weight) and the data's
  row order (time, for a logged run): what a model term would have to explain.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..kinematics import walk
from ..kinematics.fk import gravity
from ..methods import JointReadings
from ..methods.contact import PointContact
from ..model import frame_matrix
from ..model.rotations import cross
from .fit import per_pose
from .initial import start
from .problem import Problem
from .solvers import solve

BINS = 5


@dataclass
class Validation:
    kind: str  # what is measured
    source: str  # where the poses come from
    rows: np.ndarray  # their row numbers (data file rows, header = 1) or pose numbers
    before: np.ndarray  # per-pose error, m (length rows)
    after: np.ndarray
    before_angle: np.ndarray | None = None  # per-pose rotation error, rad (pose method)
    after_angle: np.ndarray | None = None

    @staticmethod
    def _rms(x):
        return float(np.sqrt(np.mean(x ** 2))) if x is not None and len(x) else float("nan")

    @property
    def rms_before(self) -> float:
        return self._rms(self.before)

    @property
    def rms_after(self) -> float:
        return self._rms(self.after)

    def summary(self) -> dict:
        out = {"kind": self.kind, "source": self.source, "poses": int(len(self.after)),
               "rms_before": self.rms_before, "rms_after": self.rms_after,
               "max_before": float(self.before.max(initial=0.0)), "max_after": float(self.after.max(initial=0.0))}
        if self.after_angle is not None:
            out.update(rms_angle_before=self._rms(self.before_angle), rms_angle_after=self._rms(self.after_angle))
        return out


def kind_of(exp) -> str:
    if exp.method.observes is not JointReadings:
        return "tool-point error"
    if isinstance(exp.method, PointContact):
        return "contact spread (about the refitted point)"
    if exp.unknowns:
        return "distance from the refitted plane"
    return "loop-closure error"


def at_values(exp, values) -> object:
    """The experiment whose model's nominal values are `values`."""
    model = exp.model.with_values(dict(zip(exp.model.all_parameter_names, values)))
    return replace(exp, model=model)


def held_out_errors(exp, obs, values, unknowns) -> tuple[np.ndarray, np.ndarray | None]:
    """Per-pose errors on other poses, for a robot at `values` (see the module docstring)."""
    if not isinstance(obs, JointReadings):
        return per_pose(exp, exp.residual(obs, values, unknowns))
    e = at_values(exp, values)
    e, v0, u0, _ = start(e, obs)
    if len(u0) == 0:
        return per_pose(e, e.residual(obs, v0, u0))
    P = Problem(e, obs, (), v0, u0)
    sol = solve(P.fun, P.jac, np.zeros(P.size), "lm")
    v, u = P.unpack(sol.x)
    return per_pose(e, e.residual(obs, v, u))


def validate(exp, obs, start_values, values, unknowns, source: str, rows) -> Validation:
    before, before_a = held_out_errors(exp, obs, start_values, unknowns)
    after, after_a = held_out_errors(exp, obs, values, unknowns)
    return Validation(kind_of(exp), source, np.asarray(rows), before, after, before_a, after_a)


@dataclass
class Structure:
    """Binned RMS of the per-pose residual against one quantity."""

    quantity: str
    unit: str
    edges: list  # BINS + 1 quantile edges
    rms: list  # per bin, m
    correlation: list = field(default_factory=list)  # of the x, y, z residuals with the quantity


def structure(exp, obs, values, unknowns) -> list[Structure]:
    """Residual structure of a position fit (Points only; empty otherwise)."""
    if not hasattr(obs, "xyz") or exp.n_poses < 2 * BINS:
        return []
    r = exp.residual(obs, values, unknowns).reshape(exp.n_poses, -1)
    w = walk(exp.model, exp.Q, values, record=True)
    B = frame_matrix(exp.model.base_xyz, exp.model.base_rpy)  # nominal base: reach is not sensitive to it
    local = (w.origin - B[:3, 3]) @ B[:3, :3]
    reach = np.hypot(local[:, 0], local[:, 1])
    g = gravity(exp.model, values)
    tau = [np.sum(g * cross(w.step_axis[k], w.origin - w.step_origin[k]), axis=1)
           for k, s in enumerate(exp.model.steps) if s.joint >= 0 and s.kind == "R"]
    load = np.max(np.abs(np.stack(tau, axis=1)), axis=1) if tau else None
    out = [_bins("reach", "m", reach, r)]
    if load is not None:
        out.append(_bins("gravity lever", "m", load, r))
    out.append(_bins("row order", "", np.arange(exp.n_poses, dtype=float), r))
    return out


def _bins(name, unit, x, r) -> Structure:
    edges = np.quantile(x, np.linspace(0.0, 1.0, BINS + 1))
    b = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, BINS - 1)
    n2 = np.sum(r ** 2, axis=1)
    rms = [float(np.sqrt(n2[b == k].mean())) if np.any(b == k) else float("nan") for k in range(BINS)]
    corr = []
    for c in range(r.shape[1]):
        sx, sr = np.std(x), np.std(r[:, c])
        corr.append(float(np.mean((x - x.mean()) * (r[:, c] - r[:, c].mean())) / (sx * sr)) if sx > 0 and sr > 0
                    else 0.0)
    return Structure(name, unit, [float(e) for e in edges], rms, corr)


__all__ = ["Structure", "Validation", "at_values", "held_out_errors", "kind_of", "structure", "validate"]
