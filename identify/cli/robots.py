"""`identify robots` and `identify show ROBOT`."""
from __future__ import annotations

from ..report.output import write_text
from ..robot_file import builtin_names, load_robot


def add_robots(sub) -> None:
    p = sub.add_parser("robots", help="list the built-in robots", description="List the built-in robots "
                       "(name, DOF, convention, source).")
    p.add_argument("--output", help="write to this file instead of stdout")
    p.set_defaults(run=run_robots)


def run_robots(args) -> int:
    lines = ["| name | DOF | convention | source |", "|---|---|---|---|"]
    for name in builtin_names():
        r = load_robot(name)
        lines.append(f"| {name} | {r.n} | {r.convention} | {r.source} |")
    write_text("\n".join(lines), args.output)
    return 0


def add_show(sub) -> None:
    p = sub.add_parser("show", help="print a robot's parameter table", description="Print a robot's link "
                       "table in the notes' layout (Markdown). ROBOT is a built-in name or a YAML file.")
    p.add_argument("robot", metavar="ROBOT")
    p.add_argument("--convention", choices=["dh", "mdh", "hayati"], help="convert before printing")
    p.add_argument("--output", help="write to this file instead of stdout")
    p.set_defaults(run=run_show)


def run_show(args) -> int:
    from ..report.robot_table import robot_table

    robot = robot_for_args(args)
    write_text(robot_table(robot), args.output)
    return 0


def robot_for_args(args):
    """Load ROBOT and apply --convention when the command has it."""
    robot = load_robot(args.robot)
    conv = getattr(args, "convention", None)
    if conv and conv != robot.convention:
        from ..conventions import convert

        robot = convert(robot, conv)
    return robot
