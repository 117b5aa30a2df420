"""`closed-loop`: joint readings only, the end effector holding a door handle whose hinge is a
passive joint (Bennett & Hollerbach 1991), or any robot file with `loop: closed`.

Door-hinge loop (an open arm): the hinge frame is the world frame; the arm is placed by row 1
(α0 = 90°, a0 = 0.5 m, θ1 = 0, d1 = 0.2 m by default) and a row n+1 is added for the handle
(α_n = 0, a_n = 0.05 m, d_{n+1} = 0, θ_{n+1} = the hinge angle, passive). The loop closes
when T_0^{n+1} = Rz(θ_hinge) with zero translation: 5 equations per pose, the translation and
the tilt entries R[0,2], R[1,2]. The sixth, the hinge angle, is computed.

General loop (`loop: closed`, all joints sensed, e.g. the four-bar): the tool frame must
coincide with the base frame: 6 equations per pose, the translation and log(R).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import InputError
from ..kinematics import solve_ik, tool_pose
from ..model import Family, Joint, Unit, convert
from ..model.rotations import left_jacobian_inverse, rotation_log
from .base import Method, MethodModel
from .contact import NOTES_ROD, last_d, with_rod
from .options import Options, length, option, vector

PLACEMENT = (90.0, 0.5, 0.0, 0.2)  # α0 (deg), a0 (m), θ1 (deg), d1 (m): the reference loop's row 1
HANDLE = 0.05  # a_n, m: the handle offset from the hinge axis


@dataclass(frozen=True)
class ClosedLoopOptions(Options):
    placement: tuple | None = option(help="row 1 of the hinge loop as alpha0_deg,a0,theta1_deg,d1 "
                                     "(default 90,0.5,0,0.2)", parse=vector(4), metavar="A0,a0,T1,d1")
    handle: float | None = option(help=f"handle offset a_n from the hinge axis, m (default {HANDLE})",
                                  parse=length, metavar="M")
    rod: float | None = option(help=f"rod along the last arm z axis, m (default {NOTES_ROD}); known: it is the "
                               "length reference", parse=length, metavar="M")


class ClosedLoop(Method):
    name = "closed-loop"
    measures = "joint readings of a closed kinematic loop (no end-point sensing)"
    Options = ClosedLoopOptions
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        if robot.closed:
            given = sorted(options.given())
            if given:
                raise InputError(f"{robot.name} is a closed loop of its own (loop: closed); the door-hinge "
                                 "options do not apply", f"--{given[0].replace('_', '-')}")
            if robot.tool_rpy is None:
                raise InputError("a closed loop needs a tool frame (xyz and rpy) that closes on the base", "tool")
            return MethodModel(robot.with_families(Family.TOOL), settings={"loop": "general"})
        arm = convert(robot, "mdh")
        pl = options.placement or PLACEMENT
        handle = HANDLE if options.handle is None else options.handle
        rod = NOTES_ROD if options.rod is None else options.rod
        arm = with_rod(arm, rod)
        first = replace(arm.joints[0], alpha=np.radians(pl[0]), a=pl[1], theta=np.radians(pl[2]), d=pl[3])
        hinge = Joint("R", a=handle, d=0.0, alpha=0.0, theta=0.0, limits=(-np.pi, np.pi), passive=True)
        model = replace(arm, name=f"{robot.name}+hinge", joints=(first, *arm.joints[1:], hinge),
                        tool_xyz=(0.0, 0.0, 0.0), tool_rpy=None)
        n = model.n
        rod_param = last_d(arm)
        hinge_angle = model.joint_variable(n - 1)
        note = (f"{hinge_angle.symbol} is the hinge angle: computed from the loop, not measured. "
                f"{rod_param.symbol} = {model.joints[n - 2].d:g} m (the rod) is the known length.")
        settings = {"loop": "hinge", "placement": list(pl), "handle": handle, "rod": rod}
        return MethodModel(model, known={rod_param.name: model.joints[n - 2].d}, computed=(hinge_angle.name,),
                           settings=settings, notes=(note,))

    def general(self, exp) -> bool:
        return exp.settings["loop"] == "general"

    def row_units(self, exp):
        return (Unit.LENGTH,) * 3 + (Unit.ANGLE,) * (3 if self.general(exp) else 2)

    def readings(self, exp) -> np.ndarray:
        """Joint readings with the passive hinge at zero: its angle is what the loop computes."""
        if self.general(exp):
            return exp.Q
        Q = exp.Q.copy()
        Q[:, -1] = 0.0
        return Q

    def residual(self, exp, obs, values, unknowns):
        p, axes = tool_pose(exp.model, self.readings(exp), values, exp.rod)
        if self.general(exp):
            return np.concatenate([p, rotation_log(np.stack(axes, axis=2))], axis=1).reshape(-1)
        return np.concatenate([p, axes[2][:, :2]], axis=1).reshape(-1)

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        if self.general(exp):  # d log(R) = J_l⁻¹(log R)·ω
            Jl = left_jacobian_inverse(rotation_log(np.stack(walk.axes, axis=2)))
            J = np.concatenate([Jp, Jl @ Jr], axis=1)
        else:  # d(R[0:2, 2]) = (ω × z)[0:2]
            J = np.concatenate([Jp, np.cross(Jr, walk.axes[2][:, :, None], axis=1)[:, :2, :]], axis=1)
        return J.reshape(J.shape[0] * J.shape[1], -1)

    def user_robot(self, exp, values):
        """The arm without the hinge row: rows 2..n and the rod's d_n map back; row 1 of the
        model (α0, a0, θ1, d1) is the hinge placement, an unknown of the environment, so the
        arm keeps its own; the handle replaces the arm's tool in the model, so the tool stays."""
        if self.general(exp):
            return super().user_robot(exp, values)
        arm = convert(exp.robot, "mdh")
        placement = {p.name for p in arm.parameters if p.joint == 1 and p.family in
                     (Family.A, Family.ALPHA, Family.THETA, Family.D)}
        rod = exp.settings["rod"]
        dn = last_d(arm).name
        own = set(arm.all_parameter_names) - placement
        out = {nm: float(v) - (rod if nm == dn else 0.0) for nm, v in zip(exp.model.all_parameter_names, values)
               if nm in own and exp.model.parameter(nm).family is not Family.TOOL}
        return convert(arm.with_values(out), exp.robot.convention)

    def make_poses(self, exp, count: int, rng):
        model = exp.model
        zeros = (np.zeros(count, dtype=int), np.zeros(count))
        if self.general(exp):  # the first joint driven at random, the others by IK
            eye = np.eye(3)
            active = np.r_[False, np.ones(model.n - 1, bool)]
            Q = solve_ik(model, count, rng, lambda k: (np.zeros((k, 3)), np.tile(eye, (k, 1, 1))), active=active,
                         what="the closed loop")
            return (Q, *zeros)
        # Close the loop: T_0^n · T_n^{n+1} = Rz(h) for a random hinge angle h, so the arm's end
        # frame must be at Rz(h)·(T_n^{n+1})⁻¹; full-pose IK for the arm's joints with the hinge at 0.
        arm_active = np.r_[np.ones(model.n - 1, bool), False]

        def target(k):
            h = rng.uniform(-np.pi, np.pi, k)
            c, s = np.cos(h), np.sin(h)
            R = np.zeros((k, 3, 3))
            R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
            return np.zeros((k, 3)), R

        Q = solve_ik(model, count, rng, target, active=arm_active, what="the hinge loop (--placement)")
        Q[:, -1] = 0.0  # the hinge is not sensed; any residual rotation about z is its angle
        return (Q, *zeros)
