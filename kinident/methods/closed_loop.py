"""`closed-loop`: joint readings only, the end effector holding a door handle whose hinge is a
passive joint (Bennett & Hollerbach 1991), or any robot file with `loop: closed`.

Door-hinge loop (an open arm): the hinge frame is the world frame; the arm is placed by row 1
(`--placement`, else the robot file's `defaults.placement`, else one derived from the arm's
workspace: `derived_placement`; puma560 declares α0 = 90°, a0 = 0.5 m, θ1 = 0, d1 = 0.2 m, the
reference loop) and a row n+1 is added for the handle
(α_n = 0, a_n = 0.05 m, d_{n+1} = 0, θ_{n+1} = the hinge angle, passive). The loop closes
when T_0^{n+1} = Rz(θ_hinge) with zero translation: 5 equations per pose, the translation and
the tilt entries R[0,2], R[1,2]. The sixth, the hinge angle, is computed.

General loop (`loop: closed`, all joints sensed, e.g. the four-bar): the tool frame must
coincide with the base frame: 6 equations per pose, the translation and log(R).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from ..errors import InputError
from ..kinematics import random_configurations, solve_ik, tool_pose, walk
from ..kinematics.ik import ik_attempts
from ..model import Family, Joint, Unit, convert
from ..model.rotations import cross, left_jacobian_inverse, rotation_log
from .base import Method, MethodModel
from .checks import mismatch
from .contact import last_d, rod_of, tip_text, with_rod
from .defaults import ATTEMPTS, DERIVE_SEED, LOOSE_RATE, SAMPLES, derived_note
from .options import Options, length, option, vector

HANDLE = 0.05  # a_n, m: the handle offset from the hinge axis
PLACEMENT_CANDIDATES = 12  # hinge placements tried when deriving one


@dataclass(frozen=True)
class ClosedLoopOptions(Options):
    placement: tuple | None = option(help="row 1 of the hinge loop as alpha0_deg,a0,theta1_deg,d1 (default: the "
                                     "robot's, else derived from its workspace)", parse=vector(4),
                                     metavar="A0,a0,T1,d1")
    handle: float | None = option(help=f"handle offset a_n from the hinge axis, m (default {HANDLE})",
                                  parse=length, metavar="M")
    rod: float | None = option(help="rod along the last arm z axis, m (default: the robot file's `defaults: rod`, "
                               "else none); known (a known length can fix the scale)", parse=length, metavar="M")


def _hinge_target(rng):
    """Targets of the hinge loop: T_0^{n+1} = Rz(h), zero translation, h uniform."""
    def target(k):
        h = rng.uniform(-np.pi, np.pi, k)
        c, s = np.cos(h), np.sin(h)
        R = np.zeros((k, 3, 3))
        R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
        return np.zeros((k, 3)), R
    return target


def hinge_model(arm, placement, handle: float, name: str, link=(0.0, 0.0)):
    """The loop's model: the arm (with its rod) placed by row 1 = `placement` (α0, a0, θ1, d1;
    SI) relative to the hinge frame, and a passive row n+1 for the handle. `link` = (a, α): the
    arm's own last link beyond its last joint frame (a DH arm's a_n, α_n), which the handle row
    carries (α_n = α, a_n = a + handle), so that it stays a parameter of the loop."""
    a0, l0, t1, d1 = placement
    first = replace(arm.joints[0], alpha=a0, a=l0, theta=t1, d=d1)
    hinge = Joint("R", a=handle + link[0], d=0.0, alpha=link[1], theta=0.0, limits=(-np.pi, np.pi), passive=True)
    return replace(arm, name=name, joints=(first, *arm.joints[1:], hinge), tool_xyz=(0.0, 0.0, 0.0), tool_rpy=None)


def hinge_placement(arm, handle: float, Q: np.ndarray, link=(0.0, 0.0)) -> tuple[np.ndarray, np.ndarray]:
    """Row-1 placements (K, 4) that put the hinge axis on the handle's axis at configurations
    Q (K, n) of the arm (q1 = 0), and how far (K,) the loop then is from closing there.

    In frame 1 the handle frame H is F(q2..qn)·Rx(α)·Tx(a + handle) (`link` = (a, α), see
    hinge_model); its z axis is the hinge axis. The
    MDH row 1 Rx(α0)·Tx(a0)·Rz(θ1)·Tz(d1) runs from the hinge (world) frame along the common
    normal of the hinge axis and axis 1, so the world origin is the foot of that normal on the
    hinge axis; the loop closes at Q when that foot is H's origin, and the distance along the
    hinge axis between the two is returned (0 for parallel axes, where any foot will do)."""
    zero = replace(arm.joints[0], alpha=0.0, a=0.0, theta=0.0, d=0.0)
    bare = replace(arm, joints=(zero, *arm.joints[1:]), tool_xyz=(0.0, 0.0, 0.0), tool_rpy=None)
    Q = Q.copy()
    Q[:, 0] = 0.0
    w = walk(bare, Q)
    o = w.origin + (handle + link[0]) * w.axes[0]
    u = np.cos(link[1]) * w.axes[2] - np.sin(link[1]) * w.axes[1]  # Rx(α)·z
    ez = np.array([0.0, 0.0, 1.0])
    b = u[:, 2]
    uo = np.einsum("ij,ij->i", u, o)
    par = 1.0 - b * b < 1e-12  # parallel axes (|sin| < 1e-6)
    den = np.where(par, 1.0, 1.0 - b * b)
    s = np.where(par, o[:, 2], (o[:, 2] - b * uo) / den)
    t = np.where(par, 0.0, s * b - uo)
    pA = s[:, None] * ez
    pB = o + t[:, None] * u
    gap = pA - pB
    a0 = np.linalg.norm(gap, axis=1)
    cross = np.cross(u, ez)
    cross_n = np.linalg.norm(cross, axis=1)
    fallback = np.where(cross_n[:, None] > 1e-12, cross / np.maximum(cross_n, 1e-300)[:, None], np.array([1.0, 0, 0]))
    xw = np.where(a0[:, None] > 1e-12, gap / np.maximum(a0, 1e-300)[:, None], fallback)
    yw = np.cross(u, xw)
    alpha0 = np.arctan2(-yw[:, 2], u[:, 2])
    theta1 = np.arctan2(np.cross(xw, np.array([1.0, 0, 0]))[:, 2], xw[:, 0])
    return np.stack([alpha0, a0, theta1, -s], axis=1), np.abs(t)


@lru_cache(maxsize=32)
def derived_placement(arm, handle: float, name: str, link=(0.0, 0.0)) -> tuple[float, float, float, float] | None:
    """A hinge placement (SI) whose loop IK closes most often from random starts, among the
    PLACEMENT_CANDIDATES closest to closing of SAMPLES sampled arm configurations."""
    rng = np.random.default_rng(DERIVE_SEED)
    Q = random_configurations(arm, SAMPLES, rng)
    pl, miss = hinge_placement(arm, handle, Q, link)
    order = np.argsort(miss, kind="stable")[:PLACEMENT_CANDIDATES]
    best, best_rate = None, LOOSE_RATE - 1e-12
    for k in order:
        cand = (round(float(np.degrees(pl[k, 0])), 2), round(float(pl[k, 1]), 4),
                round(float(np.degrees(pl[k, 2])), 2), round(float(pl[k, 3]), 4))
        si = (np.radians(cand[0]), cand[1], np.radians(cand[2]), cand[3])
        model = hinge_model(arm, si, handle, name, link)
        p_t, R_t = _hinge_target(rng)(ATTEMPTS)
        active = np.r_[np.ones(model.n - 1, bool), False]
        _, ok = ik_attempts(model, p_t, R_t, random_configurations(model, ATTEMPTS, rng), np.zeros(ATTEMPTS), active)
        if ok.mean() > best_rate:
            best, best_rate = si, float(ok.mean())
    return None if best is None else tuple(float(v) + 0.0 for v in best)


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
        arm, link = _arm(robot)
        handle = options.handle if options.handle is not None else robot.defaults.get("handle", HANDLE)
        rod, rod_from = rod_of(options, robot)
        arm = with_rod(arm, rod)
        notes = []
        if options.placement is not None:
            a, l0, t, d = options.placement
            pl, origin = (float(np.radians(a)), l0, float(np.radians(t)), d), "--placement"
        elif robot.defaults.get("placement") is not None:
            pl, origin = tuple(robot.defaults["placement"]), "robot"
        else:
            pl, origin = derived_placement(arm, handle, f"{robot.name}+hinge", link), "derived"
            if pl is None:
                raise InputError(f"found no hinge placement that {robot.name}'s arm can close a loop with (the "
                                 f"handle {handle:g} m off the hinge axis); give --placement", "--placement")
            notes.append(derived_note(f"The hinge placement (α0, a0, θ1, d1) = ({_placement_text(pl)})", robot.name,
                                      "--placement"))
        model = hinge_model(arm, pl, handle, f"{robot.name}+hinge", link)
        n = model.n
        rod_param = last_d(arm)
        hinge_angle = model.joint_variable(n - 1)
        handle_row = [p for p in model.parameters if p.joint == n and p.family in (Family.A, Family.ALPHA)]
        known_text = f" {rod_param.symbol} = {model.joints[n - 2].d:g} m (the rod) is the known length." if rod else ""
        notes.insert(0, f"{hinge_angle.symbol} is the hinge angle: computed from the loop, not measured.{known_text}")
        if any(link):
            notes.append(f"{', '.join(p.symbol for p in handle_row)} carry the arm's own last link (DH a{robot.n} = "
                         f"{link[0]:g} m, α{robot.n} = {np.degrees(link[1]):g}°) with the handle: only their sum with "
                         "the handle is seen, and the arm's part is written back with the handle at its nominal.")
        settings = {"loop": "hinge", "placement": [float(v) for v in pl], "placement_from": origin,
                    "handle": handle, "rod": rod, "link": [float(v) for v in link],
                    "tip": tip_text(arm, rod, rod_from) + f"; the handle {handle:g} m beyond it, off the hinge axis"}
        known = {rod_param.name: model.joints[n - 2].d} if rod else {}
        return MethodModel(model, known=known, computed=(hinge_angle.name,), settings=settings, notes=tuple(notes))
    def validation_model(self, exp):
        """The handle taken off again (and the rod): the arm's own tool point, in the handle
        row's frame at hinge angle 0, where it sits at (−handle, −rod·sin α_n, −rod·cos α_n)."""
        if self.general(exp):
            return exp.model
        s, m = exp.settings, exp.model
        alpha = m.joints[-1].alpha
        return replace(m, tool_xyz=(-s["handle"], -s["rod"] * np.sin(alpha), -s["rod"] * np.cos(alpha)))

    def environment(self, exp):
        """A door loop's row 1 places the arm relative to the hinge, and the handle row is the
        door's (with a DH arm's own a_n, α_n folded in): the setup, not the robot."""
        if self.general(exp):
            return set()
        n = exp.model.n
        return {p.name for p in exp.model.active_parameters if p.joint in (1, n)
                and p.family in (Family.A, Family.ALPHA, Family.THETA, Family.D)}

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
            J = np.concatenate([Jp, cross(Jr, walk.axes[2][:, :, None], axis=1)[:, :2, :]], axis=1)
        return J.reshape(J.shape[0] * J.shape[1], -1)

    def user_robot(self, exp, values):
        """The arm without the hinge row: rows 2..n and the rod's d_n map back; row 1 of the
        model (α0, a0, θ1, d1) is the hinge placement, an unknown of the environment, so the
        arm keeps its own; the handle replaces the arm's tool in the model, so the tool stays."""
        if self.general(exp):
            return super().user_robot(exp, values)
        arm, link = _arm(exp.robot)
        placement = {p.name for p in arm.parameters if p.joint == 1 and p.family in
                     (Family.A, Family.ALPHA, Family.THETA, Family.D)}
        rod = exp.settings["rod"]
        dn = last_d(arm).name
        own = set(arm.all_parameter_names) - placement
        out = {nm: float(v) - (rod if nm == dn else 0.0) for nm, v in zip(exp.model.all_parameter_names, values)
               if nm in own and exp.model.parameter(nm).family is not Family.TOOL}
        robot = convert(arm.with_values(out), exp.robot.convention)
        if exp.robot.convention != "dh":
            return robot
        n, m = exp.robot.n, exp.model
        a_n = float(values[m.index(f"a{n}")]) - exp.settings["handle"]  # the handle row carries the arm's a_n, α_n
        last = replace(robot.joints[-1], a=a_n, alpha=float(values[m.index(f"alpha{n}")]))
        return replace(robot, joints=(*robot.joints[:-1], last), tool_xyz=exp.robot.tool_xyz,
                       tool_rpy=exp.robot.tool_rpy)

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
        try:
            Q = solve_ik(model, count, rng, _hinge_target(rng), active=arm_active, what="the hinge loop (--placement)")
        except InputError:
            raise InputError(self._unreachable(exp), "--placement") from None
        Q[:, -1] = 0.0  # the hinge is not sensed; any residual rotation about z is its angle
        return (Q, *zeros)

    def _unreachable(self, exp) -> str:
        s = exp.settings
        text = (f"the arm cannot close the hinge loop placed at (α0, a0, θ1, d1) = ({_placement_text(s['placement'])}) "
                f"with the handle {s['handle']:g} m off the hinge axis (IK from random starts within the joint "
                "limits found too few closures)")
        arm = replace(exp.model, joints=exp.model.joints[:-1])
        other = derived_placement(arm, s["handle"], exp.model.name, tuple(s["link"]))
        if other is not None and not np.allclose(other, s["placement"]):
            text += f"; try --placement {_placement_option(other)}"
        return text

    def check_poses(self, exp, source: str, strict: bool = True) -> list[str]:
        r = self.residual(exp, None, exp.model.values, exp.unknown_values).reshape(exp.n_poses, -1)
        length = float(np.max(np.linalg.norm(r[:, :3], axis=1)))
        angle = float(np.max(np.abs(r[:, 3:])))
        return mismatch(exp, source, length, angle, what="the loop does not close",
                        hint="are these poses of another loop, placement or robot?", strict=strict)


def _arm(robot):
    """(the arm in MDH rows, `link`): a DH arm's last link (a_n, α_n, beyond its last joint
    frame) is taken out of the rows, for the handle row to carry (hinge_model); the arm's own
    tool is the handle's in a door loop."""
    if robot.convention != "dh":
        return convert(robot, "mdh"), (0.0, 0.0)
    last = robot.joints[-1]
    bare = replace(robot, joints=(*robot.joints[:-1], replace(last, a=0.0, alpha=0.0)), tool_xyz=(0.0, 0.0, 0.0),
                   tool_rpy=None)
    return convert(bare, "mdh"), (float(last.a), float(last.alpha))


def _placement_text(pl) -> str:
    return f"{np.degrees(pl[0]):.6g}°, {pl[1]:.6g} m, {np.degrees(pl[2]):.6g}°, {pl[3]:.6g} m"


def _placement_option(pl) -> str:
    return f"{np.degrees(pl[0]):.6g},{pl[1]:.6g},{np.degrees(pl[2]):.6g},{pl[3]:.6g}"

