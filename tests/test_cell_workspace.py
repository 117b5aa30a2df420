"""The workspace of the cell (issue 17, section 6): `--workspace` boxes, balls and half-spaces
for the measured tip, respected by every pose the tool draws; the tips are computed here with
yourdfpy's own forward kinematics of the URDF (independent of the tool's), or a hand DH chain."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import kinident
from kinident.io import urdf_fk
from kinident.methods.cell import MAX_DRAWS_PER_POSE, TIP_SLACK, parse_workspace

from cli_helpers import one_error_line, run

FIXTURES = Path(__file__).parent / "fixtures"
UR5_URDF = str(FIXTURES / "ur5.urdf")
UR5_27 = [UR5_URDF, "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free"]
# yourdfpy and the tool's FK agree to rounding (~1e-15 m on a metre-sized arm); a tip drawn on a
# boundary may sit TIP_SLACK outside it. 1e-8 m covers both by far and is no real excursion.
TIP_TOL = 1e-8


def read_q(path: Path) -> np.ndarray:
    return np.atleast_2d(np.genfromtxt(path, delimiter=",", skip_header=1))


def hand_dh_tips(robot, Q: np.ndarray) -> np.ndarray:
    """Tips of a standard-DH robot (Paul: Rz(θ)·Tz(d)·Tx(a)·Rx(α) per row, θ = q + offset)."""
    out = []
    for q in Q:
        T = np.eye(4)
        for j, qi in zip(robot.joints, q):
            th = qi + j.theta
            ct, st_, ca, sa = math.cos(th), math.sin(th), math.cos(j.alpha), math.sin(j.alpha)
            T = T @ np.array([[ct, -st_ * ca, st_ * sa, j.a * ct], [st_, ct * ca, -ct * sa, j.a * st_],
                              [0, sa, ca, j.d], [0, 0, 0, 1]])
        out.append(T[:3, 3])
    return np.array(out)


def test_every_chosen_pose_of_a_urdf_has_its_tip_in_the_box_and_the_half_space(tmp_path, capsys):
    poses = tmp_path / "poses.csv"
    code, out, err = run(["poses", *UR5_27, "--count", "12", "--candidates", "300",
                          "--workspace", "box:-600,600,-600,600,50,900mm", "--workspace", "x+y<=0.3",
                          "--poses-out", str(poses), "--format", "json"], capsys)
    assert code == 0, err
    Q = read_q(poses)
    assert Q.shape == (12, 6)
    p = urdf_fk(UR5_URDF, Q, tip="marker")[:, :3, 3]
    assert np.all(np.abs(p[:, :2]) <= 0.6 + TIP_TOL)
    assert np.all((p[:, 2] >= 0.05 - TIP_TOL) & (p[:, 2] <= 0.9 + TIP_TOL))
    assert np.all(p[:, 0] + p[:, 1] <= 0.3 + TIP_TOL)
    ws = json.loads(out)["cell"]["workspace"]
    assert [w["text"] for w in ws] == ["box:-600,600,-600,600,50,900mm", "x+y<=0.3"]
    assert ws[0]["halfspaces"][5] == [0.0, 0.0, 1.0, 0.9]  # z <= 0.9 m: the unit went to every value


def test_every_candidate_is_inside_and_the_box_is_filled():
    sel = kinident.select_poses(UR5_URDF, "position", {"base": "free", "tool": "free"}, tip="marker", count=10,
                                poses=600, n_random=2, design=False, workspace=["z>=0.2", "ball:0,0,0.1,0.7"])
    Q = sel.candidates.Q
    p = urdf_fk(UR5_URDF, Q, tip="marker")[:, :3, 3]
    assert np.all(p[:, 2] >= 0.2 - TIP_TOL)
    assert np.all(np.linalg.norm(p - [0, 0, 0.1], axis=1) <= 0.7 + TIP_TOL)
    assert p[:, 2].min() < 0.25  # rejection keeps poses near the boundary: not a shrunken set
    assert Q.shape[0] == 600


def test_a_built_in_dh_robots_drawn_poses_respect_a_half_space_by_a_hand_fk(tmp_path, capsys):
    out = tmp_path / "data.csv"
    code, _, err = run(["simulate", "ur5", "--method", "position", "--poses", "300", "--workspace", "0.5x-y>=100mm",
                        "--workspace", "-0.4<=z<=0.5", "--output", str(out)], capsys)
    assert code == 0, err
    data = np.genfromtxt(out, delimiter=",", names=True)
    Q = np.stack([data[f"q{k}"] for k in range(1, 7)], axis=1)
    p = hand_dh_tips(kinident.load_robot("ur5"), Q)
    assert np.all(0.5 * p[:, 0] - p[:, 1] >= 0.1 - TIP_TOL)
    assert np.all((p[:, 2] >= -0.4 - TIP_TOL) & (p[:, 2] <= 0.5 + TIP_TOL))


def test_the_plane_methods_tips_stay_on_the_plane_and_inside(capsys):
    exp = kinident.experiment("puma560", "plane", poses=60, workspace="x>=0.3")
    tips = kinident.fk(exp.model, exp.Q)[:, :3, 3]
    assert np.all(tips[:, 0] >= 0.3 - TIP_TOL)
    assert np.allclose(tips[:, 2], exp.settings["plane"][3], atol=1e-9)  # IK's tolerance is 1e-12 m


def test_an_unreachable_workspace_exits_2_naming_the_draws_and_the_worst_constraint(tmp_path, capsys):
    out = tmp_path / "r.md"
    code, _, err = run(["poses", "ur5", "--method", "position", "--count", "6", "--candidates", "50",
                        "--workspace", "x>=-5", "--workspace", "z>=3", "--output", str(out)], capsys)
    assert code == 2
    line = one_error_line(err, "--workspace", "only 0 of", "drawn poses put the tip inside", "z>=3 rejected most")
    drawn = int(line.split("only 0 of ")[1].split(" drawn")[0].replace(",", ""))
    assert 50 <= drawn <= MAX_DRAWS_PER_POSE * 50  # bounded: it stops once even an optimistic rate cannot do
    assert not out.exists()


def test_a_touched_point_outside_the_workspace_is_named(capsys):
    code, _, err = run(["analyze", "puma560", "--method", "fixed-point", "--workspace", "z>=0.5"], capsys)
    assert code == 2
    one_error_line(err, "--workspace z>=0.5", "touched point (0.6, -0.4, 0.3) m is outside")


@pytest.mark.parametrize("spec, needle", [
    ("box:1,0,0,1,0,1", "xmin must be below xmax"),
    ("box:0,1,0,1", "expected 6 comma-separated lengths"),
    ("ball:0,0,0,0", "radius must be positive"),
    ("z>0.1", "<= or >="),
    ("z>=0.1>=0", "compares a linear expression"),
    ("2x+x<=1", "not a linear expression"),
    ("x*y<=1", "not a linear expression"),
    ("z>=1furlong", "unknown unit"),
    ("0.1<=0.2", "compares a linear expression"),
    ("0<=x>=1", "one way"),
    ("box:0,1,0,1,0,2000", "within ±1000 m"),
    ("", "expected a box:"),
])
def test_bad_workspaces_exit_2_with_one_line(spec, needle, tmp_path, capsys):
    code, _, err = run(["poses", "ur5", "--method", "position", "--count", "6", "--candidates", "50",
                        "--workspace", spec], capsys)
    assert code == 2
    one_error_line(err, "--workspace", needle)


def test_candidates_from_a_file_outside_the_workspace_are_dropped_with_a_note(tmp_path, capsys):
    exp = kinident.experiment("ur5", "position", poses=120, seed=4)
    f = tmp_path / "cands.csv"
    f.write_text(kinident.io.poses_csv(exp.Q))
    z = hand_dh_tips(kinident.load_robot("ur5"), exp.Q)[:, 2]
    inside = np.flatnonzero(z >= 0.1)
    code, out, err = run(["poses", "ur5", "--method", "position", "--count", "8", "--candidates-file", str(f),
                          "--workspace", "z>=0.1", "--format", "json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["n_candidates"] == inside.size
    assert f"{120 - inside.size} of the 120 candidates leave the cell" in d["cell"]["note"]
    assert f"row {int(np.flatnonzero(z < 0.1)[0]) + 2}" in d["cell"]["note"]
    chosen = np.array(d["chosen"])  # numbers among the candidates as given: the file's row - 2
    assert set(chosen.tolist()) <= set(inside.tolist())
    assert np.array_equal(np.array([p["q"] for p in d["poses"]]), exp.Q[chosen])
    code, _, err = run(["poses", "ur5", "--method", "position", "--count", "8", "--candidates-file", str(f),
                        "--workspace", "z>=5"], capsys)
    assert code == 2
    one_error_line(err, str(f), "none of the 120 candidates is inside the cell", "z>=5")


def test_a_poses_file_leaving_the_workspace_is_analysed_with_a_warning(tmp_path, capsys):
    exp = kinident.experiment("ur5", "position", poses=30, seed=5)
    f = tmp_path / "poses.csv"
    f.write_text(kinident.io.poses_csv(exp.Q))
    code, out, err = run(["analyze", "ur5", "--method", "position", "--poses-file", str(f), "--workspace",
                          "z>=0.1", "--format", "json"], capsys)
    assert code == 0, err
    assert any("leave the cell" in w for w in json.loads(out)["warnings"])


def test_the_experiment_files_workspace_and_the_command_line_over_it(tmp_path, capsys):
    exp = tmp_path / "exp.yaml"
    exp.write_text("robot: ur5\nmethod: position\nworkspace: ['z>=0.1', 'box:-1,1,-1,1,-1,1']\n")
    code, out, err = run(["poses", "--config", str(exp), "--count", "6", "--candidates", "100", "--format", "json"],
                         capsys)
    assert code == 0, err
    assert [w["text"] for w in json.loads(out)["cell"]["workspace"]] == ["z>=0.1", "box:-1,1,-1,1,-1,1"]
    code, out, err = run(["poses", "--config", str(exp), "--count", "6", "--candidates", "100", "--format", "json",
                          "--workspace", "z<=0"], capsys)
    assert code == 0, err
    assert [w["text"] for w in json.loads(out)["cell"]["workspace"]] == ["z<=0"]
    exp.write_text("robot: ur5\nmethod: position\nworkspace: 'z>=oops'\n")
    code, _, err = run(["analyze", "--config", str(exp)], capsys)
    assert code == 2
    one_error_line(err, "exp.yaml: workspace z>=oops", "expected a number")


def test_the_same_seed_gives_the_same_bytes_with_a_workspace(capsys):
    argv = ["poses", "ur5", "--method", "position", "--count", "6", "--candidates", "200", "--seed", "3",
            "--workspace", "z>=0.2", "--format", "json"]
    first, second = run(argv, capsys), run(argv, capsys)
    assert first[0] == 0 and first == second


_coef = st.floats(-3, 3, allow_nan=False).map(lambda v: round(v, 3))


@settings(max_examples=60, deadline=None)
@given(a=_coef, b=_coef, c=_coef, h=st.floats(-2, 2).map(lambda v: round(v, 4)), le=st.booleans(),
       P=st.lists(st.tuples(*[st.floats(-2, 2)] * 3), min_size=1, max_size=20))
def test_an_inequality_means_what_it_says(a, b, c, h, le, P):
    """`a x + b y + c z <= h` (or >=) as text: outside exactly where the arithmetic says, up to
    the slack measured along the normal."""
    if a == b == c == 0.0:
        return
    text = f"{a!r}x{b:+}y{c:+}z{'<=' if le else '>='}{h!r}".replace("+-", "-")
    (con,) = parse_workspace(text)
    P = np.array(P)
    s = P @ np.array([a, b, c]) - h
    dist = (s if le else -s) / math.sqrt(a * a + b * b + c * c)
    clear = np.abs(dist - TIP_SLACK) > 1e-9  # away from the boundary's slack, where rounding decides
    assert np.array_equal(con.outside(P)[clear], (dist > TIP_SLACK)[clear])
