"""Layer 6, estimation: calibration from measured data (the identification step) and
simulated experiments. What is estimated (parameter_set.py), closed-form starts (initial.py),
the scaled problem (problem.py), the solvers (solvers.py), one fit with its covariance and
outliers (fit.py), held-out accuracy and residual structure (validation.py), the calibration
(calibrate.py), simulated data (simulate.py) and Monte Carlo trials (montecarlo.py)."""
from .calibrate import Calibration, ParameterEstimate, calibrate
from .data import Measurements, load_data
from .montecarlo import MonteCarlo
from .parameter_set import FitParameters, Regrouping, fit_parameters
from .solvers import LOSSES, SOLVERS, SolveResult, solve

__all__ = ["Calibration", "FitParameters", "LOSSES", "Measurements", "MonteCarlo", "ParameterEstimate", "Regrouping",
           "SOLVERS", "SolveResult", "calibrate", "fit_parameters", "load_data", "solve"]
