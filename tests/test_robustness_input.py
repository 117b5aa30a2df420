"""Bad input of every class exits 2 with one stderr line naming the file, field, row or option,
never "internal error", never a Python warning (every warning is an error in this module), and
writes nothing. Spreadsheet CSVs are accepted as a spreadsheet writes them."""
from __future__ import annotations

import numpy as np
import pytest

from kinident import experiment
from kinident.cli import main
from cli_helpers import run

pytestmark = pytest.mark.filterwarnings("error")

H6 = "q1,q2,q3,q4,q5,q6"
ROWS = ["0,0.1,0.2,0.3,0.4,0.5", "0.5,-0.4,0.3,-0.2,0.1,0", "0.1,0.2,-0.3,0.4,-0.5,0.6", "0.2,-0.1,0.1,0,0.3,-0.2"]


def bad(argv, capsys, *needles, out_file=None):
    code, out, err = run(argv, capsys)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "error" in lines[0] and "internal error" not in lines[0] and "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    assert out == ""
    if out_file is not None:
        assert not out_file.exists()
    return lines[0]


def write(tmp_path, name, data):
    path = tmp_path / name
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return str(path)


# --- poses files ------------------------------------------------------------------------------

@pytest.mark.parametrize("name, data, needles", [
    ("latin1", (H6 + "\n" + ROWS[0] + "\n0,0,0,0,0,0 \xe9\n").encode("latin-1"), ["row 3", "not UTF-8", "0xe9"]),
    ("utf16", (H6 + "\n" + ROWS[0] + "\n").encode("utf-16"), ["not UTF-8"]),
    ("huge-field", H6 + "\n" + ROWS[0] + "\n" + "1" * 2_000_000 + ",0,0,0,0,0\n", ["row 3"]),
    ("long-number", H6 + "\n" + "1" * 100_000 + ",0,0,0,0,0\n", ["row 2", "finite"]),
    ("blank-line-between", H6 + "\n" + ROWS[0] + "\n\n" + ROWS[1] + "\n", ["row 3", "blank line"]),
    ("column-twice", "q1,q2,q3,q4,q5,q6,q1\n" + ROWS[0] + ",0\n", ["row 1", "'q1' is given twice"]),
    ("unknown-column", H6 + ",grup\n" + ROWS[0] + ",1\n", ["row 1", "'grup'"]),
    ("group-for-fixed-point", H6 + ",group\n" + ROWS[0] + ",0\n", ["row 1", "'group'"]),
    ("semicolons", "q1;q2;q3;q4;q5;q6\n0;0,1;0;0;0;0\n", ["row 1", "semicolon"]),
    ("value-in-unnamed-column", H6 + ",\n" + ROWS[0] + ",7\n", ["row 2", "without a name"]),
    ("only-header", H6 + "\n", ["no poses"]),
    ("empty", "", ["empty file"]),
    ("nan", H6 + "\n" + ROWS[0] + "\n0,0,nan,0,0,0\n", ["row 3", "finite"]),
    ("inf", H6 + "\n0,0,0,0,0,-inf\n", ["row 2", "finite"]),
    ("text", H6 + "\n0,0,x,0,0,0\n", ["row 2", "not a number"]),
    ("short-row", H6 + "\n0,0,0\n", ["row 2", "fields"]),
    ("1e308", H6 + "\n1e308,0,0,0,0,0\n", ["row 2", "joint limits"]),
])
def test_bad_poses_files(tmp_path, capsys, name, data, needles):
    path = write(tmp_path, f"{name}.csv", data)
    out = tmp_path / "report.md"
    method = "fixed-point" if name == "group-for-fixed-point" else "position"
    bad(["analyze", "puma560", "--method", method, "--poses-file", path, "--no-profile", "--output", str(out)], capsys,
        path, *needles, out_file=out)


