"""The 27-parameter case: a UR-type 6R arm (joints 2, 3, 4 parallel) measured by position only,
with the tracker frame (base) and the marker's offset (tool) unknown and the marker off the
last axis. Everhart's count for a complete, minimal model is 4R + 2P + 6 = 30 for full poses,
less the 3 of the tool's orientation that a point cannot see: 27. A complete parameterisation
must reach it: the URDF placements (with rotation parameters free of the UR origins' gimbal
lock) and Hayati's (β at the parallel axes) do; DH and MDH lose one rank per parallel pair.
"""
from __future__ import annotations

from pathlib import Path

import pytest

pytest.importorskip("yourdfpy")

import kinident  # noqa: E402
from kinident.analysis import Status  # noqa: E402

FIXTURES = Path(__file__).parent / "fixtures"
UR5 = str(FIXTURES / "ur5.urdf")
HAYATI = str(FIXTURES / "ur5-marker-hayati.yaml")
OPTIONS = {"base": "free", "tool": "free"}
EXPECTED = 4 * 6 + 2 * 0 + 6 - 3


def _count(a) -> int:
    return sum(p.status is Status.IDENTIFIABLE for p in a.parameters)


def _every_dependent_has_a_reason(a) -> None:
    for p in a.parameters:
        if p.status is not Status.IDENTIFIABLE:
            assert p.cause is not None and p.note, p.symbol


def test_urdf_placements_identify_27():
    a = kinident.analyze(UR5, "position", OPTIONS, tip="marker", profiles=False)
    assert a.experiment.model.convention == "urdf" and len(a.experiment.free) == 6 * 7 + 6 + 6
    assert a.rank == EXPECTED == 27 and _count(a) == 27
    for name in ("tool_roll", "tool_pitch", "tool_yaw"):  # a point does not see the tool's turn
        assert a.status(name) is Status.UNIDENTIFIABLE
    _every_dependent_has_a_reason(a)


def test_hayati_yaml_identifies_27():
    a = kinident.analyze(HAYATI, "position", OPTIONS, profiles=False)
    assert a.experiment.model.convention == "hayati" and len(a.experiment.free) == 33
    assert a.rank == 27 and _count(a) == 27
    _every_dependent_has_a_reason(a)


def test_hayati_from_the_urdf_identifies_27_and_dh_does_not():
    hay = kinident.analyze(UR5, "position", OPTIONS, tip="marker", convention="hayati", profiles=False)
    assert hay.rank == 27
    for conv in ("mdh", "dh"):  # d along parallel axes: one rank lost per parallel pair
        assert kinident.analyze(UR5, "position", OPTIONS, tip="marker", convention=conv, profiles=False).rank == 25


def test_marker_on_the_last_axis_loses_rank():
    """On the flange (tool0, on axis 6) the last joint's turn does not move the point."""
    a = kinident.analyze(UR5, "position", OPTIONS, tip="tool0", profiles=False)
    assert a.rank < EXPECTED


def test_cli_prints_27(capsys):
    from kinident.cli import main

    assert main(["analyze", UR5, "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free",
                 "--no-profile"]) == 0
    assert "Rank: **27** of 54" in capsys.readouterr().out
