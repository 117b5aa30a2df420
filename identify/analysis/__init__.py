"""Identifiability analysis: rank (rank.py), relations (relations.py), nonlinear checks
(nonlinear.py), causes (causes.py), and the classification that ties them (classify.py)."""
