"""Outputs never destroy what the user has (issue 9): an output naming an input or another
output, a folder, a special file, an unwritable place; modes; encodings; closed streams.
Each case runs the command line in a fresh interpreter with `-W error`, so that a Python
warning would fail it, and checks the exit status, the one stderr line and the files."""
from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CLI = str(ROOT / "cli.py")
FAST = ["--no-profile"]


def run(args, cwd, env=None, umask=None, stdin=None):
    """(exit status, stdout bytes, stderr text) of `python -W error cli.py ARGS`."""
    full_env = {**os.environ, **(env or {})}
    pre = (lambda: os.umask(umask)) if umask is not None else None
    p = subprocess.run([sys.executable, "-W", "error", CLI, *args], cwd=cwd, capture_output=True, env=full_env,
                       preexec_fn=pre, stdin=stdin)
    return p.returncode, p.stdout, p.stderr.decode("utf-8", "replace")


def one_error_line(err: str, *needles: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "error:" in lines[0] and "Traceback" not in err and "internal error" not in err, err
    for n in needles:
        assert n in lines[0], lines[0]


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """A poses file written by `identify poses`, made once."""
    folder = tmp_path_factory.mktemp("made")
    code, _, err = run(["poses", "puma560", "--candidates", "60", "--count", "12", "--poses-out", "p.csv",
                        "--output", "s.md"], folder)
    assert code == 0, err
    return folder


@pytest.fixture
def work(tmp_path, made):
    """A folder with a robot file, a poses file (p.csv) and a summary (s.md)."""
    (tmp_path / "rob.yaml").write_bytes((ROOT / "kinident" / "models" / "planar3r.yaml").read_bytes())
    for name in ("p.csv", "s.md"):
        (tmp_path / name).write_bytes((made / name).read_bytes())
    return tmp_path


@pytest.mark.parametrize("args, option, what", [
    (["show", "rob.yaml", "--output", "rob.yaml"], "--output", "ROBOT"),
    (["analyze", "puma560", "--poses-file", "p.csv", "--output", "p.csv", *FAST], "--output", "--poses-file"),
    (["poses", "puma560", "--candidates-file", "p.csv", "--count", "6", "--poses-out", "p.csv"], "--poses-out",
     "--candidates-file"),
    (["poses", "puma560", "--candidates-file", "p.csv", "--count", "6", "--output", "p.csv"], "--output",
     "--candidates-file"),
    (["poses", "puma560", "--candidates", "40", "--count", "6", "--poses-out", "x.csv", "--output", "x.csv"],
     "--output", "--poses-out"),
    (["poses", "puma560", "--candidates", "40", "--count", "6", "--poses-out", "./x.csv", "--output", "x.csv"],
     "--output", "--poses-out"),
])
def test_an_output_equal_to_an_input_or_another_output_is_refused(work, args, option, what):
    before = {p.name: p.read_bytes() for p in work.iterdir()}
    code, out, err = run(args, work)
    assert code == 2
    one_error_line(err, option, what)
    assert {p.name: p.read_bytes() for p in work.iterdir()} == before  # nothing written, nothing left


def test_a_hard_link_or_a_symlink_to_an_input_is_the_input(work):
    os.link(work / "p.csv", work / "hard.csv")
    os.symlink("p.csv", work / "soft.csv")
    before = (work / "p.csv").read_bytes()
    for name in ("hard.csv", "soft.csv"):
        code, _, err = run(["analyze", "puma560", "--poses-file", "p.csv", "--output", name, *FAST], work)
        assert code == 2
        one_error_line(err, "--output", "input")
    assert (work / "p.csv").read_bytes() == before


def test_the_builtin_robot_file_is_an_input_too(tmp_path):
    model = ROOT / "kinident" / "models" / "puma560.yaml"
    before = model.read_bytes()
    code, _, err = run(["show", "puma560", "--output", str(model)], tmp_path)
    assert code == 2
    one_error_line(err, "--output", "input")
    assert model.read_bytes() == before


def test_a_folder_is_refused_naming_the_option(work):
    (work / "d").mkdir()
    code, _, err = run(["robots", "--output", "d"], work)
    assert code == 2
    one_error_line(err, "--output d", "folder")
    code, _, err = run(["poses", "puma560", "--candidates", "40", "--count", "6", "--output", "d"], work)
    assert code == 2
    one_error_line(err, "--output d", "folder")


@pytest.mark.parametrize("target, reason", [("nope/x.md", "does not exist"), ("/proc/identify-test.md", "cannot write"),
                                             ("", "empty")])
def test_an_output_that_cannot_be_written_is_found_before_the_work(work, target, reason, monkeypatch, capsys):
    """In-process, with the selection replaced by one that fails the test if it is reached."""
    import kinident.cli.poses_cmd as poses_cmd
    from cli_helpers import run as run_in_process

    def no_work(*args, **kwargs):
        raise AssertionError("the selection started before the output was checked")

    monkeypatch.setattr(poses_cmd, "select_poses", no_work)
    monkeypatch.chdir(work)
    code, _, err = run_in_process(["poses", "puma560", "--method", "fixed-point", "--candidates", "200000",
                                   "--count", "30", "--poses-out", target], capsys)
    assert code == 2
    one_error_line(err, "--poses-out", reason)


def test_character_devices_are_written_through_never_replaced(work):
    code, out, err = run(["robots", "--output", "/dev/null"], work)
    assert code == 0 and out == b"" and err == ""
    code, out, err = run(["robots", "--format", "json", "--output", "/dev/stdout"], work)  # a pipe here
    assert code == 0 and json.loads(out)[0]["name"] == "fourbar"
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    if os.path.exists("/dev/full"):
        code, _, err = run(["robots", "--output", "/dev/full"], work)
        assert code == 2
        one_error_line(err, "--output /dev/full", "cannot write")
        assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_a_failing_special_output_leaves_the_other_output_unwritten(work):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    code, _, err = run(["poses", "puma560", "--candidates", "40", "--count", "6", "--poses-out", "new.csv",
                        "--output", "/dev/full"], work)
    assert code == 2
    assert not (work / "new.csv").exists()
    assert not [p for p in work.iterdir() if p.name.startswith(".new.csv")]


def test_plots_are_committed_with_the_report(work):
    """--plots are staged with the report: when the report cannot be written, no PNG is left,
    and a plots folder that did not exist is not made (issue 18)."""
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    (work / "old").mkdir()
    for folder in ("figs", "old"):
        code, _, err = run(["analyze", "planar3r", "--method", "position", "--no-profile", "--plots", folder,
                            "--output", "/dev/full"], work)
        assert code == 2, err
        one_error_line(err, "--output /dev/full", "cannot write: no space left on device")
    assert not (work / "figs").exists() and list((work / "old").iterdir()) == []
    assert not [p for p in work.iterdir() if p.name.endswith((".tmp", ".probe"))]


def test_a_fifo_is_written_through(work):
    fifo = work / "pipe"
    os.mkfifo(fifo)
    reader = subprocess.Popen(["cat", str(fifo)], stdout=subprocess.PIPE)
    code, _, err = run(["robots", "--format", "json", "--output", str(fifo)], work)
    got = reader.communicate(timeout=60)[0]
    assert code == 0, err
    assert stat.S_ISFIFO(os.stat(fifo).st_mode)
    assert {r["name"] for r in json.loads(got)} >= {"puma560", "scara"}


def test_a_symlink_stays_a_link_and_its_target_is_written(work):
    (work / "target.md").write_text("old\n")
    os.symlink("target.md", work / "link.md")
    os.symlink("dangling-target.md", work / "dangling.md")
    for link, target in (("link.md", "target.md"), ("dangling.md", "dangling-target.md")):
        code, _, err = run(["robots", "--output", link], work)
        assert code == 0, err
        assert (work / link).is_symlink()
        assert "puma560" in (work / target).read_text(encoding="utf-8")


def test_modes_follow_the_umask_and_a_replaced_file_keeps_its_mode(work):
    code, _, _ = run(["robots", "--output", "a.md"], work, umask=0o022)
    assert code == 0 and stat.S_IMODE(os.stat(work / "a.md").st_mode) == 0o644
    code, _, _ = run(["robots", "--output", "b.md"], work, umask=0o077)
    assert code == 0 and stat.S_IMODE(os.stat(work / "b.md").st_mode) == 0o600
    os.replace(work / "a.md", work / "a.txt")  # a name that says no format: any format may replace it
    os.chmod(work / "a.txt", 0o640)
    code, _, _ = run(["robots", "--format", "csv", "--output", "a.txt"], work, umask=0o022)
    assert code == 0 and stat.S_IMODE(os.stat(work / "a.txt").st_mode) == 0o640
    assert (work / "a.txt").read_text().startswith("name,dof")  # replaced, not appended


def test_files_are_utf8_whatever_the_locale_and_stdout_falls_back_to_ascii(work):
    env = {"PYTHONIOENCODING": "ascii", "LC_ALL": "C", "LANG": "C"}
    code, out, err = run(["analyze", "puma560", "--method", "fixed-point", *FAST, "--output", "r.md"], work, env)
    assert code == 0, err
    assert "◎ combination" in (work / "r.md").read_text(encoding="utf-8")
    for encoding in ("ascii", "latin-1"):
        code, out, err = run(["analyze", "puma560", "--method", "fixed-point", *FAST], work,
                             {"PYTHONIOENCODING": encoding})
        assert code == 0 and err == "", err
        text = out.decode("ascii")  # ASCII marks, not a crash
        assert "| D3 " in text and "@ combination" in text and "x unidentifiable" in text
        assert "| alpha5 " in text  # α5 spelled out, the table still aligned
        assert len({len(ln) for ln in text.splitlines() if ln.startswith("|")}) == 1
        code, out, err = run(["analyze", "puma560", "--method", "fixed-point", *FAST, "--format", "json"], work,
                             {"PYTHONIOENCODING": encoding})
        assert code == 0
        doc = json.loads(out.decode("ascii"))  # \\u escapes: the same data
        assert {p["mark"] for p in doc["parameters"]} >= {"○", "◎", "×"}


def test_ascii_option_gives_ascii_files(work):
    code, _, err = run(["show", "puma560", "--ascii", "--output", "t.md"], work)
    assert code == 0, err
    text = (work / "t.md").read_bytes()
    assert text.isascii() and b"alpha_{i-1} (deg)" in text


def test_a_closed_stdout_and_a_reader_that_stops_are_quiet(work):
    p = subprocess.run(f"{sys.executable} -W error {CLI} robots >&-", shell=True, cwd=work, capture_output=True)
    assert p.returncode == 0 and p.stderr == b""
    p = subprocess.run(f"{sys.executable} -W error {CLI} analyze puma560 --method fixed-point --no-profile | head -1",
                       shell=True, cwd=work, capture_output=True, executable="/bin/bash")
    assert p.stdout.startswith(b"# puma560") and p.stderr == b""


def test_ctrl_c_exits_130_with_one_line_and_writes_nothing(work):
    proc = subprocess.Popen([sys.executable, "-W", "error", CLI, "poses", "puma560", "--method", "fixed-point",
                             "--candidates", "200000", "--count", "30", "--poses-out", "int.csv", "--output", "int.md"],
                            cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    time.sleep(4)  # past the imports, into the work
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)  # a guard against a hang; the latency is benchmarks/bench_interrupt.py's
    assert proc.returncode == 130
    lines = err.decode().strip().splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0], err
    assert not (work / "int.csv").exists() and not (work / "int.md").exists()
    assert not [p for p in work.iterdir() if p.name.startswith(".int.")]


