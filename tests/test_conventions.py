"""Conversions between DH, modified DH and Hayati keep the forward kinematics (to 1e-12)."""
from __future__ import annotations

import json
import os
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from kinident import Family, fk, load_robot
from kinident.model import Joint, Robot
from kinident.model.conventions import (PARALLEL_TOL, convert, dh_to_mdh, hayati_to_mdh, mdh_to_dh, mdh_to_hayati)
from kinident.model.rotations import frame_matrix, rpy_from_rotation

TOL = 1e-12
FIXTURES = Path(__file__).parent / "fixtures"
SETTINGS = settings(max_examples=int(os.environ.get("HYPOTHESIS_EXAMPLES", 150)), deadline=None, suppress_health_check=[HealthCheck.too_slow])

PI = math.pi
SPECIAL = [0.0, PI, -PI, PI / 2, -PI / 2]
lengths = st.one_of(st.floats(-1.0, 1.0, allow_nan=False), st.just(0.0))
angles = st.one_of(st.floats(-PI, PI, allow_nan=False), st.sampled_from(SPECIAL))
parallel = st.sampled_from([0.0, PI, -PI])
seeds = st.integers(0, 2**32 - 1)


@st.composite
def limits_for(draw, jtype):
    if not draw(st.booleans()):
        return None
    span = PI if jtype == "R" else 1.0
    lo = draw(st.floats(-span, span * 0.9))
    hi = draw(st.floats(lo + 0.05 * span, span * 1.1))
    return (lo, hi)


@st.composite
def joint(draw, alpha=angles, revolute=False, beta=None):
    jtype = "R" if revolute or beta is not None else draw(st.sampled_from("RRRP"))
    b = None if beta is None else draw(beta)
    return Joint(type=jtype, a=draw(lengths), d=0.0 if b is not None else draw(lengths), alpha=draw(alpha),
                 theta=draw(angles), beta=b, limits=draw(limits_for(jtype)), passive=draw(st.booleans()))


@st.composite
def frames(draw, point_ok=True):
    xyz = tuple(draw(lengths) for _ in range(3))
    if point_ok and draw(st.booleans()):
        return xyz, None
    pitch = st.one_of(st.floats(-PI, PI), st.sampled_from([PI / 2, -PI / 2, PI / 2 - 1e-9, 0.0]))
    return xyz, (draw(angles), draw(pitch), draw(angles))


@st.composite
def robots(draw, convention, joint_strategy=None, n=st.integers(1, 6)):
    """Random robot; joint_strategy(k) gives the strategy for row k (0-based)."""
    count = draw(n)
    js = tuple(draw(joint_strategy(k) if joint_strategy else joint()) for k in range(count))
    base_xyz, base_rpy = draw(frames(point_ok=True))
    tool_xyz, tool_rpy = draw(frames(point_ok=True))
    fams = frozenset(draw(st.sets(st.sampled_from([Family.GAIN, Family.BASE, Family.TOOL]))))
    return Robot(name="random", convention=convention, joints=js, base_xyz=base_xyz,
                 base_rpy=base_rpy or (0.0, 0.0, 0.0), tool_xyz=tool_xyz, tool_rpy=tool_rpy, families=fams,
                 closed=draw(st.booleans()), configurations={"zero": (0.0,) * count})


def hayati_joint(k):
    """A Hayati row (β = 0 or clearly non-zero) or an MDH row."""
    betas = st.one_of(st.just(0.0), st.floats(0.05, 1.2), st.floats(-1.2, -0.05))
    return st.one_of(joint(), joint(beta=betas))


def mdh_joint_with_parallels(k):
    """MDH rows, many with α_{i-1} exactly 0 or ±π (parallel to the previous axis)."""
    return st.one_of(joint(alpha=parallel), joint(alpha=parallel, revolute=True), joint())


def poses(robot: Robot, seed: int, count: int = 12) -> np.ndarray:
    rng = np.random.default_rng(seed)
    span = np.array([PI if j.type == "R" else 1.0 for j in robot.joints])
    Q = rng.uniform(-1.0, 1.0, (count, robot.n)) * 2.0 * span
    return np.vstack([np.zeros(robot.n), Q])


