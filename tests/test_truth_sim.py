"""Sanity checks of the truth harness (tests/truth/) itself, before it judges the calibration:

- its forward kinematics agrees with kinident's on the built-ins and on random robots, reading
  files both ways (ours read by kinident, kinident's read by ours): two independent codes;
- its data have zero residual on the true robot up to the noise it put in, and the noise has the
  stated size;
- kinident's own method residual, with the true robot as the nominal, equals the truth's noise
  at the truth's data (both codes agree on what each method measures);
- "calibrating" with the true robot as the nominal ends at the noise level.
"""
from __future__ import annotations

import dataclasses
import tempfile
from pathlib import Path

import numpy as np
import pytest

import kinident
import kinident.io
import kinident.model
from kinident.methods import JointReadings, Points, Poses
from truth import arms, kin
from truth import experiments as E
from truth.cases import Case, robot
from truth.methods import quaternion_matrix
from truth.run import evaluate, identify, kinident_experiment

# FK agreement: both codes multiply ~30 elementary transforms of metre-sized links in double
# precision, and files hold 17 significant digits: differences are rounding, ~1e-15 m.
FK_TOL = 1e-12  # m (entries of the rotation part are compared at the same size: unitless, ≤ 1)
BUILTINS = ("puma560", "puma560-dh", "ur5", "ur10", "stanford", "scara", "planar3r", "fourbar")


def _random_arms() -> list[arms.Arm]:
    rng = np.random.default_rng(7)
    out = []
    for conv in ("mdh", "dh"):
        a = arms.random_arm(rng, conv, f"r-{conv}", base=True)
        out.append(a.with_values({"tool_roll": 0.3, "tool_pitch": -0.2, "tool_yaw": 1.1}))
    return out


@pytest.mark.parametrize("name", BUILTINS)
def test_fk_agrees_with_kinident_on_builtins(name):
    ours, theirs = arms.read_robot(name), kinident.load_robot(name)
    Q = ours.random_q(200, np.random.default_rng(1))
    assert np.abs(ours.fk(Q) - kinident.fk(theirs, Q)).max() < FK_TOL


@pytest.mark.parametrize("k", range(2))
def test_fk_agrees_both_ways_on_random_robots(k, tmp_path):
    arm = _random_arms()[k]
    ours_file = arms.write_robot(arm, tmp_path / "ours.yaml")
    theirs = kinident.load_robot(str(ours_file))  # our file read by kinident
    Q = arm.random_q(200, np.random.default_rng(2))
    assert np.abs(arm.fk(Q) - kinident.fk(theirs, Q)).max() < FK_TOL
    other = "dh" if arm.convention == "mdh" else "mdh"  # kinident converts and writes; we read it
    converted = kinident.model.convert(theirs, other)
    path = tmp_path / "theirs.yaml"
    kinident.io.write_robot(converted, str(path))
    back = arms.read_robot(path)
    assert back.convention == other
    assert np.abs(back.fk(Q) - kinident.fk(converted, Q)).max() < FK_TOL
    assert np.abs(back.fk(Q) - arm.fk(Q)).max() < 1e-9  # a conversion's rounding (kinident's own test bound)


def test_link_matrices_are_the_elementary_products():
    rng = np.random.default_rng(3)
    al, a, th, d = rng.uniform(-3, 3, 4)
    for conv, ref in (("mdh", kin.mdh_link), ("dh", kin.dh_link)):
        assert np.abs(kin.link_matrix(conv, al, a, np.array([th]), np.array([d])) - ref(al, a, th, d)).max() < 1e-15


def test_quaternions_and_registration():
    rng = np.random.default_rng(4)
    R = kin.rotvec_matrix(rng.normal(0, 2, (50, 3)))
    assert np.abs(quaternion_matrix(kin.quaternion(R)) - R).max() < 1e-14
    P = rng.normal(0, 1, (30, 3))
    moved = P @ R[0].T + np.array([1.0, -2.0, 0.5])
    assert kin.rms(kin.registered(P, moved) - moved) < 1e-14


def _case(method: str, robot_kind: str = "random-mdh", **kw) -> Case:
    return Case(f"sanity-{method}", robot_kind, method, 5, **kw)


SANITY = [("position", {}), ("position", {"base": "free", "tool": "free"}), ("pose", {"base": "free"}),
          ("fixed-point", {}), ("multi-point", {}), ("multi-rod", {}), ("plane", {}), ("closed-loop", {})]


