"""Exactly redundant parameters (kinident/analysis/redundant.py): a ● parameter whose finite
move other robot or setup parameters reproduce at every configuration is the same motion
described twice, ◎ with the cause "redundant"; one that only this method cannot see (the PUMA
one-point wrist, absorbed through a common scale and the touched point) stays ●.

The redundancy is derived by hand here and checked with the forward kinematics: in the UR5
URDF (tests/fixtures/ur5.urdf) joint 1 turns about the base z axis through the base origin, so
θ1 + δ and base_yaw + δ give the same tool point everywhere.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import kinident
from kinident.analysis.redundant import TOLERANCE, described_twice
from kinident.analysis.status import Cause, Status
from kinident.kinematics import random_configurations, tool_pose

URDF = str(Path(__file__).parent / "fixtures" / "ur5.urdf")


@pytest.fixture(scope="module")
def ur5_urdf():
    return kinident.analyze(URDF, "position", {"base": "free", "tool": "free"}, tip="marker", poses=32, seed=0)


def test_theta1_is_base_yaw_by_hand(ur5_urdf):
    """The hand-derived redundancy holds in the kinematics: θ1 + δ ≡ base_yaw + δ."""
    model = ur5_urdf.experiment.model
    Q = random_configurations(model, 50, np.random.default_rng(1))
    rod = np.zeros(len(Q))
    a, b = model.values.copy(), model.values.copy()
    a[model.index("theta1")] += 0.01
    b[model.index("base_yaw")] += 0.01
    pa, _ = tool_pose(model, Q, a, rod)
    pb, _ = tool_pose(model, Q, b, rod)
    assert np.max(np.abs(pa - pb)) < 1e-12 * model.reach


def test_exact_redundancies_are_combinations(ur5_urdf):
    a = ur5_urdf
    theta1 = a.parameter("theta1")
    assert theta1.status is Status.COMBINATION and theta1.cause is Cause.REDUNDANT
    assert "base_yaw" in theta1.note and "described twice" in theta1.note
    assert not [p.name for p in a.parameters if p.status is Status.WEAK]  # the 10 ● on UR arms
    twice = a.to_dict()["estimated_set"]["described_twice"]
    assert len(twice) == 10 and "theta1" in twice
    # the kept setup parameters (base_roll instead of roll1) are still estimated
    assert a.parameter("base_roll").estimated and a.parameter("base_roll").status is Status.COMBINATION


def test_first_order_rank_does_not_change(ur5_urdf):
    a = ur5_urdf
    assert a.rank == 27 and sum(p.estimated for p in a.parameters) == 27


def test_a_wrist_the_method_cannot_see_stays_weak():
    """PUMA fixed point: α5 is absorbed by D5 and a common scale with the touched point: the
    robot differs, only this method cannot tell (docs/reference-tables.md)."""
    a = kinident.analyze("puma560", "fixed-point")
    for name in ("alpha5", "theta5"):
        p = a.parameter(name)
        assert p.status is Status.WEAK and p.cause is Cause.SECOND_ORDER
    assert a.to_dict()["estimated_set"]["described_twice"] == {}


def test_a_solution_exact_only_at_the_poses_is_not_described_twice(ur5_urdf):
    """The same verdict with its solution moved by 1e-6 L along x3 (the size of a dependency seen
    only at some poses) is refused: the tool point differs at random configurations."""
    est = ur5_urdf.estimated
    exp = ur5_urdf.experiment
    v = est.weak_alone["theta1"]
    values = np.array(v.solution[0])
    values[exp.model.index("x3")] += 1e-6 * exp.model.reach
    moved = dataclasses.replace(v, solution=(tuple(values), v.solution[1]))
    fake = dataclasses.replace(est, weak_alone={"theta1": moved}, swaps=[])
    assert described_twice(exp, fake, ["theta1"]) == {}
    assert described_twice(exp, dataclasses.replace(est, weak_alone={"theta1": v}, swaps=[]), ["theta1"]) == {
        "theta1": "theta1"}
    assert 1e-6 > 100 * TOLERANCE  # the refused move is far from the line
