"""Layer 4, measurement methods: one module per method behind the interface in `base.py`
(options, model, rows, residual, Jacobian, valid poses), the typed observations, and the front
door that builds an `Experiment` (`experiment.py`), with its poses (`attach.py`), its cell
(`cell.py`, `limits.py`) and its task poses (`task.py`). A new method goes in its own module and
into `registry.METHODS`."""
from .base import Method, MethodJacobian, MethodModel
from .attach import MAX_POSES, attach_file_rows, attach_poses, attach_poses_file
from .experiment import (PLAN_KEYS, POSE_KEYS, Experiment, as_experiment, check_seed, default_method, experiment,
                         parse_fix, plan, prepare_robot, split_setup)
from .observations import JointReadings, Observation, Points, Poses
from .options import Options, cli_name
from .registry import METHODS, build_options, get_method, methods_using

__all__ = ["MAX_POSES", "METHODS", "PLAN_KEYS", "POSE_KEYS", "Experiment", "JointReadings", "Method", "MethodJacobian",
           "MethodModel", "Observation", "Options", "Points", "Poses", "as_experiment", "attach_file_rows", "attach_poses",
           "attach_poses_file", "build_options", "check_seed", "cli_name", "default_method", "experiment", "get_method",
           "methods_using", "parse_fix", "plan", "prepare_robot", "split_setup"]
