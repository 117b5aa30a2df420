"""Hard to break, second round (issue 18): every file a run writes goes through one check.

Each bad case runs in a folder holding a robot file, a data file and a poses file, with the trap
the case sets (a plot name that is an input, a link to one, a name ending in a slash, a suffix
that says another format); it must exit 2 with one stderr line naming the option, write
nothing, leave every input as it was, and leave no temporary file and no new folder
(`cli_helpers.refused` compares the whole folder before and after).
"""
from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from cli_helpers import refused, run, snapshot

pytestmark = pytest.mark.filterwarnings("error")

ROOT = Path(__file__).resolve().parent.parent
POS = ["--method", "position"]


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """Simulated data (d.csv) and poses (p.csv) of planar3r, made once."""
    from kinident.cli import main

    folder = tmp_path_factory.mktemp("made")
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        assert main(["simulate", "planar3r", *POS, "--poses", "20", "--output", "d.csv"]) == 0
        assert main(["simulate", "planar3r", *POS, "--poses", "20", "--seed", "1", "--output", "p.csv"]) == 0
    finally:
        os.chdir(cwd)
    return folder


@pytest.fixture
def work(tmp_path, made, monkeypatch):
    (tmp_path / "rob.yaml").write_bytes((ROOT / "kinident" / "models" / "planar3r.yaml").read_bytes())
    for name in ("d.csv", "p.csv"):
        (tmp_path / name).write_bytes((made / name).read_bytes())
    (tmp_path / "figs").mkdir()
    (tmp_path / "report.md").write_text("an old report\n")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _copy(src, dst):
    return lambda w: (w / dst).write_bytes((w / src).read_bytes())


def _link(src, dst):
    return lambda w: os.symlink(os.path.relpath(w / src, (w / dst).parent), w / dst)


def _hard(src, dst):
    return lambda w: os.link(w / src, w / dst)


CAL = ["calibrate", "rob.yaml", *POS, "--data", "d.csv"]
ANA = ["analyze", "rob.yaml", *POS, "--poses-file", "p.csv", "--no-profile"]
SEL = ["poses", "rob.yaml", *POS, "--candidates-file", "p.csv", "--count", "6"]
SIM = ["simulate", "rob.yaml", *POS, "--poses", "10"]

# name -> (trap, argv, needles)
OUTPUT_CASES = {
    # --plots: each plot file is checked as --output is, before the work
    "plot-is-the-data": (_copy("d.csv", "figs/residuals.png"), [*CAL[:-1], "figs/residuals.png", "--plots", "figs"],
                         ["--plots figs/residuals.png", "an input", "--data"]),
    "plot-links-to-the-data": (_link("d.csv", "figs/parameters.png"), [*CAL, "--plots", "figs"],
                               ["--plots figs/parameters.png", "an input", "--data d.csv"]),
    "plot-hard-links-the-robot": (_hard("rob.yaml", "figs/residuals.png"), [*CAL, "--plots", "figs"],
                                  ["--plots figs/residuals.png", "an input", "ROBOT"]),
    "plot-links-the-poses-file": (_link("p.csv", "figs/status.png"), [*ANA, "--plots", "figs"],
                                  ["--plots figs/status.png", "--poses-file"]),
    "plot-links-the-candidates": (_link("p.csv", "figs/coverage.png"), [*SEL, "--plots", "figs"],
                                  ["--plots figs/coverage.png", "--candidates-file"]),
    "plot-is-the-output": (None, [*SEL, "--output", "figs/coverage.png", "--format", "md", "--plots", "figs"],
                           ["figs/coverage.png", "another output"]),
    "plots-folder-is-the-output": (None, [*CAL, "--plots", "new", "--output", "new"], ["new", "another output"]),
    "plots-folder-is-a-file": (None, [*CAL, "--plots", "rob.yaml"], ["--plots rob.yaml", "not a folder"]),
    "plots-parent-missing": (None, [*CAL, "--plots", "nope/figs"], ["--plots nope/figs", "parent"]),
    # an error after the checks: no --plots folder is made
    "plots-then-bad-option": (None, [*CAL, "--plots", "new", "--k-sigma", "-1"], ["--k-sigma"]),
    "plots-then-bad-monte-carlo": (None, [*SIM, "--monte-carlo", "0", "--plots", "new"], ["--monte-carlo"]),
    # a name that ends in a slash names a folder
    "output-slash-over-a-file": (None, [*CAL, "--output", "report.md/"], ["--output report.md/", "slash"]),
    "output-robot-slash": (None, [*CAL, "--output-robot", "rob.yaml/"], ["--output-robot rob.yaml/", "slash"]),
    "poses-out-slash": (None, [*SEL, "--poses-out", "chosen.csv/"], ["--poses-out chosen.csv/", "slash"]),
    "output-new-folder-slash": (None, [*ANA, "--output", "newdir/"], ["--output newdir/", "slash"]),
    "output-dot": (None, ["robots", "--output", "figs/."], ["--output figs/.", "folder"]),
    "output-dotdot": (None, ["robots", "--output", "figs/.."], ["--output figs/..", "folder"]),
    "truth-slash": (None, [*SIM, "--output", "x.csv", "--truth", "t.yaml/"], ["--truth t.yaml/", "slash"]),
    # every format carries the robot in the file it names
    "convert-urdf-into-yaml": (None, ["convert", "rob.yaml", "--to", "urdf", "--output", "x.yaml"],
                               ["--output x.yaml", "urdf", "yaml"]),
    "convert-yaml-into-urdf": (None, ["convert", "rob.yaml", "--to", "dh", "--output", "x.urdf"],
                               ["--output x.urdf", "*.yaml"]),
    "convert-no-suffix": (None, ["convert", "rob.yaml", "--to", "mdh", "--output", "robot"], ["--output robot"]),
    "report-json-named-md": (None, [*ANA, "--format", "json", "--output", "r.md"], ["--output r.md", "--format md"]),
    "poses-report-md-named-csv": (None, [*SEL, "--output", "s.csv"], ["--output s.csv", "csv"]),
    "poses-file-named-yaml": (None, [*SEL, "--poses-out", "chosen.yaml"], ["--poses-out chosen.yaml", "*.csv"]),
    "data-named-json": (None, [*SIM, "--output", "data.json"], ["--output data.json", "*.csv"]),
    "monte-carlo-md-named-csv": (None, [*SIM, "--monte-carlo", "2", "--output", "mc.csv"], ["--output mc.csv"]),
}


