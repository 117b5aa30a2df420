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
from .io import DataSpec, builtin_names, load_robot
from .kinematics import fk, jacobian, numeric_jacobian
from .methods import METHODS, Experiment, JointReadings, Points, Poses, experiment, plan
from .model import Family, Joint, Parameter, Robot, Unit, convert
from .version import __version__


def load_config(path, command: str | None = None):
    """An experiment file (`identify ... --config`) as the CLI reads it: an ExperimentFile with
    `.setup` (the front door's arguments; `.setup.experiment()` builds it), `.data` and
    `.validate` (DataSpecs: `calibrate(exp, data, validate=...)` reads them) and `.settings` (the
    other options, by name). See docs/experiment-file.md. Imported lazily: it reads the
    commands' own options."""
    from .cli.config import load_config as load

    return load(path, command)


__all__ = ["Analysis", "Calibration", "DataSpec", "Experiment", "Family", "InputError", "JointReadings", "Joint",
           "METHODS", "Measurements", "Parameter", "Points", "Poses", "Robot", "Selection", "Unit", "__version__",
           "analyze", "builtin_names", "calibrate", "convert", "experiment", "fk", "jacobian", "load_config",
           "load_data", "load_robot", "numeric_jacobian", "plan", "select_poses"]
