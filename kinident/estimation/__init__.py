"""Layer 6, estimation: calibration from measured data (the notes' identification step) and
simulated experiments. What is estimated (parameter_set.py), closed-form starts (initial.py),
the scaled problem (problem.py), the solvers (solvers.py), one fit with its covariance and
outliers (fit.py), held-out accuracy and residual structure (validation.py), the calibration
(calibrate.py), simulated data (simulate.py) and Monte Carlo trials (montecarlo.py)."""
from .calibrate import Calibration, ParameterEstimate, calibrate, load_data
from .montecarlo import MonteCarlo
from .parameter_set import EstimatedSet, Regrouping, estimated_set
from .solvers import LOSSES, SOLVERS, SolveResult, solve

__all__ = ["Calibration", "EstimatedSet", "LOSSES", "MonteCarlo", "ParameterEstimate", "Regrouping", "SOLVERS", "SolveResult",
           "calibrate", "estimated_set", "load_data", "solve"]
