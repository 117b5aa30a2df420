"""Serial arms for the truth: a plain record, its own robot-file reader and writer (the YAML
schema of README.md "Robot files", parsed here from the YAML document, not by kinident), random
MDH/DH 6R arms, and realistic errors.

Parameter names follow the notes: an MDH row i (1-based) holds a_{i-1}, alpha_{i-1}, theta_i,
d_i; a DH row i holds a_i, alpha_i, theta_i, d_i. Everything is SI inside.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from . import kin

MODELS = Path(__file__).resolve().parents[2] / "kinident" / "models"
COLS = ("a", "alpha", "theta", "d")  # the columns of Arm.rows
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}
ANGLE_UNITS = {"deg": math.pi / 180, "rad": 1.0}


@dataclass(frozen=True, eq=False)
class Arm:
    name: str
    convention: str  # "mdh" or "dh"
    rows: np.ndarray  # (n, 4): a, alpha, theta, d per file row, SI
    types: tuple  # "R" or "P" per joint
    limits: np.ndarray  # (n, 2) SI
    base_xyz: np.ndarray = field(default_factory=lambda: np.zeros(3))
    base_rpy: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tool_xyz: np.ndarray = field(default_factory=lambda: np.zeros(3))
    tool_rpy: np.ndarray | None = None
    defaults: dict = field(default_factory=dict)  # SI: point, points, plane, rod, rods, placement, handle

    @property
    def n(self) -> int:
        return len(self.rows)

    @property
    def reach(self) -> float:
        """Σ|a| + Σ|d| + |tool|: an upper bound on the tip's distance from the first axis."""
        return float(np.abs(self.rows[:, 0]).sum() + np.abs(self.rows[:, 3]).sum() + np.linalg.norm(self.tool_xyz))

    def names(self) -> list[str]:
        """The link parameter names, in the rows' order: a, alpha, theta, d of each row."""
        out = []
        for i in range(1, self.n + 1):
            r = i - 1 if self.convention == "mdh" else i
            out += [f"a{r}", f"alpha{r}", f"theta{i}", f"d{i}"]
        return out

    def values(self) -> dict[str, float]:
        out = dict(zip(self.names(), self.rows.reshape(-1).tolist()))
        for part in ("base", "tool"):
            for ax, v in zip("xyz", getattr(self, f"{part}_xyz")):
                out[f"{part}_{ax}"] = float(v)
        for ax, v in zip(("roll", "pitch", "yaw"), self.base_rpy):
            out[f"base_{ax}"] = float(v)
        if self.tool_rpy is not None:
            for ax, v in zip(("roll", "pitch", "yaw"), self.tool_rpy):
                out[f"tool_{ax}"] = float(v)
        return out

    def with_values(self, changes: dict[str, float]) -> "Arm":
        """A copy with some parameters (by name, SI) changed."""
        rows = self.rows.copy().reshape(-1)
        names = self.names()
        frames = {"base_xyz": self.base_xyz.copy(), "base_rpy": self.base_rpy.copy(),
                  "tool_xyz": self.tool_xyz.copy(),
                  "tool_rpy": None if self.tool_rpy is None else self.tool_rpy.copy()}
        for nm, v in changes.items():
            if nm in names:
                rows[names.index(nm)] = v
                continue
            part, ax = nm.split("_")
            if ax in "xyz":
                frames[f"{part}_xyz"]["xyz".index(ax)] = v
            else:
                key = f"{part}_rpy"
                if frames[key] is None:
                    frames[key] = np.zeros(3)
                frames[key][("roll", "pitch", "yaw").index(ax)] = v
        return dataclasses.replace(self, rows=rows.reshape(-1, 4), **frames)

    def fk(self, Q, rod: float = 0.0) -> np.ndarray:
        """(N, 4, 4) base·chain·tool, with a probe rod `rod` added to d_n (the methods' rod)."""
        extra = np.zeros(self.n)
        extra[-1] = rod
        T = kin.chain(self.convention, self.rows, self.types, Q, extra)
        return kin.frame(self.base_xyz, self.base_rpy)[None] @ T @ kin.frame(self.tool_xyz, self.tool_rpy)[None]

    def tip(self, Q, rod: float = 0.0, delta=None) -> np.ndarray:
        """(N, 3) the tool point with the rod on d_n, moved by `delta` (N,) along the tool z axis
        (the further rods of multi-rod)."""
        T = self.fk(Q, rod)
        p = T[:, :3, 3]
        return p if delta is None else p + np.asarray(delta)[:, None] * T[:, :3, 2]

    def random_q(self, count: int, rng: np.random.Generator) -> np.ndarray:
        lo, hi = self.limits[:, 0], self.limits[:, 1]
        return lo + (hi - lo) * rng.random((count, self.n))


