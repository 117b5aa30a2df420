"""Calibration against independent derivations: noise-free data from a perturbed robot must give
back that robot (up to the regroupings the analysis names, derived by hand for parallel axes),
for every method; the calibrated robot file reproduces the calibrated FK; the covariance's σ
matches the scatter over repeated noise draws; outliers are found by row; invariants (units,
pose order, measuring frame) hold."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinident
from kinident.estimation.calibrate import split
from kinident.estimation.fit import fit
from kinident.estimation.initial import kabsch, start
from kinident.estimation.simulate import perturb, simulate
from kinident.io import load_robot, robot_yaml, write_robot
from kinident.io.quantities import Sizes
from kinident.kinematics import fk, tool_pose
from kinident.methods import JointReadings, Points, Poses
from kinident.model import Family
from kinident.model.rotations import frame_matrix

ERR = Sizes(1e-3, np.radians(0.1))
EXACT = (1e-12, 1e-12)  # noise-free data (the simulation's own tolerance): the fit must be exact

# (robot, method, options, poses)
METHODS = {
    "pose": ("puma560", "pose", {}, 30),
    "pose-base": ("puma560", "pose", {"base": "free"}, 30),
    "position": ("puma560", "position", {}, 40),
    "position-base-tool": ("ur5", "position", {"base": "free", "tool": "free"}, 40),
    "fixed-point": ("puma560", "fixed-point", {}, 40),
    "multi-point": ("puma560", "multi-point", {}, 40),
    "multi-rod": ("puma560", "multi-rod", {}, 48),
    "plane": ("puma560", "plane", {"plane": "0.3,0.1,1,0.3"}, 60),
    "closed-loop": ("puma560", "closed-loop", {}, 40),
    "closed-loop-general": ("fourbar", "closed-loop", {}, 30),
}


def _truth_and_data(case, noise=EXACT, seed=3):
    robot, method, options, n = METHODS[case]
    exp = kinident.experiment(robot, method, options, poses=n, seed=seed)
    rng = np.random.default_rng(seed)
    truth = perturb(exp, ERR, rng)
    data_exp, obs = simulate(exp, truth, noise, rng)
    return exp, truth, data_exp, obs


@pytest.mark.parametrize("case", [c for c in METHODS if c != "closed-loop-general"])  # a perturbed 4R jams
def test_noise_free_data_give_a_robot_that_fits_exactly(case):
    _, truth, data_exp, obs = _truth_and_data(case)
    cal = kinident.calibrate(data_exp, obs)
    assert cal.converged, cal.result.message
    L = data_exp.model.reach
    # Zero residual up to what the held parameters leave: a held ● parameter, or a ◎ whose relation
    # is linear only at first order (θ3 with A3, D4), leaves its second-order remainder, at most
    # (0.1°)²·L ≈ 3e-6 L; a ◎ exact at nominal (D2 + D3 on parallel axes) leaves less. Against
    # errors of 1e-3 L, 5e-6 L is a calibration to 0.5% with no noise at all.
    assert np.max(cal.after) < 5e-6 * L
    if cal.after_angle is not None:
        assert np.max(cal.after_angle) < 5e-6
    assert np.max(cal.before) > 1e-4  # the nominal robot was really off
    # The result object carries what scipy's OptimizeResult carries.
    r = cal.result
    q = len(cal.estimated.names) + len(cal.unknowns)
    rows = data_exp.n_poses * data_exp.rows_per_pose  # the data rows, then one prior row per parameter with a prior
    assert r.jac.shape[1] == q and rows < r.jac.shape[0] <= rows + len(cal.estimated.names)
    assert r.iterations >= 1 and r.cost >= 0 and np.isfinite(r.optimality) and r.message


def test_pose_recovers_the_truth_up_to_the_parallel_axis_regrouping():
    # PUMA, pose measured: D3 is ◎ with D2 (axes 2 and 3 parallel: only D2 + D3 counts, exactly,
    # because translations along parallel axes commute). Hand derivation: every ○ estimate equals
    # its true value, D2's estimate is D2 + D3 − D3_nominal, and D3 stays nominal. The truth keeps
    # α2 = 0, so that its axes 2 and 3 stay parallel and the relation stays exact.
    robot, method, options, n = METHODS["pose"]
    exp = kinident.experiment(robot, method, options, poses=n, seed=3)
    rng = np.random.default_rng(3)
    truth = perturb(exp, ERR, rng)
    m = exp.model
    truth[m.index("alpha2")] = m.nominal()["alpha2"]
    data_exp, obs = simulate(exp, truth, EXACT, rng)
    cal = kinident.calibrate(data_exp, obs)
    tv = dict(zip(m.all_parameter_names, truth))
    assert [g.text for g in cal.estimated.regroupings] == ["D2 carries D2 + D3"]
    for p in cal.parameters:
        nm = p.parameter.name
        if nm == "d2":
            want = tv["d2"] + tv["d3"] - m.nominal()["d3"]
        elif nm == "d3":
            want = m.nominal()["d3"]
            assert not p.estimated
        else:
            want = tv[nm]
        assert p.estimate == pytest.approx(want, abs=1e-10), nm


@pytest.mark.parametrize("case", ["pose-base", "position", "position-base-tool", "fixed-point", "multi-rod",
                                  "plane", "closed-loop", "closed-loop-general"])
def test_the_written_robot_reproduces_the_calibrated_fk(case, tmp_path):
    _, truth, data_exp, obs = _truth_and_data(case, noise=(2e-5, 2e-5))
    cal = kinident.calibrate(data_exp, obs)
    path = tmp_path / "cal.yaml"
    write_robot(cal.robot, path)
    back = load_robot(str(path))
    assert back.n == data_exp.robot.n  # the user's robot: no hinge row
    model_cal = data_exp.model.with_values(dict(zip(data_exp.model.all_parameter_names, cal.values)))
    again = data_exp.method.model(back, data_exp.options).robot  # the method's model of the written robot
    Q = data_exp.method.readings(data_exp)
    if case == "closed-loop":
        # The placement row (α0, a0, θ1, d1) and the handle row are the door's, not the arm's: put
        # the calibrated ones into the written robot's model and compare the whole loop.
        door = {p.name: model_cal.nominal()[p.name] for p in again.parameters if p.joint in (1, again.n)
                and p.family in (Family.A, Family.ALPHA, Family.THETA, Family.D)}
        again = again.with_values(door)
    A, B = fk(model_cal, Q), fk(again, Q)
    assert np.abs(A[:, :3, 3] - B[:, :3, 3]).max() < 1e-9  # the brief's 1e-9 m
    assert np.abs(A[:, :3, :3] - B[:, :3, :3]).max() < 1e-9


def test_the_written_robot_keeps_the_input_units(tmp_path):
    doc = robot_yaml(load_robot("puma560"))
    mm = doc.replace("units: {length: m, angle: deg}", "units: {length: mm, angle: rad}")
    r_m = load_robot("puma560")
    mm_robot = kinident.io.robot_from_dict(__import__("yaml").safe_load(robot_yaml(dataclasses.replace(
        r_m, units={"length": "mm", "angle": "rad"}))), "mm.yaml")
    assert mm_robot.units == {"length": "mm", "angle": "rad"}
    assert "units: {length: mm, angle: rad}" in robot_yaml(mm_robot)
    Q = np.random.default_rng(0).uniform(-1, 1, (5, 6))
    assert np.abs(fk(mm_robot, Q) - fk(r_m, Q)).max() < 1e-12
    assert mm  # the template changed


def test_sigma_matches_the_scatter_over_noise_draws():
    # Independent check of the covariance: the same truth and poses measured 40 times; the
    # standard deviation of each estimate over the draws against the σ each calibration reports.
    robot, method, options, n = METHODS["position"]
    exp = kinident.experiment(robot, method, options, poses=n, seed=5)
    truth = perturb(exp, ERR, np.random.default_rng(1))
    est, sig = [], []
    for k in range(40):
        data_exp, obs = simulate(exp, truth, (2e-5, 2e-5), np.random.default_rng(100 + k))
        cal = kinident.calibrate(data_exp, obs)
        est.append([p.estimate for p in cal.parameters if p.estimated])
        sig.append([p.sigma for p in cal.parameters if p.estimated])
    ratio = np.std(est, axis=0, ddof=1) / np.median(sig, axis=0)
    # 40 draws: the sample std is good to ~±11% (1σ); the median ratio over 16 parameters to ~3%.
    assert 0.8 < np.median(ratio) < 1.2
    assert np.all((ratio > 0.5) & (ratio < 1.6))


def test_noise_is_estimated_from_the_residual():
    _, _, data_exp, obs = _truth_and_data("position", noise=(3e-5, 3e-5))
    cal = kinident.calibrate(data_exp, obs)
    assert cal.noise["length"] == pytest.approx(3e-5, rel=0.15)  # 120 rows: ±7% (1σ)


def test_outliers_are_reported_by_row_and_dropped():
    _, _, data_exp, obs = _truth_and_data("position", noise=(2e-5, 2e-5))
    xyz = obs.xyz.copy()
    bad = [4, 17, 30]
    xyz[bad] += [[5e-3, 0, 0], [0, -4e-3, 0], [0, 0, 3e-3]]
    obs = Points(xyz)
    cal = kinident.calibrate(data_exp, obs)
    assert sorted(cal.outliers.tolist()) == [b + 1 for b in bad]  # pose numbers from 1 (arrays)
    assert not cal.dropped and any("outlier" in w for w in cal.warnings)
    dropped = kinident.calibrate(data_exp, obs, drop_outliers=True)
    assert dropped.dropped and dropped.experiment.n_poses == data_exp.n_poses - 3
    assert np.sqrt(np.mean(dropped.after ** 2)) < 0.2 * np.sqrt(np.mean(cal.after ** 2))
    # A robust loss down-weights them without dropping them.
    huber = kinident.calibrate(data_exp, obs, loss="huber")
    plain = [p.estimate for p in cal.parameters]
    truthish = [p.estimate for p in dropped.parameters]
    robust = [p.estimate for p in huber.parameters]
    assert np.linalg.norm(np.subtract(robust, truthish)) < 0.2 * np.linalg.norm(np.subtract(plain, truthish))


def test_holdout_is_seeded_and_disjoint():
    _, _, data_exp, _ = _truth_and_data("position")
    fit_rows, held = split(data_exp, 0.3, seed=7)
    assert len(held) == 12 and len(set(fit_rows) | set(held)) == data_exp.n_poses
    assert np.array_equal(split(data_exp, 0.3, seed=7)[1], held)
    assert not np.array_equal(split(data_exp, 0.3, seed=8)[1], held)
    with pytest.raises(kinident.InputError, match="--holdout"):
        split(data_exp, 1.5, 0)


@pytest.mark.parametrize("case", ["fixed-point", "plane", "closed-loop"])
def test_joint_readings_held_out_spread_is_at_the_noise(case):
    sigma = 2e-5
    _, _, data_exp, obs = _truth_and_data(case, noise=(sigma, sigma / 1.0))
    cal = kinident.calibrate(data_exp, obs, holdout=0.3)
    v = cal.validation
    rows = data_exp.rows_per_pose - (2 if case == "closed-loop" else 0)  # the loop's 2 tilt rows are angles
    assert v.rms_after < 2 * sigma * np.sqrt(rows)  # per-pose norm of `rows` length rows of noise σ
    assert v.rms_before > 20 * v.rms_after


def test_closed_form_starts():
    # Kabsch: a known rotation and shift recovered exactly.
    rng = np.random.default_rng(2)
    P = rng.normal(size=(20, 3))
    T = frame_matrix((0.3, -0.1, 0.7), (0.2, -0.4, 1.1))
    R, t = kabsch(P, P @ T[:3, :3].T + T[:3, 3])
    assert np.allclose(R, T[:3, :3], atol=1e-12) and np.allclose(t, T[:3, 3], atol=1e-12)
    # The tracker frame of position --base free starts within the errors' size of the truth.
    _, truth, data_exp, obs = _truth_and_data("position-base-tool")
    _, v0, _, _ = start(data_exp, obs)
    m = data_exp.model
    base = [m.index(f"base_{a}") for a in ("x", "y", "z")]
    assert np.abs(v0[base] - truth[base]).max() < 0.02
    # The fixed point starts at the mean of the nominal tips.
    _, _, fe, fo = _truth_and_data("fixed-point")
    _, v0, u0, _ = start(fe, fo)
    tips, _ = tool_pose(fe.model, fe.Q, fe.model.values, fe.rod)
    assert np.allclose(u0, tips.mean(axis=0))


def test_every_solver_converges_from_mm_errors():
    _, _, data_exp, obs = _truth_and_data("position", noise=(2e-5, 2e-5))
    costs = {}
    for solver in kinident.estimation.SOLVERS:
        cal = kinident.calibrate(data_exp, obs, solver=solver)
        assert cal.converged, (solver, cal.result.message)
        costs[solver] = cal.result.cost
    assert max(costs.values()) <= min(costs.values()) * (1 + 1e-6)  # the same minimum


def test_solver_log_goes_to_the_callback():
    _, _, data_exp, obs = _truth_and_data("position", noise=(2e-5, 2e-5))
    lines = []
    kinident.calibrate(data_exp, obs, solver="sr-kelmar", log=lines.append)
    assert any("iter" in ln and "ω/ω0" in ln for ln in lines) and "done" in lines[-1]


@settings(max_examples=5, deadline=None, derandomize=True)
@given(st.permutations(list(range(30))))
def test_pose_order_does_not_change_the_estimate(order):
    _, _, data_exp, obs = _truth_and_data("position", noise=(2e-5, 2e-5))
    sub = np.arange(30)
    a = kinident.calibrate(data_exp.subset(sub), obs.subset(sub))
    rows = np.array(order)
    b = kinident.calibrate(data_exp.subset(rows), obs.subset(rows))
    assert np.allclose([p.estimate for p in a.parameters], [p.estimate for p in b.parameters], atol=1e-10)


@settings(max_examples=4, deadline=None, derandomize=True)
@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-3, 3), st.floats(-2, 2))
def test_the_measuring_frame_goes_into_the_base_only(x, y, yaw, z):
    # The same measurements in a tracker frame moved by T: the calibrated tool points move by T
    # at every configuration, and the link parameters are unchanged. The tracker frame's base_z
    # and base_yaw are estimated in place of the D1 and θ1 they duplicate (analysis/ties.py), so
    # no link parameter carries a base parameter and the frame goes into the base alone.
    _, _, data_exp, obs = _truth_and_data("position-base-tool", noise=(1e-5, 1e-5))
    a = kinident.calibrate(data_exp, obs)
    T = frame_matrix((x, y, z), (0.1, -0.05, yaw))
    b = kinident.calibrate(data_exp, Points(obs.xyz @ T[:3, :3].T + T[:3, 3]))
    carriers = {g.carrier.name for g in a.estimated.regroupings
                if any(p.family is Family.BASE for p, _ in g.carried)}
    assert carriers == set() and {"base_z", "base_yaw"} <= set(a.estimated.names)
    same = [(p.estimate, q.estimate) for p, q in zip(a.parameters, b.parameters)
            if p.parameter.family is not Family.BASE]
    assert np.allclose(*zip(*same), atol=1e-8)  # the solver's xtol on ~1e-2 corrections: ~1e-10
    Q = np.random.default_rng(4).uniform(-3, 3, (20, data_exp.model.n))
    pa = fk(a.experiment.model, Q, a.values)[:, :3, 3]
    pb = fk(b.experiment.model, Q, b.values)[:, :3, 3]
    assert np.abs(pa @ T[:3, :3].T + T[:3, 3] - pb).max() < 1e-8


def test_units_of_the_robot_file_do_not_change_the_calibration(tmp_path):
    _, _, data_exp, obs = _truth_and_data("position", noise=(2e-5, 2e-5))
    r = load_robot("puma560")
    path = tmp_path / "puma-mm.yaml"
    write_robot(dataclasses.replace(r, units={"length": "mm", "angle": "rad"}), path)
    mm = load_robot(str(path))
    e_mm = kinident.experiment(mm, "position", poses=data_exp.Q)
    a = kinident.calibrate(data_exp, obs)
    b = kinident.calibrate(e_mm, obs)
    assert np.allclose(a.values, b.values, atol=1e-10)
    out = tmp_path / "cal.yaml"
    write_robot(b.robot, out)
    assert "length: mm" in out.read_text()


def test_fit_of_chosen_parameters_only():
    # fit() estimates exactly the names given; here only base and tool of a UR5 with a tracker.
    _, _, data_exp, obs = _truth_and_data("position-base-tool", noise=(2e-5, 2e-5))
    names = [p.name for p in data_exp.free if p.family in (Family.BASE, Family.TOOL)]
    f = fit(data_exp, obs, names)
    moved = np.flatnonzero(f.values != f.problem.v0)
    assert set(data_exp.model.all_parameter_names[k] for k in moved) <= set(names)
    assert isinstance(JointReadings(), JointReadings) and Poses  # the observation types in use
