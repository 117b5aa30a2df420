"""One front door: the CLI and the Python API accept and reject exactly the same experiments,
with the same message (the cases listed in the restructuring issue, and their kin)."""
import numpy as np
import pytest

import kinident
from kinident.cli import main
from kinident.errors import InputError

# (CLI arguments after `analyze`, the same experiment through the API)
CASES = {
    "pose --measure": (["puma560", "--method", "pose", "--measure", "x,y"],
                       dict(robot="puma560", method="pose", options={"measure": "x,y"})),
    "pose --rod": (["puma560", "--method", "pose", "--rod", "0.1"],
                   dict(robot="puma560", method="pose", options={"rod": "0.1"})),
    "pose --tool": (["puma560", "--method", "pose", "--tool", "free"],
                    dict(robot="puma560", method="pose", options={"tool": "free"})),
    "fixed-point --measure": (["puma560", "--method", "fixed-point", "--measure", "x"],
                              dict(robot="puma560", method="fixed-point", options={"measure": "x"})),
    "multi-point --rod -0.2": (["puma560", "--method", "multi-point", "--rod", "-0.2"],
                               dict(robot="puma560", method="multi-point", options={"rod": "-0.2"})),
    "plane --rod -0.2": (["puma560", "--method", "plane", "--rod", "-0.2"],
                         dict(robot="puma560", method="plane", options={"rod": -0.2})),
    "closed-loop --rod -0.2": (["puma560", "--method", "closed-loop", "--rod", "-0.2"],
                               dict(robot="puma560", method="closed-loop", options={"rod": "-0.2"})),
    "position --rod nan": (["puma560", "--method", "position", "--rod", "nan"],
                           dict(robot="puma560", method="position", options={"rod": float("nan")})),
    "--fix k2 without gains": (["puma560", "--fix", "k2=1.001"],
                               dict(robot="puma560", method=None, fix=["k2=1.001"])),
    "--fix twice": (["puma560", "--fix", "D3=0.02", "--fix", "d3=0.03"],
                    dict(robot="puma560", method=None, fix=["D3=0.02", "d3=0.03"])),
    "--fix unknown": (["puma560", "--fix", "D9=0.02"], dict(robot="puma560", method=None, fix={"D9": 0.02})),
    "too few poses": (["puma560", "--method", "fixed-point", "--poses", "1"],
                      dict(robot="puma560", method="fixed-point", poses=1)),
    "--seed -1": (["puma560", "--seed", "-1"], dict(robot="puma560", method=None, seed=-1)),
    "pose on a loop": (["fourbar", "--method", "pose"], dict(robot="fourbar", method="pose")),
}


def _api_error(kw) -> str:
    kw = dict(kw)
    robot, method = kw.pop("robot"), kw.pop("method")
    with pytest.raises(InputError) as err:
        kinident.experiment(robot, method, **kw)
    return str(err.value)


@pytest.mark.parametrize("case", list(CASES))
def test_cli_and_api_give_the_same_error(case, capsys):
    argv, kw = CASES[case]
    assert main(["analyze", *argv, "--no-profile"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.count("\n") == 0  # one line
    assert err == f"identify analyze: error: {_api_error(kw)}"


def test_an_unused_option_names_the_methods_that_use_it():
    msg = _api_error(dict(robot="puma560", method="pose", options={"rod": 0.1}))
    assert msg.startswith("--rod: not used by the pose method")
    for m in ("position", "fixed-point", "multi-point", "plane", "closed-loop"):
        assert m in msg
    assert "multi-rod" not in msg  # multi-rod takes --rods, not --rod


def test_a_known_gain_is_known(capsys):
    exp = kinident.experiment("puma560", "pose", fix=["k2=1.001"], gains=True)
    assert exp.known["k2"] == 1.001 and "k2" not in exp.names
    assert exp.model.joints[1].gain == 1.001
    assert main(["analyze", "puma560", "--gains", "--fix", "k2=1.001", "--no-profile", "--format", "json"]) == 0
    assert '"name": "k2"' in capsys.readouterr().out


def test_the_joint_limit_check_is_the_same_for_arrays_and_files(tmp_path, capsys):
    Q = np.zeros((4, 6))
    Q[2, 1] = 3.5  # q2 beyond the PUMA's [-225°, 45°]
    with pytest.raises(InputError, match=r"q2 = 3\.5 is outside the joint limits") as err:
        kinident.experiment("puma560", "pose", poses=Q)
    assert "poses[2]" in str(err.value)
    path = tmp_path / "p.csv"
    path.write_text(kinident.io.poses_csv(Q))
    assert main(["analyze", "puma560", "--poses-file", str(path), "--no-profile"]) == 2
    err = capsys.readouterr().err
    assert f"{path}: row 4" in err and "q2 = 3.5 is outside the joint limits" in err


def test_analyze_and_select_poses_refuse_arguments_beside_an_experiment():
    exp = kinident.experiment("puma560", "fixed-point", poses=40)
    with pytest.raises(InputError, match="method"):
        kinident.analyze(exp, "pose")
    with pytest.raises(InputError, match="method"):
        kinident.select_poses(exp, 20)
    assert kinident.select_poses(exp, count=20).count == 20


def test_calibrate_refuses_arguments_beside_an_experiment_and_poses_in_its_setup(tmp_path):
    exp = kinident.plan("puma560", "position")
    with pytest.raises(InputError, match="given with an Experiment"):
        kinident.calibrate(exp, str(tmp_path / "x.csv"), method="pose")
    with pytest.raises(InputError, match="the poses of a calibration are the data's"):
        kinident.calibrate("puma560", str(tmp_path / "x.csv"), method="position", poses=10)
    with pytest.raises(TypeError, match="unexpected keyword"):  # a typo is not dropped
        kinident.analyze("puma560", "pose", seeds=3)


def test_every_option_that_changes_the_model_is_the_experiments():
    """gains, compliance, fix, convention, the rod, the noise and the prior: set once on the
    experiment, seen by every algorithm (the analysis and the calibration model agree)."""
    exp = kinident.experiment("puma560", "position", {"rod": 0.1}, compliance=True, gains=True, convention="hayati",
                              fix={"d1": 0.0}, noise="20um", prior="0.5mm,0.05deg", poses=40)
    names = set(exp.names)
    assert {"c2", "k2"} <= names and "d1" not in names and exp.robot.convention == "hayati"
    assert exp.noise.length == pytest.approx(2e-5) and exp.prior.length == pytest.approx(5e-4)
    assert exp.prior.angle == pytest.approx(np.radians(0.05))
    a = kinident.analyze(exp, profiles=False)
    assert {p.name for p in a.parameters} >= {"c2", "k2"}
    sel = kinident.select_poses(exp, count=30)
    assert sel.accuracy is not None and sel.accuracy["noise_length"] == pytest.approx(2e-5)  # from the experiment
    assert set(sel.experiment.names) == names


def test_analyze_takes_compliance_on_the_command_line(capsys):
    assert main(["analyze", "puma560", "--method", "position", "--compliance", "--no-profile", "--format",
                 "json"]) == 0
    import json
    doc = json.loads(capsys.readouterr().out)
    assert {"c2", "c3"} <= {p["name"] for p in doc["parameters"]}


def test_results_are_built_by_keyword():
    sel = kinident.select_poses("puma560", "pose", count=8, poses=60)
    with pytest.raises(TypeError):
        type(sel)(sel.indices, sel.experiment)  # no positional construction
    with pytest.raises(AttributeError):  # built once: not filled in afterwards
        sel.accuracy = {}
