"""`identify simulate` and `identify calibrate` on the command line: a simulated data file
calibrates back; bad input exits 2 with one line naming the file and row (or the option) and
writes nothing; the same seed gives byte-identical files; every report format parses."""
from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest

import kinident
from kinident.cli import main
from cli_helpers import run


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    """A position data file of a perturbed PUMA (40 poses, 20 µm) and its true robot."""
    d = tmp_path_factory.mktemp("sim")
    assert main(["simulate", "puma560", "--method", "position", "--poses", "40", "--seed", "2", "--errors",
                 "1mm,0.1deg", "--noise", "20um", "--output", str(d / "data.csv"), "--truth", str(d / "truth.yaml")]) == 0
    return d


def test_simulate_then_calibrate_recovers_the_truth(data, tmp_path, capsys):
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(data / "data.csv"),
                          "--holdout", "0.25", "--output-robot", str(tmp_path / "cal.yaml"), "--format", "json"], capsys)
    assert code == 0, err
    rep = json.loads(out)
    assert rep["solver"]["converged"] and rep["validation"]["rms_after"] < 1e-4
    assert rep["residuals"]["after"]["rms"] < 0.02 * rep["residuals"]["before"]["rms"]
    cal, truth = kinident.load_robot(str(tmp_path / "cal.yaml")), kinident.load_robot(str(data / "truth.yaml"))
    Q = np.random.default_rng(0).uniform(-1, 1, (50, 6))
    err = np.linalg.norm(kinident.fk(cal, Q)[:, :3, 3] - kinident.fk(truth, Q)[:, :3, 3], axis=1)
    assert np.sqrt(np.mean(err ** 2)) < 5e-5  # 20 µm noise, 30 poses: tens of µm at most


def test_degrees_read_the_same(data, tmp_path, capsys):
    rows = list(csv.DictReader(open(data / "data.csv")))
    deg = tmp_path / "deg.csv"
    with open(deg, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(float(np.degrees(float(v)))) if k.startswith("q") else v) for k, v in r.items()})
    a = json.loads(run(["calibrate", "puma560", "--method", "position", "--data", str(data / "data.csv"),
                        "--format", "json"], capsys)[1])
    b = json.loads(run(["calibrate", "puma560", "--method", "position", "--data", str(deg), "--angles", "deg",
                        "--format", "json"], capsys)[1])
    for p, q in zip(a["parameters"], b["parameters"]):
        assert p["estimate"] == pytest.approx(q["estimate"], abs=1e-11)


def test_formats_parse_and_verbose_logs(data, capsys):
    base = ["calibrate", "puma560", "--method", "position", "--data", str(data / "data.csv")]
    code, out, err = run(base + ["--format", "csv", "-v"], capsys)
    assert code == 0 and "iter" in err
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0] == ["section", "item", "field", "value"] and any(r[0] == "parameter" for r in rows)
    code, out, _ = run(base, capsys)
    assert code == 0 and "## Parameters" in out and "Δ ± σ" in out and "D2 carries D2 + D3" in out


def test_same_seed_same_bytes(tmp_path, capsys):
    args = ["simulate", "puma560", "--method", "fixed-point", "--poses", "12", "--seed", "5"]
    for k in (1, 2):
        assert run(args + ["--output", str(tmp_path / f"d{k}.csv"), "--truth", str(tmp_path / f"t{k}.yaml")],
                   capsys)[0] == 0
    assert (tmp_path / "d1.csv").read_bytes() == (tmp_path / "d2.csv").read_bytes()
    assert (tmp_path / "t1.yaml").read_bytes() == (tmp_path / "t2.yaml").read_bytes()
    cal = ["calibrate", "puma560", "--method", "fixed-point", "--data", str(tmp_path / "d1.csv"), "--holdout", "0.25"]
    one, two = run(cal, capsys)[1], run(cal, capsys)[1]
    assert one == two and "contact spread" in one


