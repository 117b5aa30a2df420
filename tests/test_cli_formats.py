"""What a user reads: every command's formats, one naming style per output kind, clean numbers
in the Jacobian, and the chosen poses with their settings in the selection summary."""
from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from kinident import experiment, jacobian, load_robot, numeric_jacobian
from kinident.cli import main
from kinident.io import builtin_names
from kinident.report.jacobian_table import ZERO_TOL
from cli_helpers import run


def test_robots_in_every_format(capsys):
    rows = {}
    for fmt in ("md", "csv", "json"):
        code, out, err = run(["robots", "--format", fmt], capsys)
        assert code == 0 and err == ""
        rows[fmt] = out
    listed = json.loads(rows["json"])
    assert [r["name"] for r in listed] == builtin_names()
    assert {r["name"]: r["dof"] for r in listed}["puma560"] == 6
    assert {r["name"]: r["closed"] for r in listed}["fourbar"] is True
    parsed = list(csv.DictReader(io.StringIO(rows["csv"])))
    assert [r["name"] for r in parsed] == builtin_names() and parsed[0].keys() >= {"dof", "convention", "source"}
    assert "the notes" not in rows["md"] and "design notes" not in rows["md"]


def test_show_names_each_output_kind_one_way(capsys):
    code, md, _ = run(["show", "puma560"], capsys)
    code2, js, _ = run(["show", "puma560", "--format", "json"], capsys)
    code3, cs, _ = run(["show", "puma560", "--format", "csv"], capsys)
    assert code == code2 == code3 == 0
    assert "(mdh:" in md and "MDH" not in md  # conventions as files spell them
    params = md.split("Parameters (24): ")[1].split(", ")
    assert params[0] == "A0" and "α0" in params and "θ6\n" in md  # Markdown: table symbols
    doc = json.loads(js)
    assert doc["convention"] == "mdh" and doc["units"] == {"length": "m", "angle": "rad"}
    assert [p["name"] for p in doc["parameters"]][:1] == ["a0"] and "alpha0" in [p["name"] for p in doc["parameters"]]
    assert doc["joints"][1]["alpha"] == pytest.approx(-math.pi / 2)  # SI
    assert doc["defaults"]["point"] == [0.6, -0.4, 0.3]
    rows = list(csv.DictReader(io.StringIO(cs)))
    assert len(rows) == 6 and float(rows[2]["a"]) == 0.4318 and float(rows[1]["alpha"]) == pytest.approx(-math.pi / 2)


def test_jacobian_formats_and_no_text(capsys):
    code, _, err = run(["jacobian", "puma560", "--format", "text"], capsys)
    assert code == 2 and "invalid choice" in err
    code, out, _ = run(["jacobian", "puma560", "--q", "0.1,0.2,0.3,0.4,0.5,0.6", "--measure", "pose", "--format",
                        "json"], capsys)
    assert code == 0
    doc = json.loads(out)
    robot = load_robot("puma560")
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    J = np.array(doc["jacobian"])
    assert doc["rows"] == ["x", "y", "z", "rx", "ry", "rz"] and doc["parameters"][0]["name"] == "a0"
    np.testing.assert_allclose(J, jacobian(robot, q, "pose"), rtol=0, atol=1e-12)
    # against central differences of the forward kinematics, not the tool's own columns
    np.testing.assert_allclose(J[:3], numeric_jacobian(robot, q, "position"), rtol=0, atol=1e-8)


