"""The experiment file (--config), as a user meets it: real files in tmp_path, the CLI run
in-process. The file must give exactly what the same options on the command line give; the
command line overrides it; a bad file exits 2 with one line naming the file and the key, and
writes nothing."""
from __future__ import annotations

import json

import numpy as np
import pytest

import kinident
from kinident.cli import config as cfgmod
from kinident.io import poses_csv
from cli_helpers import run

pytestmark = pytest.mark.filterwarnings("error")

FIXED_POINT = """\
robot: puma560
method: fixed-point
options: {point: [0.6, -0.4, 0.3], rod: 0.1}
fix: {A1: 0.0}
poses: 12
seed: 3
no_profile: true
"""
FIXED_POINT_ARGS = ["puma560", "--method", "fixed-point", "--point", "0.6,-0.4,0.3", "--rod", "0.1", "--fix",
                    "A1=0.0", "--poses", "12", "--seed", "3", "--no-profile"]


def write(folder, name, text):
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return str(path)


def ok(argv, capsys):
    code, out, err = run(argv, capsys)
    assert code == 0, err
    return out


def bad(argv, capsys, *needles, out_file=None):
    code, out, err = run(argv, capsys)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "internal error" not in err and "Traceback" not in err
    for n in needles:
        assert n in lines[0], lines[0]
    if out_file is not None:
        assert not out_file.exists()
    return lines[0]


def test_the_file_gives_what_the_same_options_give(tmp_path, capsys):
    exp = write(tmp_path, "exp.yaml", FIXED_POINT)
    assert ok(["analyze", "--config", exp], capsys) == ok(["analyze", *FIXED_POINT_ARGS], capsys)


def test_flat_keys_and_spellings_are_the_option_names(tmp_path, capsys):
    # the same file without groups, with the command line's hyphens and a symbol in fix
    flat = write(tmp_path, "flat.yaml", "robot: {name: Puma560}\nmethod: fixed-point\npoint: 0.6,-0.4,0.3\n"
                 "rod: 0.1\nfix: [A1=0.0]\nposes: 12\nseed: 3\nno-profile: true\n")
    assert ok(["analyze", "--config", flat], capsys) == ok(["analyze", *FIXED_POINT_ARGS], capsys)


def test_the_command_line_overrides_the_file(tmp_path, capsys):
    exp = write(tmp_path, "exp.yaml", FIXED_POINT)
    over = json.loads(ok(["analyze", "--config", exp, "--poses", "14", "--seed", "4", "--format", "json"], capsys))
    direct = json.loads(ok(["analyze", *FIXED_POINT_ARGS, "--poses", "14", "--seed", "4", "--format", "json"], capsys))
    assert over == direct and over["poses"] == 14
    # a method on the command line replaces the file's; the file's options then go with it
    line = bad(["analyze", "--config", exp, "--method", "pose"], capsys, "exp.yaml: options.", "the pose method")
    assert "--point" not in line and "--rod" not in line


def test_an_exclusive_option_on_the_command_line_drops_the_files_other(tmp_path, capsys):
    poses = tmp_path / "poses.csv"
    exp0 = kinident.experiment("puma560", "fixed-point", {"rod": 0.1}, poses=12, seed=5)
    poses.write_text(poses_csv(exp0.file_columns()))
    exp = write(tmp_path, "exp.yaml", FIXED_POINT.replace("poses: 12", "poses_file: poses.csv"))
    from_file = json.loads(ok(["analyze", "--config", exp, "--format", "json"], capsys))
    assert from_file["poses_source"].endswith("poses.csv")
    counted = json.loads(ok(["analyze", "--config", exp, "--poses", "13", "--format", "json"], capsys))
    assert counted["poses"] == 13  # --poses on the command line, the file's poses_file dropped


