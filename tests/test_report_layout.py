"""Reports people read (issue 17, section 5): Markdown that fits a 100-column terminal, a
calibration report that summarises its poses, `--output` as every command's report (the poses
file of `identify poses` goes to `--poses-out`), and a `--help` that ends with examples.

The width is checked on every committed report in reports/ and on the Markdown output of every
command, in Unicode and in the ASCII spelling of `--ascii`. A line may be longer only where
nothing can break it: a single word (a URL, a path) longer than the width; none of the reports
has one today.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import kinident
from kinident.cli import build_parser, main
from kinident.io import to_ascii
from kinident.report import render
from kinident.report.tables import WIDTH, fitted_table, wrap_markdown

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures"


def too_wide(text: str) -> list[str]:
    """The lines longer than WIDTH that could have been broken (more than one word), in the
    text as written or in its ASCII spelling (`--ascii`: α0 -> alpha0, tables realigned)."""
    return [line for t in (text, to_ascii(text)) for line in t.splitlines()
            if len(line) > WIDTH and len(line.split()) > 1]


def table_widths(text: str) -> set[int]:
    """The widths of each Markdown table's lines (one value per well-formed table)."""
    return {len(line) for line in text.splitlines() if line.startswith("|")}


@pytest.mark.parametrize("path", sorted((ROOT / "reports").glob("*.md")), ids=lambda p: p.name)
def test_committed_reports_fit_100_columns(path):
    assert too_wide(path.read_text(encoding="utf-8")) == []


COMMANDS = {
    "robots": ["robots"],
    "show": ["show", "ur5"],
    "show-urdf": ["show", str(FIXTURES / "ur5.urdf"), "--tip", "marker"],
    "jacobian": ["jacobian", "ur5", "--measure", "pose"],
    "jacobian-symbolic": ["jacobian", "puma560", "--symbolic"],
    "analyze": ["analyze", "puma560", "--method", "closed-loop", "--handle", "0"],
    "analyze-urdf": ["analyze", str(FIXTURES / "ur5.urdf"), "--tip", "marker", "--method", "position", "--base",
                     "free", "--tool", "free", "--no-profile"],
    "poses": ["poses", "ur5", "--method", "position", "--base", "free", "--tool", "free", "--count", "30",
              "--candidates", "200", "--noise", "20um"],
    "monte-carlo": ["simulate", "puma560", "--method", "position", "--monte-carlo", "3", "--chosen",
                    "--candidates", "100"],
}


@pytest.mark.parametrize("name", COMMANDS)
def test_every_command_prints_markdown_that_fits(capsys, name):
    assert main(COMMANDS[name]) == 0
    out = capsys.readouterr().out
    assert out.strip() and too_wide(out) == []


@pytest.fixture(scope="module")
def data(tmp_path_factory):
    path = tmp_path_factory.mktemp("data") / "data.csv"
    assert main(["simulate", "puma560", "--method", "position", "--poses", "60", "--seed", "5",
                 "--output", str(path)]) == 0
    return path


def _table_rows(text: str, heading: str) -> list[list[str]]:
    """The body rows of the first table after `heading`."""
    block = []
    for ln in text.split(heading, 1)[1].splitlines():
        if ln.startswith("|"):
            block.append(ln)
        elif block:
            break
    return [[c.strip() for c in ln.strip("|").split("|")] for ln in block[2:]]


def test_calibrate_report_summarises_the_poses(capsys, data):
    assert main(["calibrate", "puma560", "--method", "position", "--data", str(data)]) == 0
    md = capsys.readouterr().out
    assert too_wide(md) == []
    shown = _table_rows(md, "## Per-pose residuals")
    assert len(shown) == 10  # the 10 largest after the fit
    afters = [float(r[2]) for r in shown]
    assert afters == sorted(afters, reverse=True)
    cal = kinident.calibrate("puma560", str(data), method="position")
    worst = sorted(cal.after * 1e6, reverse=True)[:10]
    assert afters == pytest.approx(worst, abs=0.051)  # printed to 0.1 µm
    hist = _table_rows(md, "Residual per pose after the fit, all poses:")
    assert sum(int(r[1]) for r in hist) == 60  # every pose in the histogram
    assert main(["calibrate", "puma560", "--method", "position", "--data", str(data), "--per-pose"]) == 0
    full = _table_rows(capsys.readouterr().out, "## Per-pose residuals")
    assert [int(r[0]) for r in full] == list(cal.rows)  # every pose, in data order
    assert main(["calibrate", "puma560", "--method", "position", "--data", str(data), "--format", "json"]) == 0
    assert len(json.loads(capsys.readouterr().out)["per_pose"]) == 60  # JSON is for programs: every pose


