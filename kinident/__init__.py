"""identify: which kinematic parameters can a measurement method identify?

The pipeline is the package layout, each layer importing only those below it:
model → io → kinematics → methods → analysis → design → estimation → report → cli.
The public API mirrors the CLI; heavy third-party packages (sympy, pandas, matplotlib,
scipy.optimize) are imported only where they are used, and the API's layers themselves when a
name of theirs is first used (PEP 562): `import kinident.cli` for `identify analyze` does not
load the pose selection or the calibration.
"""
from __future__ import annotations

from importlib import import_module

from .errors import InputError
from .version import __version__

_LAZY = {"Analysis": "analysis", "analyze": "analysis", "Selection": "design", "select_poses": "design",
         "Calibration": "estimation", "Measurements": "estimation", "calibrate": "estimation",
         "load_data": "estimation", "builtin_names": "io", "load_robot": "io", "fk": "kinematics",
         "jacobian": "kinematics", "numeric_jacobian": "kinematics", "METHODS": "methods", "Experiment": "methods",
         "JointReadings": "methods", "Points": "methods", "Poses": "methods", "experiment": "methods",
         "plan": "methods", "Family": "model", "Joint": "model", "Parameter": "model", "Robot": "model",
         "Unit": "model", "convert": "model", "DataSpec": "io"}


def load_config(path, command: str | None = None):
    """An experiment file (`identify ... --config`) as the CLI reads it: an ExperimentFile with
    `.setup` (the front door's arguments; `.setup.experiment()` builds it), `.data` and
    `.validate` (DataSpecs: `calibrate(exp, data, validate=...)` reads them) and `.settings` (the
    other options, by name). See docs/experiment-file.md. Imported lazily: it reads the
    commands' own options."""
    from .cli.config import load_config as load

    return load(path, command)


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = ["Analysis", "Calibration", "DataSpec", "Experiment", "Family", "InputError", "JointReadings", "Joint",
           "METHODS", "Measurements", "Parameter", "Points", "Poses", "Robot", "Selection", "Unit", "__version__",
           "analyze", "builtin_names", "calibrate", "convert", "experiment", "fk", "jacobian", "load_config",
           "load_data", "load_robot", "numeric_jacobian", "plan", "select_poses"]