def assert_same_robot(original: Robot, converted: Robot, seed: int = 0, target: str | None = None) -> None:
    """Same FK (1e-12) and the joint-level data carried over."""
    if target is not None:
        assert converted.convention == target
    assert converted.n == original.n
    assert [j.type for j in converted.joints] == [j.type for j in original.joints]
    assert [j.limits for j in converted.joints] == [j.limits for j in original.joints]
    assert [j.passive for j in converted.joints] == [j.passive for j in original.joints]
    assert [j.gain for j in converted.joints] == [j.gain for j in original.joints]
    assert converted.families == original.families
    assert converted.closed == original.closed
    assert converted.name == original.name
    assert converted.configurations == original.configurations
    Q = poses(original, seed)
    np.testing.assert_allclose(fk(converted, Q), fk(original, Q), rtol=0, atol=TOL)


def geometry_names(robot: Robot) -> set[str]:
    link = (Family.A, Family.D, Family.ALPHA, Family.THETA, Family.BETA)
    return {p.name for p in robot.parameters if p.family in link}


def expected_names(robot: Robot) -> set[str]:
    """Geometry parameter names derived independently from the convention."""
    names = set()
    for i, j in enumerate(robot.joints, start=1):
        r = i if robot.convention == "dh" else i - 1
        names |= {f"a{r}", f"alpha{r}", f"theta{i}"}
        names |= {f"beta{r}"} if j.beta is not None else {f"d{i}"}
    return names


# -- property tests ----------------------------------------------------------------------
@SETTINGS
@given(robots("dh"), seeds)
def test_dh_to_mdh_keeps_fk(robot, seed):
    mdh = dh_to_mdh(robot)
    assert_same_robot(robot, mdh, seed, "mdh")
    assert mdh.joints[0].a == 0.0 and mdh.joints[0].alpha == 0.0
    for k in range(1, robot.n):  # MDH row i holds a_{i-1}, alpha_{i-1} of DH row i-1
        assert mdh.joints[k].a == robot.joints[k - 1].a
        assert mdh.joints[k].alpha == robot.joints[k - 1].alpha
    assert [j.d for j in mdh.joints] == [j.d for j in robot.joints]
    assert [j.theta for j in mdh.joints] == [j.theta for j in robot.joints]
    assert geometry_names(mdh) == expected_names(mdh)


@SETTINGS
@given(robots("mdh"), seeds)
def test_mdh_to_dh_keeps_fk(robot, seed):
    dh = mdh_to_dh(robot)
    assert_same_robot(robot, dh, seed, "dh")
    assert dh.joints[-1].a == 0.0 and dh.joints[-1].alpha == 0.0
    for k in range(robot.n - 1):
        assert dh.joints[k].a == robot.joints[k + 1].a
        assert dh.joints[k].alpha == robot.joints[k + 1].alpha
    assert dh.tool_xyz == robot.tool_xyz and dh.tool_rpy == robot.tool_rpy
    assert geometry_names(dh) == expected_names(dh)


@SETTINGS
@given(st.sampled_from(["dh", "mdh"]), st.sampled_from(["dh", "mdh", "hayati"]), st.data())
def test_round_trips_keep_fk(src, via, data):
    robot = data.draw(robots(src, mdh_joint_with_parallels if src == "mdh" else None))
    seed = data.draw(seeds)
    there = convert(robot, via)
    assert_same_robot(robot, there, seed, via)
    back = convert(there, src)
    assert_same_robot(robot, back, seed, src)


@SETTINGS
@given(robots("mdh", mdh_joint_with_parallels), seeds)
def test_mdh_to_hayati_parallel_rows(robot, seed):
    hay = mdh_to_hayati(robot)
    assert_same_robot(robot, hay, seed, "hayati")
    # nearly parallel rows (1e-15 < |sin α| < tol) take the exact general path instead
    exact = all(abs(math.sin(j.alpha)) <= 1e-15 or abs(math.sin(j.alpha)) >= PARALLEL_TOL for j in robot.joints)
    for i, (old, new) in enumerate(zip(robot.joints, hay.joints), start=1):
        is_parallel = i >= 2 and old.type == "R" and abs(math.sin(old.alpha)) < PARALLEL_TOL
        assert (new.beta is not None) == is_parallel, i
        if is_parallel and exact:  # exactly parallel: the brief's d move, nothing else changes
            assert new.beta == 0.0 and new.d == 0.0
            assert new.alpha == old.alpha and new.a == old.a and new.theta == old.theta
    assert geometry_names(hay) == expected_names(hay)
    assert_same_robot(robot, hayati_to_mdh(hay), seed, "mdh")


