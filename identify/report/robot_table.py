"""The link table of a robot in the notes' layout (Markdown)."""
from __future__ import annotations

import math

from ..model import Robot
from ..model.placements import placement_matrix
from ..model.rotations import rpy_from_rotation


def _fmt(x: float, deg: bool = False) -> str:
    v = math.degrees(x) if deg else x
    v = 0.0 if abs(v) < 5e-13 else v
    return f"{v:.6g}"


def _plus(var: str, offset: float, deg: bool) -> str:
    """'q2' for a zero offset, else 'q2 + 5' (or 'q2 − 5')."""
    v = _fmt(offset, deg)
    if v == "0":
        return var
    return f"{var} − {v[1:]}" if v.startswith("-") else f"{var} + {v}"


def _placements(robot: Robot) -> list[str]:
    """The rows of a "urdf" robot: each joint's placement (URDF origin) and axis."""
    head = ["i", "joint", "type", "xyz (m)", "rpy (°)", "axis", "q_i", "limits"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, j in enumerate(robot.joints, start=1):
        xyz = ", ".join(_fmt(v) for v in (j.x, j.y, j.z))
        rpy = ", ".join(_fmt(v, True) for v in rpy_from_rotation(placement_matrix(j)[:3, :3]))
        var = _plus(f"q{i}", j.theta, True) if j.type == "R" else _plus(f"q{i}", j.d, False)
        lines.append("| " + " | ".join([str(i), j.name or "—", j.type, xyz, rpy, ", ".join(_fmt(v) for v in j.axis),
                                        var, _limits(j)]) + " |")
    return lines


def _limits(j) -> str:
    if j.limits is None:
        return "—"
    lo, hi = (math.degrees(v) for v in j.limits) if j.type == "R" else j.limits
    return f"[{lo:.6g}, {hi:.6g}]"


def robot_table(robot: Robot) -> str:
    """Markdown: one row per joint, angles in degrees, lengths in metres, as the notes print."""
    if robot.convention == "urdf":
        lines = [f"# {robot.name} (URDF placements, {robot.n} joints)", ""]
        if robot.source:
            lines += [f"Source: {robot.source}", ""]
        lines += _placements(robot) + [""]
        return "\n".join(lines + _frames(robot)) + "\n"
    dh = robot.convention == "dh"
    if dh:
        head = ["i", "type", "θ_i (°)", "d_i (m)", "a_i (m)", "α_i (°)", "limits"]
    else:
        head = ["i", "type", "α_{i−1} (°)", "a_{i−1} (m)", "d_i (m)", "θ_i (°)", "limits"]
        if robot.convention == "hayati":
            head.insert(4, "β_{i−1} (°)")
    lines = [f"# {robot.name} ({robot.convention.upper()}, {robot.n} joints)", ""]
    if robot.source:
        lines += [f"Source: {robot.source}", ""]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i, j in enumerate(robot.joints, start=1):
        var = "q" if j.type == "P" else None
        d = _plus(f"q{i}", j.d, False) if var else _fmt(j.d)
        th = _plus(f"q{i}", j.theta, True) if j.type == "R" else _fmt(j.theta, True)
        if j.passive:
            th = _plus("#", j.theta, True)
        lim = _limits(j)
        if dh:
            row = [str(i), j.type, th, d, _fmt(j.a), _fmt(j.alpha, True), lim]
        else:
            d_cell = "—" if j.beta is not None else d
            row = [str(i), j.type, _fmt(j.alpha, True), _fmt(j.a), d_cell, th, lim]
            if robot.convention == "hayati":
                row.insert(4, "—" if j.beta is None else _fmt(j.beta, True))
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    return "\n".join(lines + _frames(robot)) + "\n"


def _frames(robot: Robot) -> list[str]:
    lines = []
    if any(robot.base_xyz) or any(robot.base_rpy):
        lines.append(f"Base: xyz ({', '.join(map(_fmt, robot.base_xyz))}) m, rpy "
                     f"({', '.join(_fmt(v, True) for v in robot.base_rpy)}) deg")
    tool = f"Tool: xyz ({', '.join(map(_fmt, robot.tool_xyz))}) m"
    if robot.tool_rpy is not None:
        tool += f", rpy ({', '.join(_fmt(v, True) for v in robot.tool_rpy)}) deg"
    lines.append(tool)
    lines += ["", f"Parameters ({len(robot.parameter_names)}): " + ", ".join(robot.parameter_names)]
    return lines
