"""The calibration report (`identify calibrate`) and the Monte Carlo report (`identify
simulate --monte-carlo`) in Markdown, CSV or JSON, drawn from their `to_dict()`.

Display units: nominal values and estimates in the robot file's units (m or mm, deg or rad);
corrections Δ ± σ in µm for lengths, in millidegrees (or µrad) for angles, in ppm for gains and
in µrad/m for compliances, so that a calibration's small numbers read without exponents.
"""
from __future__ import annotations

import math

from ..estimation.calibrate import Calibration
from ..estimation.montecarlo import MonteCarlo
from .tables import csv_text, fitted_table, json_text, markdown_table

_LEN = {"m": 1.0, "mm": 1e-3}
_ANG = {"deg": math.pi / 180.0, "rad": 1.0}


def _um(x) -> str:
    return "-" if x is None else f"{x * 1e6:.1f}"


def _len(x) -> str:
    """A length in µm below 1 mm, else in mm."""
    if x is None or not math.isfinite(x):
        return "-"
    return f"{x * 1e6:.3g} µm" if abs(x) < 1e-3 else f"{x * 1e3:.4g} mm"


class _Units:
    def __init__(self, robot):
        self.lu = robot.units.get("length", "m")
        self.au = robot.units.get("angle", "deg")

    def value(self, x, unit: str) -> str:
        if x is None:
            return "-"
        if unit == "length":
            return f"{x / _LEN[self.lu]:.8g}"
        if unit == "angle":
            return f"{x / _ANG[self.au]:.8g}"
        return f"{x:.8g}"

    def small(self, x, unit: str) -> str:
        if x is None:
            return "-"
        if not math.isfinite(x):
            return "∞"
        if unit == "length":
            return f"{x * 1e6:.4g}"
        if unit == "angle":
            return f"{x / _ANG['deg'] * 1e3:.4g}" if self.au == "deg" else f"{x * 1e6:.4g}"
        return f"{x * 1e6:.4g}"  # gain: ppm; compliance: µrad/m


def calibration_json(cal: Calibration, per_pose: bool = True) -> str:
    """The JSON report; it keeps every pose (it is for programs), whatever `per_pose` says."""
    return json_text(cal.to_dict())


def calibration_csv(cal: Calibration, per_pose: bool = True) -> str:
    """Long format: section, item, field, value (every number of the JSON report, SI; every pose,
    whatever `per_pose` says)."""
    d = cal.to_dict()
    rows = []

    def put(section, item, field, value):
        rows.append([section, item, field, "" if value is None else (f"{value:.10g}" if isinstance(value, float)
                                                                     else value)])

    for k in ("robot", "model", "method", "tip", "data", "poses"):
        put("summary", "", k, d[k])
    for k, v in d["solver"].items():
        put("solver", "", k, v)
    for k, v in d["noise_estimate"].items():
        put("noise_estimate", "", k, v)
    for part in ("parameters", "unknowns"):
        for p in d[part]:
            for k in ("symbol", "unit", "status", "estimated", "nominal", "estimate", "delta", "sigma", "note"):
                put(part[:-1], p["name"], k, p[k])
    for g in d["regroupings"]:
        put("regrouping", "", "text", g)
    for c in d["correlations"]:
        put("correlation", f"{c['a']}~{c['b']}", "rho", c["rho"])
    for when, st in d["residuals"].items():
        for k, v in st.items():
            put("residuals", when, k, v)
    for p in d["per_pose"]:
        for k, v in p.items():
            if k != "row":
                put("pose", str(p["row"]), k, v)
    if d["validation"]:
        for k, v in d["validation"].items():
            if k != "per_pose":
                put("validation", "", k, v)
        for p in d["validation"]["per_pose"]:
            put("validation_pose", str(p["row"]), "before", p["before"])
            put("validation_pose", str(p["row"]), "after", p["after"])
    for w in d["warnings"]:
        put("warning", "", "text", w)
    return csv_text(["section", "item", "field", "value"], rows)


SHOWN_POSES = 10  # the per-pose table of a summarised report: the poses with the largest residual after
HISTOGRAM_BINS = 8
BAR = 40  # characters of the longest histogram bar


