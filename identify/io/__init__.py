"""Layer 2, input and output: robot files (read and written back), poses and data CSVs,
data-set loaders, and writing outputs atomically."""
from .data_file import data_csv, read_data
from .datasets import ur5_lasertracker, ur5_lasertracker_file
from .output import check_output, write_text
from .poses_file import poses_csv, read_poses
from .robot_file import builtin_names, load_robot, robot_from_dict
from .robot_writer import check_robot_output, robot_yaml, write_robot

__all__ = ["builtin_names", "check_output", "check_robot_output", "data_csv", "load_robot", "poses_csv", "read_data",
           "read_poses", "robot_from_dict", "robot_yaml", "ur5_lasertracker", "ur5_lasertracker_file", "write_robot",
           "write_text"]
