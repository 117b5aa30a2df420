"""A user with only a URDF: simulate measurements, calibrate, and get the same URDF back with its
joint origins corrected. yourdfpy's own FK of the written file must reproduce the calibrated
chain's FK at the data's poses to 1e-9 m (the URDF carries the chain; the tracker frame and the
marker's offset on the flange are the measurement set-up, which it leaves as they were)."""
import dataclasses
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("yourdfpy")

import kinident  # noqa: E402
from kinident.cli import main  # noqa: E402
from kinident.io import read_chain, urdf_fk  # noqa: E402

URDF = Path(__file__).resolve().parent / "fixtures" / "ur5.urdf"
OPTIONS = {"base": "free", "tool": "free"}
ARGS = [str(URDF), "--tip", "marker", "--method", "position", "--base", "free", "--tool", "free"]


def _without_setup(robot, like):
    """`robot` with the base and tool frames of `like` (the URDF's own, not the fitted set-up)."""
    return dataclasses.replace(robot, base_xyz=like.base_xyz, base_rpy=like.base_rpy, tool_xyz=like.tool_xyz,
                               tool_rpy=like.tool_rpy)


def test_urdf_in_simulate_calibrate_urdf_out(tmp_path, capsys):
    data, truth, cal = tmp_path / "data.csv", tmp_path / "truth.urdf", tmp_path / "cal.urdf"
    assert main(["simulate", *ARGS, "--errors", "1mm,0.1deg", "--noise", "1nm", "--poses", "60", "--seed", "4",
                 "--output", str(data), "--truth", str(truth)]) == 0
    assert main(["calibrate", *ARGS, "--data", str(data), "--output-robot", str(cal)]) == 0
    capsys.readouterr()
    nominal = kinident.load_robot(str(URDF), tip="marker")
    result = kinident.calibrate(str(URDF), str(data), method="position", options=OPTIONS, tip="marker")
    Q = result.experiment.Q
    # The written file is the input URDF with new origins: the same joints, links and names.
    assert [j.name for j in read_chain(cal, "marker").moving] == [j.name for j in read_chain(URDF, "marker").moving]
    assert cal.read_text().count("<link ") == URDF.read_text().count("<link ")
    written = urdf_fk(cal, Q, "marker")
    own = kinident.fk(_without_setup(result.robot, nominal), Q)
    assert np.abs(written[:, :3, 3] - own[:, :3, 3]).max() < 1e-9
    assert np.abs(written[:, :3, :3] - own[:, :3, :3]).max() < 1e-9
    # Data of a perturbed robot with 1 nm of noise: the fit goes down to the noise.
    assert np.sqrt((result.after ** 2).mean()) < 1e-8 and np.sqrt((result.before ** 2).mean()) > 1e-4
    # simulate --truth wrote the true robot as the same URDF too.
    assert [j.name for j in read_chain(truth, "marker").moving] == [j.name for j in read_chain(URDF, "marker").moving]


def test_a_urdf_robot_is_written_back_as_a_urdf(tmp_path, capsys):
    data = tmp_path / "data.csv"
    assert main(["simulate", *ARGS, "--poses", "40", "--output", str(data)]) == 0
    assert main(["calibrate", *ARGS, "--data", str(data), "--output-robot", str(tmp_path / "cal.yaml")]) == 2
    err = capsys.readouterr().err
    assert "--output-robot" in err and ".urdf" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "cal.yaml").exists()
