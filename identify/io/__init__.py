"""Layer 2, input and output: robot files, poses and data CSVs, data-set loaders, and writing
outputs atomically."""
from .datasets import ur5_lasertracker, ur5_lasertracker_file
from .output import check_output, write_text
from .poses_file import poses_csv, read_poses
from .robot_file import builtin_names, load_robot, robot_from_dict

__all__ = ["builtin_names", "check_output", "load_robot", "poses_csv", "read_poses", "robot_from_dict",
           "ur5_lasertracker", "ur5_lasertracker_file", "write_text"]