def per_pose_rows(d: dict, per_pose: bool) -> tuple[str, list, list]:
    """(what is shown, table head, rows) of the per-pose residuals: every pose in data order
    with `per_pose` (or when there are at most SHOWN_POSES), else the SHOWN_POSES largest after
    the fit, largest first."""
    poses = d["per_pose"]
    angle = bool(poses) and "before_angle" in poses[0]
    if per_pose or len(poses) <= SHOWN_POSES:
        shown, what = poses, f"all {len(poses)} poses, in data order"
    else:
        shown = sorted(poses, key=lambda p: (-p["after"], p["row"]))[:SHOWN_POSES]
        what = f"the {SHOWN_POSES} largest after the fit of {len(poses)} (all of them with --per-pose)"
    head = ["row", "before", "after"] + (["rot. before", "rot. after"] if angle else []) + [""]
    rows = []
    for p in shown:
        item = [p["row"], _um(p["before"]), _um(p["after"])]
        if angle:
            item += [f"{p['before_angle'] * 1e6:.3g}", f"{p['after_angle'] * 1e6:.3g}"]
        rows.append(item + ["outlier" if p["outlier"] else ""])
    return what, head, rows


def histogram(values, bins: int = HISTOGRAM_BINS) -> list[tuple[float, float, int]]:
    """(low, high, count) of equal bins from 0 to the largest value (the last bin closed)."""
    top = max(values, default=0.0) or 1.0
    edges = [top * k / bins for k in range(bins + 1)]
    counts = [0] * bins
    for v in values:
        counts[min(int(v / top * bins), bins - 1)] += 1
    return [(edges[k], edges[k + 1], counts[k]) for k in range(bins)]


def per_pose_markdown(d: dict, per_pose: bool) -> list[str]:
    what, head, rows = per_pose_rows(d, per_pose)
    angle = "rot. before" in head
    out = ["Length rows, per pose (µm)" + (" and rotation (µrad)" if angle else "") + f": {what}; rows as in the "
           "data file.", "", markdown_table(head, rows)]
    if len(rows) < len(d["per_pose"]):
        hist = histogram([p["after"] * 1e6 for p in d["per_pose"]])
        most = max(c for _, _, c in hist) or 1
        out += ["", "Residual per pose after the fit, all poses:", "",
                markdown_table(["after (µm)", "poses", ""],
                               [[f"{lo:.3g} – {hi:.3g}", c, "#" * math.ceil(BAR * c / most)] for lo, hi, c in hist])]
    return out


def summary_items(d: dict) -> list[str]:
    """The calibration's summary, one item each (Markdown emphasis: **...**)."""
    r = d["solver"]
    out = [f"Solver: {r['name']} (loss {r['loss']}): {r['message']}; {r['iterations']} iterations, "
           f"{r['evaluations']} evaluations, cost {r['cost']:.6g}, optimality {r['optimality']:.3g}"
           + ("" if r["converged"] else " — **not converged**")]
    noise = f"{_len(d['noise_estimate']['length'])} per length row"
    if d["noise_estimate"]["angle"] is not None:
        noise += f", {d['noise_estimate']['angle'] * 1e6:.3g} µrad per angle row"
    out.append(f"Noise estimated from the residual: {noise} (σ below come from the covariance with it)")
    res = d["residuals"]
    out.append(f"Residual per pose (length rows): RMS {_len(res['before']['rms'])} → {_len(res['after']['rms'])}, "
               f"max {_len(res['before']['max'])} → {_len(res['after']['max'])}")
    if "before_angle" in res:
        out.append(f"Rotation residual per pose: RMS {res['before_angle']['rms'] * 1e6:.3g} → "
                   f"{res['after_angle']['rms'] * 1e6:.3g} µrad")
    v = d["validation"]
    if v:
        out.append(f"**Held out** ({v['source']}, {v['poses']} poses), {v['kind']}: RMS {_len(v['rms_before'])} → "
                   f"**{_len(v['rms_after'])}**, max {_len(v['max_before'])} → {_len(v['max_after'])}")
    pa = d.get("predicted_accuracy")
    if pa:
        rep = f", repeatability {_len(pa['repeatability'])}" if pa["repeatability"] else ""
        where = (f"the {pa['validation_poses']} task poses of {pa['task_poses']}" if pa.get("task_poses") else
                 f"{pa['validation_poses']} random configurations")
        out.append(f"Predicted accuracy at {where}"
                   + (" (up to a rigid motion)" if pa["up_to_rigid_motion"] else "")
                   + f": RMS {_len(pa['chosen_rms'])} (noise {_len(pa['noise_rms'])}, floor of the held "
                   f"parameters {_len(pa['floor_rms'])}{rep}), p95 {_len(pa['chosen_p95'])}")
    o = d["outliers"]
    if o["rows"]:
        what = "dropped and the fit rerun" if o["dropped"] else "kept (--drop-outliers removes them)"
        out.append(f"Outliers above {o['k_sigma']:g}σ: rows {', '.join(map(str, o['rows']))}: {what}")
    else:
        out.append(f"Outliers above {o['k_sigma']:g}σ: none")
    out.append(f"Scaling: columns with lengths in units of the reach L = {d['scaling']['reach_m']:.4g} m; rows "
               "divided by their noise (docs/calibration.md)")
    return out + [f"Regrouped: {g}" for g in d["regroupings"]]


