"""Layer 5a, identifiability analysis: scaling and rank (rank.py), relations (relations.py),
nonlinear checks (nonlinear.py, lsq.py), causes (causes.py), the classification that ties them
(classify.py), statuses and causes as types (status.py), and the one call (api.py)."""
from .api import Analysis, analyze, parse_order
from .classify import ParameterStatus
from .status import Cause, Status

__all__ = ["Analysis", "Cause", "ParameterStatus", "Status", "analyze", "parse_order"]
