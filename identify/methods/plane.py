"""`plane`: the tip touches a plane (Zhong & Lewis 1995; Ikits & Hollerbach 1997).

One distance equation per pose: n·p − h = 0. The plane is unknown by default: its tilt (two
small rotations of the normal, radians) and its offset h (metres) join the unknowns;
`--plane-known` takes it as given.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .base import Method, Setup, empty_setup, parse_vector, tool_points, tool_pose
from .fixed_point import NOTES_ROD, with_rod

DEFAULT_PLANE = (0.0, 0.0, 1.0, 0.3)  # z = 0.3 m, through the notes' point


def _tangents(n0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = np.eye(3)[int(np.argmin(np.abs(n0)))]
    t1 = np.cross(n0, a)
    t1 /= np.linalg.norm(t1)
    return t1, np.cross(n0, t1)


class Plane(Method):
    name = "plane"
    measures = "joint readings while the tip touches a plane"
    rows_per_pose = 1
    min_poses = 1
    default_poses = 32

    def add_options(self, parser) -> None:
        parser.add_argument("--plane", help="the plane as nx,ny,nz,h (n·p = h, metres; default 0,0,1,0.3)")
        parser.add_argument("--plane-known", action="store_true", help="the plane is known (default: unknown)")
        parser.add_argument("--rod", type=float, help="probe rod length along the last z axis, m (default 0.1)")

    def prepare(self, robot, options: dict) -> Setup:
        vals = parse_vector(options["plane"], "--plane", 4) if options.get("plane") else DEFAULT_PLANE
        n0 = np.array(vals[:3])
        if np.linalg.norm(n0) == 0:
            raise InputError("the normal must not be zero", "--plane")
        n0 = n0 / np.linalg.norm(n0)
        rod = NOTES_ROD if options.get("rod") is None else float(options["rod"])
        known = bool(options.get("plane_known"))
        kw = {} if known else dict(nuisance_names=("plane_u", "plane_v", "plane_h"),
                                   nuisance_values=np.array([0.0, 0.0, vals[3]]),
                                   nuisance_is_length=(False, False, True))
        model = with_rod(robot, rod)
        return empty_setup(self, model, options={"n0": n0.tolist(), "h": vals[3], "known": known}, **kw,
                           fixed={f"d{robot.n}": model.joints[-1].d})

    def _plane(self, setup, nuisance):
        n0 = np.array(setup.options["n0"])
        if setup.options["known"]:
            return n0, setup.options["h"], None
        t1, t2 = _tangents(n0)
        u, v, h = nuisance
        m = n0 + u * t1 + v * t2
        norm = np.linalg.norm(m)
        n = m / norm
        dn = [(t - n * (n @ t)) / norm for t in (t1, t2)]  # derivative of the unit normal
        return n, h, dn

    def make_poses(self, setup: Setup, count: int, rng) -> Setup:
        from ..poses.ik import solve_ik

        n, h, _ = self._plane(setup, setup.nuisance_values)
        t1, t2 = _tangents(n)
        R = 0.8 * setup.robot.reach

        def target(k):
            a, b = rng.uniform(-R, R, (2, k))
            return h * n + a[:, None] * t1 + b[:, None] * t2, None

        return self.with_poses(setup, solve_ik(setup.robot, count, rng, target, what="--plane"))

    def residual(self, setup: Setup, values, nuisance):
        p, _ = tool_pose(setup.robot, setup.Q, values, setup.rod)
        n, h, _ = self._plane(setup, nuisance)
        return p @ n - h

    def jacobian(self, setup: Setup, values, nuisance):
        p, Jp, _, _ = tool_points(setup.robot, setup.Q, values, setup.rod)
        n, h, dn = self._plane(setup, nuisance)
        Jr = np.einsum("i,nip->np", n, Jp)
        N = setup.n_poses
        Jn = np.zeros((N, 0)) if dn is None else np.stack([p @ dn[0], p @ dn[1], -np.ones(N)], axis=1)
        return Jr, Jn, np.ones(N, dtype=bool)
