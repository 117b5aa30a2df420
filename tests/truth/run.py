"""Run `identify calibrate` on a true experiment and score what comes back against the truth.

Score: the RMS over SCORE_POSES random configurations within the limits of the tool-point
distance, √(mean ‖p_calibrated − p_true‖²) — the same RMS `identify poses --noise` predicts.
Joint-readings methods cannot see where the arm stands, so their calibrated points are first
registered onto the true ones by a rigid motion (Kabsch); so is the nominal robot's "before"
when the measuring frame is free (what the tool's own start does: a registration).

The prediction is what the tool states: `predicted_accuracy` of the calibrate report (JSON)
when it has one. The current report has none, so the fallback is the tool's own covariance
prediction (kinident.design.accuracy.predict_accuracy, what `identify poses --noise` prints) for
the parameters the report says it estimated, at the data's poses and the stated noise
("covariance"); `predict_with_poses` runs `identify poses --noise` itself (slower: it also
selects poses and draws random sets), for a cross-check.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import arms, kin
from .experiments import ANGLE_ERROR, LENGTH_ERROR, Data, Setup, data_csv, poses_csv

SCORE_POSES = 300
SCORE_SEED = 15  # the validation configurations: the same for every case of a robot
SCALE_MIN_LENGTH = 0.1  # m: lengths whose ratios enter the scale (a 0.5 mm error is ≤ 5e-3 of them)


@dataclass
class Outcome:
    label: str
    method: str
    robot: str
    exit: int
    before: float  # m, the nominal robot's score (registered when the frame is unknown)
    after: float | None = None  # m, the calibrated robot's score
    predicted: float | None = None  # m, what the tool predicts
    predicted_from: str = "-"
    scale: float | None = None  # median calibrated/nominal over lengths ≥ SCALE_MIN_LENGTH
    drift: float | None = None  # median calibrated/true − 1 over the same lengths
    largest: tuple = ("", 0.0)  # the link parameter with the largest |calibrated − nominal| / error size
    warnings: list = field(default_factory=list)
    error: str = ""  # stderr of a failed run
    report: dict = field(default_factory=dict)
    calibrated: arms.Arm | None = None

    @property
    def ratio(self) -> float | None:
        """measured / predicted."""
        if self.after is None or not self.predicted:
            return None
        return self.after / self.predicted

    def short_warnings(self, width: int = 70) -> str:
        text = " | ".join(w.split("warning:", 1)[-1].strip() for w in self.warnings)
        return text if len(text) <= width else text[: width - 1] + "…"


def identify(argv: list[str]) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of `identify ARGV`, in-process."""
    from kinident.cli import main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = int(exc.code or 0)
    return code, out.getvalue(), err.getvalue()


def score_configurations(arm: arms.Arm, count: int = SCORE_POSES, seed: int = SCORE_SEED) -> np.ndarray:
    return arm.random_q(count, np.random.default_rng(seed))


def score(arm: arms.Arm, true: arms.Arm, rigid: bool, Q=None) -> float:
    """The tool-point RMS error of `arm` against `true` (module docstring)."""
    Q = score_configurations(true) if Q is None else Q
    p, t = arm.tip(Q), true.tip(Q)
    if rigid:
        p = kin.registered(p, t)
    return kin.rms(p - t)


def lengths(arm: arms.Arm) -> dict[str, float]:
    return {nm: v for nm, v in zip(arm.names(), arm.rows.reshape(-1)) if nm[0] in "ad" and not nm.startswith("alpha")}


def scale_of(cal: arms.Arm, nominal: arms.Arm, true: arms.Arm) -> tuple[float, float]:
    """(median calibrated/nominal, median calibrated/true − 1) over the lengths ≥ SCALE_MIN_LENGTH."""
    c, n, t = lengths(cal), lengths(nominal), lengths(true)
    keys = [k for k in n if abs(n[k]) >= SCALE_MIN_LENGTH and k in c]
    if not keys:
        return math.nan, math.nan
    return (float(np.median([c[k] / n[k] for k in keys])), float(np.median([c[k] / t[k] for k in keys])) - 1.0)


def largest_correction(cal: arms.Arm, nominal: arms.Arm, skip_first_row: bool,
                       length: float = LENGTH_ERROR, angle: float = ANGLE_ERROR) -> tuple[str, float]:
    """(name, |calibrated − nominal| / its error size) of the link parameter corrected most, in
    units of the truth's error sizes (the prior). Row 1 is left out when it carries a free
    measuring frame or a rigid motion (A0 carries A0 + base_x: metres by nature)."""
    c, n = cal.values(), nominal.values()
    names = cal.names()[4:] if skip_first_row else cal.names()
    best = ("", 0.0)
    for k in names:
        e = angle if k.startswith(("alpha", "theta")) else length
        v = abs(c[k] - n[k]) / e
        if v > best[1]:
            best = (k, float(v))
    return best


