"""Completeness of the parameterisation: how many directions would a complete error model
identify at the same poses, and which of them does this parameterisation miss?

The complete model. Between two consecutive joint motions the links are rigid, so any
geometric error there is one small rigid motion: 6 parameters (3 rotations, 3 translations)
per segment. The segments are: base → joint 1 (base frame and the first row's fixed part),
joint i → joint i+1, and the last joint → the tool (the marker). Each segment's error twist is
written in the frame just before the next joint's motion (z along that joint's axis), or in the
tool frame for the last segment, so "rotation about y at joint 3" is a tilt of joint 3's axis
about its own y axis. The parameterisation already describes some of those 6 directions: every
elementary step of the segment (a, d, α, θ, β, base, tool), free or known. A known one (the rod,
a --fix, a known base) is known, not missing. The other directions of each segment (the
orthogonal complement, in local coordinates with lengths in units of L) are the complete model's
extra columns: their derivatives of the measured point and tool rotation go through the
method's own equations (`Method.tool_rows`), with the method's unknowns projected out, exactly
like the parameters' columns.

R = rank([parameter columns, extra columns]) is the number of identifiable directions of the
complete model; r = rank(parameter columns) is the table's rank. The extra columns that raise the
rank beyond r, in segment order, are the missing directions, named by the local axis they are
closest to (the tilt about y at parallel axes that Hayati's β adds; a prismatic axis' tilt).

Gains are joint-level, not geometric: when switched on they are columns of both.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError
from ..kinematics import walk
from ..methods import experiment
from ..model import convert
from ..model.rotations import cross
from . import factor as fac
from .rank import RTOL, singular_values

AXIS_NAMES = ("rotation about x", "rotation about y", "rotation about z",
              "translation along x", "translation along y", "translation along z")
ALIGNED = 0.999  # a complement vector this close to one local axis is named by that axis


@dataclass
class Direction:
    segment: int  # 0..n: the segment ending at joint segment+1 (n: after the last joint)
    local: np.ndarray  # (6,) unit vector: rotation (rad), translation (units of L)
    name: str  # "rotation about y at joint 3"

    def to_dict(self) -> dict:
        return {"segment": self.segment, "direction": self.name, "local": [round(float(x), 12) for x in self.local]}


@dataclass
class Completeness:
    rank: int  # r: the parameterisation's first-order rank
    complete_rank: int  # R
    missing: list[Direction]
    conventions: dict = field(default_factory=dict)  # convention -> {"rank": r_c, "missing": [names]}
    convention: str = ""
    experiments: dict = field(default_factory=dict, repr=False)  # convention -> its Experiment (not in JSON)
    factors: dict = field(default_factory=dict, repr=False)  # convention -> its first-order Factor


def _frames_at(robot, wk, k_step: int | None):
    """(axes (N|1, 3, 3) as columns, origin) of the frame before step k (None: the tool frame)."""
    if k_step is None:
        return np.stack(wk.axes, axis=2), wk.origin
    cols, o = wk.step_frame[k_step], wk.step_origin[k_step]
    shape = np.broadcast_shapes(o.shape, *(c.shape for c in cols))
    return np.stack([np.broadcast_to(c, shape) for c in cols], axis=2), np.broadcast_to(o, shape)


def segment_steps(robot) -> tuple[list[int | None], list[list[int]]]:
    """Per segment, the step whose frame is its reference (None: the tool frame) and its steps."""
    refs, members, cur = [], [[]], 0
    for k, s in enumerate(robot.steps):
        members[cur].append(k)
        if s.joint >= 0:
            refs.append(k)
            members.append([])
            cur += 1
    refs.append(None)
    return refs, members


def complement_directions(robot, Q0: np.ndarray) -> list[tuple[int, int | None, np.ndarray, str]]:
    """(segment, reference step, local 6-vector, name) of every direction the segments' steps
    do not cover, from the geometry at one pose (a segment is rigid, so any pose gives the same)."""
    wk = walk(robot, Q0[None, :], frames=True)
    L = robot.reach
    refs, members = segment_steps(robot)
    out = []
    for seg, (ref, steps) in enumerate(zip(refs, members)):
        A, o = _frames_at(robot, wk, ref)
        A, o = A[0], o[0]
        cov = []
        for k in steps:
            s = robot.steps[k]
            w = np.asarray(wk.step_axis[k]).reshape(3)
            if s.kind == "R":
                om, v = w, cross(w, o - np.asarray(wk.step_origin[k]).reshape(3))
            else:
                om, v = np.zeros(3), w
            cov.append(np.r_[A.T @ om, A.T @ v / L])
        C = np.array(cov).T if cov else np.zeros((6, 0))
        U, sv, _ = np.linalg.svd(C, full_matrices=True)
        r = int(np.sum(sv > 1e-9 * max(sv.max(initial=0.0), 1.0))) if sv.size else 0
        N = U[:, r:]
        for vec in _axis_like(N):
            j = int(np.argmax(np.abs(vec)))
            vec = vec * np.sign(vec[j])
            where = f"at joint {seg + 1}" if ref is not None else "at the tool"
            name = AXIS_NAMES[j] if abs(vec[j]) >= ALIGNED else f"mostly {AXIS_NAMES[j]}"
            out.append((seg, ref, vec, f"{name} {where}"))
    return out


def _axis_like(N: np.ndarray) -> list[np.ndarray]:
    """A basis of span(N) whose vectors are as close as possible to the local axes."""
    basis, rest = [], N.copy()
    while rest.shape[1]:
        proj = rest @ rest.T  # projector onto what is left
        j = int(np.argmax(np.diag(proj)))
        v = proj[:, j] / np.linalg.norm(proj[:, j])
        basis.append(v)
        rest = rest - np.outer(v, v @ rest)
        U, sv, _ = np.linalg.svd(rest, full_matrices=False)
        rest = U[:, sv > 1e-9]
    return basis


def twist_columns(exp, directions):
    """The chunk function giving the directions' scaled residual columns (factor.accumulate)."""
    robot, method = exp.model, exp.method
    L = robot.reach

    def extra(sub, obs, row):
        if not directions:
            return np.zeros((sub.n_poses * sub.rows_per_pose, 0))
        Q = method.readings(sub)
        wk = walk(robot, Q, frames=True)
        p = wk.origin
        N = p.shape[0]
        Jp = np.empty((N, 3, len(directions)))
        Jr = np.empty((N, 3, len(directions)))
        for c, (_, ref, vec, _) in enumerate(directions):
            A, o = _frames_at(robot, wk, ref)
            om = A @ vec[:3]
            v = A @ (vec[3:] * L)
            om = np.broadcast_to(om, (N, 3))
            Jr[:, :, c] = om
            Jp[:, :, c] = cross(om, p - o) + v
        if np.any(sub.rod):
            Jp = Jp + sub.rod[:, None, None] * cross(Jr, wk.axes[2][:, :, None], axis=1)
        rows = method.tool_rows(sub, obs, robot.values, sub.unknown_values, Jp, Jr, wk)
        return rows * row[:, None]

    return extra


