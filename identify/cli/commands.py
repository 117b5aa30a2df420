"""Sub-commands. Each `add_*` registers a parser whose `run` does the work."""
from __future__ import annotations

from .robots import add_robots, add_show
from .jacobian_cmd import add_jacobian
from .analyze_cmd import add_analyze
from .poses_cmd import add_poses

REGISTRY = [add_robots, add_show, add_jacobian, add_analyze, add_poses]
