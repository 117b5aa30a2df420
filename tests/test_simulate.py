"""Simulated experiments and the predicted accuracy: the simulated true robot misses its
constraint by exactly the injected noise; data files round-trip; the covariance prediction
obeys its exact invariants (linear in the noise, 1/√2 for every pose measured twice) and agrees
with Monte Carlo trials within 20%."""
from __future__ import annotations

import json

import numpy as np
import pytest

import kinident
from kinident.cli import main
from kinident.design.accuracy import predict_accuracy, validation_poses
from kinident.estimation import montecarlo
from kinident.estimation import load_data
from kinident.estimation.data import data_text
from kinident.estimation.simulate import perturb, simulate
from kinident.io.quantities import Sizes, sizes
from kinident.methods import Poses
from kinident.model import Unit

ERR = Sizes(1e-3, np.radians(0.1))


def test_errors_parse_by_unit():
    s = sizes("1mm, 0.1deg,1e-4,2urad/m", "--errors")
    assert s.length == pytest.approx(1e-3) and s.angle == pytest.approx(np.radians(0.1))
    assert s.gain == pytest.approx(1e-4) and s.compliance == pytest.approx(2e-6)
    assert sizes("20µm", "--noise").length == pytest.approx(2e-5)


def test_perturb_leaves_known_and_computed_alone():
    exp = kinident.experiment("puma560", "closed-loop", poses=4)
    v = perturb(exp, ERR, np.random.default_rng(0))
    nominal = exp.model.values
    moved = {exp.model.all_parameter_names[k] for k in np.flatnonzero(v != nominal)}
    assert moved == {p.name for p in exp.free}
    assert not moved & (set(exp.known) | set(exp.computed))
    d = (v - nominal)[[exp.model.index(p.name) for p in exp.free if p.unit is Unit.LENGTH]]
    assert 0.5e-3 < np.std(d) < 2e-3  # N(0, (1 mm)²)


@pytest.mark.parametrize("method", ["fixed-point", "multi-point", "plane", "closed-loop"])
def test_the_true_robot_misses_its_constraint_by_the_noise(method):
    sigma = 3e-5
    exp = kinident.experiment("puma560", method, poses=60, seed=2)
    rng = np.random.default_rng(4)
    truth = perturb(exp, ERR, rng)
    data_exp, obs = simulate(exp, truth, (sigma, sigma / exp.model.reach), rng)
    r = data_exp.residual(obs, truth).reshape(data_exp.n_poses, -1)
    length = np.array([u is Unit.LENGTH for u in data_exp.row_units])
    assert np.std(r[:, length]) == pytest.approx(sigma, rel=0.15)  # 60·k rows: ±10%
    assert np.abs(data_exp.residual(obs)).max() > 10 * sigma  # the nominal robot does not close it
    assert np.abs(data_exp.Q - exp.Q).max() < 0.1  # readings moved by the errors' size, not re-drawn


def test_pose_data_round_trip(tmp_path):
    exp = kinident.experiment("puma560", "pose", poses=10, seed=1)
    rng = np.random.default_rng(0)
    data_exp, obs = simulate(exp, perturb(exp, ERR, rng), (2e-5, 1e-5), rng)
    path = tmp_path / "pose.csv"
    path.write_text(data_text(data_exp, obs))
    m = load_data(kinident.plan("puma560", "pose"), str(path))
    back_exp, back = m.experiment, m.observation
    assert isinstance(back, Poses)
    assert np.abs(back.T - obs.T).max() < 1e-15 and np.array_equal(back_exp.Q, data_exp.Q)


def test_prediction_is_linear_in_the_noise_and_halves_its_variance_for_duplicated_poses():
    exp = kinident.experiment("puma560", "position", poses=40, seed=3)
    names = kinident.estimation.fit_parameters(kinident.analyze(exp, profiles=False)).names
    QV = validation_poses(exp.model, 300, 0)
    a = predict_accuracy(exp, names, (2e-5, 2e-5), QV)
    b = predict_accuracy(exp, names, (4e-5, 4e-5), QV)
    assert b.rms == pytest.approx(2 * a.rms, rel=1e-12)
    twice = exp.subset(np.r_[np.arange(40), np.arange(40)])
    c = predict_accuracy(twice, names, (2e-5, 2e-5), QV)
    assert c.rms == pytest.approx(a.rms / np.sqrt(2), rel=1e-10)
    assert a.p95 > a.rms  # the tail above the RMS


def test_prediction_agrees_with_monte_carlo_within_20_percent():
    # 40 trials of 60 poses: the RMS over trials is good to ~±3% here (16 estimated parameters).
    exp = kinident.experiment("puma560", "position", poses=60, seed=1)
    mc = montecarlo.run(exp, 40, ERR, (2e-5, 2e-5), ["lm", "gn", "sr-nakamura", "sr-kelmar"], seed=0)
    rows = mc.summary()
    assert [r["solver"] for r in rows] == ["lm", "gn", "sr-nakamura", "sr-kelmar"]
    for r in rows:
        assert r["converged"] == 1.0
        assert 0.8 < r["predicted_over_observed"] < 1.2, r
        assert r["after_median"] < 0.02 * r["before_median"]
    d = mc.to_dict()
    assert len(d["trials_data"][0]["solvers"][0]["validation_rms"]) == 40  # the arrays a plot needs


