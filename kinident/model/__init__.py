"""Layer 1, the robot model: joints, elementary steps, parameter records, conventions and
rotations. Imports nothing of the layers above."""
from .compile import Step
from .conventions import PARALLEL_TOL, convert, parallel_rows
from .parameters import Family, Parameter, Unit, lookup
from .robot import CONVENTIONS, Joint, Robot
from .rotations import frame_matrix, rotation_log, rpy_from_rotation

__all__ = ["CONVENTIONS", "PARALLEL_TOL", "Family", "Joint", "Parameter", "Robot", "Step", "Unit", "convert",
           "frame_matrix", "lookup", "parallel_rows", "rotation_log", "rpy_from_rotation"]
