"""Symbolic kinematics and identification Jacobian (sympy, imported lazily), built the same way
as the numeric ones: see `core.py` for the construction."""
from .core import (exact_value, is_angle, joint_symbols, latex_names, parameter_symbols, symbolic_fk,
                   symbolic_jacobian, symbolic_walk, tidy)
from .lambdify import lambdify_fk, lambdify_jacobian

__all__ = ["exact_value", "is_angle", "joint_symbols", "latex_names", "lambdify_fk", "lambdify_jacobian",
           "parameter_symbols", "symbolic_fk", "symbolic_jacobian", "symbolic_walk", "tidy"]
