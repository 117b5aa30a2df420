"""The pose-selection summary (`identify poses`) in Markdown, CSV or JSON, drawn from
`Selection.to_dict()`. JSON and CSV are SI (radians, metres) with code names; Markdown shows
the chosen joint values in degrees (metres for prismatic joints) and the table symbols."""
from __future__ import annotations

import math

from ..design import CRITERIA, SOURCES, Selection
from .tables import csv_text, fitted_table, json_text, markdown_table


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.6g}"


def _value(v) -> str:
    """A setting as text: numbers to 6 significant digits, lists in brackets."""
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_value(x) for x in v) + ")"
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return str(v)
    return _fmt(v)


def to_json(sel: Selection) -> str:
    return json_text(sel.to_dict())


def to_csv(sel: Selection) -> str:
    """Key, value rows; a list is space-separated, a mapping gives one row per entry (key_entry),
    and each chosen pose one row (pose_k: candidate, then the joint values, group/rod)."""
    rows = []
    for k, v in sel.to_dict().items():
        if k == "cell":
            rows += [[f"cell_limits_{q}", f"{lo!r} {hi!r}"] for q, (lo, hi) in v["limits"].items()]
            rows += [[f"cell_workspace_{n}", c["text"]] for n, c in enumerate(v["workspace"], start=1)]
            rows.append(["cell_note", _cell(v["note"])])
        elif k == "poses":
            for n, pose in enumerate(v, start=1):
                rest = [f"{c}={pose[c]}" for c in pose if c not in ("candidate", "q")]
                rows.append([f"pose_{n}", " ".join([str(pose["candidate"]), *(repr(q) for q in pose["q"]), *rest])])
        elif isinstance(v, dict):
            rows += [[f"{k}_{kk}", _cell(vv)] for kk, vv in v.items()]
        else:
            rows.append([k, _cell(v)])
    return csv_text(["key", "value"], rows)


def _cell(v) -> str:
    if v is None:
        return ""
    if isinstance(v, (list, tuple)):
        return " ".join(_cell(x) for x in v)
    if isinstance(v, float):
        return _fmt(v)
    return str(v)


def accuracy_where(acc: dict) -> str:
    """How the predicted accuracy is judged: the noise, where, and in which frame."""
    where = (f"at the {acc['validation_poses']} task poses of {acc['task_poses']}" if acc.get("task_poses")
             else f"at {acc['validation_poses']} random configurations")
    frame = " up to a rigid motion (joint readings cannot see where the arm stands)" \
        if acc["up_to_rigid_motion"] else ""
    return f"noise {_fmt(acc['noise_length'] * 1e6)} µm per length row; tool-position error {where}{frame}"


def accuracy_rows(acc: dict) -> list:
    return [["chosen", _fmt(acc["chosen_rms"] * 1e6), _fmt(acc["chosen_p95"] * 1e6)],
            [f"random (median of {acc['random_sets']} sets)", _fmt(acc["random_rms"] * 1e6),
             _fmt(acc["random_p95"] * 1e6)]]


def accuracy_parts(acc: dict) -> str:
    """The chosen poses' total in its parts, which add in quadrature (issue 15: the noise, the
    floor the held parameters leave under the prior, the robot's repeatability)."""
    held = acc.get("held") or []
    rep = acc.get("repeatability") or 0.0
    return (f"The chosen poses' RMS in its parts: noise {_fmt(acc['chosen_noise_rms'] * 1e6)} µm, floor of the "
            f"{len(held)} parameters held at nominal {_fmt(acc['chosen_floor_rms'] * 1e6)} µm (their errors as "
            f"the prior says), repeatability {_fmt(rep * 1e6)} µm"
            + ("" if rep else " (none stated: --repeatability)") + "; they add in quadrature.")


def poses_table(sel: Selection) -> str:
    """The chosen joint values: degrees for revolute joints, metres for prismatic ones."""
    return markdown_table(*pose_rows(sel))


def pose_rows(sel: Selection) -> tuple[list, list]:
    """(head, rows) of the chosen joint values: degrees for revolute joints, metres for prismatic."""
    e = sel.experiment
    joints = [(i, j) for i, j in enumerate(e.model.joints) if not j.passive]
    head = ["#", "candidate"] + [f"q{i + 1} ({'°' if j.type == 'R' else 'm'})" for i, j in joints]
    poses = sel.poses()
    extra = [c for c in (poses[0] if poses else {}) if c not in ("candidate", "q")]
    head += ["point" if c == "group" else "rod (m)" for c in extra]
    rows = []
    for n, pose in enumerate(poses, start=1):
        q = [f"{math.degrees(v):.4f}" if j.type == "R" else f"{v:.6f}" for v, (_, j) in zip(pose["q"], joints)]
        labels = [str(pose[c] + 1) if c == "group" else f"{pose[c]:.6g}" for c in extra]
        rows.append([str(n), str(pose["candidate"]), *q, *labels])
    return head, rows


