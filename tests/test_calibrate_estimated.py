"""What --include-weak adds comes from the analysis' finite-move checks (question 2): a ●
parameter absorbed even alone stays nominal; of a group that cannot be added together, one."""
import kinident
from kinident.estimation import fit_parameters


def test_one_point_wrist_weak_parameters_cannot_be_added_even_alone():
    # The rod pins the scale at first order only: α5 is absorbed by D5 and a common scale of the
    # lengths (docs/analysis.md), θ5 likewise; --include-weak must not add them.
    s = fit_parameters(kinident.analyze("puma560", "fixed-point"), include_weak=True)
    names = {p.name for p in s.estimated}
    assert "alpha5" not in names and "theta5" not in names
    assert "even alone" in s.held["alpha5"] and "even alone" in s.held["theta5"]
    assert {"a2", "d4", "theta2"} <= names


def test_a_pinned_scale_lets_one_wrist_parameter_in_but_not_both():
    # A tracker with the rod's length known: α5 and θ5 can each be added alone, not together.
    a = kinident.analyze("puma560", "position", {"rod": 0.1}, fix={"d6": 0.1})
    assert ("alpha5", "theta5") in a.estimated.weak_groups
    s = fit_parameters(a, include_weak=True)
    names = {p.name for p in s.estimated}
    assert "alpha5" in names and "theta5" not in names  # the first in table order
    assert "together with α5" in s.held["theta5"]
    without = fit_parameters(a)
    assert "alpha5" not in {p.name for p in without.estimated}
