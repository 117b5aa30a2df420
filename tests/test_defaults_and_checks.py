"""Defaults that fit the robot, unreachable settings, and given poses checked against their
method (issue 9)."""
from __future__ import annotations

import json

import numpy as np
import pytest

from kinident import InputError, experiment, load_robot
from kinident.cli import main
from kinident.io import poses_csv, robot_from_dict
from kinident.kinematics import random_configurations, tool_pose
from kinident.methods.checks import GROSS, QUIET

pytestmark = pytest.mark.filterwarnings("error")  # no numpy warning on the way

CONSTRAINED = ["fixed-point", "multi-point", "multi-rod", "plane", "closed-loop"]


@pytest.mark.parametrize("robot", ["scara", "planar3r"])
@pytest.mark.parametrize("method", CONSTRAINED)
def test_every_constrained_method_runs_with_the_defaults(robot, method):
    options = {"rods": "0.1,0.07"} if method == "multi-rod" else {}  # rods are never assumed
    if method == "multi-rod":
        with pytest.raises(InputError, match="multi-rod needs the known lengths of its rods"):
            experiment(robot, method)
    if (robot, method) == ("planar3r", "multi-rod"):
        # rods along the last joint axis stand out of a planar arm's plane: no point is touched by
        # both, and the error says so instead of proposing an impossible point
        with pytest.raises(InputError, match="each of the rods"):
            experiment(robot, method, options)
        return
    exp = experiment(robot, method, options, poses=16)
    assert exp.n_poses == 16
    assert any("derived from" in n for n in exp.notes)
    r = exp.residual(exp.simulate())
    assert np.abs(r).max() < 1e-9  # the poses meet the derived constraint on the nominal model
    assert not exp.warnings


def test_a_derived_default_belongs_to_the_robot_not_to_the_seed():
    a = experiment("scara", "fixed-point", poses=4, seed=0).settings
    b = experiment("scara", "fixed-point", poses=4, seed=7).settings
    assert a["points"] == b["points"]


def test_the_planar_arm_gets_a_plane_across_its_motion():
    exp = experiment("planar3r", "plane", poses=16)
    n = np.array(exp.settings["plane"][:3])
    assert abs(n[2]) < 1e-9  # not the plane the tip never leaves (z = rod): that would be no constraint
    code = main(["analyze", "planar3r", "--method", "plane", "--no-profile", "--format", "json", "--output", "/dev/null"])
    assert code == 0


def test_the_robot_file_defaults_come_before_the_derived_ones(tmp_path):
    doc = {"name": "t", "units": {"length": "mm"}, "joints": [
        {"type": "R", "alpha": 0, "a": 0, "d": 400, "theta": 0},
        {"type": "R", "alpha": -90, "a": 50, "d": 0, "theta": 0},
        {"type": "R", "alpha": 0, "a": 400, "d": 0, "theta": 0},
        {"type": "R", "alpha": -90, "a": 30, "d": 350, "theta": 0},
        {"type": "R", "alpha": 90, "a": 0, "d": 0, "theta": 0},
        {"type": "R", "alpha": -90, "a": 0, "d": 0, "theta": 0}]}
    robot = robot_from_dict(doc, "t.yaml")
    derived = experiment(robot, "fixed-point", poses=4).settings
    assert derived["points_from"] == "derived"
    p = derived["points"][0]
    declared = robot_from_dict({**doc, "defaults": {"point": [1e3 * v for v in p]}}, "t.yaml")
    exp = experiment(declared, "fixed-point", poses=4)
    assert exp.settings["points_from"] == "given" and exp.settings["points"][0] == pytest.approx(p, abs=1e-12)
    assert not any("derived" in n for n in exp.notes)


