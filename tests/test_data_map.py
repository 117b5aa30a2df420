"""Any data CSV, mapped by name in the experiment file: the joint columns by name, measured
values as sums or differences of columns, units per group. A mapped file must give exactly
what the same data written in the standard columns (q1..qn, x, y, z in SI) gives."""
from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import kinident
from kinident.io import DataSpec, read_data
from kinident.io.data_map import parse_expression
from cli_helpers import run

pytestmark = pytest.mark.filterwarnings("error")


@pytest.mark.parametrize("text, terms", [
    ("x", ((1, "x"),)),
    ("x_t + x_dif", ((1, "x_t"), (1, "x_dif"))),
    ("  -z_raw ", ((-1, "z_raw"),)),
    ("a \u2212 b + c", ((1, "a"), (-1, "b"), (1, "c"))),  # the minus sign as typeset
    ('"x-dif" - y', ((1, "x-dif"), (-1, "y"))),
    ("Joint 1 + Joint 2", ((1, "Joint 1"), (1, "Joint 2"))),  # spaces inside a name are the name's
    ("+a", ((1, "a"),)),
])
def test_expressions(text, terms):
    assert parse_expression(text, "k") == terms


@pytest.mark.parametrize("text, needle", [
    ("", "expected a column name"), ("x +", "after the last sign"), ("a + + b", "two signs"),
    ("--a", "two signs"), ('"a" b', "expected + or -"), ('"a', "unclosed quote"), ('a + ""', "empty column"),
    ("a + a", "twice"), (" + ".join(f"c{k}" for k in range(33)), "more than 32"), (3, "expected a column name"),
    ("__import__('os')", None),  # a name like any other: looked up in the header, never evaluated
])
def test_bad_expressions(text, needle):
    if needle is None:
        assert parse_expression(text, "k") == ((1, "__import__('os')"),)
        return
    with pytest.raises(kinident.InputError, match=re.escape(needle)) as exc:
        parse_expression(text, "exp.yaml: data.position.x")
    assert exc.value.where == "exp.yaml: data.position.x"


