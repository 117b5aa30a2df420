"""`identify jacobian ROBOT`: the identification Jacobian, numeric at given poses or symbolic."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..io import check_output, write_text
from ..kinematics import jacobian
from ..methods import prepare_robot
from ..report.symbolic import symbolic_report
from .arguments import add_robot_arguments


def add_jacobian(sub) -> None:
    p = sub.add_parser("jacobian", help="print the identification Jacobian",
                       description="Print the identification Jacobian of ROBOT: numerically at --q, or "
                       "symbolically (--symbolic: the position-Jacobian columns).")
    add_robot_arguments(p)
    p.add_argument("--symbolic", action="store_true", help="symbolic position-Jacobian columns (sympy)")
    p.add_argument("--q", help="comma-separated joint values (rad or m) for the numeric Jacobian; default 0")
    p.add_argument("--measure", choices=["position", "pose"], default="position",
                   help="rows: position (3 per pose) or pose (6); numeric only")
    p.add_argument("--format", choices=["md", "text", "csv"], default="md",
                   help="md (Markdown with LaTeX), text or csv (numeric only)")
    p.add_argument("--output", help="write to this file instead of stdout")
    p.set_defaults(run=run_jacobian)


def run_jacobian(args) -> int:
    check_output(args.output)
    robot = prepare_robot(args.robot, args.convention, tip=args.tip, root=args.root)
    if args.symbolic:
        if args.measure != "position":
            raise InputError("the symbolic report has the position columns only", "--measure")
        if args.format == "csv":
            raise InputError("the symbolic report is md or text, not csv", "--format")

        write_text(symbolic_report(robot, fmt="text" if args.format == "text" else "md"), args.output)
        return 0
    q = np.zeros(robot.n)
    if args.q:
        try:
            q = np.array([float(v) for v in args.q.split(",")])
        except ValueError:
            raise InputError("expected comma-separated numbers", f"--q {args.q}") from None
        if q.size != robot.n or not np.all(np.isfinite(q)):
            raise InputError(f"expected {robot.n} finite numbers", f"--q {args.q}")
    J = jacobian(robot, q, args.measure)
    rows = ["x", "y", "z"] + (["rx", "ry", "rz"] if args.measure == "pose" else [])
    names = robot.parameter_names
    if args.format == "csv":
        out = ["row," + ",".join(names)] + [f"{r}," + ",".join(f"{v:.17g}" for v in J[k]) for k, r in enumerate(rows)]
    else:
        out = ["| row | " + " | ".join(names) + " |", "|" + "---|" * (len(names) + 1)]
        out += [f"| {r} | " + " | ".join(f"{v:.6g}" for v in J[k]) + " |" for k, r in enumerate(rows)]
    write_text("\n".join(out), args.output)
    return 0
