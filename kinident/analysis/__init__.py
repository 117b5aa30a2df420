"""Layer 5a, identifiability analysis. The first-order factor accumulated over chunks of poses
(factor.py, rank.py); question 1, the incremental table with its relations, groups and scales
(classify.py, relations.py) and the higher-order test (nonlinear.py); question 2, the estimated
set by batched finite-move refits (estimated.py, finite.py, lsq.py); completeness against a
complete error model (complete.py); rounding of nominal values (structure.py); causes
(causes.py); the table's rows, each built once (table.py); the report's wording (wording.py); statuses and causes as types (status.py); and
the one call (api.py); rank against the number of poses (sweep.py)."""
from .api import Analysis, analyze, first_order, parse_order
from .status import Cause, FiniteMoves, RelationKind, Status
from .sweep import RankSweep, rank_sweep
from .table import ParameterStatus

__all__ = ["Analysis", "Cause", "FiniteMoves", "ParameterStatus", "RankSweep", "RelationKind", "Status", "analyze",
           "first_order", "parse_order", "rank_sweep"]