def test_spreadsheet_csvs_are_accepted(tmp_path, capsys):
    plain = write(tmp_path, "plain.csv", H6 + "\n" + "\n".join(ROWS) + "\n")
    variants = {
        "bom": b"\xef\xbb\xbf" + (H6 + "\n" + "\n".join(ROWS) + "\n").encode(),
        "crlf-trailing-blank": (H6 + "\r\n" + "\r\n".join(ROWS) + "\r\n\r\n\r\n").encode(),
        "quoted-spaces": (H6 + "\n" + "\n".join(",".join(f'" {v} "' for v in r.split(",")) for r in ROWS) + "\n").encode(),
        "trailing-empty-column": (H6 + ",\n" + "\n".join(r + "," for r in ROWS) + "\n,,,,,,\n").encode(),
        "no-final-newline": (H6 + "\n" + "\n".join(ROWS)).encode(),
    }
    ref = experiment("puma560", "position", poses_file=plain)
    for name, data in variants.items():
        exp = experiment("puma560", "position", poses_file=write(tmp_path, f"{name}.csv", data))
        assert np.array_equal(exp.Q, ref.Q), name
    code, out, err = run(["analyze", "puma560", "--method", "position", "--poses-file",
                          str(tmp_path / "bom.csv"), "--no-profile", "--format", "json"], capsys)
    assert code == 0 and err == ""


# --- labels: group and rod ----------------------------------------------------------------------

def _contact_file(tmp_path, method, labels, options):
    """Valid poses of the method with the label columns replaced (written as given: 0.5 stays 0.5)."""
    exp = experiment("puma560", method, options, poses=8, seed=1)
    cols = {k: v for k, v in exp.file_columns().items() if k.startswith("q")}
    cols.update(labels(len(exp.Q)))
    lines = [",".join(cols)] + [",".join(repr(float(cols[c][k])) for c in cols) for k in range(len(exp.Q))]
    return write(tmp_path, "labels.csv", "\n".join(lines) + "\n")


@pytest.mark.parametrize("method, labels, needles", [
    ("multi-point", lambda n: {"group": np.r_[np.zeros(n - 1), 0.5]}, ["group 0.5"]),
    ("multi-point", lambda n: {"group": np.zeros(n)}, ["no pose touches point 2"]),
    ("multi-rod", lambda n: {"rod": np.full(n, 0.1)}, ["one length only"]),
    ("multi-rod", lambda n: {"rod": np.r_[np.full(n - 1, 0.1), 0.08]}, ["rod 0.08", "not one of the rods"]),
])
def test_ambiguous_labels(tmp_path, capsys, method, labels, needles):
    path = _contact_file(tmp_path, method, labels, {})
    bad(["analyze", "puma560", "--method", method, "--poses-file", path, "--no-profile"], capsys, *needles)


# --- options and arguments ------------------------------------------------------------------------

@pytest.mark.parametrize("argv, needles", [
    (["analyze", "puma560", "--seed", "-1"], ["--seed"]),
    (["analyze", "puma560", "--fix", "d6=0.1", "--fix", "D6=0.2"], ["given twice"]),
    (["analyze", "puma560", "--method", "fixed-point", "--point", "1e308,0,0"], ["--point", "within"]),
    (["analyze", "puma560", "--method", "fixed-point", "--rod", "-0.1"], ["--rod"]),
    (["analyze", "puma560", "--method", "fixed-point", "--rod", "1e308"], ["--rod"]),
    (["analyze", "puma560", "--fix", "d2=1e308"], ["--fix", "within"]),
    (["analyze", "puma560", "--method", "multi-point", "--points", ";".join(["0.5,0,0.3"] * 101)], ["--points", "100"]),
    (["analyze", "puma560", "--method", "plane", "--plane", "0,0,0,1"], ["--plane", "normal"]),
    (["analyze", "puma560", "--method", "multi-rod", "--rods", "0.1"], ["--rods"]),
    (["analyze", "puma560", "--poses", "20000000"], ["--poses", "10,000,000"]),
    (["analyze", "puma560", "--method", "fixed-point", "--point", "5,5,5"], ["--point", "out of reach", "try --point"]),
    (["analyze", "fourbar", "--method", "pose"], ["--method", "closed loop"]),
    (["analyze", "puma560", "--method", "pose", "--rod", "0.1"], ["--rod", "not used by the pose method"]),
    (["jacobian", "puma560", "--q", "1e308,0,0,0,0,0"], ["--q", "within"]),
    (["jacobian", "puma560", "--q", "0,0"], ["--q", "6"]),
    (["jacobian", "puma560", "--symbolic", "--q", "0,0,0,0,0,0"], ["--q"]),
    (["poses", "puma560", "--candidates", "100000000"], ["--candidates", "available"]),
    (["poses", "puma560", "--candidates", "0"], ["--candidates"]),
])
def test_bad_options(capsys, argv, needles):
    bad(argv, capsys, *needles)


