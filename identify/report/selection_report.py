"""The pose-selection summary (`identify poses`) in Markdown, CSV or JSON, drawn from
`Selection.to_dict()`."""
from __future__ import annotations

import json
import math

from ..design import CRITERIA, SOURCES, Selection
from .tables import csv_text, markdown_table


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.6g}"


def to_json(sel: Selection) -> str:
    return json.dumps(_json_safe(sel.to_dict()), indent=2, ensure_ascii=False) + "\n"


def _json_safe(value):
    """NaN and infinities become null: JSON has no such numbers."""
    if isinstance(value, dict):
        return {k: _json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_json_safe(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_csv(sel: Selection) -> str:
    rows = []
    for k, v in sel.to_dict().items():
        if isinstance(v, dict):
            rows += [[f"{k}_{kk}", "" if vv is None else _fmt(vv)] for kk, vv in v.items()]
        elif isinstance(v, list):
            rows.append([k, " ".join(str(x) for x in v)])
        elif isinstance(v, float):
            rows.append([k, _fmt(v)])
        else:
            rows.append([k, v])
    return csv_text(["key", "value"], rows)


def to_markdown(sel: Selection) -> str:
    d = sel.to_dict()
    symbols = {p.name: p.symbol for p in sel.setup.model.parameters}
    out = [f"# Poses for {d['model']}, method {d['method']}", ""]
    out.append(f"- candidates: {d['candidates']}")
    how = "greedy, DETMAX and Fedorov exchange" if d["criterion"] == "O1" else "greedy and exchange"
    out.append(f"- chosen: {d['count']} poses maximising {d['criterion']} ({how})")
    base = ", ".join(symbols.get(n, n) for n in d["base_parameters"])
    out.append(f"- identifiable (base) parameters: {len(d['base_parameters'])} ({base})")
    out.append(f"- rank of the chosen poses on them: {d['rank']} of {len(d['base_parameters'])}")
    proved = " (the minimum)" if d["min_poses"] == d["min_poses_lower_bound"] else \
        f" (greedy; no fewer than {d['min_poses_lower_bound']} can)"
    out.append(f"- smallest number of poses for full rank: {d['min_poses']}{proved}")
    out.append(f"- chosen candidates (0-based): {' '.join(str(i) for i in d['chosen'])}")
    out += ["", markdown_table(["index", "chosen", f"median of {d['random_sets']} random sets", "best random",
                                "what it measures"],
                               [[k, _fmt(d["indices"][k]), _fmt(d["random_median"][k]), _fmt(d["random_best"][k]),
                                 SOURCES[k]] for k in CRITERIA])]
    out += ["", f"Random sets: {d['random_sets']} sets of {d['count']} poses from the same candidates; "
            "best is each index's best value over them.", ""]
    out.append(f"Continuous bound (D-optimal weights on the candidates, Titterington's multiplicative "
               f"algorithm): log det M* = {_fmt(d['continuous_logdet'])}, O1 ≤ {_fmt(d['continuous_O1'])} "
               f"for any number of poses.")
    out.append(f"D-efficiency of the chosen poses: {_fmt(d['d_efficiency'])} (at least "
               f"{_fmt(d['d_efficiency_certified'])} with the bound's remaining gap).")
    acc = d.get("predicted_accuracy")
    if acc is not None:
        frame = " up to a rigid motion (joint readings cannot see where the arm stands)" \
            if acc["up_to_rigid_motion"] else ""
        out += ["", f"Predicted accuracy after calibration (noise {_fmt(acc['noise_length'] * 1e6)} µm per length "
                f"row; tool-position error at {acc['validation_poses']} random configurations{frame}; "
                "docs/calibration.md):", "",
                markdown_table(["poses", "RMS (µm)", "95th percentile (µm)"],
                               [["chosen", _fmt(acc["chosen_rms"] * 1e6), _fmt(acc["chosen_p95"] * 1e6)],
                                [f"random (median of {acc['random_sets']} sets)", _fmt(acc["random_rms"] * 1e6),
                                 _fmt(acc["random_p95"] * 1e6)]])]
    for w in d["warnings"]:
        out += ["", f"Warning: {w}"]
    return "\n".join(out) + "\n"


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}

__all__ = ["FORMATS", "to_csv", "to_json", "to_markdown"]