def warning_lines(stderr: str, report: dict) -> list[str]:
    lines = [ln.strip() for ln in stderr.splitlines() if "warning" in ln]
    for w in report.get("warnings") or []:
        text = w if isinstance(w, str) else json.dumps(w)
        if not any(text in ln for ln in lines):
            lines.append(f"(report) warning: {text}")
    return lines


def _predicted(report: dict) -> float | None:
    acc = report.get("predicted_accuracy")
    if isinstance(acc, dict):
        v = acc.get("chosen_rms", acc.get("rms"))
        return None if v is None else float(v)
    return None if acc is None else float(acc)


def predict_with_poses(setup: Setup, data: Data, robot_file: Path, folder: Path) -> float | None:
    """`identify poses --noise` at the data's poses (module docstring); None if it fails."""
    poses = folder / "poses.csv"
    poses.write_text(poses_csv(data), encoding="utf-8")
    summary = folder / "poses.json"
    argv = ["poses", robot_file, "--method", setup.method, *_options(setup), "--candidates-file", poses,
            "--count", len(data.Q), "--noise", setup.noise_option(), "--format", "json", "--output", summary,
            "--poses-out", folder / "chosen.csv"]
    code, _, _ = identify(argv)
    if code != 0:
        return None
    acc = json.loads(summary.read_text(encoding="utf-8")).get("predicted_accuracy") or {}
    v = acc.get("chosen_rms")
    return None if v is None else float(v)


def kinident_experiment(setup: Setup, data: Data, robot_file: Path):
    """kinident's experiment of `setup` (its options) at the data's poses, on `robot_file`."""
    import kinident
    opts = {k[2:].replace("-", "_"): v for k, v in setup.options.items()}
    Q = data.Q if setup.method != "closed-loop" else np.c_[data.Q, np.zeros(len(data.Q))]  # the hinge's column
    kw = {c: data.columns[c] for c in ("group", "rod") if c in data.columns}
    return kinident.experiment(str(robot_file), setup.method, opts, poses=Q, **kw)


def predict_covariance(setup: Setup, data: Data, robot_file: Path, report: dict) -> float | None:
    """The tool's covariance prediction for the estimated set (module docstring)."""
    from kinident.design.accuracy import predict_accuracy
    exp = kinident_experiment(setup, data, robot_file)
    names = [p["name"] for p in report.get("parameters", []) if p.get("estimated")]
    if not names:
        return None
    return float(predict_accuracy(exp, names, setup.noise, seed=SCORE_SEED).rms)


def _options(setup: Setup) -> list[str]:
    out = []
    for k, v in setup.options.items():
        out += [k, v]
    return out


def evaluate(setup: Setup, data: Data, extra: tuple = (), predict=True, folder=None) -> Outcome:
    """Calibrate `setup`'s nominal robot from `data` with identify and score the result.
    `predict`: True (the report's, else the covariance prediction), "poses" (the report's, else
    `identify poses --noise`) or False."""
    with contextlib.ExitStack() as stack:
        if folder is None:
            folder = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="truth-")))
        folder = Path(folder)
        robot_file = arms.write_robot(setup.nominal, folder / "nominal.yaml")
        data_file = folder / "data.csv"
        data_file.write_text(data_csv(data), encoding="utf-8")
        cal_file, report_file = folder / "calibrated.yaml", folder / "report.json"
        argv = ["calibrate", robot_file, "--method", setup.method, *_options(setup), "--data", data_file,
                "--noise", setup.noise_option(), "--errors", setup.errors_option(), "--output-robot", cal_file,
                "--format", "json", "--output", report_file, *extra]
        code, _, err = identify(argv)
        rigid = setup.joint_readings or setup.options.get("--base") == "free"
        Q = score_configurations(setup.true)
        out = Outcome(setup.label, setup.method, setup.nominal.name, code, score(setup.nominal, setup.true, rigid, Q))
        if code != 0:
            out.error = err.strip()
            return out
        out.report = json.loads(report_file.read_text(encoding="utf-8"))
        out.warnings = warning_lines(err, out.report)
        cal = arms.read_robot(cal_file)
        out.calibrated = cal
        out.after = score(cal, setup.true, setup.joint_readings, Q)
        out.scale, out.drift = scale_of(cal, setup.nominal, setup.true)
        out.largest = largest_correction(cal, setup.nominal, rigid)
        out.predicted = _predicted(out.report)
        if out.predicted is not None:
            out.predicted_from = "calibrate report"
        elif predict == "poses":
            out.predicted = predict_with_poses(setup, data, robot_file, folder)
            out.predicted_from = "identify poses" if out.predicted is not None else "-"
        elif predict:
            out.predicted = predict_covariance(setup, data, robot_file, out.report)
            out.predicted_from = "covariance" if out.predicted is not None else "-"
        return out


__all__ = ["Outcome", "SCALE_MIN_LENGTH", "SCORE_POSES", "evaluate", "identify", "kinident_experiment", "largest_correction", "lengths",
           "predict_covariance", "predict_with_poses", "scale_of", "score", "score_configurations"]