def test_an_unreachable_point_says_how_far_and_suggests_one_that_works(capsys):
    code = main(["analyze", "scara", "--method", "fixed-point", "--point", "2,2,2", "--no-profile"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "--point" in err and "out of reach" in err and " m from the nearest" in err
    suggestion = err.split("try --point ")[1].split()[0]
    assert main(["analyze", "scara", "--method", "fixed-point", "--point", suggestion, "--no-profile",
                 "--format", "json", "--output", "/dev/null"]) == 0


def test_an_unreachable_plane_and_placement_suggest_reachable_ones(capsys):
    assert main(["analyze", "scara", "--method", "plane", "--plane", "0,0,1,5", "--no-profile"]) == 2
    err = capsys.readouterr().err
    assert "--plane" in err and "try --plane" in err
    assert main(["analyze", "scara", "--method", "closed-loop", "--placement", "90,0.5,0,0.2", "--no-profile"]) == 2
    err = capsys.readouterr().err
    assert "--placement" in err and "try --placement" in err


def test_fourbar_runs_its_own_loop_by_default(capsys):
    assert main(["analyze", "fourbar", "--no-profile", "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "closed-loop"


# --- given poses against their method -----------------------------------------------------------

def _file(tmp_path, exp, Q=None, name="p.csv"):
    cols = exp.file_columns()
    if Q is not None:
        cols.update({f"q{i + 1}": Q[:, i] for i in range(Q.shape[1]) if f"q{i + 1}" in cols})
    path = tmp_path / name
    path.write_text(poses_csv(cols))
    return str(path)


@pytest.mark.parametrize("method", ["fixed-point", "multi-point", "plane", "closed-loop"])
def test_poses_made_by_the_tool_pass_quietly(tmp_path, method):
    exp = experiment("puma560", method, poses=12, seed=2)
    again = experiment("puma560", method, poses_file=_file(tmp_path, exp))
    assert not again.warnings


@pytest.mark.parametrize("method", ["fixed-point", "plane", "closed-loop"])
def test_real_readings_warn_with_the_miss_in_mm(tmp_path, method):
    exp = experiment("puma560", method, poses=12, seed=2)
    Q = exp.Q + np.random.default_rng(0).normal(scale=2e-4, size=exp.Q.shape)  # encoder-level errors
    again = experiment("puma560", method, poses_file=_file(tmp_path, exp, Q))
    assert len(again.warnings) == 1
    w = again.warnings[0]
    assert "p.csv" in w and " mm" in w and "off by up to" in w
    mm = float(w.split("off by up to ")[1].split(" mm")[0])
    assert QUIET * exp.model.reach * 1e3 < mm < GROSS * exp.model.reach * 1e3


def test_the_reported_spread_is_the_distance_from_the_common_point(tmp_path):
    exp = experiment("puma560", "fixed-point", poses=12, seed=2)
    Q = exp.Q.copy()
    Q[0, 0] += 1e-3  # one pose off by a rotation of the base axis: its tip moves by r·1e-3
    again = experiment("puma560", "fixed-point", poses_file=_file(tmp_path, exp, Q))
    tips, _ = tool_pose(again.model, again.Q, again.model.values, again.rod)
    expect = np.max(np.linalg.norm(tips - tips.mean(axis=0), axis=1)) * 1e3
    got = float(again.warnings[0].split("off by up to ")[1].split(" mm")[0])
    assert got == pytest.approx(expect, rel=1e-2)


@pytest.mark.parametrize("method, other", [("fixed-point", "position"), ("plane", "pose"), ("closed-loop", "position")])
def test_poses_of_another_method_are_refused_naming_the_file(tmp_path, capsys, method, other):
    exp = experiment("puma560", method, poses=12, seed=2)
    Q = random_configurations(exp.model, 12, np.random.default_rng(1))
    path = _file(tmp_path, exp, Q)
    with pytest.raises(InputError, match="another"):
        experiment("puma560", method, poses_file=path)
    code = main(["analyze", "puma560", "--method", method, "--poses-file", path, "--no-profile"])
    err = capsys.readouterr().err
    assert code == 2 and path in err and len(err.strip().splitlines()) == 1


def test_poses_of_another_robot_are_refused(tmp_path, capsys):
    exp = experiment("ur5", "fixed-point", poses=12, seed=2)  # ur5 contact poses on the puma560
    path = _file(tmp_path, exp)
    assert main(["analyze", "puma560", "--method", "fixed-point", "--poses-file", path, "--no-profile"]) == 2
    assert path in capsys.readouterr().err


def test_an_array_off_the_constraint_is_a_warning_not_an_error():
    robot = load_robot("puma560")
    Q = random_configurations(robot, 8, np.random.default_rng(3))
    exp = experiment(robot, "fixed-point", poses=Q)  # a program may study the equations off the constraint
    assert exp.warnings and "another method" in exp.warnings[0]
