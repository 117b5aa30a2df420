"""The method contract: for every method, on robots with prismatic joints, free base and tool
frames and joint gains, the analytic Jacobian of the method's residual equals the central-
difference derivative of that same residual — at nominal, and with every parameter and every
method unknown perturbed by 1e-3 and by 1e-2 (SI), so that the residual is far from zero.

Tolerance: 1e-7 relative to the largest entry. Central differences with h = 1e-6 are good to
~h²·|f'''| + eps·|e|/h ≈ 1e-12 + 1e-10 on metre-sized arms, far below it.
"""
import numpy as np
import pytest

import kinident
from kinident.io import robot_from_dict
from kinident.kinematics import random_configurations

H = 1e-6
RTOL = 1e-7

PRISMATIC = robot_from_dict({
    "name": "prismatic-arm", "convention": "mdh",
    "joints": [{"type": "R", "alpha": 0, "a": 0, "theta": 10, "d": 0.3},
               {"type": "P", "alpha": -90, "a": 0.1, "theta": 5, "d": 0.2, "limits": [0, 0.5]},
               {"type": "R", "alpha": 90, "a": 0.05, "theta": -20, "d": 0.1},
               {"type": "R", "alpha": -90, "a": 0.02, "theta": 30, "d": 0.25},
               {"type": "R", "alpha": 60, "a": 0.03, "theta": 0, "d": 0.08}],
    "tool": {"xyz": [0.01, 0.02, 0.1], "rpy": [5, -3, 10]},
    "base": {"xyz": [0.1, -0.2, 0.05], "rpy": [2, 1, 30]},
}, "prismatic-arm")

# (robot, method, options, gains)
CASES = {
    "pose": ("puma560", "pose", {}, False),
    "pose-base-gains": ("puma560", "pose", {"base": "free"}, True),
    "pose-prismatic": (PRISMATIC, "pose", {"base": "free"}, True),
    "position": ("puma560", "position", {"rod": 0.1}, False),
    "position-xz-base-tool": ("ur5", "position", {"measure": "x,z", "base": "free", "tool": "free"}, True),
    "position-prismatic": (PRISMATIC, "position", {"base": "free", "tool": "free"}, True),
    "position-scara": ("scara", "position", {"tool": "free"}, True),
    "fixed-point": ("puma560", "fixed-point", {}, True),
    "fixed-point-prismatic": (PRISMATIC, "fixed-point", {}, False),
    "multi-point": ("puma560", "multi-point", {}, False),
    "multi-rod": ("puma560", "multi-rod", {}, True),
    "plane": ("puma560", "plane", {"plane": "0.2,0.1,1,0.3"}, True),
    "plane-known": ("puma560", "plane", {"plane_known": True}, False),
    "plane-prismatic": (PRISMATIC, "plane", {}, True),
    "closed-loop-hinge": ("puma560", "closed-loop", {}, True),
    "closed-loop-general": ("fourbar", "closed-loop", {}, True),
}


def build(case):
    """The experiment at 12 poses. The contract holds at any pose, on the constraint or not:
    the contact methods get random joint values (every point and rod used), the others the
    method's own valid poses."""
    robot, method, options, gains = CASES[case]
    robot = robot if isinstance(robot, kinident.Robot) else kinident.load_robot(robot)
    if method in ("pose", "position", "closed-loop"):
        return kinident.experiment(robot, method, options, gains=gains, poses=12, seed=3)
    Q = random_configurations(robot, 12, np.random.default_rng(5))
    k = np.arange(12)
    group = k % 2 if method == "multi-point" else None
    rod = np.where(k % 2, 0.1, 0.07) if method == "multi-rod" else None
    return kinident.experiment(robot, method, options, gains=gains, poses=Q, group=group, rod=rod)


def _perturbed(exp, size, seed):
    rng = np.random.default_rng(seed)
    v = exp.model.values + size * rng.choice([-1.0, 1.0], exp.model.values.size)
    u = exp.unknown_values + size * rng.choice([-1.0, 1.0], exp.unknown_values.size)
    return v, u


def _central(exp, obs, v, u, names):
    cols = []
    for nm in names:
        k = exp.model.index(nm)
        vp, vm = v.copy(), v.copy()
        vp[k] += H
        vm[k] -= H
        cols.append((exp.residual(obs, vp, u) - exp.residual(obs, vm, u)) / (2 * H))
    for k in range(u.size):
        up, um = u.copy(), u.copy()
        up[k] += H
        um[k] -= H
        cols.append((exp.residual(obs, v, up) - exp.residual(obs, v, um)) / (2 * H))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("size", [0.0, 1e-3, 1e-2])
@pytest.mark.parametrize("case", list(CASES))
def test_jacobian_is_the_derivative_of_the_residual(case, size):
    exp = build(case)
    obs = exp.simulate()  # the data stay at nominal: off nominal the residual is far from zero
    v, u = _perturbed(exp, size, seed=11) if size else (exp.model.values, exp.unknown_values)
    names = exp.model.parameter_names  # every active column, known and computed ones included
    MJ = exp.jacobian(obs, v, u, names=names)
    analytic = np.hstack([MJ.robot, MJ.unknowns])
    numeric = _central(exp, obs, v, u, names)
    assert analytic.shape == numeric.shape
    assert MJ.rows == exp.n_poses * exp.rows_per_pose
    if size:
        assert np.abs(exp.residual(obs, v, u)).max() > 1e-4  # really away from zero residual
    scale = max(1.0, float(np.abs(numeric).max()))
    assert np.abs(analytic - numeric).max() <= RTOL * scale


@pytest.mark.parametrize("case", list(CASES))
def test_rows_follow_the_options(case):
    exp = build(case)
    obs = exp.simulate()
    assert exp.residual(obs).size == exp.n_poses * exp.rows_per_pose
    assert len(exp.jacobian(obs).row_is_length) == exp.n_poses * exp.rows_per_pose
