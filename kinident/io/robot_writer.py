"""Writing a robot back as a file, in the schema `robot_file.py` reads and in the units the
robot was read in (`Robot.units`), so that a calibrated robot reads like its input.

Numbers are written with 17 significant digits (Python's repr), so reading the file back gives
the same SI values to rounding (one unit in the last place, ~1e-16 relative) and the same FK.
`tidy=True` (a converted robot, `identify convert`) writes 15 significant digits instead, which
clears rounding residue (89.99999999999999 -> 90) and keeps every value to 1e-15 relative, and
prints a conversion's residue as 0: lengths below 1e-14·reach and angles below 1e-13 rad, which
moves the tool by less than 1e-13·reach, far below the 1e-12·reach FK check of `identify convert`.
The writer is chosen by the file's extension (`WRITERS`): a URDF writer plugs in there.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import InputError
from ..model import Family, Robot
from .output import write_text
from .robot_file import ANGLE_UNITS, LENGTH_UNITS


_PLAIN = re.compile(r"[A-Za-z][A-Za-z0-9_.+-]*")
_YAML_WORDS = {"y", "n", "yes", "no", "on", "off", "true", "false", "null", "nan", "inf"}


_GEOMETRY = (Family.A, Family.D, Family.ALPHA, Family.THETA, Family.BETA, Family.BASE, Family.TOOL)
SNAP_LENGTH = 1e-14  # of the reach: tidy mode prints smaller lengths as 0
SNAP_ANGLE = 1e-13  # rad: tidy mode prints smaller angles as 0


def _num(x: float) -> float | int:
    x = float(x) + 0.0
    return int(x) if x.is_integer() and abs(x) < 1e15 else x


def _fmt(v, digits: int | None = None) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(_num(float(f"{v:.{digits}g}") if digits else v))
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x, digits) for x in v) + "]"
    text = str(v)
    if _PLAIN.fullmatch(text) and text.lower() not in _YAML_WORDS:
        return text
    return json.dumps(text, ensure_ascii=False)  # a JSON string is a YAML double-quoted scalar


def _flow(d: dict, digits: int | None = None) -> str:
    return "{" + ", ".join(f"{k}: {_fmt(v, digits)}" for k, v in d.items()) + "}"


def robot_yaml(robot: Robot, comment: str = "", tidy: bool = False) -> str:
    """The robot as a YAML robot file (README: Robot files), in `robot.units` (default m, deg).
    `tidy`: 15 significant digits and conversion residue as 0 (see the module's docstring)."""
    if robot.convention == "urdf":
        raise InputError("a robot in URDF placements is written as a URDF (--to urdf), or converted to "
                         "mdh, hayati or dh first", "--to")
    lu = robot.units.get("length", "m")
    au = robot.units.get("angle", "deg")
    L, A = LENGTH_UNITS[lu], ANGLE_UNITS[au]
    if tidy:
        reach = robot.reach
        robot = robot.with_values({p.name: 0.0 for p, v in zip(robot.parameters, robot.values)
                                   if v != 0.0 and abs(v) < (SNAP_LENGTH * reach if p.is_length else SNAP_ANGLE)
                                   and p.family in _GEOMETRY})
    digits = 15 if tidy else None
    _fl = (lambda d: _flow(d, digits))
    out = [f"# {line}".rstrip() for line in comment.splitlines()] if comment else []
    out += [f"name: {_fmt(robot.name)}", f"convention: {robot.convention}", f"units: {{length: {lu}, angle: {au}}}"]
    if robot.source:
        out.append(f"source: {_fmt(robot.source)}")
    if robot.closed:
        out.append("loop: closed")
    out.append("joints:")
    for j in robot.joints:
        row = {"type": j.type, "a": j.a / L}
        row.update({"beta": j.beta / A} if j.beta is not None else {"d": j.d / L})
        row.update({"alpha": j.alpha / A, "theta": j.theta / A})
        if j.limits is not None:
            unit = A if j.type == "R" else L
            row["limits"] = [j.limits[0] / unit, j.limits[1] / unit]
        if j.passive:
            row["passive"] = True
        if j.gain != 1.0:
            row["gain"] = j.gain
        if j.compliance != 0.0:
            row["compliance"] = j.compliance * L / A  # file units: angle per length
        row.update({k: v for k, v in (("name", j.name), ("link", j.link)) if v})
        for key, value in (("effort", j.effort), ("velocity", j.velocity)):
            if value is not None:
                row[key] = value / (1.0 if key == "effort" else A if j.type == "R" else L)
        out.append(f"  - {_fl(row)}")
    if any(robot.base_xyz) or any(robot.base_rpy):
        out.append(f"base: {_fl({'xyz': [v / L for v in robot.base_xyz], 'rpy': [v / A for v in robot.base_rpy]})}")
    tool = {}
    if any(robot.tool_xyz) or robot.tool_rpy is not None:
        tool["xyz"] = [v / L for v in robot.tool_xyz]
    if robot.tool_rpy is not None:
        tool["rpy"] = [v / A for v in robot.tool_rpy]
    if tool:
        out.append(f"tool: {_fl(tool)}")
    if robot.urdf_names:
        given = robot.urdf_names
        names = {k: ([v / A for v in given[k]] if k == "root_rpy" else given[k])
                 for k in ("root", "root_rpy", "base", "tool") if k in given}
        out.append(f"urdf: {_fl(names)}")
    if robot.configurations:
        out.append("configurations:")
        for name, q in robot.configurations.items():
            vals = [v / (A if j.type == "R" else L) for v, j in zip(q, robot.joints)]
            out.append(f"  {_fmt(str(name))}: {_fmt(vals, digits)}")
    if robot.defaults:  # the method settings the file declares (the rod, the point...), back in file units
        out.append("defaults:")
        for key, value in _defaults_in_units(robot.defaults, L, A).items():
            out.append(f"  {key}: {_fmt(value, digits)}")
    return "\n".join(out) + "\n"


def _defaults_in_units(defaults: dict, L: float, A: float) -> dict:
    """`defaults:` (SI) in the file's units: lengths / L; the placement's two angles / A."""
    out = {}
    for key, value in defaults.items():
        if key == "placement":
            a0, l0, t1, d1 = value
            out[key] = [a0 / A, l0 / L, t1 / A, d1 / L]
        elif key == "plane":
            out[key] = [*value[:3], value[3] / L]
        elif key == "points":
            out[key] = [[v / L for v in p] for p in value]
        elif isinstance(value, (list, tuple)):
            out[key] = [v / L for v in value]
        else:
            out[key] = value / L
    return out


WRITERS = {".yaml": robot_yaml, ".yml": robot_yaml}


def write_robot(robot: Robot, path, comment: str = "", option: str = "--output-robot") -> None:
    """Write `robot` to `path` (atomically), in the format its extension names."""
    suffix = Path(str(path)).suffix.lower()
    if suffix not in WRITERS:
        raise InputError(f"cannot write a robot as {suffix or 'a file without extension'!r}; "
                         f"use {' or '.join(WRITERS)}", f"{option} {path}")
    write_text(WRITERS[suffix](robot, comment), str(path), option)


def check_robot_output(path, option: str = "--output-robot") -> None:
    """Fail early (before any fitting) on an output name no writer takes."""
    if path is not None and Path(str(path)).suffix.lower() not in WRITERS:
        raise InputError(f"cannot write a robot as {Path(str(path)).suffix or 'a file without extension'!r}; "
                         f"use {' or '.join(WRITERS)}", f"{option} {path}")


__all__ = ["WRITERS", "check_robot_output", "robot_yaml", "write_robot"]
