"""True experiments: a nominal robot file, the true robot (nominal + realistic errors), the
method's settings, and the data the true robot gives, written as `identify calibrate` reads it
(README.md "Calibration", the data-file column table).

The truth's errors (issue 15): 0.5 mm on every a and d, 0.05° on every α and θ, drawn as
N(0, e²). A parameter the method takes as known stays exact: the rod's d_n of fixed-point,
multi-point, plane and closed-loop ("known (a known length can fix the scale)"), because a
known value that is wrong is another experiment (the "d6 already the tip" case is that one,
built on purpose). Where a method has them free: a tracker frame (`--base free`) far from the
nominal base, the marker (`--tool free`) off by 0.5 mm per coordinate, the hinge placement and
handle (0.5 mm, 0.05°). A plane or a point is the environment's: the truth's own.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import arms, ik, kin, places
from .methods import true_residual

NOISE = 1e-5  # m, the 10 µm per measured coordinate (per length row for joint readings)
ANGLE_NOISE = 1e-5  # rad: 10 µrad on a measured rotation (pose) and on the loop's axis tilt
LENGTH_ERROR, ANGLE_ERROR = 5e-4, math.radians(0.05)
ROD = 0.1  # m, the probe rod the contact methods use unless a case says otherwise (the notes' rod)
RODS = (0.1, 0.07)  # m, multi-rod's two rods (the notes')
HANDLE = 0.05  # m, the hinge loop's handle offset
METHODS = ("position", "pose", "fixed-point", "multi-point", "multi-rod", "plane", "closed-loop")
JOINT_READINGS = ("fixed-point", "multi-point", "multi-rod", "plane", "closed-loop")


@dataclass(eq=False)
class Setup:
    method: str
    nominal: arms.Arm  # the robot file given to identify
    true: arms.Arm  # the true robot
    options: dict  # CLI options, e.g. {"--point": "0.5,0.1,0.3"}
    settings: dict  # the truth's environment: points, rods, plane, loop placement and handle
    noise: tuple = (NOISE, ANGLE_NOISE)
    label: str = ""
    errors: dict = field(default_factory=dict)  # name -> true − nominal (SI)

    @property
    def joint_readings(self) -> bool:
        return self.method in JOINT_READINGS

    def errors_option(self) -> str:
        """--errors: the tolerance the user states, the true robot's error sizes."""
        return f"{LENGTH_ERROR * 1e3:.6g}mm,{math.degrees(ANGLE_ERROR):.6g}deg"

    def noise_option(self) -> str:
        """--noise as identify reads it; the angle part is ours where the method has angle rows."""
        if self.method in ("pose", "closed-loop"):
            return f"{self.noise[0] * 1e6:.6g}um,{math.degrees(self.noise[1]):.6g}deg"
        return f"{self.noise[0] * 1e6:.6g}um"


@dataclass(eq=False)
class Data:
    Q: np.ndarray  # (N, n) joint readings
    columns: dict  # extra columns: group, rod, x, y, z, qx, qy, qz, qw
    noise: np.ndarray  # (N, rows) the noise realised (the true residual, for the sanity checks)


def _vec(v) -> str:
    return ",".join(repr(float(x) + 0.0) for x in v)


