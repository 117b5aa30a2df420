"""Layer 4, measurement methods: one module per method behind the interface in `base.py`
(options, model, rows, residual, Jacobian, valid poses), the typed observations, and the front
door that builds an `Experiment` (`experiment.py`). A new method goes in its own module and
into `registry.METHODS`."""
from .base import Method, MethodJacobian, MethodModel
from .experiment import (MAX_POSES, Experiment, attach_file_rows, attach_poses_file, check_seed, experiment,
                         only_experiment, parse_fix, plan, prepare_robot)
from .observations import JointReadings, Observation, Points, Poses
from .options import Options, cli_name
from .registry import METHODS, build_options, get_method, methods_using

__all__ = ["MAX_POSES", "METHODS", "Experiment", "JointReadings", "Method", "MethodJacobian", "MethodModel", "Observation",
           "Options", "Points", "Poses", "attach_file_rows", "attach_poses_file", "build_options", "cli_name", "experiment",
           "check_seed", "get_method", "methods_using", "only_experiment", "parse_fix", "plan", "prepare_robot"]