@pytest.fixture(scope="module")
def position_data(tmp_path_factory):
    """A simulated position data set in the standard columns, and the same numbers as an
    instrument writes them: joints in degrees under their own names, the point in mm as a
    target plus a difference, a timestamp, other column order."""
    folder = tmp_path_factory.mktemp("mapped")
    exp = kinident.experiment("puma560", "position", {"base": "free"}, poses=40, seed=4)
    rng = np.random.default_rng(7)
    xyz = exp.simulate().xyz + rng.normal(0, 2e-5, (40, 3)) + [1e-3, -2e-3, 0.5e-3]
    cols = {**exp.file_columns(), "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2]}
    (folder / "plain.csv").write_text(kinident.io.data_csv(cols))
    target = np.round(xyz * 1e3, 1)  # mm, as commanded
    dif = xyz * 1e3 - target
    lines = ["time,z_cmd,dz,x_cmd,dx,y_cmd,dy," + ",".join(f"Joint {k + 1}" for k in range(6))]
    for r in range(40):
        vals = [f"{r * 0.5}", *(repr(float(v)) for c in (2, 0, 1) for v in (target[r, c], dif[r, c])),
                *(repr(math.degrees(float(q))) for q in exp.Q[r])]
        lines.append(",".join(vals))
    (folder / "tracker.csv").write_text("\n".join(lines) + "\n")
    return folder, exp


MAPPING = {"joints": [f"Joint {k + 1}" for k in range(6)], "position": ["x_cmd + dx", "y_cmd + dy", "z_cmd + dz"],
           "units": {"joints": "deg", "position": "mm"}}


def test_a_mapped_file_reads_as_the_standard_one(position_data):
    folder, exp = position_data
    Q0, c0, s0 = read_data(folder / "plain.csv", 6, measured=("x", "y", "z"), revolute=tuple(range(6)))
    spec = DataSpec(file=folder / "tracker.csv", **MAPPING)
    Q1, c1, s1 = read_data(spec, 6, measured=("x", "y", "z"), revolute=tuple(range(6)))
    # degrees written with repr and converted back: a few ulps; mm sums: rounding of the sum
    np.testing.assert_allclose(Q1, Q0, rtol=1e-14, atol=1e-15)
    for c in "xyz":
        np.testing.assert_allclose(c1[c], c0[c], rtol=1e-13)
    assert s0 == [] and s1 == ["time"]
    # an empty mapping is the standard reader
    Q2, c2, s2 = read_data(DataSpec(file=folder / "plain.csv"), 6, measured=("x", "y", "z"), revolute=tuple(range(6)))
    assert np.array_equal(Q2, Q0) and all(np.array_equal(c2[c], c0[c]) for c in "xyz") and s2 == s0


def _yaml_list(items):
    return "[" + ", ".join(f'"{i}"' for i in items) + "]"


def _config(folder, name="exp.yaml", data="tracker.csv", extra=""):
    text = ("robot: puma560\nmethod: position\noptions: {base: free}\ndata:\n"
            f"  file: {data}\n  joints: {_yaml_list(MAPPING['joints'])}\n"
            f"  position: {_yaml_list(MAPPING['position'])}\n  units: {{joints: deg, position: mm}}\n" + extra)
    path = folder / name
    path.write_text(text)
    return str(path)


def test_calibrate_from_the_mapped_file_equals_the_standard_file(position_data, capsys):
    folder, exp = position_data
    code, out, err = run(["calibrate", "--config", _config(folder), "--format", "json"], capsys)
    assert code == 0, err
    mapped = json.loads(out)
    code, out, err = run(["calibrate", "puma560", "--method", "position", "--base", "free", "--data",
                          str(folder / "plain.csv"), "--format", "json"], capsys)
    plain = json.loads(out)
    assert [p["name"] for p in mapped["parameters"]] == [p["name"] for p in plain["parameters"]]
    estimated = [(a, b) for a, b in zip(mapped["parameters"], plain["parameters"]) if b["estimated"]]
    assert len(estimated) >= 15  # PUMA position, base free: 18 estimated
    for a, b in estimated:  # the same estimate to a millionth of its own σ (the inputs differ by ulps)
        assert abs(a["estimate"] - b["estimate"]) < 1e-6 * b["sigma"], a["name"]
    assert any("time not used" in n for n in mapped["notes"])


def test_the_command_lines_data_file_is_read_with_the_files_mapping(position_data, tmp_path, capsys):
    folder, _ = position_data
    exp = _config(tmp_path, data="not-here.csv")  # the file's own data path does not exist
    code, out, err = run(["calibrate", "--config", exp, "--data", str(folder / "tracker.csv"),
                          "--validate", str(folder / "tracker.csv"), "--format", "json"], capsys)
    assert code == 2 and "is the --data file" in err  # the validate file got the mapping too, and is the same file
    copy = tmp_path / "second.csv"
    copy.write_bytes((folder / "tracker.csv").read_bytes())
    code, out, err = run(["calibrate", "--config", exp, "--data", str(folder / "tracker.csv"),
                          "--validate", str(copy), "--format", "json"], capsys)
    assert code == 0, err
    assert json.loads(out)["validation"]["poses"] == 40


def test_angles_on_the_command_line_override_the_mappings_joint_unit(position_data, tmp_path, capsys):
    folder, _ = position_data
    code, out, err = run(["calibrate", "--config", _config(folder, "deg.yaml"), "--angles", "rad"], capsys)
    assert code == 2 and "look like degrees" in err and "--angles deg" in err


def test_pose_group_and_rod_columns(tmp_path, capsys):
    # pose: orientation columns under other names, scalar first in the file
    exp = kinident.experiment("puma560", "pose", poses=20, seed=2)
    from kinident.estimation.data import data_columns
    cols = data_columns(exp, exp.simulate())
    lines = ["W,X,Y,Z,px,py,pz," + ",".join(f"j{k}" for k in range(1, 7))]
    for r in range(20):
        lines.append(",".join(repr(float(v)) for v in (cols["qw"][r], cols["qx"][r], cols["qy"][r], cols["qz"][r],
                                                       cols["x"][r] * 1e3, cols["y"][r] * 1e3, cols["z"][r] * 1e3,
                                                       *exp.Q[r])))
    (tmp_path / "pose.csv").write_text("\n".join(lines) + "\n")
    spec = DataSpec(file=tmp_path / "pose.csv", joints=[f"j{k}" for k in range(1, 7)], position=["px", "py", "pz"],
                    orientation={"qx": "X", "qy": "Y", "qz": "Z", "qw": "W"}, units={"position": "mm"})
    cal = kinident.calibrate("puma560", spec, method="pose")
    assert np.sqrt(np.mean(cal.after ** 2)) < 1e-9  # noise-free data of the nominal robot: nothing to fix
    # multi-rod: the rod column in mm under its own name
    exp = kinident.experiment("puma560", "multi-rod", {"rods": "0.1,0.07"}, poses=24, seed=2)
    rod = exp.file_columns()["rod"]  # what a standard data file holds, in metres
    (tmp_path / "rods.csv").write_text("rod_mm," + ",".join(f"q{k}" for k in range(1, 7)) + "\n" + "".join(
        f"{float(rod[r]) * 1e3!r}," + ",".join(repr(float(q)) for q in exp.Q[r]) + "\n" for r in range(24)))
    Q, cols, _ = read_data(DataSpec(file=tmp_path / "rods.csv", rod="rod_mm", units={"rod": "mm"}), 6,
                           labels=("rod",))
    assert set(np.round(cols["rod"], 12)) == {0.1, 0.07}
    np.testing.assert_allclose(cols["rod"], rod, rtol=1e-15)
    np.testing.assert_array_equal(Q, exp.Q)


BAD_MAPPINGS = [  # (case, the data: mapping's YAML lines, needles)
    ("a joint column not in the file", "  joints: [J1, J2, J3, J4, J5, J6]\n",
     ["exp.yaml: data.joints", "'J1' is not in", "tracker.csv"]),
    ("a misspelt measured column", '  joints: ["Joint 1", "Joint 2", "Joint 3", "Joint 4", "Joint 5", "Joint 6"]\n'
     "  position: [x_cmd + dx, y_cmd + dy, z_cmd + dzz]\n", ["exp.yaml: data.position.z", "'dzz'", "did you mean 'dz'"]),
    ("too few joints", '  joints: ["Joint 1", "Joint 2"]\n', ["exp.yaml: data.joints", "2 columns for a 6-joint"]),
    ("a joint twice", '  joints: ["Joint 1", "Joint 1"]\n', ["exp.yaml: data.joints", "given twice"]),
    ("joints not a list", "  joints: Joint 1\n", ["exp.yaml: data.joints", "list of column names"]),
    ("two coordinates", "  position: [x_cmd, y_cmd]\n", ["exp.yaml: data.position", "expected 3 columns"]),
    ("a coordinate that is none", "  position: {x: x_cmd, w: dx}\n", ["exp.yaml: data.position", "'w'"]),
    ("a bad expression", "  position: [x_cmd +, y_cmd, z_cmd]\n", ["exp.yaml: data.position.x", "after the last sign"]),
    ("an unknown unit", "  units: {position: inch}\n", ["exp.yaml: data.units.position", "m or mm"]),
    ("an unknown unit group", "  units: {lengths: mm}\n", ["exp.yaml: data.units", "lengths"]),
    ("units not a mapping", "  units: mm\n", ["exp.yaml: data.units", "mapping"]),
    ("a column the method does not read", "  orientation: [a, b, c, d]\n",
     ["exp.yaml: data.orientation.qx", "does not read qx"]),
    ("an unknown mapping key", "  posiiton: [a, b, c]\n", ["exp.yaml: data.posiiton", "did you mean position"]),
    ("no file anywhere", None, ["--data", "required"]),
]


@pytest.mark.parametrize("case, lines, needles", BAD_MAPPINGS, ids=[c[0] for c in BAD_MAPPINGS])
def test_a_bad_mapping_exits_2_naming_the_file_the_key_and_the_column(case, lines, needles, position_data, tmp_path,
                                                                      capsys):
    folder, _ = position_data
    text = "robot: puma560\nmethod: position\noptions: {base: free}\ndata:\n"
    if lines is None:  # a mapping, but no file: the command line must give it
        text += '  joints: ["Joint 1"]\n'
    else:
        text += f"  file: {folder / 'tracker.csv'}\n" + lines + ("" if "units:" in lines else "  units: {joints: deg}\n")
    (tmp_path / "exp.yaml").write_text(text)
    out = tmp_path / "report.md"
    code, stdout, err = run(["calibrate", "--config", str(tmp_path / "exp.yaml"), "--output", str(out)], capsys)
    assert code == 2, err
    lines_err = err.strip().splitlines()
    assert len(lines_err) == 1 and "internal error" not in err, err
    for n in needles:
        assert n in lines_err[0], lines_err[0]
    assert not out.exists()


def test_bad_rows_name_the_csv_file_the_row_and_the_instruments_column(position_data, tmp_path, capsys):
    folder, _ = position_data
    rows = (folder / "tracker.csv").read_text().splitlines()
    cells = rows[3].split(",")
    cells[4] = "n/a"  # dx of the third pose
    rows[3] = ",".join(cells)
    (tmp_path / "tracker.csv").write_text("\n".join(rows) + "\n")
    code, _, err = run(["calibrate", "--config", _config(tmp_path)], capsys)
    assert code == 2 and "tracker.csv: row 4: not a number ('n/a') in column dx" in err


def test_degrees_read_as_radians_are_named_and_the_option_suggested(tmp_path, capsys):
    exp = kinident.experiment("ur5", "position", poses=20, seed=1)
    cols = {**{f"q{k + 1}": np.degrees(exp.Q[:, k]) for k in range(6)},
            **dict(zip("xyz", exp.simulate().xyz.T))}
    (tmp_path / "deg.csv").write_text(kinident.io.data_csv(cols))
    code, _, err = run(["calibrate", "ur5", "--method", "position", "--data", str(tmp_path / "deg.csv")], capsys)
    assert code == 2 and "look like degrees" in err and "--angles deg" in err and "units: {joints: deg}" in err
    code, _, err = run(["calibrate", "ur5", "--method", "position", "--data", str(tmp_path / "deg.csv"),
                        "--angles", "deg"], capsys)
    assert code == 0, err
    # values no unit explains (beyond ±360 as degrees too) get no such guess
    cols["q2"] = cols["q2"] * 0 + 400.0
    (tmp_path / "wild.csv").write_text(kinident.io.data_csv(cols))
    code, _, err = run(["calibrate", "ur5", "--method", "position", "--data", str(tmp_path / "wild.csv")], capsys)
    assert code == 2 and "joint limits" in err and "look like degrees" not in err


def test_validate_inherits_the_data_mapping_and_replaces_what_it_names(position_data, tmp_path, capsys):
    folder, _ = position_data
    text = (folder / "tracker.csv").read_text()
    head, rest = text.split("\n", 1)
    (tmp_path / "other.csv").write_text(head.replace("Joint ", "J") + "\n" + rest)  # its own joint names
    extra = "validate:\n  file: other.csv\n  joints: [J1, J2, J3, J4, J5, J6]\n"
    exp = _config(tmp_path, data=str(folder / "tracker.csv"), extra=extra)
    code, out, err = run(["calibrate", "--config", exp, "--format", "json"], capsys)
    assert code == 0, err
    held = json.loads(out)["validation"]
    assert held["poses"] == 40 and held["rms_after"] < 1e-4  # the position and the units (mm, deg) inherited
