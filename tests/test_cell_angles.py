"""Poses files in degrees (issue 17, section 6): `--angles deg` writes `q1_deg` columns whose
values read back to the same radians bit for bit, a prismatic joint stays in metres, and a file
of degrees read as radians gets the "look like degrees" hint."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import kinident
from kinident.io.angles import degrees_text, radians_from_text

from cli_helpers import one_error_line, run

FIXTURES = Path(__file__).parent / "fixtures"


@settings(max_examples=400, deadline=None)
@given(st.floats(-1000.0, 1000.0, allow_nan=False, allow_infinity=False))
def test_degree_text_reads_back_to_the_same_radians_and_is_the_degrees(q):
    text = degrees_text(q)
    assert radians_from_text(text) == q  # exact, also where float64 degrees cannot hold q
    assert math.isclose(float(text), math.degrees(q), rel_tol=4e-16, abs_tol=1e-300)  # 2 ulps of a float64


def test_the_exact_conversion_is_needed():
    """Half-way evidence that the care is not idle: 17-digit float64 degrees lose some radians."""
    Q = np.random.default_rng(0).uniform(-6, 6, 20000)
    lost = sum(float(repr(float(np.degrees(q)))) * (math.pi / 180) != q for q in Q)
    assert lost > 1000  # about 1 in 5 (measured: 19 %)
    assert all(radians_from_text(degrees_text(q)) == q for q in Q[:2000])


def test_poses_out_in_degrees_reads_back_exactly_without_being_told(tmp_path, capsys):
    deg, rad = tmp_path / "deg.csv", tmp_path / "rad.csv"
    base = ["poses", "puma560", "--method", "position", "--count", "12", "--candidates", "200"]
    assert run([*base, "--angles", "deg", "--poses-out", str(deg)], capsys)[0] == 0
    assert run([*base, "--poses-out", str(rad)], capsys)[0] == 0
    head = deg.read_text().splitlines()[0]
    assert head == "q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg"
    D = np.genfromtxt(deg, delimiter=",", skip_header=1)
    R = np.genfromtxt(rad, delimiter=",", skip_header=1)
    assert np.allclose(np.radians(D), R, rtol=1e-15, atol=0)
    a = kinident.experiment("puma560", "position", poses_file=str(deg))
    b = kinident.experiment("puma560", "position", poses_file=str(rad))
    assert np.array_equal(a.Q, b.Q)  # bit for bit
    # the same through the command line: identical analyses
    ja = json.loads(run(["analyze", "puma560", "--method", "position", "--poses-file", str(deg), "--format", "json"],
                        capsys)[1])
    jb = json.loads(run(["analyze", "puma560", "--method", "position", "--poses-file", str(rad), "--format", "json"],
                        capsys)[1])
    ja.pop("poses", None), jb.pop("poses", None)
    assert {k: v for k, v in ja.items() if k != "poses_source"} == {k: v for k, v in jb.items() if k != "poses_source"}


def test_a_prismatic_joint_stays_in_metres(tmp_path, capsys):
    f = tmp_path / "p.csv"
    code, _, err = run(["poses", "scara", "--method", "position", "--count", "8", "--candidates", "150",
                        "--angles", "deg", "--poses-out", str(f)], capsys)
    assert code == 0, err
    assert f.read_text().splitlines()[0] == "q1_deg,q2_deg,q3,q4_deg"
    q3 = np.genfromtxt(f, delimiter=",", skip_header=1)[:, 2]
    assert np.all((q3 >= 0) & (q3 <= 0.210))  # metres, within scara's [0, 0.21] m
    exp = kinident.experiment("scara", "position", poses_file=str(f))
    assert np.array_equal(exp.Q[:, 2], q3)


def test_degrees_files_without_the_unit_need_angles_deg_and_get_the_hint(tmp_path, capsys):
    exp = kinident.experiment("puma560", "position", poses=150, seed=9)
    cols = {f"q{k + 1}": np.degrees(exp.Q[:, k]) for k in range(6)}
    f = tmp_path / "deg.csv"
    f.write_text(kinident.io.poses_csv(cols))  # plain q1..q6 holding degrees, as a controller writes
    for argv in (["analyze", "puma560", "--method", "position", "--poses-file", str(f)],
                 ["poses", "puma560", "--method", "position", "--count", "8", "--candidates-file", str(f)]):
        code, _, err = run(argv, capsys)
        assert code == 2
        one_error_line(err, str(f), "look like degrees", "--angles deg")
        code, out, err = run([*argv, "--angles", "deg", "--format", "json"], capsys)
        assert code == 0, err
    got = kinident.experiment("puma560", "position", poses_file=str(f), angles="deg")
    assert np.allclose(got.Q, exp.Q, rtol=1e-15, atol=1e-15)


def test_candidates_in_degrees_in_an_experiment_file(tmp_path, capsys):
    exp = kinident.experiment("puma560", "position", poses=120, seed=2)
    f = tmp_path / "cands.csv"
    f.write_text(kinident.io.poses_csv({f"q{k + 1}": np.degrees(exp.Q[:, k]) for k in range(6)}))
    cfg = tmp_path / "exp.yaml"
    cfg.write_text(f"robot: puma560\nmethod: position\nangles: deg\ncandidates_file: {f.name}\n")
    code, out, err = run(["poses", "--config", str(cfg), "--count", "8", "--format", "json"], capsys)
    assert code == 0, err
    code, _, err = run(["poses", "--config", str(cfg), "--count", "8", "--angles", "rad"], capsys)
    assert code == 2 and "look like degrees" in err


def test_simulated_data_in_degrees_says_so_and_calibrates_as_it_is(tmp_path, capsys):
    data = tmp_path / "data.csv"
    code, _, err = run(["simulate", "puma560", "--method", "position", "--poses", "40", "--angles", "deg",
                        "--output", str(data)], capsys)
    assert code == 0, err
    assert data.read_text().splitlines()[0].startswith("q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,x,y,z")
    for extra in ([], ["--angles", "deg"]):  # the columns say degrees: --angles changes nothing for them
        code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(data), "--format", "json",
                              *extra], capsys)
        assert code == 0, err


def test_bad_joint_columns_exit_2_with_one_line(tmp_path, capsys):
    cases = {"q1,q1_deg,q2,q3,q4,q5,q6": "joint 1 is given twice (q1 and q1_deg)",
             "q1_deg,q2_rad,q3_deg,q4_deg,q5_deg,q6_deg,q7_deg": "wrong joint columns",
             "q1_DEG,q2,q3,q4,q5,q6": "missing column(s) q1"}  # units are lower case, as written
    for head, needle in cases.items():
        f = tmp_path / "p.csv"
        f.write_text(head + "\n" + ",".join(["0.1"] * len(head.split(","))) + "\n")
        code, _, err = run(["analyze", "puma560", "--method", "position", "--poses-file", str(f)], capsys)
        assert code == 2
        one_error_line(err, str(f), needle)
    f.write_text("q1_deg,q2_deg,q3_deg,q4_deg\n1,2,0.1,3\n")
    code, _, err = run(["analyze", "scara", "--method", "position", "--poses-file", str(f)], capsys)
    assert code == 2
    one_error_line(err, "column 'q3_deg': joint 3 is not revolute")
    code, _, err = run(["analyze", "scara", "--method", "position", "--angles", "grad"], capsys)
    assert code == 2 and "--angles" in err
