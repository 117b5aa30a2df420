"""Each cause detector on a mechanism built for it. The detectors look at geometry, poses and the
Jacobian, never at the robot's name, so some cases use hand-built robots as well."""
from __future__ import annotations

import numpy as np
import pytest

from kinident import experiment
from kinident.analysis import Cause, RelationKind, Status, analyze
from kinident.io import load_robot
from kinident.model import Joint, Robot, convert
from kinident.report.analysis_report import note_text


def param(a, name):
    return next(p for p in a.parameters if p.name == name)


def causes(a) -> dict[str, Cause | None]:
    return {p.name: p.cause for p in a.parameters}


@pytest.fixture(scope="module")
def puma_fixed_point():
    return analyze("puma560", "fixed-point", seed=0, profiles=False)


def test_identifiable_have_no_cause(puma_fixed_point):
    for p in puma_fixed_point.parameters:
        assert (p.cause is None) == (p.status in (Status.IDENTIFIABLE, Status.COMPUTED, Status.KNOWN)), p.name
        if p.cause is not None:
            assert p.note
        if p.status is Status.KNOWN:  # the row it would have were it unknown carries the cause
            f = p.if_free
            assert (f.cause is None) == (f.status is Status.IDENTIFIABLE), p.name
            if f.cause is not None:
                assert f.note


def test_linear_entry(puma_fixed_point):
    d6 = param(puma_fixed_point, "d6")
    assert d6.status is Status.KNOWN  # the rod is the method's known length; were it unknown:
    d6 = d6.if_free
    assert d6.status is Status.COMBINATION and d6.relation.kind is RelationKind.SCALE
    assert d6.cause is Cause.LINEAR_ENTRY
    assert "multi-rod" in d6.note


def test_no_effect(puma_fixed_point):
    th6 = param(puma_fixed_point, "theta6")  # the probe lies on z6: turning about it moves nothing
    assert th6.status is Status.UNIDENTIFIABLE and th6.cause is Cause.NO_EFFECT


def test_second_order(puma_fixed_point):
    al5 = param(puma_fixed_point, "alpha5")
    assert al5.status is Status.WEAK and al5.cause is Cause.SECOND_ORDER
    assert al5.order == 2 and "ε^2" in al5.note


def test_parallel_axis_ur5_and_hayati_removes_it():
    a = analyze("ur5", "position", options={"rod": 0.1}, seed=0, profiles=False)
    par = [p for p in a.parameters if p.cause is Cause.PARALLEL_AXIS]
    assert par and all(p.name.startswith("d") and p.status is Status.COMBINATION for p in par)
    assert all("hayati" in p.note for p in par)
    h = analyze(convert(load_robot("ur5"), "hayati"), "position", options={"rod": 0.1}, seed=0, profiles=False)
    assert not [p.name for p in h.parameters if p.cause is Cause.PARALLEL_AXIS]
    assert h.rank > a.rank


def test_parallel_axis_hayati_puma(puma_fixed_point):
    assert param(puma_fixed_point, "d3").cause is Cause.PARALLEL_AXIS
    h = analyze(convert(load_robot("puma560"), "hayati"), "fixed-point", seed=0, profiles=False)
    assert not [p.name for p in h.parameters if p.cause is Cause.PARALLEL_AXIS]


def test_parallel_axis_hand_built():
    """A small spatial arm whose axes 2 and 3 are parallel (α2 = 0): d2 and d3 translate along
    the same direction in every pose, so only d2 + d3 is seen; the detector must find it from
    the geometry alone."""
    deg = np.radians
    robot = Robot("zz", "mdh", (
        Joint("R", a=0.0, d=0.1, alpha=0.0),
        Joint("R", a=0.3, d=0.05, alpha=deg(-90)),
        Joint("R", a=0.4, d=0.02, alpha=0.0),
        Joint("R", a=0.1, d=0.3, alpha=deg(90)),
    ), tool_xyz=(0.05, 0.0, 0.1))
    a = analyze(robot, "position", seed=0, profiles=False)
    d3 = param(a, "d3")
    assert d3.status is Status.COMBINATION and set(d3.relation.partners) == {"d2"}
    assert d3.cause is Cause.PARALLEL_AXIS


def test_four_bar():
    a = analyze(load_robot("fourbar"), "closed-loop", seed=0, profiles=False)
    fb = [p for p in a.parameters if p.cause is Cause.FOUR_BAR]
    assert any(p.name.startswith("a") and p.status is Status.COMBINATION for p in fb)


def test_immobility():
    s = experiment("puma560", "pose", poses=32, seed=0)
    Q = s.Q.copy()
    Q[:, 2] = 0.3  # joint 3 never moves
    a = analyze("puma560", "pose", poses=Q, profiles=False)
    imm = [p for p in a.parameters if p.cause is Cause.IMMOBILITY]
    assert imm
    assert all("joint 3" in p.note for p in imm)
    full = analyze("puma560", "pose", poses=s.Q, profiles=False)
    assert Cause.IMMOBILITY not in causes(full).values()


def test_excitation():
    few = analyze("puma560", "multi-point", poses=4, seed=0, profiles=False)  # 2 poses per point
    assert few.poses == 4
    assert Cause.EXCITATION in causes(few).values()
    many = analyze("puma560", "multi-point", seed=0, profiles=False)  # default 32
    assert many.poses == 32
    assert Cause.EXCITATION not in causes(many).values()


def test_fixed_parameter_note():
    a = analyze("puma560", "fixed-point", seed=0, profiles=False)
    d6 = param(a, "d6")
    assert d6.status is Status.KNOWN and d6.known_value == pytest.approx(0.1, rel=1e-12)
    assert note_text(d6).startswith("known: 0.1 m")  # the report's note for a known parameter
