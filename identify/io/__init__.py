"""Layer 2, input and output: robot files, poses and data CSVs, data-set loaders, bounds on
what a user may give, and writing outputs safely (atomically, never over an input)."""
from .bounds import MAX_ANGLE, MAX_JOINTS, MAX_LENGTH, MAX_POINTS
from .datasets import ur5_lasertracker, ur5_lasertracker_file
from .output import Target, check_output, emit, stdout_text, write_text
from .poses_file import poses_csv, read_poses
from .robot_file import builtin_names, load_robot, robot_from_dict, robot_path
from .text import to_ascii

__all__ = ["MAX_ANGLE", "MAX_JOINTS", "MAX_LENGTH", "MAX_POINTS", "Target", "builtin_names", "check_output", "emit",
           "load_robot", "poses_csv", "read_poses", "robot_from_dict", "robot_path", "stdout_text", "to_ascii",
           "ur5_lasertracker", "ur5_lasertracker_file", "write_text"]