# -- robot files ------------------------------------------------------------------------------
def read_robot(path_or_name) -> Arm:
    """An Arm from a robot YAML file or a built-in's name (kinident/models/NAME.yaml)."""
    path = Path(path_or_name)
    if not path.suffix:
        path = MODELS / f"{path_or_name}.yaml"
    return arm_from_doc(yaml.safe_load(path.read_text(encoding="utf-8")))


def arm_from_doc(doc: dict) -> Arm:
    units = doc.get("units") or {}
    L, A = LENGTH_UNITS[units.get("length", "m")], ANGLE_UNITS[units.get("angle", "deg")]
    conv = doc.get("convention", "mdh")
    if conv not in ("mdh", "dh"):
        raise ValueError(f"the truth handles mdh and dh robots, not {conv}")
    rows, types, limits = [], [], []
    for j in doc["joints"]:
        if "beta" in j or j.get("passive") or j.get("gain", 1) != 1 or j.get("compliance", 0):
            raise ValueError("the truth handles plain rows (no beta, passive joints, gains, compliance)")
        kind = j.get("type", "R")
        rows.append([j["a"] * L, j["alpha"] * A, j["theta"] * A, j.get("d", 0.0) * L])
        types.append(kind)
        q_unit = A if kind == "R" else L
        limits.append([v * q_unit for v in j["limits"]] if "limits" in j else [-math.pi, math.pi])
    kw = {}
    for part in ("base", "tool"):
        d = doc.get(part) or {}
        if "xyz" in d:
            kw[f"{part}_xyz"] = np.array(d["xyz"], dtype=float) * L
        if "rpy" in d:
            kw[f"{part}_rpy"] = np.array(d["rpy"], dtype=float) * A
    return Arm(doc.get("name", "robot"), conv, np.array(rows, dtype=float), tuple(types),
               np.array(limits, dtype=float), defaults=_defaults(doc.get("defaults") or {}, L, A), **kw)


def _defaults(raw: dict, L: float, A: float) -> dict:
    out = {}
    for key, v in raw.items():
        if key in ("point",):
            out[key] = tuple(x * L for x in v)
        elif key == "points":
            out[key] = tuple(tuple(x * L for x in p) for p in v)
        elif key == "plane":
            out[key] = (*v[:3], v[3] * L)
        elif key in ("rod", "handle"):
            out[key] = v * L
        elif key == "rods":
            out[key] = tuple(x * L for x in v)
        elif key == "placement":
            out[key] = (v[0] * A, v[1] * L, v[2] * A, v[3] * L)
    return out


def _num(v: float) -> str:
    return repr(float(v) + 0.0)  # 17 significant digits, no "-0.0"


