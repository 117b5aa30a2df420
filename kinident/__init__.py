"""identify: which kinematic parameters can a measurement method identify?

The pipeline is the package layout, each layer importing only those below it:
model → io → kinematics → methods → analysis → design → estimation → report → cli.
The public API mirrors the CLI; heavy third-party packages (sympy, pandas, matplotlib,
scipy.optimize) are imported only where they are used.
"""
from __future__ import annotations

from .analysis import Analysis, analyze
from .design import Selection, select_poses
from .errors import InputError
from .estimation import Calibration, Measurements, calibrate, load_data
from .io import builtin_names, load_robot
from .kinematics import fk, jacobian, numeric_jacobian
from .methods import METHODS, Experiment, JointReadings, Points, Poses, experiment, plan
from .model import Family, Joint, Parameter, Robot, Unit, convert
from .version import __version__

__all__ = ["Analysis", "Calibration", "Experiment", "Family", "InputError", "JointReadings", "Joint", "METHODS",
           "Measurements", "Parameter", "Points", "Poses", "Robot", "Selection", "Unit", "__version__", "analyze",
           "builtin_names", "calibrate", "convert", "experiment", "fk", "jacobian", "load_data", "load_robot",
           "numeric_jacobian", "plan", "select_poses"]