def tracker_frame(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A laser tracker's frame: 1.5–2.5 m from the robot, any heading, tilted up to 5°."""
    r, phi = rng.uniform(1.5, 2.5), rng.uniform(-np.pi, np.pi)
    xyz = np.array([r * np.cos(phi), r * np.sin(phi), rng.uniform(-0.5, 0.5)])
    rpy = np.array([*np.radians(rng.uniform(-5, 5, 2)), rng.uniform(-np.pi, np.pi)])
    return xyz, rpy


def environment(method: str, nominal: arms.Arm, rng: np.random.Generator, rod: float,
                plane_tilt: float = 30.0) -> tuple[dict, dict]:
    """(options, settings) of a joint-readings method's environment on the nominal arm with the
    rod `rod` on it: the touched point(s), the plane, the hinge placement. What the robot file
    declares (`defaults:`) is used and not passed; otherwise the truth chooses (places.py) and
    passes it as the option."""
    opts: dict = {}
    if method in ("fixed-point", "multi-point", "multi-rod"):
        rods = list(RODS) if method == "multi-rod" else [rod]
        key = "points" if method == "multi-point" else "point"
        if key in nominal.defaults:
            given = nominal.defaults["points"] if key == "points" else [nominal.defaults["point"]]
            pts = [np.array(p) for p in given]
        else:
            P1 = places.choose_point(nominal, rng, rods)
            pts = [P1] if key == "point" else [P1, places.choose_point(nominal, rng, rods, avoid=P1)]
            opts[f"--{key}"] = ";".join(_vec(p) for p in pts)
        if method == "multi-rod":
            opts["--rods"] = _vec(RODS)
        return opts, {"points": [p.tolist() for p in pts], "rods": rods}
    if method == "plane":
        plane = nominal.defaults.get("plane")
        if plane is None:
            plane = places.choose_plane(nominal, rng, rod, plane_tilt)
            opts["--plane"] = _vec(plane)
        n = np.asarray(plane[:3], dtype=float)
        return opts, {"plane": (*(n / np.linalg.norm(n)).tolist(), plane[3] / float(np.linalg.norm(n))), "rod": rod}
    if method == "closed-loop":
        pl = nominal.defaults.get("placement")
        if pl is None:
            pl, _ = places.choose_placement(nominal, rng, HANDLE, rod)
            opts["--placement"] = _vec([math.degrees(pl[0]), pl[1], math.degrees(pl[2]), pl[3]])
        opts["--handle"] = repr(HANDLE)
        return opts, places.loop_settings(pl, HANDLE, rod)
    return opts, {}


def make_setup(method: str, nominal: arms.Arm, rng: np.random.Generator, base: str = "known", tool: str = "known",
               rod: float | None = ROD, true_rod: float | None = None, label: str = "",
               plane_tilt: float = 30.0, env: tuple | None = None) -> Setup:
    """The experiment of `method` on `nominal` with a fresh true robot. `rod`: the rod passed as
    --rod (None: no option, identify's default); `true_rod`: the rod physically on the arm
    (default: `rod`, or 0 when no option is passed). `env`: the environment (options, settings)
    of `environment`, chosen with `rng` when not given."""
    phys_rod = true_rod if true_rod is not None else (rod if rod is not None else 0.0)
    opts: dict = {} if rod is None or method in ("position", "pose", "multi-rod") else {"--rod": repr(rod)}
    skip = (arms.last_d(nominal),) if method in ("fixed-point", "multi-point", "plane", "closed-loop") else ()
    true = arms.perturb(nominal, rng, LENGTH_ERROR, ANGLE_ERROR, skip=skip)
    env_opts, settings = env if env is not None else environment(method, nominal, rng, phys_rod, plane_tilt)
    opts.update(env_opts)
    settings = dict(settings)
    if method in ("position", "pose"):
        opts["--base"] = base
        if method == "position":
            opts["--tool"] = tool
        if base == "free":
            xyz, rpy = tracker_frame(rng)
            true = true.with_values({f"base_{a}": v for a, v in zip(("x", "y", "z", "roll", "pitch", "yaw"),
                                                                    (*xyz, *rpy))})
        if tool == "free":
            true = true.with_values({f"tool_{a}": v + LENGTH_ERROR * rng.standard_normal()
                                     for a, v in zip("xyz", nominal.tool_xyz)})
    elif method == "closed-loop":  # the hinge's placement and handle are the environment's: not exact either
        pl = settings["placement"]
        e = rng.standard_normal(7) * np.array([ANGLE_ERROR, LENGTH_ERROR, ANGLE_ERROR, LENGTH_ERROR,
                                               ANGLE_ERROR, LENGTH_ERROR, LENGTH_ERROR])
        settings = places.loop_settings(np.add(pl, e[:4]), HANDLE + e[5], phys_rod, e[4], e[6])
        settings["nominal_placement"] = tuple(pl)
    elif method not in METHODS:
        raise ValueError(method)
    nv, tv = nominal.values(), true.values()
    errors = {k: tv[k] - nv.get(k, 0.0) for k in tv if tv[k] != nv.get(k, 0.0)}
    return Setup(method, nominal, true, opts, settings, label=label, errors=errors)


def measure(setup: Setup, count: int, rng: np.random.Generator) -> Data:
    """`count` poses of the true robot with noise, by the method's definition (methods.py)."""
    m, s, arm = setup.method, setup.settings, setup.true
    sl, sa = setup.noise
    if m in ("position", "pose"):
        Q = arm.random_q(count, rng)
        T = arm.fk(Q)
        p = T[:, :3, 3] + sl * rng.standard_normal((count, 3))
        cols = dict(zip("xyz", p.T))
        if m == "pose":
            R = kin.rotvec_matrix(sa * rng.standard_normal((count, 3))) @ T[:, :3, :3]
            cols.update(zip(("qx", "qy", "qz", "qw"), kin.quaternion(R).T))
        return Data(Q, cols, true_residual(setup, Q, cols))
    if m in ("fixed-point", "multi-point", "multi-rod"):
        pts = np.asarray(s["points"])
        labels = [(g, r) for g in range(len(pts)) for r in s["rods"]]
        Qs, cols = [], {"group": [], "rod": []}
        for k, (g, r) in enumerate(labels):
            c = count // len(labels) + (k < count % len(labels))

            def make(b, g=g, r=r):
                T = pts[g] + sl * rng.standard_normal((b, 3))
                return places.contact_residual(arm, s["rods"][0], np.full(b, r), T), T
            Q, _ = ik.sample(make, arm, c, rng)
            Qs.append(Q)
            cols["group"].append(np.full(c, g))
            cols["rod"].append(np.full(c, r))
        Q = np.concatenate(Qs)
        cols = {k: np.concatenate(v) for k, v in cols.items()}
        keep = {"multi-point": "group", "multi-rod": "rod"}.get(m)  # the column the method's file has
        cols = {k: v for k, v in cols.items() if k == keep}
        return Data(Q, cols, true_residual(setup, Q, cols))
    if m == "plane":
        n, h = np.asarray(s["plane"][:3]), s["plane"][3]

        def make(b):
            e = sl * rng.standard_normal(b)
            return (lambda Q, idx: (arm.tip(Q, s["rod"]) @ n - h - e[idx])[:, None]), e[:, None]
        Q, _ = ik.sample(make, arm, count, rng)
        return Data(Q, {}, true_residual(setup, Q, {}))
    if m == "closed-loop":
        def make(b):
            eps = np.c_[sl * rng.standard_normal((b, 3)), sa * rng.standard_normal((b, 2))]
            return places.loop_problem(arm, s, rng, b, eps), eps
        Q, _ = ik.sample(make, arm, count, rng)
        return Data(Q, {}, true_residual(setup, Q, {}))
    raise ValueError(m)


def data_csv(data: Data) -> str:
    """The data file: q1..qn, then the method's columns, 17 significant digits."""
    names = [f"q{i + 1}" for i in range(data.Q.shape[1])] + list(data.columns)
    cols = [data.Q[:, i] for i in range(data.Q.shape[1])] + [np.asarray(v) for v in data.columns.values()]
    lines = [",".join(names)]
    for k in range(data.Q.shape[0]):
        cells = []
        for nm, c in zip(names, cols):
            cells.append(str(int(c[k])) if nm == "group" else repr(float(c[k]) + 0.0))
        lines.append(",".join(cells))
    return "\n".join(lines) + "\n"


def poses_csv(data: Data) -> str:
    """The poses file of the data's poses (q's and group/rod), for `identify poses`."""
    keep = {k: v for k, v in data.columns.items() if k in ("group", "rod")}
    return data_csv(Data(data.Q, keep, data.noise))


__all__ = ["ANGLE_NOISE", "Data", "HANDLE", "JOINT_READINGS", "METHODS", "NOISE", "ROD", "RODS", "Setup", "data_csv",
           "environment", "make_setup", "measure", "poses_csv", "tracker_frame"]
