"""Task poses: the configurations where the predicted accuracy is judged (`--task-poses CSV`),
the robot's task instead of random configurations within the limits."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model import Robot
from .attach import MAX_POSES
from .limits import beyond_limits


def task_configurations(value, model: Robot) -> dict:
    """The Experiment fields of `task_poses`: None (random configurations), an (V, n) array
    (SI) or a poses file (q1..qn, rad or m, or q1_deg in degrees; any other column is skipped, so that a poses file
    written for another experiment serves). Passive joints (a door's hinge) are taken at 0, as
    the random configurations take them; every value must lie within the joint limits."""
    if value is None:
        return {}
    if isinstance(value, (str, bytes)) or hasattr(value, "__fspath__"):
        from ..io.poses_file import read_poses

        path = str(value)
        Q, _ = read_poses(path, model.n, (), model.passive_joints, max_rows=MAX_POSES, ignored=[],
                          revolute=model.revolute_joints)
        where, source = (lambda k: f"{path}: row {k + 2}"), path
    else:
        Q = np.array(value, dtype=float)
        where, source = (lambda k: f"task_poses[{k}]"), "task poses"
        if Q.ndim != 2 or Q.shape[1] != model.n or not len(Q) or not np.all(np.isfinite(Q)):
            raise InputError(f"expected a non-empty (V, {model.n}) array of finite joint values", "task_poses")
    if not len(Q):
        raise InputError("no task poses", source)
    Q[:, list(model.passive_joints)] = 0.0
    lim = model.limits
    out = beyond_limits(Q, lim)
    if out.any():
        k, i = map(int, np.argwhere(out)[0])
        raise InputError(f"q{i + 1} = {Q[k, i]:.6g} is outside its limits [{lim[i, 0]:.6g}, {lim[i, 1]:.6g}] "
                         "(SI: rad or m)", where(k))
    return {"task_poses": Q, "task_source": source}


__all__ = ["task_configurations"]