@pytest.mark.parametrize("method,options,cols", [
    ("pose", [], ["x", "y", "z", "qx", "qy", "qz", "qw"]),
    ("multi-point", [], ["group"]),
    ("multi-rod", [], ["rod"]),
    ("plane", [], []),
    ("closed-loop", [], []),
])
def test_every_method_simulates_and_calibrates(method, options, cols, tmp_path, capsys):
    out = tmp_path / "d.csv"
    assert run(["simulate", "puma560", "--method", method, "--poses", "30", "--seed", "1", "--output", str(out)],
               capsys)[0] == 0
    header = out.read_text().splitlines()[0].split(",")
    assert header[:6] == [f"q{i}" for i in range(1, 7)] and all(c in header for c in cols)
    code, text, err = run(["calibrate", "puma560", "--method", method, "--data", str(out), "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(text)["solver"]["converged"]


GOOD = "q1,q2,q3,q4,q5,q6,x,y,z\n" + "".join(f"{0.1 * k},0.2,-0.3,0.4,0.5,0.6,0.1,0.2,0.3\n" for k in range(8))

BAD = {
    "missing column": ("q1,q2,q3,q4,q5,q6,x,y\n0,0,0,0,0,0,0,0\n", "missing column 'z'", "row 1"),
    "NaN": (GOOD + "0,0,0,0,0,0,nan,0,0\n", "finite", "row 10"),
    "text": (GOOD.replace("0.2,-0.3", "0.2,abc", 1), "not a number", "row 2"),
    "wrong joint count": ("q1,q2,q3,q4,q5,x,y,z\n0,0,0,0,0,0,0,0\n", "q6", "row 1"),
    "too many joints": ("q1,q2,q3,q4,q5,q6,q7,x,y,z\n" + "0," * 9 + "0\n", "joint columns", "row 1"),
    "short row": (GOOD + "0,0,0\n", "fields", "row 10"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_data_exits_2_naming_file_and_row_and_writes_nothing(case, tmp_path, capsys):
    text, needle, row = BAD[case]
    path = tmp_path / "bad.csv"
    path.write_text(text)
    robot_out, report = tmp_path / "cal.yaml", tmp_path / "rep.md"
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(path), "--output-robot",
                          str(robot_out), "--output", str(report)], capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert needle in err and str(path) in err and row in err
    assert not robot_out.exists() and not report.exists()
    assert list(tmp_path.iterdir()) == [path]


@pytest.mark.parametrize("argv,needle", [
    (["--noise", "20"], "--noise"),
    (["--noise", "20parsec"], "unknown unit"),
    (["--holdout", "1.5"], "--holdout"),
    (["--k-sigma", "-1"], "--k-sigma"),
    (["--output-robot", "cal.txt"], "--output-robot"),
    (["--noise", "1e300m"], "beyond the bound of 1000 m"),
])
def test_bad_options_exit_2(argv, needle, data, tmp_path, capsys):
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(data / "data.csv")]
                         + argv, capsys)
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv,needle", [
    (["--errors", "1mm,2mm"], "two length"),
    (["--errors", "1furlong"], "unknown unit"),
    (["--noise", "0um"], "larger than 0"),
    (["--noise=-3um"], "at least 0"),
    (["--monte-carlo", "0", "--format", "csv"], "--monte-carlo"),  # csv: the report's suffix is d.csv's
    (["--solver", "gn"], "only with --monte-carlo"),
    (["--errors", "1e300m"], "beyond the bound of 1000 m"),  # no overflow, no numpy warning
    (["--errors", "1mm,2000rad"], "beyond the bound of 1000 rad"),
    (["--errors", "1mm,0.1deg,2rad/m", "--compliance"], "beyond the bound of 1 rad/m"),
])
def test_bad_simulate_options_exit_2(argv, needle, tmp_path, capsys):
    out = tmp_path / "d.csv"
    code, _, err = run(["simulate", "puma560", "--method", "position", "--poses", "5", "--output", str(out)] + argv,
                       capsys)
    assert code == 2 and needle in err and not out.exists()


def test_a_plane_column_with_two_planes_is_refused(tmp_path, capsys):
    out = tmp_path / "p.csv"
    assert run(["simulate", "puma560", "--method", "plane", "--poses", "10", "--output", str(out)], capsys)[0] == 0
    lines = out.read_text().splitlines()
    out.write_text("\n".join([lines[0] + ",plane"] + [ln + f",{k % 2}" for k, ln in enumerate(lines[1:])]) + "\n")
    code, _, err = run(["calibrate", "puma560", "--method", "plane", "--data", str(out)], capsys)
    assert code == 2 and "one plane" in err


def test_validating_on_the_fitted_file_is_refused(data, capsys):
    """Validation on the poses the fit has seen would report the fit residual as accuracy."""
    path = data / "data.csv"
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(path),
                          "--validate", str(path.parent / "." / path.name)], capsys)
    assert code == 2 and "--validate" in err and "the --data file" in err and out == ""


def test_an_exact_fit_says_so_and_warnings_reach_stderr_when_the_report_is_a_file(data, tmp_path, capsys):
    """2 poses × 3 rows for the 6 parameters those poses identify: no residual is left to
    estimate the noise from. The Markdown report written to a file lists the warning, and
    stderr repeats it (only a report printed on stdout carries it alone)."""
    lines = (data / "data.csv").read_text().splitlines()
    two = tmp_path / "two.csv"
    two.write_text("\n".join(lines[:3]) + "\n")
    report = tmp_path / "cal.md"
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(two), "--output", str(report)],
                         capsys)
    assert code == 0, err
    assert "6 residual rows for 6 unknowns: the fit is exact" in report.read_text()
    assert "warning: 6 residual rows for 6 unknowns" in err
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(two)], capsys)
    assert code == 0 and "the fit is exact" in out and err == ""


def test_a_logs_extra_columns_are_skipped_and_named(data, capsys):
    """Real logs carry timestamps; issue 10: extra data columns are ignored, and the report says
    which (a poses file for the analysis still refuses them)."""
    lines = (data / "data.csv").read_text().splitlines()
    log = data / "log.csv"
    log.write_text("\n".join([lines[0] + ",timestamp,temp"]
                             + [ln + f",2026-12-17T07:{k:02d},21.5" for k, ln in enumerate(lines[1:])]) + "\n")
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--data", str(log), "--format", "json"],
                         capsys)
    assert code == 0, err
    rep = json.loads(out)
    assert any("columns timestamp, temp not used by the position method" in n for n in rep["notes"])
    plain = json.loads(run(["calibrate", "puma560", "--method", "position", "--data", str(data / "data.csv"),
                            "--format", "json"], capsys)[1])
    assert rep["parameters"] == plain["parameters"]
    code, _, err = run(["analyze", "puma560", "--method", "position", "--poses-file", str(log)], capsys)
    assert code == 2 and "is not used here" in err  # x, the first column a poses file does not take
