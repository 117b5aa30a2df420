"""Calibrations and Monte Carlo runs as plain data: the JSON report, from which the Markdown and
CSV reports (kinident/report/calibration_report.py) are drawn. SI units throughout."""
from __future__ import annotations

import math

import numpy as np


def _f(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _stats(x) -> dict:
    x = np.asarray(x, dtype=float)
    if x.size == 0:
        return {"rms": None, "max": None}
    return {"rms": _f(np.sqrt(np.mean(x ** 2))), "max": _f(np.max(x))}


def _estimate(p) -> dict:
    return {"name": p.parameter.name, "symbol": p.parameter.symbol, "unit": p.parameter.unit.value,
            "status": p.status.value if p.status is not None else "method unknown", "estimated": bool(p.estimated),
            "nominal": _f(p.nominal), "estimate": _f(p.estimate), "delta": _f(p.delta),
            "sigma": _f(p.sigma) if p.sigma is not None else None, "note": p.note}


def calibration_dict(cal) -> dict:
    e, r = cal.experiment, cal.result
    out = {
        "robot": cal.robot.name, "model": e.model.name, "method": e.method.name, "tip": e.settings.get("tip"),
        "data": cal.settings.get("data"),
        "poses": int(e.n_poses), "rows_per_pose": int(e.rows_per_pose),
        "settings": {k: v for k, v in cal.settings.items() if k != "data"},
        "solver": {"name": r.solver, "loss": r.loss, "status": int(r.status), "message": r.message,
                   "converged": bool(r.converged), "iterations": int(r.iterations), "evaluations": int(r.nfev),
                   "cost": _f(r.cost), "optimality": _f(r.optimality)},
        "scaling": {"reach_m": _f(e.model.reach),
                    "columns": "lengths in units of the reach L, angles and gains as they are, compliances × L",
                    "rows": "divided by their noise (length rows by σ, angle rows by σ_angle, σ_angle = σ/L "
                            "unless stated)"},
        "noise_estimate": {"length": _f(cal.noise["length"]), "angle": _f(cal.noise["angle"])},
        "parameters": [_estimate(p) for p in cal.parameters],
        "unknowns": [_estimate(p) for p in cal.unknowns],
        "regroupings": [g.text for g in cal.estimated.regroupings],
        "correlations": [{"a": a, "b": b, "rho": _f(rho)} for a, b, rho in cal.correlations],
        "residuals": {"before": _stats(cal.before), "after": _stats(cal.after)},
        "outliers": {"k_sigma": _f(cal.settings.get("k_sigma")), "rows": [int(x) for x in cal.outliers],
                     "dropped": bool(cal.dropped)},
        "per_pose": [],
        "validation": None,
        "structure": [{"quantity": s.quantity, "unit": s.unit, "edges": [_f(x) for x in s.edges],
                       "rms": [_f(x) for x in s.rms], "correlation_xyz": [_f(x) for x in s.correlation]}
                     for s in cal.structure],
        "notes": list(cal.notes), "warnings": list(cal.warnings),
    }
    if cal.predicted is not None:  # the total is chosen_rms (as `identify poses` names it), its parts beside it
        pa = cal.predicted
        out["predicted_accuracy"] = {"chosen_rms": _f(pa.rms), "chosen_p95": _f(pa.p95), "noise_rms": _f(pa.noise_rms),
                                     "floor_rms": _f(pa.floor_rms), "repeatability": _f(pa.repeatability),
                                     "held": list(pa.held), "validation_poses": pa.validation_poses,
                                     "task_poses": cal.experiment.task_source or None,
                                     "up_to_rigid_motion": bool(pa.rigid)}
    if cal.before_angle is not None:
        out["residuals"].update(before_angle=_stats(cal.before_angle), after_angle=_stats(cal.after_angle))
    flagged = set(int(x) for x in cal.outliers)
    for k, row in enumerate(cal.rows):
        item = {"row": int(row), "before": _f(cal.before[k]), "after": _f(cal.after[k]),
                "outlier": int(row) in flagged and not cal.dropped}
        if cal.before_angle is not None:
            item.update(before_angle=_f(cal.before_angle[k]), after_angle=_f(cal.after_angle[k]))
        out["per_pose"].append(item)
    v = cal.validation
    if v is not None:
        out["validation"] = {**{k: _f(x) if isinstance(x, float) else x for k, x in v.summary().items()},
                             "per_pose": [{"row": int(rw), "before": _f(b), "after": _f(a)}
                                          for rw, b, a in zip(v.rows, v.before, v.after)]}
    return out


def monte_carlo_dict(mc) -> dict:
    out = {
        "robot": mc.robot, "method": mc.method, "trials": mc.trials, "poses": mc.poses, "seed": mc.seed,
        "errors": {"length": _f(mc.errors.length), "angle": _f(mc.errors.angle), "gain": _f(mc.errors.gain),
                   "compliance": _f(mc.errors.compliance)},
        "noise": {"length": _f(mc.noise[0]), "angle": _f(mc.noise[1]) if mc.angle_rows else None},
        "validation_poses": mc.validation_poses, "task_poses": mc.task_source or None,
        "up_to_rigid_motion": bool(mc.rigid),
        # not simulated (the true robots return exactly): left out of predicted and observed alike
        "repeatability_not_simulated": _f(mc.repeatability) if mc.repeatability else None,
        "estimated": list(mc.estimated), "regroupings": list(mc.regroupings),
        # no wall times: the same seed gives the same bytes (`simulate --timings` prints them on stderr)
        "summary": [{k: (_f(v) if isinstance(v, float) else v) for k, v in row.items() if k != "seconds_median"}
                    for row in mc.summary()],
        "trials_data": [], "warnings": list(mc.warnings),
    }
    for s in mc.sets:
        out["trials_data"].append({
            "poses": s.name, "count": s.poses, "before_rms": [_f(x) for x in s.before_rms],
            "predicted_rms": [_f(x) for x in s.predicted_rms], "predicted_p95": [_f(x) for x in s.predicted_p95],
            "floor_rms": [_f(x) for x in s.floor_rms],
            "solvers": [{"solver": t.solver, "converged": [bool(x) for x in t.converged],
                         "iterations": [int(x) for x in t.iterations], "fit_rms": [_f(x) for x in t.fit_rms],
                         "validation_rms": [_f(x) for x in t.validation_rms]} for t in s.solvers]})
    return out


__all__ = ["calibration_dict", "monte_carlo_dict"]
