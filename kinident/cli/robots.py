"""`identify robots` and `identify show ROBOT`."""
from __future__ import annotations

from ..io import builtin_names, emit, load_robot
from ..methods import prepare_robot
from ..model import Robot
from ..report import formats, render
from ..report.robot_table import RobotList
from .arguments import add_output_arguments, add_robot_arguments, checked_output


def add_robots(sub) -> None:
    p = sub.add_parser("robots", help="list the built-in robots", description="List the built-in robots "
                       "(name, DOF, convention, open or closed loop, source).",
                       epilog="examples:\n  identify robots\n  identify robots --format json")
    add_output_arguments(p, formats(RobotList))
    p.set_defaults(run=run_robots)


def run_robots(args) -> int:
    target = checked_output(args)
    robots = RobotList(tuple(load_robot(name) for name in builtin_names()))
    emit([(render(robots, args.format), target, args.format == "json")], args.ascii)
    return 0


def add_show(sub) -> None:
    p = sub.add_parser("show", help="print a robot's parameter table", description="Print a robot's link "
                       "table: Markdown (table symbols, degrees and metres), CSV or JSON (code names, SI). "
                       "ROBOT is a built-in name or a YAML file.",
                       epilog="examples:\n  identify show ur5\n  identify show robot.urdf --tip tool0 --convention mdh")
    add_robot_arguments(p)
    add_output_arguments(p, formats(Robot))
    p.set_defaults(run=run_show)


def run_show(args) -> int:
    target = checked_output(args)
    robot = prepare_robot(args.robot, args.convention, tip=args.tip, root=args.root)
    emit([(render(robot, args.format), target, args.format == "json")], args.ascii)
    return 0
