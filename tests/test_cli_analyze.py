"""`identify analyze` on the command line: user errors exit 2 with one stderr line and write
nothing; the three formats parse."""
from __future__ import annotations

import csv
import io
import json

import pytest

from kinident.cli import main
from cli_helpers import markdown_rows, run

PUMA_PARAMS = ",".join([f"a{i}" for i in range(6)] + [f"d{i}" for i in range(1, 7)]
                       + [f"alpha{i}" for i in range(6)] + [f"theta{i}" for i in range(1, 7)])


def poses_file(tmp_path, text, name="poses.csv"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


GOOD_ROWS = "0,0.1,0.2,0.3,0.4,0.5\n0.5,-0.4,0.3,-0.2,0.1,0\n"
HEADER6 = "q1,q2,q3,q4,q5,q6\n"

ERRORS = {
    "unknown method": (["--method", "laser"], "method"),
    "too few poses": (["--poses", "0"], "too few poses"),
    "too few poses fixed-point": (["--method", "fixed-point", "--poses", "1"], "too few poses"),
    "poses NaN": (["--poses-file", ("nan.csv", HEADER6 + "0,0,0,0,0,nan\n" + GOOD_ROWS)], "finite"),
    "poses text": (["--poses-file", ("text.csv", HEADER6 + GOOD_ROWS + "0,0,abc,0,0,0\n")], "not a number"),
    "poses 5 columns": (["--poses-file", ("five.csv", "q1,q2,q3,q4,q5\n0,0,0,0,0\n")], "q6"),
    "poses 7 columns": (["--poses-file", ("seven.csv", "q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,0\n")],
                        "joint columns"),
    "unreachable point": (["--method", "fixed-point", "--point", "5,5,5"], "reach"),
    "bad point": (["--method", "fixed-point", "--point", "1,2"], "--point"),
    "fix unknown name": (["--fix", "D9=1"], "D9"),
    "fix no value": (["--fix", "d6"], "NAME=VALUE"),
    "fix not a number": (["--fix", "d6=abc"], "number"),
    "fix not finite": (["--fix", "d6=inf"], "finite"),
    "order missing names": (["--order", "a0,d1"], "--order"),
    "order twice": (["--order", PUMA_PARAMS + ",a0"], "--order"),
    "bad format": (["--format", "xml"], "format"),
    "unknown robot": (None, "unknown robot"),
}


@pytest.mark.parametrize("case", list(ERRORS))
def test_errors_exit_2_one_line_no_output(case, tmp_path, capsys):
    extra, needle = ERRORS[case]
    argv = ["analyze", "nosuchrobot"] if extra is None else ["analyze", "puma560"]
    for item in extra or []:
        if isinstance(item, tuple):
            item = poses_file(tmp_path, item[1], item[0])
        argv.append(item)
    out_file = tmp_path / "report.md"
    code, out, err = run(argv + ["--output", str(out_file)], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("identify") and "error" in lines[0]
    assert needle in lines[0]
    assert "Traceback" not in err
    assert out == ""
    assert not out_file.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".report")] == []  # no temp file left


def test_order_unknown_name_names_the_order_option(tmp_path, capsys):
    out_file = tmp_path / "report.md"
    code, out, err = run(["analyze", "puma560", "--order", PUMA_PARAMS.replace("theta6", "zz"),
                          "--output", str(out_file)], capsys)
    assert code == 2 and not out_file.exists()
    assert len(err.strip().splitlines()) == 1
    assert "--order" in err and "--fix" not in err


def test_help_exits_0(capsys):
    code, out, _ = run(["analyze", "--help"], capsys)
    assert code == 0
    assert "--method" in out and "--format" in out


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    folder = tmp_path_factory.mktemp("reports")
    out = {}
    for fmt in ("md", "csv", "json"):
        path = folder / f"r.{fmt}"
        code = main(["analyze", "puma560", "--method", "fixed-point", "--format", fmt, "--output", str(path)])
        assert code == 0
        out[fmt] = path.read_text(encoding="utf-8")
    return out


def test_markdown(reports):
    md = reports["md"]
    rows = markdown_rows(md)
    assert rows["Parameter"] == ["Status", "Rank", "Estimated", "Note"]
    assert "A0" in rows
    assert rows["A0"][0] == "× unidentifiable"
    assert rows["D3"][0] == "◎ combination"
    assert rows["D6"][0] == "= known (if unknown: ◎ combination)"  # the rod is the known length
    assert "Rank: **15**" in md


def test_csv_parses(reports):
    rows = list(csv.DictReader(io.StringIO(reports["csv"])))
    assert list(rows[0]) == ["name", "symbol", "status", "mark", "rank", "relation", "cause", "note",
                             "estimated", "finite_moves", "absorbed_by", "group"]
    assert len(rows) == 24
    by = {r["name"]: r for r in rows}
    assert by["a0"]["status"] == "unidentifiable" and by["a0"]["cause"] == "absorbed"  # by the unknown point
    assert by["d3"]["relation"] == "d2 + d3"
    assert {r["finite_moves"] for r in rows} >= {"identified", "absorbed"}


def test_json_parses_and_agrees_with_csv(reports):
    doc = json.loads(reports["json"])
    assert doc["robot"] == "puma560" and doc["method"] == "fixed-point" and doc["rank"] == 15
    rows = list(csv.DictReader(io.StringIO(reports["csv"])))
    assert [p["name"] for p in doc["parameters"]] == [r["name"] for r in rows]
    assert [p["status"] for p in doc["parameters"]] == [r["status"] for r in rows]
    assert [p["finite_moves"] or "" for p in doc["parameters"]] == [r["finite_moves"] or "" for r in rows]


def test_stdout_when_no_output(capsys):
    code, out, err = run(["analyze", "planar3r", "--method", "position", "--measure", "x,y", "--no-profile",
                          "--format", "json"], capsys)
    assert code == 0
    assert json.loads(out)["rank"] == 6


def test_poses_file_success(tmp_path, capsys):
    path = poses_file(tmp_path, HEADER6 + GOOD_ROWS * 4)
    code, out, _ = run(["analyze", "puma560", "--poses-file", path, "--no-profile", "--format", "json"], capsys)
    assert code == 0
    assert json.loads(out)["poses"] == 8
