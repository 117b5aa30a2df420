"""Layer 5b, experiment design: observability indices (indices.py), the candidates and the
discrete searches (exchange.py), the continuous D-optimal bound (continuous.py) and the
selection that ties them (select.py)."""
from .indices import NAMES as CRITERIA
from .indices import SOURCES, observability
from .select import DEFAULT_CANDIDATES, Selection, choose, min_full_rank, select_poses

__all__ = ["CRITERIA", "DEFAULT_CANDIDATES", "SOURCES", "Selection", "choose", "min_full_rank", "observability",
           "select_poses"]
