"""`identify jacobian ROBOT`: the identification Jacobian, numeric at given joint values or
symbolic."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..io import emit
from ..kinematics import jacobian
from ..methods import prepare_robot
from ..methods.options import MAX_LENGTH
from ..report import formats, render
from ..report.jacobian_table import JacobianTable, SymbolicJacobian
from .arguments import add_output_arguments, add_robot_arguments, checked_output

MAX_JOINT_VALUE = MAX_LENGTH  # rad or m: beyond this a joint value is a typo (≈ 160 turns, or 1 km)


def add_jacobian(sub) -> None:
    p = sub.add_parser("jacobian", help="print the identification Jacobian",
                       description="Print the identification Jacobian of ROBOT: numerically at --q (md, csv, "
                       "json), or symbolically (--symbolic: the position-Jacobian columns; md with LaTeX, or json).",
                       epilog="examples:\n  identify jacobian puma560 --q 0,0.5,-0.3,0,0.2,0 --measure pose\n"
                       "  identify jacobian planar3r --symbolic")
    add_robot_arguments(p)
    p.add_argument("--symbolic", action="store_true", help="symbolic position-Jacobian columns (sympy)")
    p.add_argument("--q", help="comma-separated joint values (rad or m) for the numeric Jacobian; default 0")
    p.add_argument("--measure", choices=["position", "pose"], default="position",
                   help="rows: position (3 per pose) or pose (6); numeric only")
    add_output_arguments(p, formats(JacobianTable))
    p.set_defaults(run=run_jacobian)


def parse_q(text: str | None, n: int) -> np.ndarray:
    if text is None:
        return np.zeros(n)
    try:
        q = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise InputError("expected comma-separated numbers", f"--q {text[:40]}") from None
    if q.size != n or not np.all(np.isfinite(q)):
        raise InputError(f"expected {n} finite numbers (rad or m)", f"--q {text[:40]}")
    if np.any(np.abs(q) > MAX_JOINT_VALUE):
        raise InputError(f"each joint value must be within ±{MAX_JOINT_VALUE:g} (rad or m)", f"--q {text[:40]}")
    return q + 0.0


def run_jacobian(args) -> int:
    target = checked_output(args)
    robot = prepare_robot(args.robot, args.convention, tip=args.tip, root=args.root)
    if args.symbolic:
        if args.measure != "position":
            raise InputError("the symbolic report has the position columns only", "--measure")
        if args.q is not None:
            raise InputError("the symbolic Jacobian keeps q1..qn symbolic; --q is for the numeric one", "--q")
        if args.format not in formats(SymbolicJacobian):
            raise InputError(f"the symbolic report is {' or '.join(formats(SymbolicJacobian))}", "--format")
        result = SymbolicJacobian(robot)
    else:
        q = parse_q(args.q, robot.n)
        result = JacobianTable(robot, q, args.measure, jacobian(robot, q, args.measure))
    emit([(render(result, args.format), target, args.format == "json")], args.ascii)
    return 0
