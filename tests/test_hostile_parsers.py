"""Hard to break, second round (issue 18): every parser is bounded, and careless inputs are
user errors, never internal ones.

Each bad case writes its file into an empty folder and runs the command there: exit 2, one
stderr line naming the file (and the row, field or option), nothing written, the input
unchanged, no temporary file (`cli_helpers.refused`). The bounds themselves are checked where
a test can reach them quickly; how fast a bomb is refused is benchmarks/bench_parsers.py's.
"""
from __future__ import annotations

import json
import os
import threading
from pathlib import Path

import pytest

from cli_helpers import refused, run

pytestmark = pytest.mark.filterwarnings("error")

ROOT = Path(__file__).resolve().parent.parent
H6 = "q1,q2,q3,q4,q5,q6"
ROW = "0,0.1,0.2,0.3,0.4,0.5"
JOINT = "  - {type: R, alpha: 0, a: 0.5, d: 0, theta: 0}\n"


def alias_bomb(levels: int = 8) -> str:
    """A few hundred bytes that expand to 9**levels values (every level names the one below 9 times)."""
    items = ["&a0 [x, x, x, x, x, x, x, x, x]"] + [f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]"
                                                   for k in range(1, levels)]
    return "name: t\nconvention: [" + ", ".join(items) + "]\n" + "joints:\n" + JOINT


def urdf_chain(moving: int, fixed: int = 0, extra: str = "") -> str:
    """A URDF chain of `moving` revolute joints, then `fixed` fixed ones, plus `extra` XML."""
    links, joints = ['<link name="l0"/>'], []
    for k in range(1, moving + fixed + 1):
        if k <= moving:
            kind, origin = "revolute", 'xyz="0.1 0 0.05" rpy="0 0.3 0"'
            limit = '<limit lower="-3" upper="3" effort="1" velocity="1"/>'
        else:  # a pure shift: the fixed joints add up to fixed * (0.01, 0, 0.005) m
            kind, origin, limit = "fixed", 'xyz="0.01 0 0.005" rpy="0 0 0"', ""
        links.append(f'<link name="l{k}"/>')
        joints.append(f'<joint name="j{k}" type="{kind}"><parent link="l{k - 1}"/><child link="l{k}"/>'
                      f'<origin {origin}/><axis xyz="0 0 1"/>{limit}</joint>')
    return '<?xml version="1.0"?>\n<robot name="chain">' + "".join(links + joints) + extra + "</robot>\n"


POSES = ["analyze", "puma560", "--method", "position", "--no-profile", "--poses-file", "{}"]
DATA = ["calibrate", "puma560", "--method", "position", "--data", "{}"]
SHOW = ["show", "{}"]
WIDE = ",".join(f"c{k}" for k in range(60_000))

