"""Batched inverse kinematics on the nominal model (damped least squares, all poses at once).

Used to make valid poses for constrained methods: touching a point (position-only IK, whose
redundancy is sampled by random starting configurations, which spreads the poses) and closing
a loop (full-pose IK). The loop is over iterations, never over poses.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model import Robot
from ..model.rotations import cross
from .tool import tool_points, tool_pose

# Converged when the position error is below 1e-12 m and the rotation error below 1e-12 rad:
# a few hundred times machine precision on metre-sized arms, far below any measurement.
TOL = 1e-12


def joint_names(robot: Robot) -> tuple[str, ...]:
    """The parameters whose columns are the joint Jacobian (θ offsets of R joints, d of P)."""
    return tuple(robot.joint_variable(i).name for i in range(robot.n))


def random_configurations(robot: Robot, count: int, rng: np.random.Generator) -> np.ndarray:
    lim = robot.limits
    return lim[:, 0] + (lim[:, 1] - lim[:, 0]) * rng.random((count, robot.n))


def _solve(robot, target_p, target_R, Q, rod, active, iters=60):
    """Damped Gauss-Newton from Q towards the targets. Returns (Q, error per pose: the last
    one measured, an upper bound). A pose leaves the iteration one step after it has converged
    (error below TOL), so the work follows the poses still moving, not the batch."""
    names = joint_names(robot)
    lim = robot.limits
    vals = robot.values
    Q = np.array(Q, dtype=float)
    err = np.full(Q.shape[0], np.inf)
    full = target_R is not None
    todo = np.arange(Q.shape[0])
    for _ in range(iters):
        Qt = Q[todo]
        p, J, Jr, w = tool_points(robot, Qt, vals, rod[todo], rotation=True, names=names)
        e = target_p[todo] - p
        if full:
            ax = w.axes
            e_rot = 0.5 * sum(cross(ax[k], target_R[todo][:, :, k]) for k in range(3))
            e = np.concatenate([e, e_rot], axis=1)
            J = np.concatenate([J, Jr], axis=1)
        err[todo] = np.abs(e).max(axis=1)
        moving = err[todo] >= TOL
        J = J[:, :, active]
        # dq = Jᵀ (J Jᵀ + λ²I)⁻¹ e, λ small: damped near singularities, Newton-like elsewhere.
        JJt = J @ np.swapaxes(J, 1, 2)
        lam2 = 1e-6 * (1.0 + np.trace(JJt, axis1=1, axis2=2))[:, None, None]
        k = JJt.shape[1]
        y = np.linalg.solve(JJt + lam2 * np.eye(k), e[:, :, None])
        dq = (np.swapaxes(J, 1, 2) @ y)[:, :, 0]
        step = np.clip(dq, -0.5, 0.5)  # rad or m per iteration: keeps the linearisation honest
        Q[np.ix_(todo, np.flatnonzero(active))] += step
        # A converged pose takes this one more step, then leaves: at TOL the step is a
        # Newton step (damping ~1e-6 relative), so it lands at rounding level, and the method's
        # constraint holds to ~1e-16 m, not merely to TOL.
        todo = todo[moving]
        if todo.size == 0:
            break
    inside = np.all((Q >= lim[:, 0] - 1e-12) & (Q <= lim[:, 1] + 1e-12), axis=1)
    err = np.where(inside, err, np.inf)
    return Q, err


def ik_attempts(robot: Robot, target_p: np.ndarray, target_R, Q0: np.ndarray, rod: np.ndarray,
                active=None) -> tuple[np.ndarray, np.ndarray]:
    """One IK attempt per row of Q0 towards its own target (p (N,3), R (N,3,3) or None):
    (Q (N, n), converged (N,) bool: within TOL and inside the limits). For the callers that
    need the success rate of a target, not only `count` solutions."""
    active = np.ones(robot.n, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    Q, err = _solve(robot, target_p, target_R, Q0, rod, active)
    return Q, err < TOL


def solve_ik(robot: Robot, count: int, rng: np.random.Generator, target, rod: float = 0.0,
             active=None, what: str = "target", max_rounds: int = 12) -> np.ndarray:
    """`count` joint configurations reaching `target(k) -> (p (k,3), R (k,3,3) | None)`.

    Random starting configurations within the limits sample the redundancy. Poses that do not
    converge or leave the limits are discarded and redrawn; if almost nothing converges the
    target is out of reach and an InputError says so.
    """
    active = np.ones(robot.n, dtype=bool) if active is None else np.asarray(active, dtype=bool)
    found: list[np.ndarray] = []
    tried = 0
    batch = max(64, 2 * count)
    for _ in range(max_rounds):
        p_t, R_t = target(batch)
        Q0 = random_configurations(robot, batch, rng)
        Q, err = _solve(robot, p_t, R_t, Q0, np.full(batch, rod), active)
        ok = err < TOL
        found.append(Q[ok])
        tried += batch
        if sum(len(f) for f in found) >= count:
            return np.concatenate(found)[:count]
    got = sum(len(f) for f in found)
    near, far = reach(robot, rng, rod)
    raise InputError(f"unreachable: only {got} of {tried} IK attempts reached it within the joint limits; "
                     f"the tool stays between {near:.3f} and {far:.3f} m from the base origin", what)


def reach(robot: Robot, rng: np.random.Generator, rod: float = 0.0) -> tuple[float, float]:
    """Nearest and farthest tool point from the base origin over 4,000 random configurations
    within the limits (a sampled estimate of the workspace's radial extent)."""
    Q = random_configurations(robot, 4000, rng)
    p, _ = tool_pose(robot, Q, robot.values, np.full(len(Q), rod))
    dist = np.linalg.norm(p, axis=1)
    return float(dist.min()), float(dist.max())


__all__ = ["ik_attempts", "joint_names", "random_configurations", "solve_ik", "reach"]
