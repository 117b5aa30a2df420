"""Layer 7, reports: the analysis table, the pose-selection summary, the robot table and the
symbolic Jacobian, as Markdown (tabulate), CSV (csv) or JSON, through one registry of formats."""
from .formats import REGISTRY, formats, render

__all__ = ["REGISTRY", "formats", "render"]
