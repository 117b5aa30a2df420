"""identify: which kinematic parameters can a measurement method identify?

Public API (mirrors the CLI): `load_robot`, `jacobian`, `analyze`, `select_poses`, ...
Heavy modules (sympy, pandas) are imported only when used.
"""
from __future__ import annotations

from .analysis.api import Analysis, analyze, build_setup
from .errors import InputError
from .jacobian import jacobian, numeric_jacobian
from .kinematics import fk
from .robot import Joint, Robot
from .robot_file import builtin_names, load_robot


def select_poses(*args, **kwargs):
    """Optimal measurement poses (see `identify.poses.select.select_poses`)."""
    from .poses.select import select_poses as _select

    return _select(*args, **kwargs)

__all__ = ["Analysis", "InputError", "analyze", "build_setup", "select_poses", "Joint", "Robot", "builtin_names", "fk", "jacobian", "load_robot", "numeric_jacobian"]
__version__ = "0.1.0"