def context_lines(sel: Selection) -> list[str]:
    """The cell the poses were drawn in (when one was given) and their measuring order."""
    d, e = sel.to_dict(), sel.experiment
    out = []
    if e.cell and e.cell.describe(e.robot) not in d["candidates"]:  # random candidates say it already
        out.append(f"the cell: {e.cell.describe(e.robot)}")
    if d["cell"]["note"]:
        out.append(d["cell"]["note"])
    t = d["tour"]
    if t is not None:
        unit = f" {t['unit']}"
        home = f"home ({t['home']})" if t["home"] == "zeros" else f"home {t['home']}"
        if d["order"] == "tour":
            out.append(f"measuring order: a joint-space tour from {home}, {_fmt(t['length'])}{unit} against "
                       f"{_fmt(t['length_selection_order'])}{unit} in candidate order (nearest neighbour, then 2-opt; "
                       f"{t['metric']})")
        else:
            out.append(f"measuring order: ascending candidate number, {_fmt(t['length'])}{unit} from {home} "
                       f"({t['metric']}; --pose-order tour gives a shorter path)")
    return out


def chosen_line(d: dict) -> str:
    """How the poses were chosen (the criterion, the algorithm, the starts it ran), from to_dict."""
    how = "greedy, DETMAX and Fedorov exchange" if d["criterion"] == "O1" else "greedy and exchange"
    return f"chosen: {d['count']} poses maximising {d['criterion']} ({how}; {d['search'] or 'one start'})"


def to_markdown(sel: Selection) -> str:
    d = sel.to_dict()
    symbols = {p.name: p.symbol for p in sel.experiment.model.parameters}
    out = [f"# Poses for {d['model']}, method {d['method']}", ""]
    out.append(f"- candidates: {d['candidates']}")
    if d["settings"]:
        out.append("- settings: " + "; ".join(f"{k} {_value(v)}" for k, v in d["settings"].items())
                   + " (SI: m, rad)")
    out.append(f"- {chosen_line(d)}")
    base = ", ".join(symbols.get(n, n) for n in d["base_parameters"])
    out.append(f"- the identifiable set: {len(d['base_parameters'])} parameters ({base})")
    out.append(f"- rank of the chosen poses on it: {d['rank']} of {len(d['base_parameters'])}")
    proved = " (the minimum)" if d["min_poses"] == d["min_poses_lower_bound"] else \
        f" (greedy; no fewer than {d['min_poses_lower_bound']} can)"
    out.append(f"- smallest number of poses for full rank: {d['min_poses']}{proved}")
    out.append(f"- chosen candidates (0-based, in measuring order): {' '.join(str(i) for i in d['chosen'])}")
    out += [f"- {line}" for line in context_lines(sel)]
    if sel.poses_file:
        out.append(f"- the chosen poses (a poses file for `identify analyze --poses-file`): {sel.poses_file}")
    out += ["", fitted_table(["index", "chosen", f"median of {d['random_sets']} random sets", "best random",
                              "what it measures"],
                             [[k, _fmt(d["indices"][k]), _fmt(d["random_median"][k]), _fmt(d["random_best"][k]),
                               SOURCES[k]] for k in CRITERIA], movable=(4,))]
    out += ["", f"Random sets: {d['random_sets']} sets of {d['count']} poses from the same candidates; "
            "best is each index's best value over them.", ""]
    out.append(f"Continuous bound (D-optimal weights on the candidates, Titterington's multiplicative "
               f"algorithm): log det M* = {_fmt(d['continuous_logdet'])}, O1 ≤ {_fmt(d['continuous_O1'])} "
               f"for any number of poses.")
    out.append(f"D-efficiency of the chosen poses: {_fmt(d['d_efficiency'])} (at least "
               f"{_fmt(d['d_efficiency_certified'])} with the bound's remaining gap).")
    acc = d.get("predicted_accuracy")
    if acc is not None:
        out += ["", f"Predicted accuracy after calibration ({accuracy_where(acc)}; docs/calibration.md):", "",
                markdown_table(["poses", "RMS (µm)", "95th percentile (µm)"], accuracy_rows(acc)), "",
                accuracy_parts(acc)]
    for n in d["notes"]:
        out += ["", n]
    for w in d["warnings"]:
        out += ["", f"Warning: {w}"]
    if not sel.poses_file:
        out += ["", "## The chosen poses", "", poses_table(sel), "",
                "Write them as a poses file with `--poses-out FILE` (SI: radians or metres, 17 digits; "
                "`--angles deg`: degrees that read back exactly)."]
    return "\n".join(out) + "\n"


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}

__all__ = ["FORMATS", "accuracy_parts", "chosen_line", "accuracy_rows", "accuracy_where", "context_lines", "pose_rows", "poses_table",
           "to_csv", "to_json", "to_markdown"]