# name -> (file name, content (None: a folder), argv ({} the file), needles)
PARSER_CASES = {
    # YAML: aliases expand, and are counted as they are composed
    "yaml-alias-bomb": ("bomb.yaml", alias_bomb(), SHOW, ["bomb.yaml: line 2", "100,000 values", "alias"]),
    "yaml-alias-bomb-in-joints": ("bomb.yaml", "name: t\njoints:\n" + "".join(
        f"  - &j{k} [" + ", ".join([f"*j{k - 1}" if k else "1"] * 10) + "]\n" for k in range(7)),
        SHOW, ["bomb.yaml", "100,000 values"]),
    "yaml-recursive-alias": ("r.yaml", "name: t\njoints: &j\n" + JOINT + "  - *j\n", SHOW,
                             ["r.yaml: line 4", "recursive"]),
    "yaml-units-list": ("u.yaml", "name: t\nunits: {length: [m]}\njoints:\n" + JOINT, SHOW,
                        ["u.yaml: units.length", "unknown length unit"]),
    "yaml-units-mapping": ("u.yaml", "name: t\nunits: {angle: {a: 1}}\njoints:\n" + JOINT, SHOW,
                           ["u.yaml: units.angle"]),
    "yaml-convention-mapping": ("u.yaml", "name: t\nconvention: {a: 1}\njoints:\n" + JOINT, SHOW,
                                ["u.yaml: convention"]),
    "yaml-type-list": ("u.yaml", "name: t\njoints:\n  - {type: [R], alpha: 0, a: 1, d: 0, theta: 0}\n", SHOW,
                       ["u.yaml: joints[0].type"]),
    # CSV: a header wider than any valid one, lines without an end, non-ASCII digits
    "csv-60000-columns": ("p.csv", WIDE + "\n" + ",".join(["0"] * 60_000) + "\n", POSES,
                          ["p.csv: row 1", "60,000 columns", "1,000"]),
    "csv-60000-columns-data": ("d.csv", H6 + ",x,y,z," + WIDE + "\n", DATA, ["d.csv: row 1", "columns"]),
    "csv-one-endless-line": ("p.csv", H6 + "\n" + "1," * 600_000 + "\n", POSES,
                             ["p.csv: row 2", "longer than 1,000,000"]),
    "csv-superscript-digit": ("p.csv", "q1,q2,q3,q4,q5,q²\n" + ROW + "\n", POSES, ["p.csv: row 1", "'q²'", "0-9"]),
    "csv-arabic-digit": ("p.csv", "q1,q2,q3,q4,q5,q٦\n" + ROW + "\n", POSES, ["p.csv: row 1", "'q٦'"]),
    "csv-superscript-digit-data": ("d.csv", "q1,q2,q3,q4,q5,q6,q²,x,y,z\n" + ROW + ",0,0,0,0\n", DATA,
                                   ["d.csv: row 1", "'q²'", "0-9"]),
    "csv-not-utf8-late": ("p.csv", (H6 + "\n" + (ROW + "\n") * 3 + "0,0,0,0,0,0\xe9\n").encode("latin-1"), POSES,
                          ["p.csv: row 5", "not UTF-8", "0xe9"]),
    "csv-a-folder": ("sub", None, POSES, ["sub", "folder"]),
    # URDF: bounded and unambiguous before any work
    "urdf-empty": ("e.urdf", "", SHOW, ["e.urdf", "empty"]),
    "urdf-blank": ("e.urdf", "\n  \n", SHOW, ["e.urdf", "XML"]),
    "urdf-101-moving-joints": ("m.urdf", urdf_chain(101), ["analyze", "{}"], ["m.urdf", "101 moving joints", "100"]),
    "urdf-duplicate-link": ("d.urdf", urdf_chain(3, extra='<link name="l2"/>'), SHOW,
                            ["d.urdf: link l2", "given twice"]),
    "urdf-duplicate-joint": ("d.urdf", urdf_chain(3, extra='<link name="x"/><joint name="j1" type="fixed"><parent '
                                       'link="l3"/><child link="x"/></joint>'), SHOW,
                             ["d.urdf: joint j1", "given twice"]),
}


@pytest.mark.parametrize("case", list(PARSER_CASES))
def test_parsers_are_bounded_and_careless_inputs_are_user_errors(tmp_path, monkeypatch, capsys, case):
    name, data, argv, needles = PARSER_CASES[case]
    if data is None:
        (tmp_path / name).mkdir()
    else:
        (tmp_path / name).write_bytes(data if isinstance(data, bytes) else data.encode())
    monkeypatch.chdir(tmp_path)
    refused([a.format(name) for a in argv] + ["--output", "out.md"], tmp_path, capsys, *needles)


def test_a_long_chain_of_fixed_joints_is_read_in_linear_time(tmp_path, capsys):
    """20,000 fixed joints after 6 moving ones fold into one tool frame, their shifts summed (to
    1e-9 m: 20,000 roundings of 1e-17 relative); the check of the tree is linear, its time is
    benchmarks/bench_parsers.py's."""
    path = tmp_path / "long.urdf"
    path.write_text(urdf_chain(6, 20_000))
    code, out, err = run(["show", str(path), "--format", "json"], capsys)
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc["joints"]) == 6
    assert max(abs(a - b) for a, b in zip(doc["tool"]["xyz"], (200.0, 0.0, 100.0))) < 1e-9


def _endless(fifo: Path, header: str, row: str, written: list) -> None:
    """Write the header and then rows into `fifo` until its reader goes away (at most 10^6)."""
    try:
        with open(fifo, "w") as fh:
            fh.write(header + "\n")
            for k in range(1_000_000):
                fh.write(row + "\n")
                written[0] = k + 1
    except (BrokenPipeError, OSError):
        pass


