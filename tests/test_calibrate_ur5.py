"""Real data: the UR5 measured with a laser tracker (1,000 grid poses to calibrate on, 20
separate random poses to test on; read from ../shared/data, skipped without it). The reference
figures (the data set's notes and the issue): nominal 2.58 mm, base and tool alone 0.56 mm, all
identifiable parameters 0.106 mm on the 20 random poses; the UR5's repeatability, ~0.1 mm, is the
floor. The joint compliance under gravity must buy something on held-out poses, not only on the fit."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import kinident
from kinident.estimation.fit import fit
from kinident.io import ur5_lasertracker, ur5_lasertracker_file
from kinident.io.datasets import UR5_TOOL
from kinident.methods import Points
from kinident.model import Family


@pytest.fixture(scope="module")
def ur5(ur5_data_dir):
    grid = ur5_lasertracker(ur5_lasertracker_file(ur5_data_dir, "grid"))
    rand = ur5_lasertracker(ur5_lasertracker_file(ur5_data_dir, "random"))
    robot = dataclasses.replace(kinident.load_robot("ur5"), tool_xyz=UR5_TOOL)
    return robot, grid, rand


def _rms(e):
    return float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))


def _calibrate(robot, grid, rand, **kw):
    exp = kinident.experiment(robot, "position", {"base": "free", "tool": "free"}, poses=grid["Q"])
    val = kinident.Measurements.of(exp.with_poses(rand["Q"]), Points(rand["measured"]))
    return exp, kinident.calibrate(exp, Points(grid["measured"]), validate=val, **kw)


def test_ur5_reference_figures(ur5):
    robot, grid, rand = ur5
    assert _rms(kinident.fk(robot, rand["Q"])[:, :3, 3] - rand["measured"]) == pytest.approx(2.58e-3, abs=0.01e-3)
    exp, cal = _calibrate(robot, grid, rand)
    assert cal.converged
    # Base and tool alone (the tracker frame and the reflector), fitted from the same start.
    frames = [p.name for p in exp.free if p.family in (Family.BASE, Family.TOOL)]
    f = fit(exp, Points(grid["measured"]), frames)
    held = exp.with_poses(rand["Q"]).residual(Points(rand["measured"]), f.values).reshape(-1, 3)
    assert _rms(held) == pytest.approx(0.56e-3, abs=0.01e-3)
    # All identifiable parameters: the plain fit of the reference, 0.106 mm.
    assert cal.validation.rms_after == pytest.approx(0.106e-3, abs=0.002e-3)
    # By hand: d2, d3, d4 lie along the parallel axes 2, 3, 4 (translations that commute); the
    # tracker's z and yaw act along and about axis 1 and the reflector's z along axis 6, so the
    # setup's frames are estimated and D1, θ1, D6 keep their nominal (analysis/ties.py).
    texts = {g.text for g in cal.estimated.regroupings}
    assert "D2 carries D2 + D3 + D4" in texts
    est = set(cal.estimated.names)
    assert {"base_z", "base_yaw", "tool_z"} <= est and not {"d1", "theta1", "d6"} & est
    assert cal.noise["length"] == pytest.approx(np.sqrt(np.mean(cal.after ** 2) / 3), rel=0.05)


def test_ur5_compliance_under_gravity_helps_on_held_out_poses(ur5):
    robot, grid, rand = ur5
    _, plain = _calibrate(robot, grid, rand)
    _, stiff = _calibrate(robot.with_families(Family.COMPLIANCE), grid, rand)
    c = {p.parameter.symbol: p for p in stiff.parameters if p.parameter.family is Family.COMPLIANCE}
    assert c["C1"].status.value == "unidentifiable"  # a vertical axis carries no gravity moment
    assert c["C2"].estimated and abs(c["C2"].estimate) > 10 * c["C2"].sigma  # the shoulder sags, clearly
    assert stiff.validation.rms_after < plain.validation.rms_after - 2e-6  # at least 2 µm better held out
    assert np.sqrt(np.mean(stiff.after ** 2)) < np.sqrt(np.mean(plain.after ** 2))
    # The residual left has more structure in time (row order) than in reach: a drift, not a load.
    order = next(s for s in stiff.structure if s.quantity == "row order")
    assert max(abs(x) for x in order.correlation) > 0.15
