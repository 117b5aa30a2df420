"""`identify robots` and `identify show ROBOT`."""
from __future__ import annotations

from ..io import builtin_names, check_output, load_robot, write_text
from ..methods import prepare_robot
from ..report.robot_table import robot_table
from .arguments import add_robot_arguments


def add_robots(sub) -> None:
    p = sub.add_parser("robots", help="list the built-in robots", description="List the built-in robots "
                       "(name, DOF, convention, source).")
    p.add_argument("--output", help="write to this file instead of stdout")
    p.set_defaults(run=run_robots)


def run_robots(args) -> int:
    check_output(args.output)
    lines = ["| name | DOF | convention | source |", "|---|---|---|---|"]
    for name in builtin_names():
        r = load_robot(name)
        lines.append(f"| {name} | {r.n} | {r.convention} | {r.source} |")
    write_text("\n".join(lines), args.output)
    return 0


def add_show(sub) -> None:
    p = sub.add_parser("show", help="print a robot's parameter table", description="Print a robot's link "
                       "table (Markdown). ROBOT is a built-in name or a YAML file.")
    add_robot_arguments(p)
    p.add_argument("--output", help="write to this file instead of stdout")
    p.set_defaults(run=run_show)


def run_show(args) -> int:
    check_output(args.output)
    write_text(robot_table(prepare_robot(args.robot, args.convention, tip=args.tip, root=args.root)), args.output)
    return 0
