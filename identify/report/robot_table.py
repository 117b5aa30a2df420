"""A robot's link table (`identify show`) and the list of built-in robots (`identify robots`).

Naming, one style per output kind: Markdown is for reading and uses the table symbols (A0,
D1, α0, θ1), degrees and metres; CSV and JSON are for programs and use the code names (a0, d1,
alpha0, theta1) and SI (metres, radians). The convention is always written as the robot file
and `--convention` spell it: dh, mdh, hayati.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass

from ..model import Robot
from ..version import __version__
from .tables import csv_text, markdown_table

CONVENTION_TEXT = {"dh": "Paul's standard DH", "mdh": "Craig's modified DH", "hayati": "Hayati (MDH with β)"}


@dataclass(frozen=True)
class RobotList:
    """The built-in robots, for `identify robots`."""

    robots: tuple[Robot, ...]


def _fmt(x: float, deg: bool = False) -> str:
    v = math.degrees(x) if deg else x
    v = 0.0 if abs(v) < 5e-13 else v  # rounding of a conversion, not a dimension (sub-picometre)
    return f"{v:.6g}"


def _plus(var: str, offset: float, deg: bool) -> str:
    """'q2' for a zero offset, else 'q2 + 5' (or 'q2 − 5')."""
    v = _fmt(offset, deg)
    if v == "0":
        return var
    return f"{var} − {v[1:]}" if v.startswith("-") else f"{var} + {v}"


def to_markdown(robot: Robot) -> str:
    """One row per joint, angles in degrees, lengths in metres, in the reference tables' layout."""
    dh = robot.convention == "dh"
    if dh:
        head = ["i", "type", "θ_i (°)", "d_i (m)", "a_i (m)", "α_i (°)", "limits"]
    else:
        head = ["i", "type", "α_{i−1} (°)", "a_{i−1} (m)", "d_i (m)", "θ_i (°)", "limits"]
        if robot.convention == "hayati":
            head.insert(4, "β_{i−1} (°)")
    rows = []
    for i, j in enumerate(robot.joints, start=1):
        d = _plus(f"q{i}", j.d, False) if j.type == "P" else _fmt(j.d)
        th = _plus(f"q{i}", j.theta, True) if j.type == "R" else _fmt(j.theta, True)
        if j.passive:
            th = _plus("#", j.theta, True)
        if j.limits is None:
            lim = "—"
        else:
            lo, hi = (math.degrees(v) for v in j.limits) if j.type == "R" else j.limits
            lim = f"[{lo:.6g}, {hi:.6g}]"
        if dh:
            row = [str(i), j.type, th, d, _fmt(j.a), _fmt(j.alpha, True), lim]
        else:
            row = [str(i), j.type, _fmt(j.alpha, True), _fmt(j.a), "—" if j.beta is not None else d, th, lim]
            if robot.convention == "hayati":
                row.insert(4, "—" if j.beta is None else _fmt(j.beta, True))
        rows.append(row)
    kind = "closed loop, " if robot.closed else ""
    lines = [f"# {robot.name} ({robot.convention}: {CONVENTION_TEXT[robot.convention]}; {kind}{robot.n} joints)", ""]
    if robot.source:
        lines += [f"Source: {robot.source}", ""]
    lines += [markdown_table(head, rows), ""]
    if any(robot.base_xyz) or any(robot.base_rpy):
        lines.append(f"Base: xyz ({', '.join(map(_fmt, robot.base_xyz))}) m, rpy "
                     f"({', '.join(_fmt(v, True) for v in robot.base_rpy)})°")
    tool = f"Tool: xyz ({', '.join(map(_fmt, robot.tool_xyz))}) m"
    if robot.tool_rpy is not None:
        tool += f", rpy ({', '.join(_fmt(v, True) for v in robot.tool_rpy)})°"
    lines.append(tool)
    if robot.defaults:
        lines.append("Method defaults: " + "; ".join(f"{k} {_setting(v)}" for k, v in robot.defaults.items())
                     + " (SI: m, rad)")
    params = robot.active_parameters
    lines += ["", f"Parameters ({len(params)}): " + ", ".join(p.symbol for p in params)]
    return "\n".join(lines) + "\n"


def _setting(value) -> str:
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(_setting(v) for v in value) + ")"
    return _fmt(value) if isinstance(value, float) else str(value)


def robot_dict(robot: Robot) -> dict:
    """The robot as plain data: code names, SI."""
    nominal = robot.nominal()
    joints = []
    for j in robot.joints:
        row = {"type": j.type, "a": j.a, "d": None if j.beta is not None else j.d, "alpha": j.alpha,
               "theta": j.theta}
        if robot.convention == "hayati":
            row["beta"] = j.beta
        row.update(limits=list(j.limits) if j.limits is not None else None, passive=j.passive, gain=j.gain)
        joints.append(row)
    return {
        "tool": "identify", "version": __version__,
        "name": robot.name, "convention": robot.convention, "units": {"length": "m", "angle": "rad"},
        "closed": robot.closed, "source": robot.source, "joints": joints,
        "base": {"xyz": list(robot.base_xyz), "rpy": list(robot.base_rpy)},
        "tool": {"xyz": list(robot.tool_xyz), "rpy": None if robot.tool_rpy is None else list(robot.tool_rpy)},
        "configurations": {k: list(v) for k, v in robot.configurations.items()},
        "defaults": {k: _plain(v) for k, v in robot.defaults.items()},
        "parameters": [{"name": p.name, "symbol": p.symbol, "family": p.family.value, "unit": p.unit.value,
                        "joint": p.joint, "value": nominal[p.name]} for p in robot.active_parameters],
    }


def _plain(value):
    return [_plain(v) for v in value] if isinstance(value, (list, tuple)) else value


def to_json(robot: Robot) -> str:
    return json.dumps(robot_dict(robot), indent=2, ensure_ascii=False) + "\n"


def to_csv(robot: Robot) -> str:
    """One row per joint, code names, SI (a hayati row has beta instead of d)."""
    head = ["joint", "type", "a", "d", "alpha", "theta", "beta", "gain", "limit_min", "limit_max", "passive"]
    rows = []
    for i, j in enumerate(robot.joints, start=1):
        lo, hi = j.limits if j.limits is not None else ("", "")
        rows.append([i, j.type, repr(j.a), "" if j.beta is not None else repr(j.d), repr(j.alpha), repr(j.theta),
                     "" if j.beta is None else repr(j.beta), repr(j.gain), repr(lo) if lo != "" else "",
                     repr(hi) if hi != "" else "", str(j.passive).lower()])
    return csv_text(head, rows)


def list_markdown(lst: RobotList) -> str:
    return markdown_table(["name", "DOF", "convention", "loop", "source"],
                          [[r.name, r.n, r.convention, "closed" if r.closed else "open", r.source]
                           for r in lst.robots]) + "\n"


def list_csv(lst: RobotList) -> str:
    return csv_text(["name", "dof", "convention", "closed", "source"],
                    [[r.name, r.n, r.convention, str(r.closed).lower(), r.source] for r in lst.robots])


def list_json(lst: RobotList) -> str:
    return json.dumps([{"name": r.name, "dof": r.n, "convention": r.convention, "closed": r.closed,
                        "source": r.source} for r in lst.robots], indent=2, ensure_ascii=False) + "\n"


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}
LIST_FORMATS = {"md": list_markdown, "csv": list_csv, "json": list_json}


__all__ = ["FORMATS", "LIST_FORMATS", "RobotList", "robot_dict", "to_csv", "to_json", "to_markdown"]
