"""`plane`: the tip touches a plane (Zhong & Lewis 1995; Ikits & Hollerbach 1997).

One distance equation per pose: n·p − h = 0. The plane is unknown by default: its tilt (two
small rotations of the normal, radians) and its offset h (metres) join the unknowns;
`--plane-known` takes it as given.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kinematics import random_configurations, solve_ik, tool_pose
from ..model import Unit
from ..model.rotations import cross
from ..model.parameters import method_parameter
from .base import Method, MethodModel
from .checks import mismatch, plane_fit
from .contact import ROD_HELP, last_d, rod_of, rod_off, tip_text, with_rod
from .defaults import derived_note, plane_for, workspace
from .options import Options, flag, length, option, vector


def _plane(value, where: str) -> tuple[float, float, float, float]:
    """nx,ny,nz,h with n·p = h; normalised, so that n is a unit vector and h its distance."""
    nx, ny, nz, h = vector(4)(value, where)
    norm = float(np.linalg.norm([nx, ny, nz]))
    if norm == 0.0:
        raise InputError("the normal must not be zero", where)
    return (nx / norm + 0.0, ny / norm + 0.0, nz / norm + 0.0, h / norm + 0.0)


@dataclass(frozen=True)
class PlaneOptions(Options):
    plane: tuple | None = option(help="the plane as nx,ny,nz,h with n·p = h (metres; default: the robot file's, "
                                 "else derived from the robot's workspace)", parse=_plane, metavar="NX,NY,NZ,H")
    plane_known: bool | None = option(help="the plane is known (default: unknown)", parse=flag, flag=True)
    rod: float | None = option(help=ROD_HELP, parse=length, metavar="M")


def targets(model, n: np.ndarray, h: float, k: int, rng: np.random.Generator) -> np.ndarray:
    """k target points on the plane n·p = h where the tip can be: the tips of random
    configurations projected onto the plane (a planar arm's tips stay on a line of a plane
    across its own, which uniform targets would never meet)."""
    p, _ = tool_pose(model, random_configurations(model, k, rng), model.values, np.zeros(k))
    return p - (p @ n - h)[:, None] * n


def tangents(n0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.eye(3)[int(np.argmin(np.abs(n0)))]
    t1 = cross(n0, a)
    t1 /= np.linalg.norm(t1)
    return t1, cross(n0, t1)


class Plane(Method):
    name = "plane"
    measures = "joint readings while the tip touches a plane"
    rotation_rows = False
    Options = PlaneOptions
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        rod, rod_from = rod_of(options, robot)
        known_plane = bool(options.plane_known)
        model = with_rod(robot, rod)
        plane, origin, notes = options.plane or robot.defaults.get("plane"), "given", ()
        if plane is None:
            plane, origin = plane_for(model, targets), "derived"
            if plane is None:
                raise InputError(f"found no plane that {robot.name}'s tip reaches reliably; give one", "--plane")
            normal = ", ".join(f"{v:.4g}" for v in plane[:3])
            notes = (derived_note(f"The plane n·p = h with n = ({normal}), h = {plane[3]:g} m", robot.name, "--plane"),)
        plane = _plane(plane, "--plane")
        unknowns, values = (), np.zeros(0)
        if not known_plane:
            unknowns = (method_parameter("plane_u", Unit.ANGLE), method_parameter("plane_v", Unit.ANGLE),
                        method_parameter("plane_h", Unit.LENGTH))
            values = np.array([0.0, 0.0, plane[3]])
        dn = last_d(model)
        settings = {"plane": list(plane), "plane_known": known_plane, "rod": rod, "plane_from": origin,
                    "tip": tip_text(model, rod, rod_from)}
        return MethodModel(model, unknowns, values, {dn.name: model.joints[-1].d}, (), settings, notes)

    def row_units(self, exp):
        return (Unit.LENGTH,)

    def validation_model(self, exp):
        return rod_off(exp.model, exp.settings["rod"])

    def normal(self, exp, unknowns):
        """The unit normal n, the offset h and dn/du, dn/dv (None for a known plane)."""
        n0 = np.array(exp.settings["plane"][:3])
        if exp.settings["plane_known"]:
            return n0, exp.settings["plane"][3], None
        t1, t2 = tangents(n0)
        u, v, h = unknowns
        m = n0 + u * t1 + v * t2
        norm = np.linalg.norm(m)
        n = m / norm
        dn = [(t - n * (n @ t)) / norm for t in (t1, t2)]  # derivative of the unit normal
        return n, h, dn

    def make_poses(self, exp, count: int, rng):
        n, h, _ = self.normal(exp, exp.unknown_values)
        try:
            Q = solve_ik(exp.model, count, rng, lambda k: (targets(exp.model, n, h, k, rng), None), what="--plane")
        except InputError:
            raise InputError(self._unreachable(exp, n, h), "--plane") from None
        return Q, np.zeros(count, dtype=int), np.zeros(count)

    def _unreachable(self, exp, n, h) -> str:
        tips = workspace(exp.model)
        dist = np.abs(tips @ n - h)
        text = (f"the plane n·p = h with n = ({', '.join(f'{v:.4g}' for v in n)}), h = {h:g} m is out of reach: IK "
                f"from random starts within the joint limits found too few poses on it; it is {dist.min():.3f} m "
                f"from the nearest of {len(tips):,} sampled tip positions")
        other = plane_for(exp.model, targets)
        if other is not None:
            text += f"; try --plane {','.join(f'{v:.6g}' for v in other)}"
        return text

    def check_poses(self, exp, source: str, strict: bool = True) -> list[str]:
        tips, _ = tool_pose(exp.model, exp.Q, exp.model.values, exp.rod)
        if exp.settings["plane_known"]:
            n, h = np.array(exp.settings["plane"][:3]), exp.settings["plane"][3]
            return mismatch(exp, source, float(np.max(np.abs(tips @ n - h))), what="the tips are not on the plane",
                            strict=strict)
        _, _, off = plane_fit(tips)
        return mismatch(exp, source, off, what="the tips are not on one plane", strict=strict)

    def _per_group(self, exp, unknowns):
        """The planes of a stacked evaluation (finite.py: each refit problem its own copy of the
        poses, told apart by group labels, and its own 3 unknowns): n (N, 3) and h (N,) per
        pose, or None for the one plane of an ordinary experiment."""
        U = np.asarray(unknowns, dtype=float)
        if exp.settings["plane_known"] or U.size == 3:
            return None
        W = U.reshape(-1, 3)
        n0 = np.array(exp.settings["plane"][:3])
        t1, t2 = tangents(n0)
        m = n0[None, :] + W[:, :1] * t1[None, :] + W[:, 1:2] * t2[None, :]
        n = m / np.linalg.norm(m, axis=1)[:, None]
        return n[exp.group], W[exp.group, 2]

    def residual(self, exp, obs, values, unknowns):
        p, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        stacked = self._per_group(exp, unknowns)
        if stacked is not None:
            return np.einsum("ni,ni->n", p, stacked[0]) - stacked[1]
        n, h, _ = self.normal(exp, unknowns)
        return p @ n - h

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        stacked = self._per_group(exp, unknowns)
        if stacked is not None:
            return np.einsum("ni,nip->np", stacked[0], Jp)
        n, _, _ = self.normal(exp, unknowns)
        return np.einsum("i,nip->np", n, Jp)

    def unknown_columns(self, exp, obs, values, unknowns, point):
        _, _, dn = self.normal(exp, unknowns)
        N = exp.Q.shape[0]
        if dn is None:
            return np.zeros((N, 0))
        return np.stack([point @ dn[0], point @ dn[1], -np.ones(N)], axis=1)
