#!/usr/bin/env python3
"""Regenerate the committed example reports: `python reports/generate.py` (from anywhere).

`tests/test_reports.py` runs the same list into a temporary folder and fails if a committed
report differs, so a change in the analysis cannot leave these stale. Reports made from real
measurement data read it from `../shared/data` (or $IDENTIFY_DATA); without it they are left
out, and the test skips them.
"""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
FIXTURES = HERE.parent / "tests" / "fixtures"
# The 27-parameter case: a UR5 (joints 2-4 parallel) measured by position only, tracker frame and
# marker offset unknown, the marker off the last axis; from the URDF (placements) and from Hayati.
UR5_27 = ["--method", "position", "--base", "free", "--tool", "free"]
UR5_URDF = [str(FIXTURES / "ur5.urdf"), "--tip", "marker"]

# file name -> command-line arguments of `identify analyze`
REPORTS = {
    "puma560-fixed-point.md": ["puma560", "--method", "fixed-point"],
    "puma560-multi-point.md": ["puma560", "--method", "multi-point"],
    "puma560-multi-point-few-poses.md": ["puma560", "--method", "multi-point", "--poses", "6"],
    "puma560-multi-rod.md": ["puma560", "--method", "multi-rod"],
    "puma560-closed-loop.md": ["puma560", "--method", "closed-loop"],
    "puma560-closed-loop-no-handle.md": ["puma560", "--method", "closed-loop", "--handle", "0"],
    "puma560-position.md": ["puma560", "--method", "position", "--rod", "0.1"],
    "puma560-pose.md": ["puma560", "--method", "pose"],
    "ur5-position.md": ["ur5", "--method", "position", "--rod", "0.1"],
    "ur5-position-hayati.md": ["ur5", "--method", "position", "--rod", "0.1", "--convention", "hayati"],
    "fourbar-closed-loop.md": ["fourbar", "--method", "closed-loop"],
    "ur5-urdf-position-27.md": [*UR5_URDF, *UR5_27],
    "ur5-hayati-position-27.md": [str(FIXTURES / "ur5-marker-hayati.yaml"), *UR5_27],
}

# The worked examples (docs/examples/*.md): `identify analyze --config` of each experiment file.
EXAMPLES = HERE.parent / "docs" / "examples"
REPORTS.update({f"example-{p.stem}.md": ["--config", str(p)] for p in sorted(EXAMPLES.glob("*.yaml"))})

# Samples of the plots and of the HTML page (written by `python reports/generate.py`, not
# compared by the test: PNG bytes depend on the matplotlib and FreeType builds).
SAMPLES = {
    "ur5-urdf-position-27.html": ["analyze", *UR5_URDF, *UR5_27, "--sweep", "4,8,12,16,24,32", "--format", "html",
                                  "--plots", "plots"],
    "ur5-urdf-position-27-poses.md": ["poses", *UR5_URDF, *UR5_27, "--count", "32", "--plots", "plots"],
    # calibration from simulated data ("data.csv": `identify simulate` of SIMULATED, in a
    # temporary folder), and a Monte Carlo run of simulate → calibrate
    "puma560-position-calibration.md": ["calibrate", "puma560", "--method", "position", "--data", "data.csv",
                                        "--holdout", "0.3", "--plots", "plots"],
    "puma560-position-calibration.html": ["calibrate", "puma560", "--method", "position", "--data", "data.csv",
                                          "--holdout", "0.3", "--format", "html"],
    "puma560-position-monte-carlo.md": ["simulate", "puma560", "--method", "position", "--monte-carlo", "50",
                                        "--plots", "plots"],
}
SIMULATED = ["puma560", "--method", "position", "--poses", "60", "--seed", "3"]  # 1 mm / 0.1° errors, 20 µm noise

# Reports on real poses: name -> (data set file inside the data folder, analyze arguments). The
# 1,000 grid poses of the UR5 laser-tracker set, with the tracker's frame (base) and the
# reflector's position on the flange (tool) free, as the set's notes ask.
DATA_REPORTS = {
    "ur5-lasertracker-grid.md": ("ur5-lasertracker/3D_UR5_uncalibrated_grid_cleaned.csv",
                                 ["ur5", "--method", "position", "--base", "free", "--tool", "free"]),
}


def data_folder() -> Path:
    """Where the shared measurement data lives: $IDENTIFY_DATA, else ../shared/data."""
    return Path(os.environ.get("IDENTIFY_DATA", HERE.parent.parent / "shared" / "data"))


def generate(folder: Path) -> list[Path]:
    """Write every report into `folder`; return their paths (data reports only where the data is)."""
    from kinident.cli import main
    from kinident.io import poses_csv, ur5_lasertracker

    out = []
    for name, args in REPORTS.items():
        out.append(_run(main, folder / name, args))
    for name, (data_file, args) in DATA_REPORTS.items():
        source = data_folder() / data_file
        if not source.is_file():
            continue
        with tempfile.TemporaryDirectory() as tmp:
            poses = Path(tmp) / "poses.csv"
            poses.write_text(poses_csv(ur5_lasertracker(source)["Q"]))
            out.append(_run(main, folder / name, [*args, "--poses-file", str(poses)]))
    return out


def generate_samples(folder: Path) -> list[Path]:
    """The sample plots (folder/plots/*.png) and HTML page; the files written."""
    from kinident.cli import main

    plots = folder.resolve() / "plots"
    out = []
    for name, args in SAMPLES.items():
        args = [str(plots) if a == "plots" else a for a in args]
        before = set(plots.glob("*.png")) if plots.is_dir() else set()
        with tempfile.TemporaryDirectory() as tmp:  # "data.csv" is relative: the report names it so
            cwd = os.getcwd()
            os.chdir(tmp)
            try:
                code = (main(["simulate", *SIMULATED, "--output", "data.csv"]) if "data.csv" in args else 0) \
                    or main([*args, "--output", str((folder / name).resolve())])
            finally:
                os.chdir(cwd)
        if code != 0:
            raise SystemExit(f"identify {' '.join(args)} failed")
        out.append(folder / name)
        stem = name.split(".")[0]
        for png in sorted(plots.glob("*.png")):  # name each plot after its sample
            if png not in before and not png.name.startswith(stem):
                target = plots / (f"{stem}.png" if stem.endswith(png.stem) else f"{stem}-{png.name}")
                png.replace(target)
                out.append(target)
    return out


def _run(main, path: Path, args: list[str]) -> Path:
    code = main(["analyze", *args, "--output", str(path)])
    if code != 0:
        raise SystemExit(f"identify analyze {' '.join(args)} failed with exit {code}")
    return path


if __name__ == "__main__":
    for p in generate(HERE) + generate_samples(HERE):
        print(p.relative_to(HERE.parent))
    missing = [n for n, (f, _) in DATA_REPORTS.items() if not (data_folder() / f).is_file()]
    if missing:
        print(f"left out (no data in {data_folder()}): {', '.join(missing)}")