@SETTINGS
@given(robots("mdh"), st.data())
def test_mdh_to_hayati_named_rows_exact(robot, data):
    """Rows that are not parallel (any α with |cos α| >= 0.3) are re-derived exactly."""
    ok = [i for i, j in enumerate(robot.joints, start=1) if j.type == "R" and abs(math.cos(j.alpha)) >= 0.3]
    rows = data.draw(st.lists(st.sampled_from(ok), unique=True) if ok else st.just([]))
    hay = mdh_to_hayati(robot, joints=rows)
    assert_same_robot(robot, hay, data.draw(seeds), "hayati")
    assert [i for i, j in enumerate(hay.joints, start=1) if j.beta is not None] == sorted(rows)
    assert all(abs(j.beta) <= PI / 2 for j in hay.joints if j.beta is not None)
    back = hayati_to_mdh(hay)
    assert_same_robot(robot, back, data.draw(seeds), "mdh")


@SETTINGS
@given(robots("hayati", hayati_joint), seeds)
def test_hayati_to_mdh_keeps_fk(robot, seed):
    mdh = hayati_to_mdh(robot)
    assert_same_robot(robot, mdh, seed, "mdh")
    assert all(j.beta is None for j in mdh.joints)
    for k, (old, new) in enumerate(zip(robot.joints, mdh.joints)):
        if old.beta == 0.0:  # exact and direct (d_i is only set by a β ≠ 0 row i+1)
            assert (new.alpha, new.a) == (old.alpha, old.a)
            nxt = robot.joints[k + 1] if k + 1 < robot.n else None
            if nxt is None or not nxt.beta:
                assert new.d == 0.0 and new.theta == old.theta
    assert_same_robot(robot, mdh_to_dh(mdh), seed, "dh")
    assert_same_robot(robot, convert(robot, "dh"), seed, "dh")


@SETTINGS
@given(robots("hayati", hayati_joint), seeds)
def test_hayati_round_trip_through_dh(robot, seed):
    dh = convert(robot, "dh")
    assert_same_robot(robot, convert(dh, "hayati"), seed, "hayati")


@settings(max_examples=300, deadline=None)
@given(angles, st.one_of(st.floats(-PI, PI), st.sampled_from([PI / 2, -PI / 2, PI / 2 - 1e-12, -PI / 2 + 1e-9])),
       angles)
def test_rpy_extraction_reproduces_rotation(roll, pitch, yaw):
    R = frame_matrix((0, 0, 0), (roll, pitch, yaw))[:3, :3]
    rpy = rpy_from_rotation(R)
    assert -PI / 2 <= rpy[1] <= PI / 2
    np.testing.assert_allclose(frame_matrix((0, 0, 0), rpy)[:3, :3], R, rtol=0, atol=1e-15)


# -- specific cases ----------------------------------------------------------------------
def test_dh_last_row_moves_into_the_tool():
    r = Robot("t", "dh", (Joint("R", a=0.3, d=0.1, alpha=0.0), Joint("R", a=0.2, d=0.0, alpha=PI / 2)),
              tool_xyz=(0.0, 0.0, 0.1))
    m = dh_to_mdh(r)
    assert m.tool_rpy is not None and m.tool_rpy[0] == pytest.approx(PI / 2)
    np.testing.assert_allclose(m.tool_xyz, (0.2, -0.1, 0.0), atol=1e-15)
    assert_same_robot(r, m)
    # no rotation in Tx(a_n)Rx(α_n): a point tool stays a point
    r2 = Robot("t", "dh", (Joint("R", a=0.3, alpha=PI / 2), Joint("R", a=0.2)))
    m2 = dh_to_mdh(r2)
    assert m2.tool_rpy is None and m2.tool_xyz == (0.2, 0.0, 0.0)
    assert_same_robot(r2, m2)


def test_mdh_first_row_moves_into_the_base():
    r = Robot("t", "mdh", (Joint("R", a=0.5, alpha=PI / 2, d=0.1), Joint("P", a=0.2, alpha=0.0)),
              base_xyz=(1.0, 0.0, 0.0), base_rpy=(0.0, 0.0, PI / 2))
    d = mdh_to_dh(r)
    np.testing.assert_allclose(d.base_xyz, (1.0, 0.5, 0.0), atol=1e-15)
    np.testing.assert_allclose(d.base_rpy, (PI / 2, 0.0, PI / 2), atol=1e-15)
    assert_same_robot(r, d)


