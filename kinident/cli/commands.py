"""Sub-commands. Each `add_*` registers a parser whose `run` does the work."""
from __future__ import annotations

from .analyze_cmd import add_analyze
from .calibrate_cmd import add_calibrate
from .convert_cmd import add_convert
from .jacobian_cmd import add_jacobian
from .poses_cmd import add_poses
from .robots import add_robots, add_show
from .simulate_cmd import add_simulate

REGISTRY = [add_robots, add_show, add_jacobian, add_analyze, add_poses, add_calibrate, add_simulate, add_convert]
