"""Layer 3, kinematics: batched forward kinematics, the identification Jacobian, tool points,
inverse kinematics, and (in `symbolic`, sympy imported lazily) their symbolic forms."""
from .fk import Walk, fk, walk
from .ik import random_configurations, reach, solve_ik
from .jacobian import MEASURES, jacobian, jacobian_blocks, numeric_jacobian
from .tool import tool_points, tool_pose

__all__ = ["MEASURES", "Walk", "fk", "jacobian", "jacobian_blocks", "numeric_jacobian", "random_configurations",
           "reach", "solve_ik", "tool_points", "tool_pose", "walk"]