def test_monte_carlo_of_a_joint_readings_method_compares_chosen_poses(capsys):
    code = main(["simulate", "puma560", "--method", "fixed-point", "--poses", "24", "--monte-carlo", "4",
                 "--chosen", "--candidates", "120", "--solver", "lm", "--format", "json"])
    out = capsys.readouterr().out
    assert code == 0
    d = json.loads(out)
    assert [r["poses"] for r in d["summary"]] == ["random", "chosen"] and d["up_to_rigid_motion"]
    assert all(r["converged"] == 1.0 for r in d["summary"])


def test_poses_reports_the_predicted_accuracy(capsys):
    code = main(["poses", "puma560", "--method", "position", "--count", "20", "--candidates", "150",
                 "--noise", "20um", "--format", "json"])
    d = json.loads(capsys.readouterr().out)
    acc = d["predicted_accuracy"]
    assert code == 0 and acc["noise_length"] == pytest.approx(2e-5)
    assert 0 < acc["chosen_rms"] < acc["random_rms"] * 1.2 and acc["random_sets"] == 10
    code = main(["poses", "puma560", "--method", "position", "--count", "20", "--candidates", "150"])
    assert "Predicted accuracy" not in capsys.readouterr().out  # without --noise the summary is unchanged


def test_what_the_plane_cannot_see_is_the_floor_of_the_monte_carlo():
    # A horizontal plane cannot see horizontal offsets (A1, D2, D3 are ×): their true errors stay
    # in the tool position. The prediction's noise part misses them, its floor (the held
    # parameters under the prior, design/accuracy.py) predicts them, and a noise-free calibration
    # on the same poses measures them: the floor dominates, and the whole prediction holds.
    exp = kinident.experiment("puma560", "plane", poses=60, seed=1)
    mc = montecarlo.run(exp, 12, ERR, (2e-5, 2e-5), ["lm"], seed=0)
    r = mc.summary()[0]
    assert r["floor_rms"] > 10 * r["predicted_noise_rms"]
    assert 0.7 < r["predicted_floor_rms"] / r["floor_rms"] < 1.4  # 12 trials: the RMS over trials is good to ~±20%
    assert 0.7 < r["predicted_over_observed"] < 1.4


def test_monte_carlo_over_processes_gives_the_same_bytes(tmp_path, capsys):
    # The trials' seeds are their indices' (SeedSequence([seed, 3, t])): the report cannot depend
    # on how many processes ran them. --jobs 2 from an experiment file, against the command line's 1.
    args = ["simulate", "puma560", "--method", "fixed-point", "--poses", "24", "--monte-carlo", "6", "--chosen",
            "--candidates", "120", "--solver", "lm", "--solver", "gn", "--format", "json"]
    assert main([*args, "--jobs", "1"]) == 0
    one = capsys.readouterr().out
    exp = tmp_path / "exp.yaml"
    exp.write_text("jobs: 2\n", encoding="utf-8")
    assert main([*args, "--config", str(exp)]) == 0
    two = capsys.readouterr().out
    assert one == two and len(json.loads(one)["trials_data"][0]["solvers"][0]["validation_rms"]) == 6


def test_jobs_are_checked_and_only_for_monte_carlo(capsys):
    assert main(["simulate", "puma560", "--method", "position", "--monte-carlo", "2", "--jobs", "0"]) == 2
    assert capsys.readouterr().err.strip() == "identify simulate: error: --jobs: must be a whole number from 1 to 256, got 0"
    assert main(["simulate", "puma560", "--method", "position", "--jobs", "2"]) == 2
    assert "--jobs: only with --monte-carlo" in capsys.readouterr().err


def test_the_monte_carlo_leaves_out_the_repeatability_it_does_not_simulate(capsys, tmp_path):
    """The simulated robots return exactly, so a stated repeatability must not enter the
    prediction the trials are compared with (it made predicted/observed 6.4 with 0.1 mm on a UR5):
    the figures equal those without it, and the report and JSON say what was left out."""
    exp = kinident.experiment("ur5", "position", poses=32, seed=2)
    rep = kinident.experiment("ur5", "position", poses=32, seed=2, repeatability="0.1mm")
    a = montecarlo.run(exp, 3, ERR, (2e-5, 2e-5), ["lm"], seed=0)
    b = montecarlo.run(rep, 3, ERR, (2e-5, 2e-5), ["lm"], seed=0)
    same = lambda mc: [{k: v for k, v in r.items() if k != "seconds_median"} for r in mc.summary()]  # noqa: E731
    assert same(a) == same(b)  # all but the wall times
    assert a.to_dict()["repeatability_not_simulated"] is None
    assert b.to_dict()["repeatability_not_simulated"] == pytest.approx(1e-4)
    code = main(["simulate", "ur5", "--method", "position", "--monte-carlo", "2", "--solver", "lm",
                 "--repeatability", "0.1mm"])
    out = " ".join(capsys.readouterr().out.split())
    assert code == 0 and "Repeatability 100 µm is not simulated" in out
    code = main(["simulate", "ur5", "--method", "position", "--repeatability", "0.1mm", "--output",
                 str(tmp_path / "d.csv")])
    err = capsys.readouterr().err
    assert code == 0 and "the repeatability (100 µm) is not simulated" in err and len(err.splitlines()) == 1
