"""Symbolic kinematics and identification Jacobian (sympy, imported lazily), built the same way
as the numeric ones: see `core.py` for the construction and the measured timings."""
from .core import (exact_value, joint_symbols, latex_name, parameter_symbols, symbolic_fk, symbolic_jacobian,
                   symbolic_walk, tidy)
from .lambdify import lambdify_fk, lambdify_jacobian


def symbolic_report(robot, fmt: str = "md", names=None) -> str:
    """The symbolic position-Jacobian columns as Markdown with LaTeX, or plain text."""
    from ..report.symbolic_report import symbolic_report as _report

    return _report(robot, fmt, names)


__all__ = ["exact_value", "joint_symbols", "latex_name", "lambdify_fk", "lambdify_jacobian", "parameter_symbols",
           "symbolic_fk", "symbolic_jacobian", "symbolic_report", "symbolic_walk", "tidy"]
