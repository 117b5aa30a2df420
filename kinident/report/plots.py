"""Plots (matplotlib, imported only when a figure is made): every figure function takes plain
numbers and labels and returns a matplotlib Figure with a title, axis labels and units; `save`
writes it as a PNG (no timestamp or version in it: the same data give the same bytes),
`png_bytes` gives the PNG for an HTML page. The figures live in plots_design.py (analyze,
poses) and plots_fit.py (calibrate, Monte Carlo); this module gathers them.

Lengths are shown in mm or µm and angles in mrad or degrees, as calibration reports usually do;
the scaled (dimensionless) quantities of the analysis say so in their labels.
"""
from .plot_base import DPI, FIGURE_STEMS, STATUS_COLOURS, png_bytes, save, write_figures
from .plots_design import (analysis_figures, coverage_figure, criterion_figure, rank_sweep_figure, selection_figures,
                           singular_values_figure, status_figure, tips_figure)
from .plots_fit import (calibration_figures, monte_carlo_figure, monte_carlo_figures, parameters_figure,
                        residuals_figure)

__all__ = ["DPI", "FIGURE_STEMS", "STATUS_COLOURS", "analysis_figures", "calibration_figures", "coverage_figure",
           "criterion_figure", "monte_carlo_figure", "monte_carlo_figures", "parameters_figure", "png_bytes",
           "rank_sweep_figure", "residuals_figure", "save", "selection_figures", "singular_values_figure",
           "status_figure", "tips_figure", "write_figures"]
