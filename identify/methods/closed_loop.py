"""`closed-loop`: joint readings only, the end effector holding a door handle whose hinge is a
passive joint (Bennett & Hollerbach 1991), or any robot file with `loop: closed`.

Door-hinge loop (an open arm): the hinge frame is the world frame; the arm is placed by row 1
(α0 = 90°, a0 = 0.5 m, θ1 = 0, d1 = 0.2 m by default) and a row 7 is added for the handle
(α6 = 0, a6 = 0.05 m, d7 = 0, θ7 = the hinge angle, passive). The loop closes when
T_0^7 = Rz(θ_hinge) with zero translation: 5 equations per pose, the translation of T_0^7 and
its tilt entries R[0,2], R[1,2]. The sixth, the hinge angle, is computed, so θ7 is `computed`.

General loop (`loop: closed`, all joints sensed, e.g. the four-bar): the tool frame must
coincide with the base frame: 6 equations per pose (translation and rotation vector).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..robot import Joint
from .base import Method, Setup, empty_setup, parse_vector, tool_points, tool_pose
from .fixed_point import NOTES_ROD, with_rod

PLACEMENT = (90.0, 0.5, 0.0, 0.2)  # α0 (deg), a0 (m), θ1 (deg), d1 (m): the notes' row 1
HANDLE = 0.05  # a6, m: the handle offset from the hinge axis


class ClosedLoop(Method):
    name = "closed-loop"
    measures = "joint readings of a closed kinematic loop (no end-point sensing)"
    min_poses = 1
    default_poses = 32

    def add_options(self, parser) -> None:
        parser.add_argument("--placement", help="row 1 of the hinge loop as alpha0_deg,a0,theta1_deg,d1 "
                            "(default 90,0.5,0,0.2)")
        parser.add_argument("--handle", type=float, help="handle offset a6 from the hinge axis, m (default 0.05)")
        parser.add_argument("--rod", type=float, help="rod along the last arm z axis, m (default 0.1)")

    def prepare(self, robot, options: dict) -> Setup:
        if robot.closed:
            model = robot.with_families("tool") if robot.tool_rpy is not None else robot
            if model.tool_rpy is None:
                raise InputError("a closed loop needs a tool frame (xyz and rpy) that closes on the base", "tool")
            return empty_setup(self, model, options={"general": True})
        from ..conventions import convert

        arm = convert(robot, "mdh") if robot.convention != "mdh" else robot
        pl = parse_vector(options["placement"], "--placement", 4) if options.get("placement") else PLACEMENT
        handle = HANDLE if options.get("handle") is None else float(options["handle"])
        rod = NOTES_ROD if options.get("rod") is None else float(options["rod"])
        arm = with_rod(arm, rod)
        first = replace(arm.joints[0], alpha=np.radians(pl[0]), a=pl[1], theta=np.radians(pl[2]), d=pl[3])
        hinge = Joint("R", a=handle, d=0.0, alpha=0.0, theta=0.0, limits=(-np.pi, np.pi), passive=True)
        model = replace(arm, name=f"{robot.name}+hinge", joints=(first, *arm.joints[1:], hinge),
                        tool_xyz=(0.0, 0.0, 0.0), tool_rpy=None)
        n = model.n
        setup = empty_setup(self, model, options={"general": False}, computed=(f"theta{n}",),
                            fixed={f"d{n - 1}": model.joints[n - 2].d})
        setup.notes.append(f"θ{n} is the hinge angle: computed from the loop, not measured. "
                           f"D{n - 1} = {model.joints[n - 2].d:g} m (the rod) is the known length.")
        return setup

    def rows(self, setup) -> int:
        return 6 if setup.options["general"] else 5

    def residual(self, setup: Setup, values, nuisance):
        from ..kinematics import rotation_log

        Q = self._readings(setup)
        p, axes = tool_pose(setup.robot, Q, values, setup.rod)
        if setup.options["general"]:
            R = np.stack(axes, axis=2)
            return np.concatenate([p, rotation_log(R)], axis=1).reshape(-1)
        z = axes[2]
        return np.concatenate([p, z[:, :2]], axis=1).reshape(-1)

    def jacobian(self, setup: Setup, values, nuisance):
        Q = self._readings(setup)
        _, Jp, Jr, w = tool_points(setup.robot, Q, values, setup.rod, rotation=True)
        N = setup.n_poses
        if setup.options["general"]:
            J = np.concatenate([Jp, Jr], axis=1)
            rows_len = np.tile([True] * 3 + [False] * 3, N)
        else:  # d(R[0:2, 2]) = (w × z)[0:2]
            tilt = np.cross(Jr, w.axes[2][:, :, None], axis=1)[:, :2, :]
            J = np.concatenate([Jp, tilt], axis=1)
            rows_len = np.tile([True] * 3 + [False] * 2, N)
        return J.reshape(N * J.shape[1], -1), np.zeros((N * J.shape[1], 0)), rows_len

    def _readings(self, setup):
        """Joint readings with the passive hinge at zero: its angle is what the loop computes."""
        if setup.options["general"]:
            return setup.Q
        Q = setup.Q.copy()
        Q[:, -1] = 0.0
        return Q

    def make_poses(self, setup: Setup, count: int, rng) -> Setup:
        from ..poses.ik import solve_ik

        model = setup.robot
        if setup.options["general"]:
            return self.with_poses(setup, _loop_poses(model, count, rng))
        # Close the loop: T_0^6 · T_6^7 = Rz(h) for a random hinge angle h, so the arm's end
        # frame 6 must be at Rz(h)·(T_6^7)⁻¹; solve full-pose IK for joints 1..6 with q7 = 0.
        arm_active = np.r_[np.ones(model.n - 1, bool), False]

        def target(k):
            h = rng.uniform(-np.pi, np.pi, k)
            c, s = np.cos(h), np.sin(h)
            R = np.zeros((k, 3, 3))
            R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
            return np.zeros((k, 3)), R

        Q = solve_ik(model, count, rng, target, active=arm_active, what="the hinge loop (--placement)")
        Q[:, -1] = 0.0  # the hinge is not sensed; any residual rotation about z is its angle
        return self.with_poses(setup, Q)


def _loop_poses(model, count, rng):
    """Poses of a general closed loop: the first joint driven at random, the others by IK."""
    from ..poses.ik import solve_ik

    eye = np.eye(3)
    active = np.r_[False, np.ones(model.n - 1, bool)]
    return solve_ik(model, count, rng, lambda k: (np.zeros((k, 3)), np.tile(eye, (k, 1, 1))), active=active,
                    what="the closed loop")

