"""A robot's link table (`identify show`) and the list of built-in robots (`identify robots`).

Naming, one style per output kind: Markdown is for reading and uses the table symbols (A0,
D1, α0, θ1), degrees and metres; CSV and JSON are for programs and use the code names (a0, d1,
alpha0, theta1) and SI (metres, radians). The convention is always written as the robot file
and `--convention` spell it: dh, mdh, hayati.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..io.text import plain
from ..model import Robot
from ..model.placements import placement_matrix
from ..model.rotations import rpy_from_rotation
from ..version import __version__
from .tables import csv_text, json_text, markdown_table

CONVENTION_TEXT = {"dh": "Paul's standard DH", "mdh": "Craig's modified DH", "hayati": "Hayati (MDH with β)",
                   "urdf": "URDF joint placements"}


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


def _limits(j) -> str:
    if j.limits is None:
        return "—"
    lo, hi = (math.degrees(v) for v in j.limits) if j.type == "R" else j.limits
    return f"[{lo:.6g}, {hi:.6g}]"


def _placement_rows(robot: Robot):
    """The rows of a "urdf" robot: each joint's placement (URDF origin, with its fixed turn) and axis."""
    head = ["i", "joint", "type", "xyz (m)", "rpy (°)", "axis", "q_i", "limits"]
    rows = []
    for i, j in enumerate(robot.joints, start=1):
        xyz = ", ".join(_fmt(v) for v in (j.x, j.y, j.z))
        rpy = ", ".join(_fmt(v, True) for v in rpy_from_rotation(placement_matrix(j)[:3, :3]))
        var = _plus(f"q{i}", j.theta, True) if j.type == "R" else _plus(f"q{i}", j.d, False)
        rows.append([str(i), j.name or "—", j.type, xyz, rpy, ", ".join(_fmt(v) for v in j.axis), var, _limits(j)])
    return head, rows


def to_markdown(robot: Robot) -> str:
    """One row per joint, angles in degrees, lengths in metres, in the reference tables' layout
    (a URDF robot: one row per joint placement)."""
    if robot.convention == "urdf":
        return _markdown(robot, *_placement_rows(robot))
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
        lim = _limits(j)
        if dh:
            row = [str(i), j.type, th, d, _fmt(j.a), _fmt(j.alpha, True), lim]
        else:
            row = [str(i), j.type, _fmt(j.alpha, True), _fmt(j.a), "—" if j.beta is not None else d, th, lim]
            if robot.convention == "hayati":
                row.insert(4, "—" if j.beta is None else _fmt(j.beta, True))
        rows.append(row)
    return _markdown(robot, head, rows)


def _markdown(robot: Robot, head, rows) -> str:
    kind = "closed loop, " if robot.closed else ""
    lines = [f"# {robot.name} ({robot.convention}: {CONVENTION_TEXT[robot.convention]}; {kind}{robot.n} joints)", ""]
    if robot.source:
        lines += [f"Source: {robot.source}", ""]
    lines += [markdown_table(head, rows), ""]
    if robot.convention != "urdf" and any(j.name for j in robot.joints):  # which row is which joint
        lines += ["Joints: " + ", ".join(f"{i} = {j.name or '—'}" for i, j in enumerate(robot.joints, start=1))
                  + ".", ""]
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
        if robot.convention == "urdf":
            row.update(placement=list(j.placement), frame_rpy=list(j.frame_rpy), axis=list(j.axis))
        row.update(limits=list(j.limits) if j.limits is not None else None, passive=j.passive, gain=j.gain,
                   compliance=j.compliance, name=j.name or None, link=j.link or None, effort=j.effort,
                   velocity=j.velocity)
        joints.append(row)
    return {  # "tool" is the robot's tool frame here, as in robot files: the program is named by "version"
        "version": __version__,
        "name": robot.name, "convention": robot.convention, "units": {"length": "m", "angle": "rad"},
        "closed": robot.closed, "source": robot.source, "joints": joints,
        "base": {"xyz": list(robot.base_xyz), "rpy": list(robot.base_rpy)},
        "tool": {"xyz": list(robot.tool_xyz), "rpy": None if robot.tool_rpy is None else list(robot.tool_rpy)},
        "configurations": {k: list(v) for k, v in robot.configurations.items()},
        "defaults": plain(robot.defaults),
        "parameters": [{"name": p.name, "symbol": p.symbol, "family": p.family.value, "unit": p.unit.value,
                        "joint": p.joint, "value": nominal[p.name]} for p in robot.active_parameters],
    }


def to_json(robot: Robot) -> str:
    return json_text(robot_dict(robot))


def to_csv(robot: Robot) -> str:
    """One row per joint, code names, SI, in the robot's own convention: DH, MDH or Hayati rows
    (a hayati row has beta instead of d), or a "urdf" robot's joint placements (as Markdown
    shows them: the origin's xyz and rpy with its fixed turn, the axis, the offset)."""
    if robot.convention == "urdf":
        return _placements_csv(robot)
    head = ["joint", "type", "a", "d", "alpha", "theta", "beta", "gain", "limit_min", "limit_max", "passive"]
    rows = []
    for i, j in enumerate(robot.joints, start=1):
        rows.append([i, j.type, repr(j.a), "" if j.beta is not None else repr(j.d), repr(j.alpha), repr(j.theta),
                     "" if j.beta is None else repr(j.beta), repr(j.gain), *_limit_cells(j), str(j.passive).lower()])
    return csv_text(head, rows)


def _limit_cells(j) -> list[str]:
    return [repr(v) for v in j.limits] if j.limits is not None else ["", ""]


def _placements_csv(robot: Robot) -> str:
    head = ["joint", "name", "type", "x", "y", "z", "roll", "pitch", "yaw", "axis_x", "axis_y", "axis_z", "offset",
            "gain", "limit_min", "limit_max", "passive"]
    rows = []
    for i, j in enumerate(robot.joints, start=1):
        rpy = rpy_from_rotation(placement_matrix(j)[:3, :3])
        offset = j.theta if j.type == "R" else j.d
        rows.append([i, j.name or "", j.type, *(repr(float(v) + 0.0) for v in (j.x, j.y, j.z, *rpy, *j.axis, offset)),
                     repr(j.gain), *_limit_cells(j), str(j.passive).lower()])
    return csv_text(head, rows)


def list_markdown(lst: RobotList) -> str:
    """The robots as a table, their sources listed under it (a citation is too long for a cell)."""
    table = markdown_table(["name", "DOF", "convention", "loop"],
                           [[r.name, r.n, r.convention, "closed" if r.closed else "open"] for r in lst.robots])
    return table + "\n\nSources:\n\n" + "\n".join(f"- {r.name}: {r.source}" for r in lst.robots) + "\n"


def list_csv(lst: RobotList) -> str:
    return csv_text(["name", "dof", "convention", "closed", "source"],
                    [[r.name, r.n, r.convention, str(r.closed).lower(), r.source] for r in lst.robots])


def list_json(lst: RobotList) -> str:
    return json_text([{"name": r.name, "dof": r.n, "convention": r.convention, "closed": r.closed,
                       "source": r.source} for r in lst.robots])


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}
LIST_FORMATS = {"md": list_markdown, "csv": list_csv, "json": list_json}


__all__ = ["FORMATS", "LIST_FORMATS", "RobotList", "robot_dict", "to_csv", "to_json", "to_markdown"]
