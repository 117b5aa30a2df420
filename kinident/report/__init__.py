"""Layer 7, reports: the analysis table, the pose-selection summary, the robot table and the
symbolic Jacobian, as Markdown, CSV (csv), JSON or one self-contained HTML page
(html.py), through one registry of formats; the plots (plots.py, matplotlib imported lazily)."""
from .formats import REGISTRY, formats, render

__all__ = ["REGISTRY", "formats", "render"]