@pytest.mark.parametrize("method,kw", SANITY, ids=[m + "".join(f"-{v}" for v in kw.values()) for m, kw in SANITY])
def test_data_close_the_true_constraint_up_to_the_noise(method, kw):
    case = _case(method, **kw)
    s = case.setup()
    exact = dataclasses.replace(s, noise=(0.0, 0.0))
    r0 = E.measure(exact, 40, np.random.default_rng(1)).noise
    assert np.abs(r0).max() < 1e-12  # the truth's IK meets its constraint to 1e-13 (ik.TOL)
    r = E.measure(s, 48, np.random.default_rng(1)).noise
    lengths = r[:, :3] if r.shape[1] >= 3 else r
    # N(0, σ²) per length row: the sample RMS of ≥ 48 rows lies within ±25 % of σ (≥ 3.5 of its
    # own standard deviations, σ/√(2·48) ≈ 0.1σ), the mean within 4σ/√N.
    assert 0.75 * E.NOISE < np.sqrt(np.mean(lengths ** 2)) < 1.25 * E.NOISE
    assert abs(lengths.mean()) < 4 * E.NOISE / np.sqrt(lengths.size)


def _true_as_nominal(s: E.Setup) -> E.Setup:
    """The setup with the true robot as the nominal one: the robot file is the truth. The hinge
    row's α and d have no option (kinident's hinge row is nominal α_n = 0, d_{n+1} = 0), so
    the truth's are zeroed, and its placement and handle are passed."""
    s = dataclasses.replace(s, nominal=dataclasses.replace(s.true, name=s.nominal.name, defaults=s.nominal.defaults),
                            options=dict(s.options), settings=dict(s.settings))
    if s.method == "closed-loop":
        s.settings.update(hinge_alpha=0.0, hinge_d=0.0)
        pl = s.settings["placement"]
        deg = (np.degrees(pl[0]), pl[1], np.degrees(pl[2]), pl[3])  # --placement takes degrees
        s.options["--placement"] = ",".join(repr(float(v)) for v in deg)
        s.options["--handle"] = repr(float(s.settings["handle"]))
    return s


def _kinident_residual(s: E.Setup, data: E.Data, path: Path) -> np.ndarray:
    exp = kinident_experiment(s, data, arms.write_robot(s.nominal, path))
    Q = data.Q
    unknowns = exp.unknown_values.copy()
    if s.method == "plane":  # the plane unknowns: tilt (u, v) from the given normal, and h
        unknowns[:] = (0.0, 0.0, s.settings["plane"][3])
    if s.method in ("fixed-point", "multi-point", "multi-rod"):
        unknowns[:] = np.asarray(s.settings["points"]).reshape(-1)
    cols = data.columns
    if s.method == "position":
        obs = Points(np.stack([cols[c] for c in "xyz"], axis=1))
    elif s.method == "pose":
        T = np.tile(np.eye(4), (len(Q), 1, 1))
        T[:, :3, 3] = np.stack([cols[c] for c in "xyz"], axis=1)
        T[:, :3, :3] = quaternion_matrix(np.stack([cols[c] for c in ("qx", "qy", "qz", "qw")], axis=1))
        obs = Poses(T)
    else:
        obs = JointReadings()
    return exp.residual(obs, exp.model.values, unknowns).reshape(len(Q), -1)


@pytest.mark.parametrize("method,kw", SANITY, ids=[m + "".join(f"-{v}" for v in kw.values()) for m, kw in SANITY])
def test_kinident_residual_at_the_truth_is_the_truths_noise(method, kw, tmp_path):
    s = _true_as_nominal(_case(method, **kw).setup())
    data = E.measure(s, 30, np.random.default_rng(2))
    theirs = _kinident_residual(s, data, tmp_path / "true.yaml")
    ours = data.noise
    if method in ("position", "pose"):
        # theirs is model − measured (rotation log(R·R_measᵀ)); ours measured − model (the
        # rotation's small-angle vector of R_meas·Rᵀ, equal to its log within θ³/6 ~ 1e-16 at 10 µrad)
        ours = -ours
    assert np.abs(theirs - ours).max() < 1e-11  # both are the same residual, rounding apart