def robot_text(arm: Arm) -> str:
    """The robot file of `arm` (metres and degrees), values to 17 significant digits."""
    deg = 180 / math.pi
    lines = [f"name: {arm.name}", f"convention: {arm.convention}", "units: {length: m, angle: deg}", "joints:"]
    for (a, al, th, d), kind, (lo, hi) in zip(arm.rows, arm.types, arm.limits):
        s = deg if kind == "R" else 1.0
        lines.append(f"  - {{type: {kind}, a: {_num(a)}, alpha: {_num(al * deg)}, theta: {_num(th * deg)}, "
                     f"d: {_num(d)}, limits: [{_num(lo * s)}, {_num(hi * s)}]}}")
    vec = lambda v, s=1.0: "[" + ", ".join(_num(x * s) for x in v) + "]"  # noqa: E731
    lines.append(f"base: {{xyz: {vec(arm.base_xyz)}, rpy: {vec(arm.base_rpy, deg)}}}")
    rpy = "" if arm.tool_rpy is None else f", rpy: {vec(arm.tool_rpy, deg)}"
    lines.append(f"tool: {{xyz: {vec(arm.tool_xyz)}{rpy}}}")
    d = arm.defaults
    if d:
        lines.append("defaults:")
        for key, v in d.items():
            if key == "points":
                lines.append(f"  points: [{', '.join(vec(p) for p in v)}]")
            elif key == "placement":
                lines.append(f"  placement: {vec([v[0] * deg, v[1], v[2] * deg, v[3]])}")
            elif key in ("rod", "handle"):
                lines.append(f"  {key}: {_num(v)}")
            else:
                lines.append(f"  {key}: {vec(v)}")
    return "\n".join(lines) + "\n"


def write_robot(arm: Arm, path) -> Path:
    path = Path(path)
    path.write_text(robot_text(arm), encoding="utf-8")
    return path


# -- random arms and errors -------------------------------------------------------------------
def random_arm(rng: np.random.Generator, convention: str = "mdh", name: str = "random6r", tip: bool = True,
               base: bool = False) -> Arm:
    """A generic 6R arm: twists near 0 or ±90° with a random part (never exactly parallel or
    perpendicular), link lengths and offsets of a real arm's size, joint offsets up to ±30°,
    a random tip (a point 3–12 cm from the flange) and optionally a random base placement."""
    n = 6
    alpha = np.radians(rng.choice([-90.0, 0.0, 90.0], n) + rng.uniform(-20, 20, n))
    a = rng.uniform(0.0, 0.4, n)
    d = rng.uniform(-0.15, 0.3, n)
    theta = np.radians(rng.uniform(-30, 30, n))
    if convention == "mdh":  # a0, alpha0 place axis 1 in the base frame: small
        a[0], alpha[0] = rng.uniform(0, 0.05), np.radians(rng.uniform(-5, 5))
    rows = np.stack([a, alpha, theta, d], axis=1)
    limits = np.tile(np.radians([-170.0, 170.0]), (n, 1))
    kw = {}
    if tip:
        u = rng.standard_normal(3)
        kw["tool_xyz"] = u / np.linalg.norm(u) * rng.uniform(0.03, 0.12) + np.array([0, 0, 0.05])
    if base:
        kw["base_xyz"], kw["base_rpy"] = rng.uniform(-0.2, 0.2, 3), np.radians(rng.uniform(-10, 10, 3))
    return Arm(name, convention, rows, ("R",) * n, limits, **kw)


def perturb(arm: Arm, rng: np.random.Generator, length: float = 5e-4, angle: float = math.radians(0.05),
            names=None, skip=()) -> Arm:
    """The arm with an error N(0, e²) on each parameter in `names` (default: every a, d, α, θ),
    e = `length` for lengths and `angle` for angles; `skip` names stay exact."""
    names = arm.names() if names is None else list(names)
    vals = arm.values()
    out = {}
    for nm in names:
        if nm in skip:
            continue
        is_angle = nm.startswith(("alpha", "theta")) or nm.endswith(("roll", "pitch", "yaw"))
        out[nm] = vals.get(nm, 0.0) + (angle if is_angle else length) * rng.standard_normal()
    return arm.with_values(out)


def last_d(arm: Arm) -> str:
    return f"d{arm.n}"


__all__ = ["Arm", "arm_from_doc", "last_d", "perturb", "random_arm", "read_robot", "robot_text", "write_robot"]