def test_negative_numbers_are_option_values(capsys):
    code, out, err = run(["analyze", "puma560", "--method", "fixed-point", "--point", "-0.5,-0.4,0.3", "--no-profile",
                          "--format", "json"], capsys)
    assert code == 0, err
    code, out, err = run(["jacobian", "puma560", "--q", "-0.1,-0.2,0,0,0,0", "--format", "json"], capsys)
    assert code == 0, err


def test_fix_given_twice_with_the_same_value_is_fine(capsys):
    code, out, err = run(["analyze", "puma560", "--fix", "d3=0.0203", "--fix", "D3=0.0203", "--no-profile",
                          "--format", "json"], capsys)
    assert code == 0, err


def test_three_or_more_points_select_without_an_internal_error(tmp_path, capsys):
    pts = "0.6,-0.4,0.3;0.5,0.3,-0.2;0.4,0.4,0.4"
    out = tmp_path / "p.csv"
    code, text, err = run(["poses", "puma560", "--method", "multi-point", "--points", pts, "--candidates", "300",
                           "--count", "24", "--poses-out", str(out)], capsys)
    assert code == 0, err
    exp_points = [line for line in text.splitlines() if line.startswith("- settings")]
    assert exp_points
    # the poses file goes back in with the points the summary names (a point the chosen poses do
    # not touch is dropped, with a warning that gives the --points to use)
    used = pts
    if "touch no point" in err:
        used = err.split("--points '")[1].split("'")[0]
    code, _, err = run(["analyze", "puma560", "--method", "multi-point", "--points", used, "--poses-file", str(out),
                        "--no-profile", "--format", "json"], capsys)
    assert code == 0, err


def test_version_and_help(capsys):
    from kinident import __version__
    code, out, _ = run(["--version"], capsys)
    assert code == 0 and out.strip() == f"identify {__version__}"
    for cmd in ("robots", "show", "jacobian", "analyze", "poses"):
        code, out, _ = run([cmd, "--help"], capsys)
        assert code == 0 and "--output" in out and "the notes" not in out


def test_one_version_for_the_command_and_the_package_metadata():
    """The distribution's metadata reads kinident/version.py (pyproject: dynamic version), and
    `python -m kinident` is the console command."""
    import importlib.metadata
    import subprocess
    import sys
    from kinident import __version__
    assert importlib.metadata.version("kinident") == __version__
    out = subprocess.run([sys.executable, "-m", "kinident", "--version"], capture_output=True, text=True)
    assert out.returncode == 0 and out.stdout.strip() == f"identify {__version__}"


class _Terminal:
    """A stderr that says it is a terminal and keeps what is written."""

    encoding = "utf-8"

    def __init__(self) -> None:
        self.text = ""

    def isatty(self) -> bool:
        return True

    def write(self, s: str) -> int:
        self.text += s
        return len(s)

    def flush(self) -> None:
        pass


def test_progress_on_a_terminal_only(monkeypatch, capsys):
    from kinident.cli import progress as progress_module

    term = _Terminal()
    monkeypatch.setattr("sys.stderr", term)
    monkeypatch.setattr(progress_module, "INTERVAL", 0.0)
    code = main(["poses", "puma560", "--method", "fixed-point", "--candidates", "9000", "--count", "20",
                 "--poses-out", "/dev/null", "--output", "/dev/null"])
    assert code == 0
    shown = [s for s in term.text.split("\r") if s.strip("\x1b[K")]
    assert any("making poses" in s for s in shown)  # the IK of the candidates, in batches
    assert any("continuous design" in s for s in shown) and any("exchange" in s for s in shown)
    assert term.text.endswith("\r\x1b[K")  # the status line is cleared at the end
    monkeypatch.undo()
    code, _, err = run(["poses", "puma560", "--candidates", "200", "--count", "10", "--poses-out", "/dev/null",
                        "--output", "/dev/null"], capsys)
    assert code == 0 and "\r" not in err  # not a terminal: no progress


def test_memory_estimate_refuses_with_the_figures():
    from kinident.design.memory import available_memory, bytes_per_candidate, check_candidates_memory

    avail = available_memory()
    assert avail is None or avail > 0
    per = bytes_per_candidate(6, 24, 0)
    assert check_candidates_memory(1000, 6, 24, 0, "--candidates") == 1000 * per
    if avail is not None:
        with pytest.raises(Exception, match="candidates need about .* more than the .* available; at most about"):
            check_candidates_memory(int(avail // per) + 10, 6, 24, 0, "--candidates")
