"""`plane`: the tip touches a plane (Zhong & Lewis 1995; Ikits & Hollerbach 1997).

One distance equation per pose: n·p − h = 0. The plane is unknown by default: its tilt (two
small rotations of the normal, radians) and its offset h (metres) join the unknowns;
`--plane-known` takes it as given.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..kinematics import solve_ik, tool_pose
from ..model import Unit
from ..model.parameters import method_parameter
from .base import Method, MethodModel
from .contact import NOTES_ROD, last_d, with_rod
from .options import MAX_LENGTH, Options, flag, length, option, vector

DEFAULT_PLANE = (0.0, 0.0, 1.0, 0.3)  # z = 0.3 m, through the reference tables' point


def _plane(value, where: str) -> tuple[float, float, float, float]:
    """nx,ny,nz,h with n·p = h; normalised, so that n is a unit vector and h its distance."""
    nx, ny, nz, h = vector(4)(value, where)
    norm = float(np.linalg.norm([nx, ny, nz]))
    if norm == 0.0:
        raise InputError("the normal must not be zero", where)
    return (nx / norm + 0.0, ny / norm + 0.0, nz / norm + 0.0, h / norm + 0.0)


@dataclass(frozen=True)
class PlaneOptions(Options):
    plane: tuple | None = option(help="the plane as nx,ny,nz,h with n·p = h (metres; default: the robot's, "
                                 "else 0,0,1,0.3)", parse=_plane, metavar="NX,NY,NZ,H")
    plane_known: bool | None = option(help="the plane is known (default: unknown)", parse=flag, flag=True)
    rod: float | None = option(help=f"probe rod length along the last z axis, m (default {NOTES_ROD}); "
                               "known: it is the length reference", parse=length, metavar="M")


def tangents(n0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.eye(3)[int(np.argmin(np.abs(n0)))]
    t1 = np.cross(n0, a)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n0, t1)


class Plane(Method):
    name = "plane"
    measures = "joint readings while the tip touches a plane"
    Options = PlaneOptions
    min_poses = 1
    default_poses = 32

    def model(self, robot, options) -> MethodModel:
        plane = options.plane or robot.defaults.get("plane") or DEFAULT_PLANE
        plane = _plane(plane, "--plane")
        rod = NOTES_ROD if options.rod is None else options.rod
        known_plane = bool(options.plane_known)
        model = with_rod(robot, rod)
        unknowns, values = (), np.zeros(0)
        if not known_plane:
            unknowns = (method_parameter("plane_u", Unit.ANGLE), method_parameter("plane_v", Unit.ANGLE),
                        method_parameter("plane_h", Unit.LENGTH))
            values = np.array([0.0, 0.0, plane[3]])
        dn = last_d(model)
        settings = {"plane": list(plane), "plane_known": known_plane, "rod": rod}
        return MethodModel(model, unknowns, values, {dn.name: model.joints[-1].d}, (), settings)

    def row_units(self, exp):
        return (Unit.LENGTH,)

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
        t1, t2 = tangents(n)
        R = min(0.8 * exp.model.reach, MAX_LENGTH)

        def target(k):
            a, b = rng.uniform(-R, R, (2, k))
            return h * n + a[:, None] * t1 + b[:, None] * t2, None

        Q = solve_ik(exp.model, count, rng, target, what="--plane")
        return Q, np.zeros(count, dtype=int), np.zeros(count)

    def residual(self, exp, obs, values, unknowns):
        p, _ = tool_pose(exp.model, exp.Q, values, exp.rod)
        n, h, _ = self.normal(exp, unknowns)
        return p @ n - h

    def tool_rows(self, exp, obs, values, unknowns, Jp, Jr, walk):
        n, _, _ = self.normal(exp, unknowns)
        return np.einsum("i,nip->np", n, Jp)

    def unknown_columns(self, exp, obs, values, unknowns, point):
        _, _, dn = self.normal(exp, unknowns)
        N = exp.Q.shape[0]
        if dn is None:
            return np.zeros((N, 0))
        return np.stack([point @ dn[0], point @ dn[1], -np.ones(N)], axis=1)
