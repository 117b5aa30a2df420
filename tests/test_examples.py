"""The worked examples of docs/examples/ run as their pages say, so that the docs cannot drift:
every experiment file has a page and a generated report (reports/generate.py runs
`analyze --config` on each; test_reports.py fails when one is stale), each line a page quotes
is in that report, several go through simulate → calibrate --config, and the UR5 tracker file
calibrates the real data as the files come (skipped without the data)."""
from __future__ import annotations

import csv
import importlib.util
import json
import re
from pathlib import Path

import numpy as np
import pytest

import kinident
from cli_helpers import run

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "docs" / "examples"
FILES = sorted(EXAMPLES.glob("*.yaml"))


def _generate():
    spec = importlib.util.spec_from_file_location("generate", ROOT / "reports" / "generate.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    return gen


def test_every_method_has_an_example_page_and_report():
    stems = {p.stem for p in FILES}
    assert set(kinident.METHODS) <= stems
    reports = _generate().REPORTS
    for path in FILES:
        assert (EXAMPLES / f"{path.stem}.md").is_file(), path.stem
        assert reports[f"example-{path.stem}.md"] == ["--config", str(path)]
        assert (ROOT / "reports" / f"example-{path.stem}.md").is_file()


@pytest.mark.parametrize("stem", [p.stem for p in FILES if p.stem != "ur5-tracker"])
def test_what_a_page_quotes_is_in_its_report(stem):
    page = (EXAMPLES / f"{stem}.md").read_text(encoding="utf-8")
    quoted = [line[2:] for line in page.splitlines() if line.startswith("> ") and line[2:].strip()]
    assert len(quoted) >= 3
    # The report wraps at 100 columns and pads table cells to their column: compare the words.
    report = " ".join((ROOT / "reports" / f"example-{stem}.md").read_text(encoding="utf-8").split())
    for line in quoted:
        assert " ".join(line.split()) in report, line


@pytest.mark.parametrize("stem", ["pose", "fixed-point", "closed-loop"])
def test_simulate_then_calibrate_with_the_example_file(stem, tmp_path, capsys):
    example = str(EXAMPLES / f"{stem}.yaml")
    data = tmp_path / f"{stem}-data.csv"
    code, _, err = run(["simulate", "--config", example, "--output", str(data)], capsys)
    assert code == 0, err
    code, out, err = run(["calibrate", "--config", example, "--data", str(data), "--format", "json"], capsys)
    assert code == 0, err
    cal = json.loads(out)
    assert cal["solver"]["converged"]
    # The fit leaves the simulated noise (20 µm per coordinate): its estimate from ~100 residual
    # rows spreads by ~10 %, so 35 % is beyond 3σ; a wrong model would leave millimetres.
    assert cal["noise_estimate"]["length"] == pytest.approx(20e-6, rel=0.35)
    held = cal["validation"]
    assert held["poses"] == round(0.3 * kinident.load_config(example).values["poses"])
    assert held["rms_after"] < held["rms_before"] / 20  # 1 mm / 0.1° errors: millimetres before, µm after


def _columns(path):
    """The UR5 files read with the csv module, independently of the mapping: Q (rad), xyz (m)."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    Q = np.radians([[float(r[f"joint_{k}"]) for k in range(1, 7)] for r in rows])
    xyz = 1e-3 * np.array([[float(r[f"{c}_t"]) + float(r[f"{c}_dif"]) for c in "xyz"] for r in rows])
    return Q, xyz


def test_the_ur5_tracker_example_calibrates_the_real_files_as_they_come(ur5_data_dir, capsys):
    example = EXAMPLES / "ur5-tracker.yaml"
    grid, rand = (ur5_data_dir / name for name in kinident.io.datasets.UR5_FILES.values())
    code, out, err = run(["calibrate", "--config", str(example), "--data", str(grid), "--validate", str(rand),
                          "--format", "json"], capsys)
    assert code == 0, err
    cli = json.loads(out)
    assert cli["validation"]["poses"] == 20 and cli["poses"] == 1000
    # The data set's reference (README, Real data; NOTES.md): 0.106 mm held out
    assert cli["validation"]["rms_after"] == pytest.approx(0.106e-3, abs=0.002e-3)
    # Issue 15: with the UR5's repeatability (the robot file's defaults, 0.05 mm RMS from UR's
    # ±0.1 mm ISO 9283 figure) the prediction says about 0.1 mm, not the 12 µm of noise alone.
    # The held-out figure is 20 poses: its own spread is ~±16% (1/√40), so 0.7–1.4× is a check.
    pa = cli["predicted_accuracy"]
    assert pa["repeatability"] == pytest.approx(50e-6)
    assert 0.7 < pa["chosen_rms"] / cli["validation"]["rms_after"] < 1.4
    # The same figure as the array API on the files read independently: one computation, so
    # equal to the rounding of the degree and mm conversions (1e-9 relative is far above it).
    Qg, Xg = _columns(grid)
    Qr, Xr = _columns(rand)
    robot = kinident.load_robot(str(EXAMPLES / "robots" / "ur5-smr.yaml"))
    exp = kinident.experiment(robot, "position", {"base": "free", "tool": "free"}, poses=Qg)
    api = kinident.calibrate(exp, kinident.Points(Xg),
                             validate=kinident.Measurements.of(exp.with_poses(Qr), kinident.Points(Xr)))
    assert cli["validation"]["rms_after"] == pytest.approx(api.validation.rms_after, rel=1e-9)
    # docs/experiment-file.md's Python: load_config, its DataSpecs given other files
    cfg = kinident.load_config(example)
    cal = kinident.calibrate(cfg.setup.plan(), cfg.data.with_file(grid), validate=cfg.validate.with_file(rand))
    assert cal.validation.rms_after == pytest.approx(api.validation.rms_after, rel=1e-9)
    # the page quotes the held-out line of the Markdown report
    code, md, err = run(["calibrate", "--config", str(example), "--data", str(grid), "--validate", str(rand)], capsys)
    page = (EXAMPLES / "ur5-tracker.md").read_text(encoding="utf-8")
    quoted = re.search(r"RMS (\d+) µm → \*\*(\d+) µm\*\*", page).groups()
    flat = re.sub(r"\n +", " ", md)  # the report wraps list items at 100 columns
    held = next(line for line in flat.splitlines() if line.startswith("- **Held out**"))
    assert f"RMS {quoted[0]} µm → **{quoted[1]} µm**" in held