def test_paths_are_relative_to_the_files_folder(tmp_path, capsys, monkeypatch):
    exp0 = kinident.experiment("puma560", "fixed-point", {"rod": 0.1}, poses=12, seed=5)
    write(tmp_path, "setup/poses/p.csv", poses_csv(exp0.file_columns()))
    write(tmp_path, "setup/robots/arm.yaml", (kinident.io.robot_file.MODELS_DIR / "puma560.yaml").read_text())
    exp = write(tmp_path, "setup/exp.yaml", "robot: robots/arm.yaml\nmethod: fixed-point\noptions: {rod: 0.1}\n"
                "poses_file: poses/p.csv\nno_profile: true\n")
    monkeypatch.chdir(tmp_path)
    report = json.loads(ok(["analyze", "--config", exp, "--format", "json"], capsys))
    direct = json.loads(ok(["analyze", "setup/robots/arm.yaml", "--method", "fixed-point", "--rod", "0.1",
                            "--poses-file", "setup/poses/p.csv", "--no-profile", "--format", "json"], capsys))
    assert report["parameters"] == direct["parameters"] and report["poses"] == 12


def test_one_file_serves_every_command_each_taking_its_keys(tmp_path, capsys):
    # simulate's errors and noise, calibrate's data and holdout, poses' count and candidates
    exp = write(tmp_path, "exp.yaml", "robot: puma560\nmethod: position\noptions: {base: free}\nposes: 30\nseed: 2\n"
                "errors: 1mm,0.1deg\nnoise: 20um\ndata: data.csv\nholdout: 0.3\ncount: 20\ncandidates: 200\n"
                "no_profile: true\n")
    ok(["analyze", "--config", exp, "--output", str(tmp_path / "a.md")], capsys)
    ok(["poses", "--config", exp, "--poses-out", str(tmp_path / "chosen.csv")], capsys)
    assert len((tmp_path / "chosen.csv").read_text().splitlines()) == 21
    ok(["simulate", "--config", exp, "--output", str(tmp_path / "data.csv")], capsys)
    cal = json.loads(ok(["calibrate", "--config", exp, "--format", "json"], capsys))
    assert cal["poses"] == 21 and cal["validation"]["poses"] == 9  # 30 simulated, 0.3 held out
    # the simulated noise (20 µm) comes back from the residual, to the spread of 63 rows' estimate
    assert cal["noise_estimate"]["length"] == pytest.approx(20e-6, rel=0.35)


def test_output_may_not_overwrite_the_experiment_file(tmp_path, capsys):
    exp = write(tmp_path, "exp.yaml", FIXED_POINT)
    before = (tmp_path / "exp.yaml").read_bytes()
    bad(["analyze", "--config", exp, "--output", exp], capsys, "--output")
    assert (tmp_path / "exp.yaml").read_bytes() == before


def test_the_python_api_reads_the_same_setup(tmp_path):
    exp = write(tmp_path, "exp.yaml", FIXED_POINT + "noise: 20um\nholdout: 0.25\n")
    cfg = kinident.load_config(exp)
    assert cfg.setup.robot == "puma560" and cfg.setup.method == "fixed-point"
    assert cfg.setup.options == {"point": "0.6,-0.4,0.3", "rod": "0.1"} and cfg.setup.fix == ("A1=0.0",)
    assert cfg.settings == {"no_profile": True, "holdout": 0.25}
    assert cfg.setup.noise == "20um"  # the noise is the experiment's (so is the prior, `errors:`)
    e = cfg.setup.experiment()
    direct = kinident.experiment("puma560", "fixed-point", {"point": (0.6, -0.4, 0.3), "rod": 0.1},
                                 fix={"A1": 0.0}, poses=12, seed=3)
    assert np.array_equal(e.Q, direct.Q) and e.names == direct.names
    with pytest.raises(TypeError):
        cfgmod.ExperimentSetup("puma560")  # keyword-only


