"""Layer 5a, identifiability analysis: scaling and rank (rank.py), relations (relations.py),
nonlinear checks (nonlinear.py, lsq.py), causes (causes.py), the classification that ties them
(classify.py), statuses and causes as types (status.py), the one call (api.py), and rank
against the number of poses (sweep.py)."""
from .api import Analysis, analyze, parse_order
from .classify import ParameterStatus
from .status import Cause, Status
from .sweep import RankSweep, rank_sweep

__all__ = ["Analysis", "Cause", "ParameterStatus", "RankSweep", "Status", "analyze", "parse_order", "rank_sweep"]