def completeness(exp, F: fac.Factor, directions) -> Completeness:
    """r, R and the missing directions from a factor whose first extra columns are `directions`'."""
    R_all = F.reduced(np.arange(F.p + len(directions)))
    p = F.p
    s = singular_values(R_all)
    smax = float(s[0]) if s.size else 0.0
    tol = RTOL * smax
    r = int(np.sum(singular_values(R_all[:, :p]) > tol)) if p else 0
    R_full = int(np.sum(s > tol))
    missing, cur = [], r
    for c, d in enumerate(directions):
        cols = np.r_[np.arange(p), p + np.array([k for k in range(c + 1)])]
        rk = int(np.sum(singular_values(R_all[:, cols]) > tol))
        if rk > cur:
            missing.append(Direction(d[0], d[2], d[3]))
            cur = rk
    return Completeness(r, R_full, missing, convention=exp.robot.convention)


def other_conventions(exp, this: Completeness, progress=None) -> dict:
    """The rank and missing directions of the same experiment in the other conventions, all in
    one pass over the poses (their experiments and factors are kept in `this.experiments` and
    `this.factors`: the Hayati remedy of causes.py classifies on that factor)."""
    out, jobs = {}, []
    labels = exp.method.file_labels(exp)
    for conv in ("dh", "mdh", "hayati"):
        if conv == exp.robot.convention:
            continue
        try:
            robot = convert(exp.robot, conv)
            rows = _representative_rows(exp)
            other = experiment(robot, exp.method.name, exp.options, fix=dict(exp.fixed) or None, poses=exp.Q[rows],
                               group=_take(labels.get("group"), rows), rod=_take(labels.get("rod"), rows),
                               seed=exp.seed)
            # the same, already validated poses, shared rather than copied (memory stays flat)
            other = replace(other, Q=exp.Q, group=exp.group, rod=exp.rod, source=exp.source)
        except (InputError, ValueError) as err:  # not expressible there (a prismatic Hayati row, a --fix name)
            out[conv] = {"rank": None, "missing": [], "why": str(err)}
            continue
        dirs = complement_directions(other.model, other.Q[0]) if other.n_poses else []
        out[conv] = None  # keeps the conventions' order
        jobs.append((conv, other, dirs))
    if jobs:
        factors = fac.accumulate_many([(o, fac.robot_columns(o, twist_columns(o, d))) for _, o, d in jobs], progress,
                                      "other parameterisations")
        for (conv, other, dirs), Fo in zip(jobs, factors):
            c = completeness(other, Fo, dirs)
            this.experiments[conv], this.factors[conv] = other, Fo
            out[conv] = {"rank": c.rank, "complete_rank": c.complete_rank, "missing": [d.name for d in c.missing]}
    return out


def _representative_rows(exp) -> np.ndarray:
    """A few poses that pass the front door's checks as the whole set did: the first of every
    (group, rod) label and enough for the method's minimum."""
    keys = np.stack([exp.group.astype(float), exp.rod], axis=1)
    _, first = np.unique(keys, axis=0, return_index=True)
    return np.unique(np.r_[first, np.arange(min(exp.n_poses, max(exp.method.min_poses, 2)))])


def _take(col, rows):
    return None if col is None else np.asarray(col)[rows]


__all__ = ["Completeness", "Direction", "complement_directions", "completeness", "other_conventions",
           "twist_columns"]
