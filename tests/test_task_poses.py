"""`--task-poses CSV` (issue 15.5): the predicted accuracy judged at the robot's task
configurations instead of random ones within the limits, for `poses`, `calibrate` and the
Python API alike.

Checks: the prediction at task poses that are the random configurations themselves equals the
default prediction (the same numbers through the other door); a file and an array give the
same figures; task poses near the calibration poses predict better than the workspace at large
(an error model extrapolates worse far from its data); bad files are refused with the row.
"""
from __future__ import annotations

import json

import numpy as np
import pytest

import kinident
from kinident.analysis import Status
from kinident.design.accuracy import VALIDATION_POSES, predicted_accuracy, validation_poses
from kinident.io import poses_csv
from cli_helpers import refused, run

SETUP = dict(options={"base": "free", "tool": "free"}, noise="20um", seed=3)


def _prediction(exp):
    a = kinident.analyze(exp, profiles=False)
    names = [p.name for p in a.parameters if p.status is Status.IDENTIFIABLE]
    return predicted_accuracy(exp, names, exp.seed, exp.noise)


def test_the_random_configurations_as_task_poses_give_the_same_prediction():
    exp = kinident.experiment("ur5", "position", poses=30, **SETUP)
    QV = validation_poses(exp.model, VALIDATION_POSES, exp.seed)
    task = kinident.experiment("ur5", "position", poses=exp.Q, task_poses=QV, **SETUP)
    a, b = _prediction(exp), _prediction(task)
    assert b["task_poses"] == "task poses" and a["task_poses"] is None
    assert b["chosen_rms"] == pytest.approx(a["chosen_rms"], rel=1e-12)
    assert b["chosen_p95"] == pytest.approx(a["chosen_p95"], rel=1e-12)


def test_a_file_and_an_array_agree_and_a_task_near_the_data_predicts_better(tmp_path):
    exp = kinident.experiment("ur5", "position", poses=30, **SETUP)
    near = exp.Q[:10] + 0.01  # 0.6° from ten of the measured poses, within the ±360° limits
    path = tmp_path / "task.csv"
    path.write_text(poses_csv({f"q{i + 1}": near[:, i] for i in range(6)}), encoding="utf-8")
    from_file = kinident.experiment("ur5", "position", poses=exp.Q, task_poses=str(path), **SETUP)
    from_array = kinident.experiment("ur5", "position", poses=exp.Q, task_poses=near, **SETUP)
    f, g = _prediction(from_file), _prediction(from_array)
    assert f["task_poses"] == str(path) and f["validation_poses"] == 10
    assert f["chosen_rms"] == g["chosen_rms"]
    assert f["chosen_rms"] < _prediction(exp)["chosen_rms"]


def test_task_poses_in_degree_columns_read_back_to_the_same_radians(tmp_path):
    exp = kinident.experiment("ur5", "position", poses=30, **SETUP)
    near = exp.Q[:10] + 0.01
    path = tmp_path / "task_deg.csv"
    path.write_text(poses_csv(near, degrees=[f"q{i + 1}" for i in range(6)]), encoding="utf-8")
    assert "q1_deg" in path.read_text(encoding="utf-8").splitlines()[0]
    task = kinident.experiment("ur5", "position", poses=exp.Q, task_poses=str(path), **SETUP)
    assert np.array_equal(task.task_poses, near)  # degrees written so that they read back bit for bit


def test_the_cli_reports_where_it_judged(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exp = kinident.experiment("ur5", "position", poses=8, seed=1)
    (tmp_path / "task.csv").write_text(poses_csv(exp.file_columns()), encoding="utf-8")
    code, out, err = run(["poses", "ur5", "--method", "position", "--base", "free", "--tool", "free", "--count",
                          "30", "--candidates", "200", "--noise", "20um", "--task-poses", "task.csv", "--format",
                          "json"], capsys)
    assert code == 0, err
    acc = json.loads(out)["predicted_accuracy"]
    assert acc["task_poses"] == "task.csv" and acc["validation_poses"] == 8
    code, out, err = run(["simulate", "ur5", "--method", "position", "--base", "free", "--tool", "free", "--poses",
                          "40", "--output", "data.csv"], capsys)
    assert code == 0, err
    code, out, err = run(["calibrate", "ur5", "--method", "position", "--base", "free", "--tool", "free", "--data",
                          "data.csv", "--task-poses", "task.csv"], capsys)
    assert code == 0, err
    flat = " ".join(out.split())
    assert "Predicted accuracy at the 8 task poses of task.csv" in flat


@pytest.mark.parametrize("text, needles", [
    ("q1,q2,q3,q4,q5,q6\n0,0,0,0,0,99\n", ["bad.csv: row 2", "q6", "limits"]),
    ("q1,q2,q3\n0,0,0\n", ["bad.csv"]),
    ("q1,q2,q3,q4,q5,q6\n", ["bad.csv"]),
])
def test_bad_task_poses_are_refused(tmp_path, capsys, monkeypatch, text, needles):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.csv").write_text(text, encoding="utf-8")
    refused(["poses", "ur5", "--method", "position", "--count", "30", "--candidates", "100", "--noise", "20um",
             "--task-poses", "bad.csv"], tmp_path, capsys, *needles)


def test_the_report_may_not_overwrite_the_task_poses(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exp = kinident.experiment("ur5", "position", poses=4, seed=1)
    (tmp_path / "task.csv").write_text(poses_csv(exp.file_columns()), encoding="utf-8")
    refused(["poses", "ur5", "--method", "position", "--count", "30", "--candidates", "100", "--noise", "20um",
             "--task-poses", "task.csv", "--poses-out", "task.csv"], tmp_path, capsys, "task.csv")


def test_array_task_poses_are_checked():
    with pytest.raises(kinident.InputError, match="task_poses"):
        kinident.experiment("ur5", "position", poses=8, task_poses=np.zeros((3, 5)))
    with pytest.raises(kinident.InputError, match="limits"):
        kinident.experiment("ur5", "position", poses=8, task_poses=np.full((3, 6), 99.0))


def test_an_experiment_file_names_task_poses_relative_to_itself(tmp_path, capsys, monkeypatch):
    folder = tmp_path / "cell"
    folder.mkdir()
    exp = kinident.experiment("ur5", "position", poses=6, seed=1)
    (folder / "task.csv").write_text(poses_csv(exp.file_columns()), encoding="utf-8")
    (folder / "exp.yaml").write_text("robot: ur5\nmethod: position\noptions: {base: free, tool: free}\n"
                                     "noise: 20um\ntask_poses: task.csv\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    code, out, err = run(["poses", "--config", "cell/exp.yaml", "--count", "30", "--candidates", "200", "--format",
                          "json"], capsys)
    assert code == 0, err
    acc = json.loads(out)["predicted_accuracy"]
    assert acc["validation_poses"] == 6 and acc["task_poses"].endswith("task.csv")
