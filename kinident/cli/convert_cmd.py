"""`identify convert ROBOT --to dh|mdh|hayati|urdf`: the same robot in another convention.

A URDF chain becomes DH, MDH or Hayati rows through its joint-axis geometry (common normals,
Hayati's β at parallel axes), with the base and tool frames that keep the FK; a DH, MDH or
Hayati robot becomes a URDF. The output (a robot YAML file, or a URDF for `--to urdf`) is read
back and its FK compared with the input's at random joint values: a difference beyond 1e-12
of the reach (the conversions are exact; MDH of nearly parallel axes is not) is a warning.
"""
from __future__ import annotations

import math

import numpy as np
import yaml

from ..io import emit, robot_from_dict, robot_urdf, robot_yaml
from ..kinematics import fk, random_configurations
from ..methods import prepare_robot
from ..model import CONVENTIONS, PARALLEL_TOL, Robot, convert
from ..model.placements import NEAR_PARALLEL
from .arguments import add_output_arguments, checked_output
from .progress import warn

CHECK_POSES = 200  # random joint values for the FK check (seed 0)
CHECK_RTOL = 1e-12  # of the reach: rounding of an exact conversion is ~1e-15


def add_convert(sub) -> None:
    p = sub.add_parser("convert", help="write a robot in another convention (YAML) or as a URDF",
                       description="Convert ROBOT (a built-in name, a robot YAML file or a URDF chain) to DH, "
                       "MDH or Hayati rows (a robot YAML file) or to a URDF, with the same forward kinematics.",
                       epilog="examples:\n  identify convert robot.urdf --tip marker --to hayati --output robot.yaml\n"
                       "  identify convert ur5 --to urdf --output ur5.urdf")
    p.add_argument("robot", metavar="ROBOT", help="a built-in robot name, a robot YAML file or a URDF file")
    p.add_argument("--tip", metavar="LINK", help="URDF: the link at the end of the chain (default: the only leaf)")
    p.add_argument("--root", metavar="LINK", help="URDF: the link at the start of the chain (default: the root)")
    p.add_argument("--to", required=True, choices=CONVENTIONS,
                   help="dh, mdh or hayati (a robot YAML file) or urdf (a URDF file)")
    add_output_arguments(p)
    p.set_defaults(run=run_convert)


def run_convert(args) -> int:
    target = checked_output(args, fmt="urdf" if args.to == "urdf" else "yaml", strict=True)
    robot = prepare_robot(args.robot, tip=args.tip, root=args.root)
    if args.to == "urdf":
        text = robot_urdf(robot)
        written = convert(robot, "urdf")  # what the URDF holds (its text is this, printed exactly)
    else:
        text = robot_yaml(convert(robot, args.to), tidy=True)
        written = robot_from_dict(yaml.safe_load(text), "converted")
    for w in _ill_conditioned(robot, args.to) + _fk_check(robot, written):
        warn("convert", w)
    emit([(text, target, False)], args.ascii)
    return 0


def _fk_check(robot: Robot, written: Robot) -> list[str]:
    Q = random_configurations(robot, CHECK_POSES, np.random.default_rng(0))
    err = float(np.max(np.abs(fk(robot, Q)[:, :3, 3] - fk(written, Q)[:, :3, 3])))
    if err > CHECK_RTOL * robot.reach:
        return [f"the converted robot's tool position differs from the original's by up to {err:.3g} m at "
                f"{CHECK_POSES} random joint values"]
    return []


def _ill_conditioned(robot: Robot, target: str) -> list[str]:
    """Consecutive axes nearly but not exactly parallel: their MDH (and DH) d runs off."""
    if target not in ("mdh", "dh"):
        return []
    mdh = convert(robot, "mdh")
    out = []
    for i, j in enumerate(mdh.joints, start=1):
        s = abs(math.sin(j.alpha))
        if i >= 2 and PARALLEL_TOL <= s < math.sin(NEAR_PARALLEL):
            out.append(f"axes {i - 1} and {i} are {math.degrees(math.asin(s)):.3g}° from parallel: the common normal "
                       f"is far away (d{i - 1} = {mdh.joints[i - 2].d:.4g} m, d{i} = {j.d:.4g} m) and ill-conditioned; "
                       "--to hayati replaces it by β")
    return out


__all__ = ["add_convert"]
