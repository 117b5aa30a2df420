"""The UR5 laser-tracker data against our UR5 model (an independent real-world check). The data
no longer ships with the package: it is read from ../shared/data/ur5-lasertracker/ (the
`ur5_data_dir` fixture skips when it is absent)."""
import dataclasses

import numpy as np

from kinident import fk, load_robot
from kinident.io import ur5_lasertracker, ur5_lasertracker_file
from kinident.io.datasets import UR5_TOOL


def test_ur5_nominal_model_reproduces_the_data_sets_targets(ur5_data_dir):
    # NOTES.md: the targets are the nominal FK with the reflector at (0, 0, 31) mm on the flange.
    # Our UR5 (UR's published DH) reproduces them to < 0.1 mm; what is left is a constant
    # 0.09 mm offset along z (the data set's d1 is evidently ~0.09 mm larger), and after
    # removing that constant the largest difference is below 0.04 mm.
    robot = dataclasses.replace(load_robot("ur5"), tool_xyz=UR5_TOOL)
    for which, n in (("grid", 1000), ("random", 20)):
        d = ur5_lasertracker(ur5_lasertracker_file(ur5_data_dir, which))
        assert d["Q"].shape == (n, 6)
        err = fk(robot, d["Q"])[:, :3, 3] - d["target"]
        assert np.abs(err).max() < 1e-4
        assert np.abs(err - err.mean(axis=0)).max() < 4e-5


def test_ur5_measurements_differ_from_targets_by_millimetres(ur5_data_dir):
    d = ur5_lasertracker(ur5_lasertracker_file(ur5_data_dir, "grid"))
    rms = np.sqrt(((d["measured"] - d["target"]) ** 2).sum(axis=1).mean())
    assert 1e-4 < rms < 1e-2  # an uncalibrated arm: mm-level errors, as in NOTES.md