@pytest.mark.parametrize("kind", ["poses", "data"])
def test_rows_stop_at_the_bound_without_reading_the_rest(tmp_path, kind):
    """A pipe of endless rows is refused at the first row beyond the bound: the writer is cut
    off after the bound plus what the pipe and the reader's buffer hold (a few thousand rows of
    these 30 bytes), not after its 10^6."""
    from kinident import InputError
    from kinident.io import read_data, read_poses

    fifo = tmp_path / "rows.csv"
    os.mkfifo(fifo)
    written = [0]
    header = H6 if kind == "poses" else H6 + ",x,y,z"
    writer = threading.Thread(target=_endless, args=(fifo, header, ROW + ("" if kind == "poses" else ",1,2,3"),
                                                     written))
    writer.start()
    with pytest.raises(InputError, match=r"rows.csv: row 1002: more than 1,000 poses"):
        if kind == "poses":
            read_poses(str(fifo), 6, max_rows=1000)
        else:
            read_data(str(fifo), 6, measured=("x", "y", "z"), max_rows=1000)
    writer.join(timeout=60)
    assert not writer.is_alive() and written[0] < 100_000


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
@pytest.mark.parametrize("argv", [
    ["analyze", "puma560", "--poses-file", "/dev/zero"],
    ["poses", "puma560", "--candidates-file", "/dev/zero"],
    ["calibrate", "puma560", "--method", "position", "--data", "/dev/zero"],
    ["calibrate", "puma560", "--method", "position", "--data", "d.csv", "--validate", "/dev/zero"],
    ["show", "/dev/zero"],
])
def test_a_device_is_no_input(tmp_path, monkeypatch, capsys, argv):
    """/dev/zero never ends: refused before it is read (it took 2.9 GB and a MemoryError)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "d.csv").write_text(H6 + ",x,y,z\n" + (ROW + ",0.1,0.2,0.3\n") * 12)
    refused([*argv, "--output", "out.txt"], tmp_path, capsys, "/dev/zero", "not a regular file")


@pytest.mark.parametrize("count", [["--min"], ["--count", "6"]])
def test_candidates_that_are_one_pose_are_refused(tmp_path, monkeypatch, capsys, count):
    """40 copies of one pose leave nothing to choose (--min raised a ValueError from sampling)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "same.csv").write_text(H6 + "\n" + (ROW + "\n") * 40)
    refused(["poses", "puma560", "--method", "position", "--candidates-file", "same.csv", *count, "--poses-out",
             "chosen.csv"], tmp_path, capsys, "same.csv", "all 40 candidates are the same pose")


def test_min_of_candidates_one_pose_can_serve(tmp_path, monkeypatch, capsys):
    """Candidates that differ only in the last joint, whose turn does not move the flange point:
    one pose reaches their rank, so --min chooses 1 (the kick of the local search took 2)."""
    monkeypatch.chdir(tmp_path)
    rows = [ROW if k % 2 else "0,0.1,0.2,0.3,0.4,0.9" for k in range(40)]
    (tmp_path / "c.csv").write_text(H6 + "\n" + "\n".join(rows) + "\n")
    code, out, err = run(["poses", "puma560", "--method", "position", "--candidates-file", "c.csv", "--min",
                          "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(out)["count"] == 1


def test_a_regular_file_with_too_many_rows_is_refused_before_it_is_parsed(tmp_path, monkeypatch):
    """The line-end scan (poses_file.check_row_count) refuses a regular file beyond the bound
    without parsing a row (the parser is replaced by one that fails if reached); at the bound,
    with trailing blank rows, or with a blank line inside (left to the parser, which names it),
    the file is parsed as before."""
    from kinident import InputError
    from kinident.io import poses_file, read_poses

    path = tmp_path / "rows.csv"
    path.write_text(H6 + "\n" + (ROW + "\n") * 1001, encoding="utf-8")

    def no_parse(*a, **k):
        raise AssertionError("parsed")

    with monkeypatch.context() as m:
        m.setattr(poses_file, "_read", no_parse)
        with pytest.raises(InputError, match=r"rows.csv: 1,001 rows of poses; this tool takes at most 1,000"):
            read_poses(str(path), 6, max_rows=1000)
    path.write_text(H6 + "\r\n" + (ROW + "\r\n") * 999 + ROW + "\r\n \r\n,,,,,\r\n\r\n", encoding="utf-8")
    assert read_poses(str(path), 6, max_rows=1000)[0].shape == (1000, 6)  # exactly the bound, blank rows after
    path.write_text(H6 + "\n" + ROW, encoding="utf-8")  # no line end after the last row
    assert read_poses(str(path), 6, max_rows=1)[0].shape == (1, 6)
    path.write_text(H6 + "\n" + (ROW + "\n") * 3 + "\n" + (ROW + "\n") * 3, encoding="utf-8")
    with pytest.raises(InputError, match=r"rows.csv: row 5: blank line between poses"):
        read_poses(str(path), 6, max_rows=5)