@pytest.mark.parametrize("case", list(OUTPUT_CASES))
def test_every_output_is_checked_before_the_work(work, capsys, case):
    trap, argv, needles = OUTPUT_CASES[case]
    if trap is not None:
        trap(work)
    refused(argv, work, capsys, *needles)


def test_plots_folder_is_made_with_the_report(work, capsys):
    code, _, err = run([*CAL, "--plots", "new/", "--output", "r.md"], capsys)  # a slash is fine on a folder
    assert code == 0, err
    assert sorted(p.name for p in (work / "new").iterdir()) == ["parameters.png", "residuals.png"]
    assert (work / "r.md").read_text(encoding="utf-8").startswith("#")


def test_python_api_writers_share_the_check(work):
    from kinident import InputError, load_robot
    from kinident.io import write_robot, write_text
    from kinident.report.plots import save
    from matplotlib.figure import Figure

    before = snapshot(work)
    for call in (lambda: write_text("x", "report.md/"), lambda: write_robot(load_robot("rob.yaml"), "rob.yaml/"),
                 lambda: save(Figure(), "figs")):
        with pytest.raises(InputError, match="folder"):
            call()
    assert snapshot(work) == before


def _fk_from_csv(rows, q):
    """The chain's FK from the CSV columns alone: the product over joints of Txyz Rz(yaw)
    Ry(pitch) Rx(roll) and the motion by q + offset along the axis (a turn, or a slide for P)."""
    def rot(axis, a):
        k = np.asarray(axis, float)
        K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
        return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K

    T = np.eye(4)
    for r, qi in zip(rows, q):
        O, M = np.eye(4), np.eye(4)
        O[:3, 3] = [r["x"], r["y"], r["z"]]
        O[:3, :3] = rot((0, 0, 1), r["yaw"]) @ rot((0, 1, 0), r["pitch"]) @ rot((1, 0, 0), r["roll"])
        axis = (r["axis_x"], r["axis_y"], r["axis_z"])
        if r["type"] == "P":
            M[:3, 3] = (qi + r["offset"]) * np.asarray(axis)
        else:
            M[:3, :3] = rot(axis, qi + r["offset"])
        T = T @ O @ M
    return T


def test_show_csv_of_a_urdf_carries_its_placements(work, capsys):
    """Issue 18: the CSV of a URDF robot has the robot's own columns (not DH zeros); the FK
    built from them alone matches yourdfpy's at random joint values (to 1e-12 m: rounding of
    17-digit numbers through a few products)."""
    import csv
    import io

    from kinident.io import urdf_fk

    urdf = ('<robot name="t"><link name="a"/><link name="b"/><link name="c"/><link name="d"/><link name="e"/>'
            '<joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.1 0.2 0.3" '
            'rpy="0.3 -0.2 0.5"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
            '<joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0.05 0.4" rpy="0.1 0.7 0"/>'
            '</joint><joint name="j2" type="revolute"><parent link="c"/><child link="d"/><origin xyz="0.3 0 0" '
            'rpy="1.2 0 -0.4"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>'
            '<joint name="j3" type="prismatic"><parent link="d"/><child link="e"/><origin xyz="0 0 0.2" rpy="0 0 0.9"/>'
            '<axis xyz="1 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint></robot>')
    (work / "t.urdf").write_text(urdf)
    code, out, err = run(["show", "t.urdf", "--format", "csv"], capsys)
    assert code == 0, err
    rows = [{k: (float(v) if k not in ("name", "type", "passive") and v else v) for k, v in r.items()}
            for r in csv.DictReader(io.StringIO(out))]
    assert [r["name"] for r in rows] == ["j1", "j2", "j3"] and {"a", "d", "alpha"}.isdisjoint(rows[0])
    first = ET.fromstring(urdf).find("joint/origin")  # j1 has nothing folded in: its origin as written
    assert [rows[0][k] for k in ("x", "y", "z")] == [float(v) for v in first.get("xyz").split()]
    rng = np.random.default_rng(0)
    for q in rng.uniform([-3, -3, 0], [3, 3, 0.5], size=(5, 3)):
        ref = urdf_fk(work / "t.urdf", q, tip="e")[0]
        assert np.abs(_fk_from_csv(rows, q) - ref).max() < 1e-12