BAD_INPUTS = {
    "yaml-1e308": ("r.yaml", "name: t\njoints:\n  - {type: R, alpha: 0, a: 1e308, d: 0, theta: 0}\n",
                   ["show", "r.yaml"], ["r.yaml: joints[0].a"]),
    "yaml-twice": ("r.yaml", "name: t\nname: u\njoints:\n  - {type: R, alpha: 0, a: 1, d: 0, theta: 0}\n",
                   ["show", "r.yaml"], ["line 2", "twice"]),
    "csv-not-utf8": ("p.csv", b"q1,q2,q3,q4,q5,q6\n0,0,0,0,0,\xff\n", ["analyze", "puma560", "--poses-file", "p.csv"],
                     ["p.csv: row 2", "UTF-8"]),
    "csv-huge-field": ("p.csv", "q1,q2,q3,q4,q5,q6\n" + "9" * 2_000_000 + ",0,0,0,0,0\n",
                       ["analyze", "puma560", "--poses-file", "p.csv"], ["p.csv: row 2"]),
    "seed": (None, None, ["analyze", "puma560", "--seed", "-1"], ["--seed"]),
    "length-option": (None, None, ["analyze", "puma560", "--method", "fixed-point", "--rod", "1e308"], ["--rod"]),
    "candidates-memory": (None, None, ["poses", "puma560", "--candidates", "100000000"], ["--candidates", "available"]),
}


@pytest.mark.parametrize("case", list(BAD_INPUTS))
def test_bad_input_in_a_fresh_interpreter_with_warnings_as_errors(tmp_path, case):
    name, data, args, needles = BAD_INPUTS[case]
    if name:
        (tmp_path / name).write_bytes(data if isinstance(data, bytes) else data.encode())
    code, out, err = run([*args, "--output", "out.txt"], tmp_path)
    assert code == 2, err
    one_error_line(err, *needles)
    assert out == b"" and not (tmp_path / "out.txt").exists()