def headline(d: dict) -> str:
    return (f"Data: {d['data']} — {d['poses']} poses used in the fit, {d['rows_per_pose']} rows each. "
            f"Estimated: {sum(p['estimated'] for p in d['parameters'])} robot parameters"
            + (f" + {len(d['unknowns'])} of the method" if d["unknowns"] else "") + "."
            + (f" Tip: {d['tip']}." if d.get("tip") else ""))


def parameter_table(cal: Calibration, d: dict) -> tuple[str, list, list]:
    """(units sentence, head, rows) of the parameter table."""
    u = _Units(cal.experiment.robot)
    units = (f"Nominal and estimate in {u.lu} and {u.au}; Δ ± σ in µm for lengths, "
             f"{'mdeg' if u.au == 'deg' else 'µrad'} for angles, ppm for gains, µrad/m for compliances.")
    rows = []
    for p in d["parameters"] + d["unknowns"]:
        delta = (f"{u.small(p['delta'], p['unit'])} ± {u.small(p['sigma'], p['unit'])}" if p["estimated"]
                 else "")
        rows.append([p["symbol"], _mark(p["status"]), u.value(p["nominal"], p["unit"]),
                     u.value(p["estimate"], p["unit"]), delta, p["note"]])
    return units, ["Parameter", "", "Nominal", "Estimate", "Δ ± σ", "Note"], rows


def correlations_text(d: dict) -> str:
    c = d["correlations"]
    return ("Correlations above 0.95: " + ", ".join(f"{x['a']}–{x['b']} {x['rho']:+.3f}" for x in c[:20])
            + (f" (and {len(c) - 20} more)" if len(c) > 20 else ""))


STRUCTURE_TEXT = ("RMS of the per-pose residual in five quantile bins of each quantity; correlation of the x, y, z "
                  "residuals with it. A trend is what a model term would have to explain.")
STRUCTURE_HEAD = ["quantity", "range", "RMS per bin (µm)", "corr x y z"]
LEGEND = "○ identifiable · ● weak · ◎ combination · × unidentifiable · # computed · = known · + method unknown"


def structure_rows(d: dict) -> list:
    rows = []
    for s in d["structure"]:
        unit = f" ({s['unit']})" if s["unit"] else ""
        rows.append([s["quantity"] + unit, f"{s['edges'][0]:.3g} … {s['edges'][-1]:.3g}",
                     " · ".join(_um(x) for x in s["rms"]), " ".join(f"{c:+.2f}" for c in s["correlation_xyz"])])
    return rows


def calibration_markdown(cal: Calibration, per_pose: bool = False) -> str:
    """The report; the per-pose residuals summarised (the largest, then a histogram) unless
    `per_pose`."""
    d = cal.to_dict()
    out = [f"# Calibration of {d['robot']}: {d['method']}", "", headline(d), ""]
    out += [f"- {item}" for item in summary_items(d)]
    units, head, rows = parameter_table(cal, d)
    out += ["", "## Parameters", "", units, "", fitted_table(head, rows, movable=(5,))]
    if d["correlations"]:
        out += ["", correlations_text(d)]
    if d["structure"]:
        out += ["", "## Residual structure after the fit", "", STRUCTURE_TEXT, "",
                markdown_table(STRUCTURE_HEAD, structure_rows(d))]
    if d["notes"] or d["warnings"]:
        out.append("")
    out += [f"- {n}" for n in d["notes"]] + [f"- **Warning:** {w}" for w in d["warnings"]]
    out += ["", "## Per-pose residuals", ""] + per_pose_markdown(d, per_pose)
    return "\n".join(out + ["", LEGEND, ""])


def _mark(status: str) -> str:
    return {"identifiable": "○", "weak": "●", "combination": "◎", "unidentifiable": "×", "computed": "#",
            "known": "=", "method unknown": "+"}.get(status, status)


def monte_carlo_json(mc: MonteCarlo) -> str:
    return json_text(mc.to_dict())