def test_mdh_to_hayati_moves_d_with_the_sign_of_cos_alpha():
    r = Robot("t", "mdh", (Joint("R", d=0.3), Joint("R", a=0.4, alpha=PI, d=0.1), Joint("R", a=0.2, d=0.05)))
    h = mdh_to_hayati(r)
    assert [j.beta for j in h.joints] == [None, 0.0, 0.0]
    # row 3 (α2 = 0): d3 -> d2 = 0.05; row 2 (α1 = π): d2 = 0.1 + 0.05 -> d1 = 0.3 - 0.15
    assert h.joints[0].d == pytest.approx(0.15, abs=1e-15)
    assert [nm for nm in h.parameter_names if nm[0] in "bd"] == ["d1", "beta1", "beta2"]
    assert_same_robot(r, h)


def test_nearly_parallel_axes_are_converted_exactly():
    r = Robot("t", "mdh", (Joint("R", d=0.2), Joint("R", a=0.5, alpha=3e-10, d=0.7), Joint("R", a=0.3, d=0.1)))
    h = mdh_to_hayati(r)
    assert h.joints[1].beta is not None and abs(h.joints[1].beta) < 1e-15
    assert_same_robot(r, h)
    assert_same_robot(r, hayati_to_mdh(h))


def test_hayati_rows_at_the_start_use_the_base():
    r = Robot("t", "hayati", (Joint("R", a=0.4, alpha=0.2, beta=0.3, d=0.0), Joint("R", a=0.2, alpha=0.0, beta=-0.1)),
              base_xyz=(0.1, 0.2, 0.3), base_rpy=(0.1, 0.2, 0.3), tool_xyz=(0.1, 0.0, 0.0))
    m = hayati_to_mdh(r)
    assert_same_robot(r, m)
    assert_same_robot(r, mdh_to_hayati(m, joints=[1, 2]))


def test_bad_requests_raise_value_error():
    r = Robot("t", "mdh", (Joint("R"), Joint("P", alpha=0.0), Joint("R", alpha=PI / 2)))
    with pytest.raises(ValueError, match="prismatic"):
        mdh_to_hayati(r, joints=[2])
    with pytest.raises(ValueError, match="perpendicular"):
        mdh_to_hayati(r, joints=[3])
    with pytest.raises(ValueError, match="range"):
        mdh_to_hayati(r, joints=[4])
    with pytest.raises(ValueError, match="convention"):
        convert(r, "craig")
    with pytest.raises(ValueError):
        dh_to_mdh(r)
    with pytest.raises(ValueError):
        hayati_to_mdh(r)
    assert convert(r, "mdh") is r


def test_puma560_dh_to_mdh_same_fk():
    dh = load_robot("puma560-dh")
    mdh = convert(dh, "mdh")
    assert mdh.convention == "mdh"
    assert "a0" in mdh.parameter_names and "alpha0" in mdh.parameter_names and "a6" not in mdh.parameter_names
    Q = np.vstack([poses(dh, 7), np.array(list(dh.configurations.values()))])
    np.testing.assert_allclose(fk(mdh, Q), fk(dh, Q), rtol=0, atol=TOL)
    # and the converted model still reproduces Corke's toolbox
    fixture = json.loads((FIXTURES / "rtb_puma560_dh.json").read_text())
    for pose in fixture["poses"]:
        np.testing.assert_allclose(fk(mdh, pose["q"])[0], pose["T"], rtol=0, atol=TOL)


def test_ur5_to_hayati():
    """UR5: axes 2, 3 and 4 are parallel. In MDH/Hayati naming the parameter of row i is
    beta_{i-1}, so the pairs (2,3) and (3,4) give beta2 and beta3."""
    ur5 = load_robot("ur5")
    hay = convert(ur5, "hayati")
    betas = [nm for nm in hay.parameter_names if nm.startswith("beta")]
    assert betas == ["beta2", "beta3"]
    assert "d3" not in hay.parameter_names and "d4" not in hay.parameter_names
    assert hay.nominal()["d2"] == pytest.approx(0.10915, abs=1e-15)  # d4 pushed back to axis 2
    assert hay.nominal()["beta2"] == 0.0 and hay.nominal()["beta3"] == 0.0
    Q = np.vstack([poses(ur5, 11), np.array(list(ur5.configurations.values()))])
    np.testing.assert_allclose(fk(hay, Q), fk(ur5, Q), rtol=0, atol=TOL)
    np.testing.assert_allclose(fk(convert(hay, "dh"), Q), fk(ur5, Q), rtol=0, atol=TOL)


@pytest.mark.parametrize("name", ["puma560", "puma560-dh", "ur5", "ur10", "stanford", "scara", "fourbar",
                                  "planar3r"])
@pytest.mark.parametrize("target", ["dh", "mdh", "hayati"])
def test_builtin_models_convert(name, target):
    robot = load_robot(name)
    assert_same_robot(robot, convert(robot, target), 3, target)