def test_poses_output_is_the_report_and_poses_out_the_csv(tmp_path, capsys):
    report, poses = tmp_path / "report.html", tmp_path / "poses.csv"
    assert main(["poses", "puma560", "--method", "fixed-point", "--count", "8", "--candidates", "100",
                 "--format", "html", "--output", str(report), "--poses-out", str(poses)]) == 0
    assert capsys.readouterr().out == ""
    assert report.read_text().startswith("<!DOCTYPE html>")
    assert poses.read_text().splitlines()[0] == "q1,q2,q3,q4,q5,q6"
    assert kinident.experiment("puma560", "fixed-point", poses_file=str(poses)).n_poses == 8
    with pytest.raises(SystemExit) as exit_:  # the old option is gone
        main(["poses", "puma560", "--method", "fixed-point", "--count", "8", "--candidates", "100",
              "--summary", "x.md"])
    assert exit_.value.code == 2 and "--summary" in capsys.readouterr().err


def test_every_help_ends_with_examples():
    parser = build_parser()
    helps = {"identify": parser.format_help()}
    sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
    helps.update({name: p.format_help() for name, p in sub.choices.items()})
    assert set(helps) >= {"identify", "robots", "show", "jacobian", "analyze", "poses", "calibrate", "simulate",
                          "convert"}
    for name, text in helps.items():
        tail = text.rstrip().split("examples:")
        assert len(tail) == 2, name
        lines = [ln for ln in tail[1].splitlines() if ln.strip()]
        commands = [ln for ln in lines if ln.strip().startswith("identify")]
        assert 1 <= len(commands) <= 2, (name, lines)
        assert not re.search(r"identifiable \(base\)", text)


def test_fitted_table_moves_long_notes_under_the_table():
    rows = [["A0", "○", "x" * 30], ["A1", "◎", "a long note " * 12], ["A2", "◎", "a long note " * 12]]
    text = fitted_table(["Parameter", "Status", "Note"], rows, movable=(2,), limit=60)
    table = [ln for ln in text.splitlines() if ln.startswith("|")]
    notes = [ln for ln in text.splitlines() if ln.startswith("- [")]
    assert len(table_widths(text)) == 1 and max(map(len, table)) <= 60
    assert [r.split("|")[3].strip() for r in table[2:]] == ["x" * 30, "[1]", "[1]"]  # one note for both
    assert len(notes) == 1 and notes[0].startswith("- [1] a long note a long note")
    assert max(map(len, text.splitlines())) <= 60


def test_wrapped_markdown_keeps_its_meaning():
    line = "- Regrouped: " + " ".join(["D2 + D3"] * 20) + " - and # more"
    text = wrap_markdown(line, 40)
    lines = text.splitlines()
    assert max(map(len, lines)) <= 40 and " ".join(x.strip() for x in lines) == " ".join(line.split())
    for ln in lines[1:]:  # continuation lines: indented under the item, never a new list item or heading
        assert ln.startswith("  ") and not re.match(r"\s*([-+*#>]|\d+\.)\s", ln)
    table = "| a | b |\n|---|---|\n| " + "x " * 60 + "| y |"
    assert wrap_markdown(table, 40) == table  # table rows are never broken


def test_render_wraps_markdown_only():
    a = kinident.analyze("puma560", "closed-loop", profiles=False)
    assert too_wide(render(a, "md")) == []
    assert max(map(len, render(a, "csv").splitlines())) > WIDTH  # CSV is data: one record a line
