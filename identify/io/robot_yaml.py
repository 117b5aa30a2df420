"""Writing a robot as a robot file (YAML, the schema `robot_file` reads; README "Robot files").

Lengths in metres, angles in degrees, as the built-in files are written. Numbers are printed
with 15 significant digits: that clears rounding residue (89.99999999999999 -> 90) and keeps
every value to 1e-15 relative. Residue of a conversion's rounding (a few ulps of the reach)
is printed as 0: lengths below 1e-14·reach and angles below 1e-13 rad, which moves the tool
by less than 1e-13·reach, far below the 1e-12·reach FK check of `identify convert`.
"""
from __future__ import annotations

import math

import yaml

from ..errors import InputError
from ..model import Robot


SNAP_LENGTH = 1e-14  # of the reach
SNAP_ANGLE = 1e-13  # rad


def _n(v: float, deg: bool = False, reach: float = 1.0) -> float | int:
    if abs(v) < (SNAP_ANGLE if deg else SNAP_LENGTH * reach):
        return 0
    x = float(f"{math.degrees(v) if deg else v:.15g}") + 0.0
    return int(x) if x.is_integer() and abs(x) < 1e15 else x


def robot_dict(robot: Robot) -> dict:
    """The robot file's document for `robot` (DH, MDH or Hayati)."""
    if robot.convention == "urdf":
        raise InputError("a robot in URDF placements is written as a URDF (--to urdf), or converted to "
                         "mdh, hayati or dh first", "--to")
    L = robot.reach
    rows = []
    for j in robot.joints:
        row: dict = {"type": j.type, "a": _n(j.a, reach=L), "alpha": _n(j.alpha, True), "theta": _n(j.theta, True)}
        if j.beta is None:
            row["d"] = _n(j.d, reach=L)
        else:
            row["beta"] = _n(j.beta, True)
        if j.limits is not None:
            row["limits"] = [_n(v, j.type == "R", L) for v in j.limits]
        if j.passive:
            row["passive"] = True
        rows.append(row)
    if any(j.gain != 1.0 for j in robot.joints):
        raise InputError("joint gains cannot be written to a robot file", "--to")
    doc: dict = {"name": robot.name, "convention": robot.convention, "units": {"length": "m", "angle": "deg"}}
    if robot.source:
        doc["source"] = robot.source
    doc["joints"] = rows
    if any(robot.base_xyz) or any(robot.base_rpy):
        doc["base"] = {"xyz": [_n(v, reach=L) for v in robot.base_xyz], "rpy": [_n(v, True) for v in robot.base_rpy]}
    if any(robot.tool_xyz) or robot.tool_rpy is not None and any(robot.tool_rpy):
        doc["tool"] = {"xyz": [_n(v, reach=L) for v in robot.tool_xyz]}
        if robot.tool_rpy is not None:
            doc["tool"]["rpy"] = [_n(v, True) for v in robot.tool_rpy]
    if robot.configurations:
        doc["configurations"] = {k: [_n(v, j.type == "R", L) for v, j in zip(q, robot.joints)]
                                 for k, q in robot.configurations.items()}
    if robot.closed:
        doc["loop"] = "closed"
    return doc


class _Dumper(yaml.SafeDumper):
    """Joint rows, vectors and limits in flow style ({type: R, a: 0, ...}), the rest in blocks."""


def _flow_rows(dumper, data):
    flow = all(not isinstance(v, (dict, list)) or (isinstance(v, list) and len(v) <= 3) for v in data.values())
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow and len(data) > 1)


def _flow_lists(dumper, data):
    flat = all(not isinstance(v, (dict, list)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flat)


_Dumper.add_representer(dict, _flow_rows)
_Dumper.add_representer(list, _flow_lists)


def robot_yaml(robot: Robot) -> str:
    """`robot` as robot-file text (YAML)."""
    header = f"# {robot.name}: written by identify ({robot.convention.upper()}, SI lengths in m, angles in deg)\n"
    return header + yaml.dump(robot_dict(robot), Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=1000)


__all__ = ["robot_dict", "robot_yaml"]