def test_a_new_option_is_a_key_with_no_further_change(tmp_path, monkeypatch):
    # One source of truth: an option added to a command's parser is a key of the file at once.
    build = kinident.cli.build_parser

    def with_prior():
        parser = build()
        calibrate = cfgmod._commands(parser)["calibrate"]
        calibrate.add_argument("--prior-weight", type=float, metavar="W")
        return parser

    monkeypatch.setattr(kinident.cli, "build_parser", with_prior)
    exp = write(tmp_path, "exp.yaml", "robot: puma560\nprior-weight: 2\n")
    assert kinident.load_config(exp, "calibrate").values["prior_weight"] == 2.0
    assert "prior_weight" not in kinident.load_config(exp, "analyze").values
    with pytest.raises(kinident.InputError, match="exp.yaml: prior-weight: invalid float value"):
        kinident.load_config(write(tmp_path, "exp.yaml", "robot: puma560\nprior-weight: heavy\n"))


def test_robot_names_are_case_insensitive(tmp_path, capsys):
    a = ok(["analyze", "UR10", "--method", "pose", "--poses", "8", "--no-profile"], capsys)
    assert a == ok(["analyze", "ur10", "--method", "pose", "--poses", "8", "--no-profile"], capsys)
    exp = write(tmp_path, "exp.yaml", "robot: Ur10\nmethod: pose\nposes: 8\nno_profile: true\n")
    assert ok(["analyze", "--config", exp], capsys) == a
    assert kinident.load_robot("PUMA560").name == "puma560"


def test_a_urdf_robot_group(tmp_path, capsys):
    pytest.importorskip("yourdfpy")
    from pathlib import Path
    urdf = Path(__file__).parent / "fixtures" / "ur5.urdf"
    exp = write(tmp_path, "exp.yaml", f"robot: {{urdf: {urdf}, tip: marker}}\nmethod: position\n"
                "options: {base: free, tool: free}\nposes: 40\nno_profile: true\n")
    args = [str(urdf), "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free", "--poses", "40",
            "--no-profile"]
    assert ok(["analyze", "--config", exp], capsys) == ok(["analyze", *args], capsys)
    # a ROBOT on the command line replaces the file's whole robot, its tip included
    assert "# ur5: position" in ok(["analyze", "--config", exp, "ur5"], capsys)


