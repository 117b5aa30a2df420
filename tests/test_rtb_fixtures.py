"""Our forward kinematics against Robotics Toolbox for Python 1.5.0 (tests/fixtures/rtb_*.json,
see tests/fixtures/README.md for the recipe).

Two independent questions: does our standard-DH kinematics agree with RTB on RTB's own link
tables (robots built here from the fixture), and do our built-in YAML models hold the numbers
they claim to (puma560-dh, ur10, stanford: RTB's; ur5: UR's published table, which differs from
RTB's in d1 only)?
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from kinident import Joint, Robot, fk, load_robot

FIXTURES = Path(__file__).parent / "fixtures"
FILES = {"puma560-dh": "rtb_puma560_dh.json", "ur5": "rtb_ur5.json", "ur10": "rtb_ur10.json",
         "stanford": "rtb_stanford.json"}
ATOL = 1e-12
UR5_D1_RTB, UR5_D1_UR = 0.089459, 0.089159


def fixture(model: str) -> dict:
    return json.loads((FIXTURES / FILES[model]).read_text())


def robot_from_links(name: str, links: list[dict]) -> Robot:
    """RTB's standard DH link table as our Robot: revolute θ = q + offset (RTB ignores the
    link's theta), prismatic d = q + offset with the link's fixed theta (RTB ignores its d)."""
    joints = []
    for L in links:
        if L["sigma"]:
            joints.append(Joint(type="P", a=L["a"], d=L["offset"], alpha=L["alpha"], theta=L["theta"],
                                limits=None if L["qlim"] is None else tuple(L["qlim"])))
        else:
            joints.append(Joint(type="R", a=L["a"], d=L["d"], alpha=L["alpha"], theta=L["offset"],
                                limits=None if L["qlim"] is None else tuple(L["qlim"])))
    return Robot(name=name, convention="dh", joints=tuple(joints))


def link_table(robot: Robot) -> list[dict]:
    """Our robot's joints in the fixture's link format (for field-by-field comparison)."""
    out = []
    for j in robot.joints:
        prismatic = j.type == "P"
        out.append({"a": j.a, "d": 0.0 if prismatic else j.d, "alpha": j.alpha,
                    "theta": j.theta if prismatic else 0.0, "offset": j.d if prismatic else j.theta,
                    "sigma": int(prismatic), "qlim": None if j.limits is None else list(j.limits)})
    return out


def link_differences(ours: list[dict], rtb: list[dict]) -> list[tuple[int, str, float, float]]:
    """(joint index, field, ours, rtb) for every field that differs; a null RTB qlim (none
    defined) matches anything."""
    assert len(ours) == len(rtb)
    diffs = []
    for i, (o, r) in enumerate(zip(ours, rtb)):
        for key in ("a", "d", "alpha", "theta", "offset", "sigma"):
            if abs(o[key] - r[key]) > ATOL:
                diffs.append((i, key, o[key], r[key]))
        if r["qlim"] is not None and (o["qlim"] is None or np.abs(np.subtract(o["qlim"], r["qlim"])).max() > ATOL):
            diffs.append((i, "qlim", o["qlim"], r["qlim"]))
    return diffs


def max_fk_error(robot: Robot, data: dict) -> float:
    Q = np.array([p["q"] for p in data["poses"]])
    T = np.array([p["T"] for p in data["poses"]])
    return float(np.abs(fk(robot, Q) - T).max())


@pytest.mark.parametrize("model", sorted(FILES))
def test_fixture_format(model):
    data = fixture(model)
    n = len(data["links"])
    assert n == 6
    assert data["seed"] == 20261213
    np.testing.assert_array_equal(data["base"], np.eye(4))  # our built robots have no base/tool
    np.testing.assert_array_equal(data["tool"], np.eye(4))
    names = [p["name"] for p in data["poses"]]
    assert names[:2] == ["qz", "qr"] and names[-5:] == [f"random{i}" for i in range(5)]
    for p in data["poses"]:
        assert len(p["q"]) == n
        T = np.array(p["T"])
        assert T.shape == (4, 4)
        np.testing.assert_array_equal(T[3], [0, 0, 0, 1])
        np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    # the random poses follow the documented recipe (fresh generator, one uniform call per pose)
    rng = np.random.default_rng(data["seed"])
    lo, hi = np.array(data["qlim_sampling"])
    for p in data["poses"][-5:]:
        np.testing.assert_array_equal(p["q"], rng.uniform(lo, hi))


@pytest.mark.parametrize("model", sorted(FILES))
def test_dh_kinematics_on_rtb_link_tables(model):
    """Our DH FK, on a robot built from the fixture's own link table, reproduces RTB's fkine."""
    data = fixture(model)
    robot = robot_from_links(model, data["links"])
    assert max_fk_error(robot, data) <= ATOL
    for p in data["poses"]:  # pose by pose too (the (n,) input path)
        np.testing.assert_allclose(fk(robot, p["q"])[0], p["T"], rtol=0, atol=ATOL, err_msg=p["name"])


def test_puma560_dh_yaml_matches_rtb():
    data = fixture("puma560-dh")
    robot = load_robot("puma560-dh")
    for p in data["poses"]:
        np.testing.assert_allclose(fk(robot, p["q"])[0], p["T"], rtol=0, atol=ATOL, err_msg=p["name"])
    assert link_differences(link_table(robot), data["links"]) == []
    # the YAML's named configurations are RTB's, up to whole turns (see the xfail below for qn)
    assert {"qz", "qr", "qs", "qn"} <= set(robot.configurations)
    for p in data["poses"]:
        if p["name"] in robot.configurations:
            turns = (np.subtract(robot.configurations[p["name"]], p["q"])) / (2 * np.pi)
            np.testing.assert_allclose(turns, np.round(turns), rtol=0, atol=ATOL, err_msg=p["name"])


def test_puma560_dh_configurations_equal_rtb_and_lie_within_limits():
    data = fixture("puma560-dh")
    robot = load_robot("puma560-dh")
    lo, hi = robot.limits.T
    for p in data["poses"]:
        if p["name"] in robot.configurations:
            q = np.array(robot.configurations[p["name"]])
            assert np.all((lo <= q) & (q <= hi)), p["name"]
            np.testing.assert_allclose(q, p["q"], rtol=0, atol=ATOL, err_msg=p["name"])


@pytest.mark.parametrize("model", ["ur10", "stanford"])
def test_yaml_matches_rtb_link_table(model):
    data = fixture(model)
    robot = load_robot(model)
    assert link_differences(link_table(robot), data["links"]) == []
    assert max_fk_error(robot, data) <= ATOL


def test_ur5_yaml_differs_from_rtb_only_in_d1():
    data = fixture("ur5")
    robot = load_robot("ur5")
    assert data["links"][0]["d"] == UR5_D1_RTB
    assert link_differences(link_table(robot), data["links"]) == [(0, "d", UR5_D1_UR, UR5_D1_RTB)]
    # with RTB's d1 the YAML robot reproduces RTB exactly; with UR's it is off by the 0.3 mm
    # shift along the base z axis
    assert max_fk_error(robot.with_values({"d1": UR5_D1_RTB}), data) <= ATOL
    Q = np.array([p["q"] for p in data["poses"]])
    T = np.array([p["T"] for p in data["poses"]])
    shift = fk(robot, Q)[:, :3, 3] - T[:, :3, 3]
    np.testing.assert_allclose(shift, np.tile([0.0, 0.0, UR5_D1_UR - UR5_D1_RTB], (len(Q), 1)), atol=ATOL)
    np.testing.assert_allclose(fk(robot, Q)[:, :3, :3], T[:, :3, :3], atol=ATOL)
    for name in ("qz", "qr"):
        q = next(p["q"] for p in data["poses"] if p["name"] == name)
        np.testing.assert_allclose(robot.configurations[name], q, rtol=0, atol=ATOL)