def test_same_seed_same_bytes_for_monte_carlo(work, capsys):
    """Issue 18: no wall time in the Monte Carlo report (md and json); --timings prints them on stderr."""
    outs = []
    for extra in ([], ["--timings"]):
        for fmt in ("md", "json"):
            code, out, err = run([*SIM, "--monte-carlo", "2", "--solver", "lm", "--format", fmt, *extra], capsys)
            assert code == 0, err
            outs.append(out)
            assert ("timings:" in err) == bool(extra)
    assert outs[0] == outs[2] and outs[1] == outs[3]
    assert "seconds" not in outs[1] and "Time" not in outs[0] and json.loads(outs[1])["trials"] == 2
    refused([*SIM, "--timings"], work, capsys, "--timings", "only with --monte-carlo")


CONTROLS = "\x1b[31m\x07\x9b\x7f\u202e"  # ESC (a colour), BEL, C1 CSI, DEL, a bidi override


def _raw_controls(text: str) -> list[str]:
    return [c for c in text if (ord(c) < 32 and c not in "\n") or 0x7f <= ord(c) <= 0x9f or c == "\u202e"]


@pytest.mark.parametrize("fmt", ["md", "csv", "json"])
def test_a_robot_name_cannot_drive_the_terminal(work, capsys, fmt):
    """Issue 18: names are printed with their control characters escaped (JSON's escapes, so
    that JSON stays the same data); the file written with --output keeps the name as given."""
    name = f"evil{CONTROLS}arm"
    (work / "evil.yaml").write_text(json.dumps({"name": name, "joints": [
        {"type": "R", "alpha": 0, "a": 0.5, "d": 0, "theta": 0}]}), encoding="utf-8")
    code, out, err = run(["show", "evil.yaml", "--format", fmt], capsys)
    assert code == 0, err
    assert _raw_controls(out) == []
    if fmt == "json":
        assert json.loads(out)["name"] == name
    if fmt == "md":  # (the CSV link table has no name)
        assert "# evil\\u001b[31m\\u0007\\u009b\\u007f\\u202earm (" in out
        code, _, err = run(["show", "evil.yaml", "--output", "r.md"], capsys)
        assert code == 0 and f"# {name} (" in (work / "r.md").read_text(encoding="utf-8")


@pytest.mark.parametrize("argv, needles", [
    (["show", "new\nline\x1b[2J.yaml"], ["new\\nline\\u001b[2J.yaml", "no such file"]),
    (["show", "rob.yaml", "--output", "a\nb\x1b]0;title\x07.md/"], ["a\\nb\\u001b]0;title\\u0007.md/", "slash"]),
    (["analyze", "rob.yaml", "extra\narg\x1b[31m"], ["unrecognized arguments", "extra\\narg"]),
    (["analyze", "rob.yaml", "--method", "pose\x1b[31m"], ["--method"]),
])
def test_an_error_message_stays_one_line_and_inert(work, capsys, argv, needles):
    refused(argv, work, capsys, *needles)  # one line, no raw control character (cli_helpers.one_error_line)


def test_progress_lines_are_escaped_too(work, monkeypatch):
    """The status line on a terminal names the robot: only our own \\r and ESC[K are raw."""
    from kinident.cli import main
    from kinident.cli import progress as progress_module

    class Terminal:
        encoding = "utf-8"
        text = ""

        def isatty(self):
            return True

        def write(self, s):
            Terminal.text += s

        def flush(self):
            pass

    (work / "evil.yaml").write_text(json.dumps({"name": f"evil{CONTROLS}", "joints": [
        {"type": "R", "alpha": 0, "a": 0.5, "d": 0, "theta": 0}, {"type": "R", "alpha": 0, "a": 0.4, "d": 0,
                                                                 "theta": 0}]}), encoding="utf-8")
    monkeypatch.setattr("sys.stderr", Terminal())
    monkeypatch.setattr(progress_module, "INTERVAL", 0.0)
    assert main(["analyze", "evil.yaml", "--method", "position", "--output", "/dev/null"]) == 0
    shown = Terminal.text.replace("\r", "").replace("\x1b[K", "")
    assert "evil\\u001b[31m" in shown and _raw_controls(shown) == []