BASE = "robot: puma560\nmethod: fixed-point\n"
BAD_CONFIGS = [  # (case, file text, needles of the one stderr line)
    ("unknown key", BASE + "holdot: 0.3\n", ["exp.yaml: holdot", "unknown key", "did you mean holdout"]),
    ("unknown group key", BASE + "robot_: x\n", ["exp.yaml: robot_", "did you mean robot"]),
    ("unknown key in a group", "robot: {nmae: puma560}\n", ["exp.yaml: robot.nmae", "did you mean name"]),
    ("option in the robot group", "robot: {name: puma560, method: pose}\n", ["exp.yaml: robot.method", "its own"]),
    ("unknown option", BASE + "options: {pont: [0.6, -0.4, 0.3]}\n", ["exp.yaml: options.pont", "did you mean point"]),
    ("an output key", BASE + "output: report.md\n", ["exp.yaml: output", "--output on the command line"]),
    ("key twice in YAML", BASE + "poses: 12\nposes: 13\n", ["exp.yaml: line 4", "given twice"]),
    ("key twice, grouped and flat", BASE + "rod: 0.1\noptions: {rod: 0.2}\n", ["exp.yaml: options.rod",
                                                                               "given twice (also as rod)"]),
    ("not an int", BASE + "poses: many\n", ["exp.yaml: poses", "invalid int value"]),
    ("a float seed", BASE + "seed: 1.5\n", ["exp.yaml: seed", "invalid int value"]),
    ("a bad choice", "robot: puma560\nmethod: fixed-pont\n", ["exp.yaml: method", "invalid choice"]),
    ("a flag not a bool", BASE + "gains: 1\n", ["exp.yaml: gains", "true or false"]),
    ("a mapping as a value", BASE + "seed: {a: 1}\n", ["exp.yaml: seed", "expected a value"]),
    ("no value", BASE + "seed:\n", ["exp.yaml: seed", "no value"]),
    ("both of an exclusive pair", BASE + "poses: 12\nposes_file: p.csv\n", ["exp.yaml: poses_file",
                                                                             "poses and poses_file"]),
    ("empty file", "", ["exp.yaml", "empty experiment file"]),
    ("a list, not a mapping", "- robot\n", ["exp.yaml", "expected a mapping"]),
    ("invalid YAML", BASE + "options: {point: [1, 2\n", ["exp.yaml: line", "invalid YAML"]),
    ("a key that is not a name", BASE + "1: 2\n", ["exp.yaml", "keys are option names"]),
    ("unknown robot", "robot: puma56\n", ["exp.yaml: robot", "unknown robot", "did you mean puma560"]),
    ("two robots", "robot: {name: ur5, file: x.yaml}\n", ["exp.yaml: robot", "one of name, file, urdf"]),
    ("a urdf that is not", "robot: {urdf: arm.yaml}\n", ["exp.yaml: robot.urdf", ".urdf"]),
    ("options not a mapping", BASE + "options: rod\n", ["exp.yaml: options", "mapping"]),
    ("bad option value", BASE + "options: {rod: -1}\n", ["exp.yaml: options.rod", "length"]),
    ("an option the method lacks", BASE + "options: {base: free}\n", ["exp.yaml: options.base", "fixed-point"]),
    ("an unknown fixed parameter", BASE + "fix: {D9: 0.1}\n", ["exp.yaml: fix D9=0.1", "unknown parameter"]),
    ("a missing robot file", "robot: arms/none.yaml\n", ["exp.yaml: robot", "none.yaml", "no such file"]),
    ("a missing poses file", BASE + "poses_file: none.csv\n", ["exp.yaml: poses_file", "none.csv", "cannot read"]),
    ("no robot anywhere", "method: pose\n", ["ROBOT", "required"]),
    ("not UTF-8", b"robot: puma560\nmethod: pose # \xe9\n", ["exp.yaml", "not UTF-8"]),
    ("aliases nested to blow up", BASE + "options: {points: [&c [&b [&a [1, 1, 1], *a, *a, *a], *b, *b], *c, *c]}\n",
     ["exp.yaml: options.points", "list of such lists"]),
    ("lists nested too deep", BASE + "options: {points: [[[0.6, -0.4, 0.3]]]}\n", ["exp.yaml: options.points",
                                                                                 "list of such lists"]),
]


@pytest.mark.parametrize("case, text, needles", BAD_CONFIGS, ids=[c[0] for c in BAD_CONFIGS])
def test_a_bad_file_exits_2_naming_the_file_and_the_key(case, text, needles, tmp_path, capsys):
    path = tmp_path / "exp.yaml"
    path.write_bytes(text if isinstance(text, bytes) else text.encode())
    out = tmp_path / "report.md"
    bad(["analyze", "--config", str(path), "--output", str(out)], capsys, *needles, out_file=out)


def test_a_file_too_large_is_refused_before_it_is_parsed(tmp_path, capsys):
    path = tmp_path / "exp.yaml"
    with open(path, "wb") as fh:
        fh.write(b"robot: puma560\n")
        fh.truncate(kinident.io.robot_file.MAX_ROBOT_FILE_BYTES + 1)
    bad(["analyze", "--config", str(path)], capsys, "exp.yaml", "no experiment file")


def test_bad_keys_of_other_commands_are_refused_by_every_command(tmp_path, capsys):
    # holdout is calibrate's; analyze does not use it, but the file is still wrong
    path = write(tmp_path, "exp.yaml", BASE + "holdout: a third\n")
    for command in ("analyze", "poses", "calibrate", "simulate"):
        bad([command, "--config", path], capsys, "exp.yaml: holdout", "invalid float value")


def test_calibrate_needs_data_from_the_file_or_the_command_line(tmp_path, capsys):
    path = write(tmp_path, "exp.yaml", "robot: puma560\nmethod: position\n")
    bad(["calibrate", "--config", path], capsys, "--data", "required")