def test_symbolic_jacobian_as_json(capsys):
    code, out, err = run(["jacobian", "planar3r", "--symbolic", "--format", "json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    col = {c["name"]: c for c in doc["columns"]}
    assert col["a1"]["symbol"] == "A1" and len(col["a1"]["expr"]) == 3 and "cos" in col["a1"]["expr"][0]


@pytest.mark.parametrize("robot, measure", [("puma560", "position"), ("puma560", "pose"), ("ur5", "pose"),
                                            ("stanford", "position")])
def test_the_numeric_jacobian_prints_exact_zeros(capsys, robot, measure):
    for fmt in ("md", "csv"):
        code, out, _ = run(["jacobian", robot, "--measure", measure, "--format", fmt], capsys)
        assert code == 0
        cells = [c.strip() for line in out.splitlines() if line.startswith(("|", "x", "y", "z", "r"))
                 for c in line.replace("|", ",").split(",")]
        numbers = [c for c in cells if c and c[0] in "-0123456789" and not set(c) <= set("-:")]
        assert "-0" not in numbers and not any(c.startswith("-0.0") and float(c) == 0 for c in numbers)
        tiny = [c for c in numbers if c != "0" and abs(float(c)) < 1e-9]
        assert not tiny, tiny  # 6.1e-17 and the like are rounding: printed as 0
    # and nothing else changed: the cleaned entries are the Jacobian's within its tolerance
    code, out, _ = run(["jacobian", robot, "--measure", measure, "--format", "json"], capsys)
    J = np.array(json.loads(out)["jacobian"])
    r = load_robot(robot)
    raw = jacobian(r, np.zeros(r.n), measure)
    assert np.abs(J - raw).max() <= ZERO_TOL * max(r.reach, 1.0)
    assert np.count_nonzero(J == 0) > np.count_nonzero(raw == 0)  # there were rounding entries to clean


def test_the_selection_summary_lists_the_chosen_poses_and_settings(tmp_path, capsys):
    code, md, err = run(["poses", "puma560", "--method", "multi-rod", "--candidates", "120", "--count", "10"], capsys)
    assert code == 0, err
    assert "- settings: points ((0.6, -0.4, 0.3)); rods (0.1, 0.07)" in md
    table = [line for line in md.split("## The chosen poses")[1].splitlines() if line.startswith("|")]
    head = [c.strip() for c in table[0].strip("|").split("|")]
    assert head[:3] == ["#", "candidate", "q1 (°)"] and head[-1] == "rod (m)"
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in table[2:]]
    assert len(rows) == 10
    cands = experiment("puma560", "multi-rod", poses=120, seed=0)
    for row in rows:
        k = int(row[1])
        np.testing.assert_allclose([float(v) for v in row[2:8]], np.degrees(cands.Q[k]), atol=5e-5)
        assert float(row[8]) == pytest.approx(cands.rod[k] + 0.1)
    code, js, _ = run(["poses", "puma560", "--method", "multi-rod", "--candidates", "120", "--count", "10",
                       "--format", "json", "--poses-out", str(tmp_path / "p.csv")], capsys)
    doc = json.loads(js)
    assert doc["version"] and doc["settings"]["rods"] == [0.1, 0.07] and doc["joint_units"] == ["rad"] * 6
    assert [p["candidate"] for p in doc["poses"]] == doc["chosen"]
    np.testing.assert_allclose([p["q"] for p in doc["poses"]], cands.Q[doc["chosen"]], rtol=0, atol=0)
    code, md, _ = run(["poses", "puma560", "--method", "multi-rod", "--candidates", "120", "--count", "10",
                       "--poses-out", str(tmp_path / "q.csv")], capsys)
    assert "## The chosen poses" not in md and str(tmp_path / "q.csv") in md


def test_the_closed_loop_poses_file_leaves_the_passive_hinge_out(tmp_path):
    out = tmp_path / "loop.csv"
    assert main(["poses", "puma560", "--method", "closed-loop", "--candidates", "80", "--count", "8", "--poses-out",
                 str(out), "--output", str(tmp_path / "s.md")]) == 0
    assert out.read_text().splitlines()[0] == "q1,q2,q3,q4,q5,q6"
    exp = experiment("puma560", "closed-loop", poses_file=str(out))
    assert exp.n_poses == 8 and not exp.warnings
