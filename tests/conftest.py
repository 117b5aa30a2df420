"""Shared test setup: make the repository importable without installing it, and find the data
sets that no longer ship with the package."""
import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings

# Property tests draw the same examples on every run ("ci", the default), so that a landing
# does not depend on luck; HYPOTHESIS_PROFILE=explore draws new ones each run (and found the
# near-parallel boundary case in test_urdf_model.py). Tests that set their own settings keep them.
settings.register_profile("ci", derandomize=True, database=None)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

# The UR5 laser-tracker set (Jacobi 2025) lives beside the repository, not inside it:
# $IDENTIFY_DATA/ur5-lasertracker/ if set (as reports/generate.py and the README say), else
# ../shared/data/ur5-lasertracker/.
UR5_DATA_DIR = Path(os.environ.get("IDENTIFY_DATA", Path(__file__).resolve().parents[2] / "shared" / "data")) \
    / "ur5-lasertracker"


@pytest.fixture(scope="session")
def ur5_data_dir() -> Path:
    """The folder of the UR5 laser-tracker data; the test is skipped when it is absent."""
    if not UR5_DATA_DIR.is_dir():
        pytest.skip(f"UR5 laser-tracker data not found at {UR5_DATA_DIR}")
    return UR5_DATA_DIR
