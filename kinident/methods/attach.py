"""Poses attached to an experiment: validated once, here, whoever gives them (an array, a poses
file, a data file's rows), so that the API and the CLI accept and reject the same poses."""
from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError
from ..io import read_poses
from ..io.bounds import MAX_POSES  # beyond it a count is a typo: the analysis streams, but the poses are held
from .cell import cell_warning
from .limits import beyond_limits

if TYPE_CHECKING:
    from .base import Method
    from .experiment import Experiment

def attach_poses(exp: "Experiment", poses=None, *, poses_file=None, group=None, rod=None, rows_of: str | None = None,
                 angles: str = "rad", progress=None, cell_check: bool = True) -> "Experiment":
    """The experiment at `poses`: a count of random valid poses (None: the method's default),
    an (N, n) array with optional `group`/`rod` (`rows_of`: the file it was read from, so that
    errors name its rows), or the poses of `poses_file` (joint columns `q1` in `angles`).
    Given poses that leave the cell (--limits, --workspace) get a warning, unless not
    `cell_check` (candidates: the selection drops them)."""
    if poses_file is not None:
        if poses is not None:
            raise InputError("give either a pose count/array or a poses file, not both", "--poses-file")
        return attach_poses_file(exp, poses_file, progress, angles, cell_check)
    if poses is None or isinstance(poses, (int, np.integer)) and not isinstance(poses, bool):
        count = exp.method.default_poses if poses is None else int(poses)
        check_count(exp.method, count, "--poses")
        return exp.with_random_poses(count, progress)
    if isinstance(poses, (bool, float, str)):
        raise InputError(f"expected a pose count or an (N, {exp.model.n}) array, got {poses!r}", "--poses")
    if rows_of is not None:
        return attach_file_rows(exp, poses, group, rod, rows_of, cell_check)
    return validated(exp, poses, group, rod, "poses", lambda k: f"poses[{k}]", strict=False, cell_check=cell_check)


def attach_poses_file(exp: "Experiment", path, progress=None, angles: str = "rad",
                      cell_check: bool = True) -> "Experiment":
    """The experiment at the poses of a poses file (q1..qn, plus the method's group/rod)."""
    path = str(path)
    Q, cols = read_poses(path, exp.model.n, exp.method.pose_columns, exp.model.passive_joints, max_rows=MAX_POSES,
                         progress=progress, angles=angles, revolute=exp.model.revolute_joints)
    return attach_file_rows(exp, Q, cols.get("group"), cols.get("rod"), path, cell_check)


def attach_file_rows(exp: "Experiment", Q, group, rod, path, cell_check: bool = True) -> "Experiment":
    """The experiment at poses read from the file `path` (pose k is its row k + 2): validated as
    the front door validates poses, errors naming the row, and poses that grossly miss the
    method's constraint refused (a file's poses are what a user measured: checks.py)."""
    path = str(path)
    return validated(exp, Q, group, rod, path, lambda k: f"{path}: row {k + 2}", strict=True, cell_check=cell_check)


def validated(exp: "Experiment", Q, group, rod, source: str, at, strict: bool, cell_check: bool = True) -> "Experiment":
    """`exp` at the joint values Q (and the method's labels), checked: shape, finite values,
    the robot's own joint limits, labels, the method's constraint (a warning, or an error when
    `strict`), and the cell (a warning)."""
    try:
        Q = np.array(Q, dtype=float)
    except (TypeError, ValueError):
        raise InputError("joint values must be numbers", source) from None
    if Q.ndim == 1 and Q.size == exp.model.n:
        Q = Q[None, :]
    if Q.ndim != 2 or Q.shape[1] != exp.model.n:
        raise InputError(f"expected joint values of shape (N, {exp.model.n}), got {Q.shape}", source)
    bad = np.argwhere(~np.isfinite(Q))
    if bad.size:
        raise InputError(f"q{bad[0][1] + 1} is not finite", at(int(bad[0][0])))
    check_count(exp.method, Q.shape[0], source)
    lim = own_limits(exp)
    sensed = np.array([not j.passive for j in exp.model.joints])
    out = beyond_limits(Q, lim) & sensed
    if out.any():
        r, c = (int(v) for v in np.argwhere(out)[0])
        raise InputError(f"q{c + 1} = {Q[r, c]:g} is outside the joint limits [{lim[c, 0]:g}, {lim[c, 1]:g}] "
                         f"(radians or metres){_degrees_hint(exp.model, lim, Q, c)}", at(r))
    for name, col in (("group", group), ("rod", rod)):
        if col is not None and np.shape(col) != (Q.shape[0],):
            raise InputError(f"expected {Q.shape[0]} values, one per pose", f"{source}: {name}")
    staged = replace(exp, Q=Q, group=np.zeros(Q.shape[0], dtype=int), rod=np.zeros(Q.shape[0]))
    g, r = exp.method.labels(staged, group, rod, at)
    attached = replace(staged, group=g, rod=r, source=source)
    found = exp.method.check_poses(attached, source, strict)
    left = cell_warning(attached, source, lambda k: at(k).rsplit(": ", 1)[-1]) if cell_check else None
    found = [*found, *([left] if left else [])]
    if found:
        attached = replace(attached, warnings=(*attached.warnings, *found))
    return attached


def own_limits(exp: "Experiment") -> np.ndarray:
    """(n, 2) the robot's own joint limits of the model's joints (given poses are held to these;
    --limits only narrows the poses the tool draws)."""
    return exp.cell.own if exp.cell.own is not None else exp.model.limits


def _degrees_hint(model, limits: np.ndarray, Q: np.ndarray, c: int) -> str:
    """When every revolute reading fits its limits once read as degrees (and joint c is
    revolute), the file is most likely in degrees: say so and name the unit option."""
    rev = [k for k, j in enumerate(model.joints) if j.type == "R" and not j.passive]
    if c not in rev:
        return ""
    lim, q = limits[rev], np.radians(Q[:, rev])
    if beyond_limits(q, lim).any():
        return ""
    return (f"; the values look like degrees (|q| up to {np.abs(Q[:, rev]).max():.4g}, every one within the limits "
            "as degrees): give --angles deg or name the columns q1_deg.., or units: {joints: deg} under data: in an "
            "experiment file")


def check_count(method: "Method", count: int, where: str) -> None:
    if count < method.min_poses:
        raise InputError(f"too few poses: {count}; the {method.name} method needs at least {method.min_poses}", where)
    if count > MAX_POSES:
        raise InputError(f"{count} poses is more than the {MAX_POSES:,} this tool takes", where)


__all__ = ["MAX_POSES", "attach_file_rows", "attach_poses", "attach_poses_file", "check_count", "own_limits",
           "validated"]
