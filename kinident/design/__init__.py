"""Layer 5b, experiment design: observability indices (indices.py), the candidates and the
discrete searches (exchange.py), the continuous D-optimal bound (continuous.py), the
selection that ties them (select.py, its result in selection.py), the measuring order of the
chosen poses (tour.py) and the criterion against the count (curve.py)."""
from .curve import CriterionCurve, criterion_curve
from .indices import NAMES as CRITERIA
from .indices import SOURCES, observability
from .select import DEFAULT_CANDIDATES, ORDERS, Selection, choose, min_full_rank, select_poses

__all__ = ["CRITERIA", "DEFAULT_CANDIDATES", "ORDERS", "SOURCES", "CriterionCurve", "Selection", "choose", "criterion_curve",
           "min_full_rank", "observability", "select_poses"]
