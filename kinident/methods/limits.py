"""Joint limits of the cell (`--limits`): narrower than the robot's own, given by joint (q1..qn
or its name) in the robot file's units (angles in its `units.angle`, deg unless it says rad; a
URDF's in rad), or with a unit on either bound (`q1=-170:170deg`, `q3=0:200mm`); numbers in a
mapping (the Python API) are SI. A limit beyond the joint's own range is refused."""
from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..io import MAX_ANGLE, MAX_LENGTH
from ..io.quantities import ANGLES, LENGTHS
from ..model import Robot

LIMIT_SLACK = 1e-9  # rad or m: a limit this far beyond the joint's own range is rounding
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_QUANTITY = re.compile(rf"^\s*({_NUM})\s*([^\d\s.+-][^\s]*)?\s*$")


def parse_limits(spec, robot: Robot) -> dict[int, tuple[float, float]]:
    """{joint index (0-based): (lower, upper) SI} from `--limits` text ("q1=-170:170,elbow=-90:45",
    robot-file units unless a bound carries its own), a list of such texts, or a mapping
    {joint: (lower, upper) SI numbers, or "lower:upper" text}."""
    if spec is None:
        return {}
    items: list[tuple[str, object, str]] = []  # (joint, value, where)
    if isinstance(spec, Mapping):
        items = [(str(k), v, f"--limits {k}") for k, v in spec.items()]
    else:
        for text in [spec] if isinstance(spec, str) else list(spec):
            if not isinstance(text, str):
                raise InputError(f"expected JOINT=LOWER:UPPER, got {text!r}", "--limits")
            for item in (t.strip() for t in text.split(",")):
                if "=" not in item:
                    raise InputError("expected JOINT=LOWER:UPPER (e.g. q1=-170:170)", f"--limits {item}")
                name, value = (t.strip() for t in item.split("=", 1))
                items.append((name, value, f"--limits {item}"))
    out: dict[int, tuple[float, float]] = {}
    for name, value, where in items:
        i = joint_index(robot, name, where)
        if i in out:
            raise InputError(f"joint {i + 1} is given twice", where)
        out[i] = _bounds(robot, i, value, where)
    return out


def joint_index(robot: Robot, name: str, where: str) -> int:
    """A joint by its name (a URDF's or robot file's) or as q1..qn."""
    for i, j in enumerate(robot.joints):
        if j.name and j.name == name:
            return i
    m = re.fullmatch(r"[qQ]([0-9]+)", name)
    if m and 1 <= int(m.group(1)) <= robot.n:
        return int(m.group(1)) - 1
    names = [j.name for j in robot.joints if j.name]
    known = f"q1..q{robot.n}" + (f" or {', '.join(names)}" if names else "")
    raise InputError(f"unknown joint {name!r} ({robot.name} has {known})", where)


def _bounds(robot: Robot, i: int, value, where: str) -> tuple[float, float]:
    j = robot.joints[i]
    rev = j.type == "R"
    unit = robot.units.get("angle", "rad") if rev else robot.units.get("length", "m")
    if isinstance(value, (tuple, list)) and len(value) == 2 and all(_is_number(v) for v in value):
        lo, hi = (float(v) for v in value)  # numbers: SI (the Python API)
        shown = "rad" if rev else "m"
    else:
        parts = str(value).split(":")
        if len(parts) != 2:
            raise InputError(f"expected LOWER:UPPER, got {value!r}", where)
        table = ANGLES if rev else LENGTHS
        (lo, lu), (hi, hu) = (quantity(p, table, where) for p in parts)
        lu, hu = lu or hu or unit, hu or lu or unit
        lo, hi = lo * table[lu], hi * table[hu]
        shown = hu
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise InputError("limits must be finite", where)
    if lo >= hi:
        raise InputError(f"the lower limit must be below the upper one (got {_show(lo, shown)} to {_show(hi, shown)})",
                         where)
    own = j.limits
    if own is not None and (lo < own[0] - LIMIT_SLACK or hi > own[1] + LIMIT_SLACK):
        raise InputError(f"outside joint {i + 1}'s own range {_show(own[0], shown)} to {_show(own[1], shown)}", where)
    bound = MAX_ANGLE if rev else MAX_LENGTH
    if max(abs(lo), abs(hi)) > bound:
        raise InputError(f"beyond the bound of ±{bound:g} {'rad' if rev else 'm'}", where)
    return (max(lo, own[0]), min(hi, own[1])) if own is not None else (lo, hi)


def beyond_limits(Q: np.ndarray, lim: np.ndarray) -> np.ndarray:
    """(N, n) True where a joint value of Q (N, n) lies outside its limits lim (n, 2) by more than
    LIMIT_SLACK (every limit test of poses: given, drawn, task)."""
    return (Q < lim[:, 0] - LIMIT_SLACK) | (Q > lim[:, 1] + LIMIT_SLACK)


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def quantity(text: str, table: dict, where: str) -> tuple[float, str | None]:
    m = _QUANTITY.match(text)
    if not m:
        raise InputError(f"expected a number, got {text.strip()!r}", where)
    unit = m.group(2)
    if unit is not None and unit not in table:
        raise InputError(f"unknown unit {unit!r} (use {', '.join(table)})", where)
    return float(m.group(1)), unit


def _show(v: float, unit: str) -> str:
    factor = ANGLES.get(unit) or LENGTHS.get(unit) or 1.0
    return f"{v / factor:g} {unit}"


def with_limits(robot: Robot, limits: dict[int, tuple[float, float]]) -> Robot:
    """The robot with these joints limited (SI)."""
    if not limits:
        return robot
    joints = list(robot.joints)
    for i, lim in limits.items():
        joints[i] = replace(joints[i], limits=(float(lim[0]), float(lim[1])))
    return replace(robot, joints=tuple(joints))


__all__ = ["LIMIT_SLACK", "beyond_limits", "joint_index", "parse_limits", "quantity", "with_limits"]