_MC_COLS = ["poses", "count", "solver", "trials", "not_worse", "converged", "before_median", "before_p95",
            "after_median", "after_p95", "after_rms", "predicted_rms", "predicted_noise_rms", "predicted_floor_rms",
            "predicted_over_observed", "floor_rms", "iterations_median"]  # no wall times: the same seed, the same bytes


def monte_carlo_csv(mc: MonteCarlo) -> str:
    rows = [[(f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in _MC_COLS] for r in mc.summary()]
    return csv_text(_MC_COLS, rows)


def monte_carlo_markdown(mc: MonteCarlo) -> str:
    d = mc.to_dict()
    err = ", ".join(f"{k} {v:g}" for k, v in d["errors"].items() if v)
    out = [f"# Monte Carlo: {d['robot']}, {d['method']}", "",
           f"- {d['trials']} trials of simulate → calibrate; {d['poses']} poses; seed {d['seed']}",
           f"- True robots: every free parameter off by N(0, e²), e = {err} (SI)",
           f"- Noise: {_len(d['noise']['length'])} per length row"
           + (f", {d['noise']['angle'] * 1e6:.3g} µrad per angle row" if d["noise"]["angle"] else ""),
           "- Accuracy: tool-position error against the true robot at "
           + (f"the {d['validation_poses']} task poses of {d['task_poses']}" if d["task_poses"]
              else f"{d['validation_poses']} random configurations")
           + (", up to a rigid motion (joint readings cannot see where the arm stands)" if d["up_to_rigid_motion"]
              else ""),
           f"- Estimated: {len(d['estimated'])} parameters" + (f"; {'; '.join(d['regroupings'])}" if d["regroupings"]
                                                               else "")]
    rep = d["repeatability_not_simulated"]
    if rep:
        out.append(f"- Repeatability {_len(rep)} is not simulated: the true robots return exactly, so the "
                   "predicted and observed figures below leave it out; a real robot adds it in quadrature "
                   "(the calibrate and poses reports include it)")
    out.append("")
    acc, pred = [], []
    for r in d["summary"]:
        acc.append([r["poses"], r["count"], r["solver"], f"{100 * r['not_worse']:.1f}%",
                    f"{100 * r['converged']:.1f}%", f"{_um(r['before_median'])} / {_um(r['before_p95'])}",
                    f"{_um(r['after_median'])} / {_um(r['after_p95'])}", _um(r["after_rms"])])
        pred.append([r["poses"], r["solver"], _um(r["predicted_rms"]), _um(r["predicted_noise_rms"]),
                     _um(r["predicted_floor_rms"]), _um(r["floor_rms"]), _um(r["after_rms"]),
                     "-" if r["predicted_over_observed"] is None else f"{r['predicted_over_observed']:.3f}",
                     f"{r['iterations_median']:g}"])
    out += ["## Accuracy (µm: median / 95th percentile over the trials)", "",
            markdown_table(["poses", "N", "solver", "not worse", "converged", "before", "after", "observed RMS"],
                           acc),
            "", "## Predicted against observed (µm)", "",
            markdown_table(["poses", "solver", "predicted", "noise", "floor", "noiseless fit", "observed", "ratio",
                            "iter."], pred)]
    out += ["", "Not worse: the trials whose accuracy after calibration is at most their accuracy before. "
            "Converged: the solver's own test, and the cost within 1e-6 of a fit started at the true values. "
            "Observed RMS: root-mean-square over all trials of each trial's accuracy against the true robot; "
            "predicted: the prediction (docs/calibration.md) at each trial's poses, likewise combined, with its "
            "parts — the noise and the floor the held parameters leave under the prior; noiseless fit: the "
            "floor measured, a calibration on the same poses measured without noise; ratio: predicted / "
            "observed; iter.: the median number of iterations. No wall times: the same seed gives the same "
            "bytes."]
    for w in d["warnings"][:5]:
        out.append(f"- **Warning:** {w}")
    return "\n".join(out) + "\n"


CALIBRATION_FORMATS = {"md": calibration_markdown, "csv": calibration_csv, "json": calibration_json}
MONTE_CARLO_FORMATS = {"md": monte_carlo_markdown, "csv": monte_carlo_csv, "json": monte_carlo_json}

__all__ = ["CALIBRATION_FORMATS", "MONTE_CARLO_FORMATS", "calibration_csv", "calibration_json",
           "calibration_markdown", "monte_carlo_csv", "monte_carlo_json", "monte_carlo_markdown"]