def test_kinident_hinge_loop_of_a_dh_arm_is_the_truths(tmp_path):
    s = _true_as_nominal(_case("closed-loop", "random-dh").setup())
    data = E.measure(s, 20, np.random.default_rng(2))
    theirs = _kinident_residual(s, data, tmp_path / "true.yaml")
    assert np.abs(theirs - data.noise).max() < 1e-11


NOISE_LEVEL = 10 * E.NOISE  # "~noise level": the predicted accuracies at 10 µm are 5–30 µm on this arm


@pytest.mark.parametrize("method,kw", SANITY, ids=[m + "".join(f"-{v}" for v in kw.values()) for m, kw in SANITY])
def test_calibrating_from_the_truth_ends_at_the_noise(method, kw):
    s = _true_as_nominal(_case(method, **kw).setup())
    data = E.measure(s, 48, np.random.default_rng(3))
    with tempfile.TemporaryDirectory() as folder:
        o = evaluate(s, data, predict=False, folder=folder)
    assert o.exit == 0, o.error
    assert o.before < 1e-12  # the nominal is the truth
    assert o.after < NOISE_LEVEL, f"{o.after * 1e6:.1f} µm"


SIMULATED = [("puma560", "fixed-point", ["--rod", "0.1"]), ("ur5", "fixed-point", ["--rod", "0.1"]),
             ("puma560", "multi-point", ["--rod", "0.1"]), ("ur5", "multi-rod", ["--rods", "0.1,0.07"]),
             ("puma560", "plane", ["--rod", "0.1"]), ("ur5", "plane", ["--rod", "0.1"]),
             ("puma560", "position", ["--base", "free", "--tool", "free"]), ("ur5", "pose", ["--base", "free"])]


@pytest.mark.parametrize("name,method,opts", SIMULATED, ids=[f"{r}-{m}" for r, m, _ in SIMULATED])
def test_kinident_simulate_agrees_with_the_truths_physics(name, method, opts, tmp_path):
    """The other direction: `identify simulate`'s data and --truth robot, read by the truth and
    put through its own physics, miss by the stated noise only. (Not the closed loop: its truth
    file is the arm alone; the hinge placement it drew is not written.)"""
    data, truth = tmp_path / "data.csv", tmp_path / "truth.yaml"
    code, _, err = identify(["simulate", name, "--method", method, *opts, "--errors", "0.5mm,0.05deg", "--noise",
                             "10um", "--poses", "40", "--seed", "3", "--output", data, "--truth", truth])
    assert code == 0, err
    arm = arms.read_robot(truth)
    rows = np.genfromtxt(data, delimiter=",", names=True)
    Q = np.stack([rows[f"q{i + 1}"] for i in range(arm.n)], axis=1)
    if method in ("position", "pose"):
        r = np.stack([rows[c] for c in "xyz"], axis=1) - arm.tip(Q)
        dof = 0
    elif method == "plane":  # distances from the plane fitted through the true tips
        p = arm.tip(Q, 0.1)
        c = p - p.mean(axis=0)
        r, dof = (c @ np.linalg.svd(c)[2][2])[:, None], 3
    else:  # the spread of the true tips about their own point(s)
        rod = rows["rod"] if "rod" in rows.dtype.names else np.full(len(Q), 0.1)
        p = arm.tip(Q, 0.1, rod - 0.1)  # the first rod (0.1 m, both methods' default) on d_n
        g = rows["group"].astype(int) if "group" in rows.dtype.names else np.zeros(len(Q), dtype=int)
        r = np.concatenate([p[g == k] - p[g == k].mean(axis=0) for k in np.unique(g)])
        dof = 3 * len(np.unique(g))
    rms = np.sqrt(np.sum(r ** 2) / (r.size - dof))
    assert 0.75 * E.NOISE < rms < 1.25 * E.NOISE  # the band of test_data_close_the_true_constraint...


def test_the_cases_robots():
    """The generated arms are what the cases say: offsets, a tip off the last axis, d6 as the tip."""
    arm = robot("random-mdh")
    assert arm.convention == "mdh" and np.all(arm.rows[:, 2] != 0) and np.linalg.norm(arm.tool_xyz[:2]) > 0.01
    assert robot("random-dh").convention == "dh"
    assert np.allclose(robot("random-mdh-axis").tool_xyz, 0.0)
    tip = robot("random-mdh-d6tip")
    assert tip.rows[-1, 3] == pytest.approx(0.12) and np.allclose(tip.tool_xyz, 0.0)
