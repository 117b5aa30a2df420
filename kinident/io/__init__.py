"""Layer 2, input and output: robot files (YAML and URDF, read and written back), poses and
data CSVs, data-set loaders, bounds on what a user may give, and writing outputs safely
(atomically, never over an input)."""
from .bounds import MAX_ANGLE, MAX_JOINTS, MAX_LENGTH, MAX_POINTS
from .data_file import data_csv, read_data
from .data_map import DataSpec
from .datasets import ur5_lasertracker, ur5_lasertracker_file
from .output import (StdoutError, Target, check_new_folder, check_output, emit, same_file, stdout_text, write_bytes,
                     write_text)
from .poses_file import poses_csv, read_poses
from .robot_file import builtin_names, load_robot, robot_from_dict, robot_path
from .robot_writer import check_robot_output, robot_yaml, write_robot
from .text import printable, to_ascii
from .urdf import is_urdf, load_urdf, read_chain, urdf_fk
from .urdf_out import calibrated_urdf, robot_urdf, write_calibrated_urdf

__all__ = ["MAX_ANGLE", "MAX_JOINTS", "MAX_LENGTH", "MAX_POINTS", "DataSpec", "StdoutError", "Target", "builtin_names",
           "calibrated_urdf", "check_new_folder", "check_output", "check_robot_output", "data_csv", "emit", "is_urdf",
           "load_robot", "load_urdf", "poses_csv", "printable", "read_chain", "read_data", "read_poses", "robot_from_dict",
           "robot_path", "robot_urdf",
           "robot_yaml", "same_file", "stdout_text", "to_ascii", "ur5_lasertracker", "ur5_lasertracker_file", "urdf_fk",
           "write_bytes", "write_calibrated_urdf", "write_robot", "write_text"]
