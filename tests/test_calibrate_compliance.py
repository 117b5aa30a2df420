"""The joint-compliance family (gravity deflection, kinematics/fk.py) keeps the method contract:
with the family switched on, every method's analytic Jacobian equals the central difference of
its own residual at nominal and perturbed by 1e-3 and 1e-2 (SI), to 1e-7 relative (the
contract's tolerance, tests/test_method_contract.py). And the model is what fk.py says: the
deflection of joint i is c_i times the gravity lever of the tool point, checked by hand."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import kinident
from kinident.kinematics import fk, jacobian, numeric_jacobian
from kinident.model import Family
from test_method_contract import CASES, RTOL, _central, _perturbed, build

COMPLIANT = {k: v for k, v in CASES.items() if k in ("pose-base-gains", "position-xz-base-tool", "fixed-point",
                                                      "multi-rod", "plane", "closed-loop-hinge", "closed-loop-general",
                                                      "position-prismatic")}


def build_compliant(case):
    exp = build(case)
    model = exp.model.with_families(Family.COMPLIANCE)
    return dataclasses.replace(exp, model=model)


@pytest.mark.parametrize("size", [0.0, 1e-3, 1e-2])
@pytest.mark.parametrize("case", list(COMPLIANT))
def test_contract_holds_with_compliance(case, size):
    exp = build_compliant(case)
    obs = exp.simulate()
    v, u = _perturbed(exp, size, seed=11) if size else (exp.model.values, exp.unknown_values)
    if not size:  # at nominal the compliances are 0: give them a value so the deflection acts
        v = v.copy()
        for p in exp.model.parameters:
            if p.family is Family.COMPLIANCE:
                v[exp.model.index(p.name)] = 2e-3
    names = exp.model.parameter_names
    assert any(exp.model.parameter(n).family is Family.COMPLIANCE for n in names)
    MJ = exp.jacobian(obs, v, u, names=names)
    analytic = np.hstack([MJ.robot, MJ.unknowns])
    numeric = _central(exp, obs, v, u, names)
    scale = max(1.0, float(np.abs(numeric).max()))
    assert np.abs(analytic - numeric).max() <= RTOL * scale


@pytest.mark.parametrize("name", ["ur5", "puma560", "stanford"])
def test_identification_jacobian_with_compliance_matches_differences(name):
    r = kinident.load_robot(name).with_families(Family.COMPLIANCE, Family.BASE, Family.TOOL, Family.GAIN)
    rng = np.random.default_rng(0)
    v = r.values + 1e-2 * rng.standard_normal(r.values.size)
    Q = rng.uniform(-2, 2, (7, r.n))
    for measure in ("position", "pose"):
        A, N = jacobian(r, Q, measure, values=v), numeric_jacobian(r, Q, measure, values=v)
        assert np.abs(A - N).max() <= 1e-7 * np.abs(N).max()


def test_deflection_by_hand():
    # A 2R arm with the tool 0.8 m out along x, gravity along −z of the base: joint 2 (a horizontal
    # axis after α1 = 90°) deflects by exactly c2·lever, which turns the tool point about axis 2.
    doc = {"name": "arm", "convention": "mdh", "units": {"length": "m", "angle": "deg"},
           "joints": [{"type": "R", "a": 0, "alpha": 0, "d": 0, "theta": 0},
                      {"type": "R", "a": 0, "alpha": 90, "d": 0, "theta": 0, "compliance": 0.05}],
           "tool": {"xyz": [0.8, 0, 0]}}
    r = kinident.io.robot_from_dict(doc, "arm.yaml")
    c = 0.05 * np.pi / 180.0  # file units: deg per m
    T = fk(r, np.zeros((1, 2)))[0]
    lever = -0.8  # the tool 0.8 m out along x; axis 2 is −y after α1 = 90°: ĝ·(z × p) = (0,0,−1)·(0,0,0.8)
    angle = c * lever  # a turn about −y by −c·0.8 is a turn about +y by c·0.8: the tool goes down
    assert T[0, 3] == pytest.approx(0.8 * np.cos(angle), abs=1e-15)
    assert T[2, 3] == pytest.approx(-0.8 * np.sin(abs(angle)), abs=1e-15)
    stiff = dataclasses.replace(r, joints=tuple(dataclasses.replace(j, compliance=0.0) for j in r.joints))
    assert np.allclose(fk(stiff, np.zeros((1, 2)))[0][:3, 3], [0.8, 0, 0])


def test_compliance_round_trips_through_the_robot_file(tmp_path):
    r = kinident.load_robot("ur5")
    r = r.with_values({"c2": 1.5e-3, "c3": -7e-4})
    path = tmp_path / "c.yaml"
    kinident.io.write_robot(r, path)
    back = kinident.load_robot(str(path))
    Q = np.random.default_rng(1).uniform(-3, 3, (10, 6))
    assert np.abs(fk(back, Q) - fk(r, Q)).max() < 1e-12
    assert np.abs(fk(back, Q) - fk(kinident.load_robot("ur5"), Q)).max() > 1e-4  # the deflection acts
