"""The analysis report in Markdown (the notes' table), CSV or JSON."""
from __future__ import annotations

import csv
import io
import json

from ..analysis.api import Analysis


def _note(p) -> str:
    note = p.note
    if p.profile_flat:
        note = (note + "; " if note else "") + "profile flat: not identifiable for finite moves"
    return note


def to_json(a: Analysis) -> str:
    return json.dumps(a.to_dict(), indent=2, ensure_ascii=False) + "\n"


def to_csv(a: Analysis) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["name", "symbol", "status", "mark", "rank", "relation", "cause", "profile_flat", "note"])
    for p in a.parameters:
        w.writerow([p.name, p.symbol, p.status, p.mark, p.rank, p.relation.text if p.relation else "",
                    p.cause or "", str(bool(p.profile_flat)).lower(), _note(p)])
    return buf.getvalue()


def to_markdown(a: Analysis) -> str:
    from ..analysis.rank import RTOL

    s = a.setup
    lines = [f"# {a.robot}: {a.method}", ""]
    if s is not None:
        lines += [f"Measures: {s.method.measures}. Poses: {a.poses}. Unknowns: {len(s.names)} robot parameters"
                  + (f" + {len(s.nuisance_names)} of the method ({', '.join(s.nuisance_names)})" if s.nuisance_names else "")
                  + ".", ""]
    lines += ["| Parameter | Status | Rank | Note |", "|---|---|---|---|"]
    for p in a.parameters:
        lines.append(f"| {p.symbol} | {p.mark} {p.status} | {p.rank} | {_note(p)} |")
    # Below the rank tolerance a singular value is rounding noise; print it as ≈0 so that the
    # report does not depend on the BLAS build.
    smax = a.singular_values[0] if len(a.singular_values) else 0.0
    sv = ", ".join(f"{v:.4g}" if v > RTOL * smax else "≈0" for v in a.singular_values)
    cond = f"{a.condition_number:.4g}" if a.condition_number != float("inf") else "∞"
    lines += ["", f"- Rank: **{a.rank}** of {len(a.parameters)} (first order; σ counts if σ > {RTOL:g}·σ_max)",
              f"- Condition number (σ_max / σ_rank): {cond}", f"- Singular values (scaled): {sv}",
              "- Scaling: length rows and columns by the robot's reach L = "
              f"{s.robot.reach:.4g} m, so lengths are in units of L and angles in radians." if s else ""]
    counts = {}
    for p in a.parameters:
        counts[p.mark] = counts.get(p.mark, 0) + 1
    lines.append("- Marks: " + ", ".join(f"{m} {counts[m]}" for m in "○●◎×#" if m in counts))
    for n in a.notes:
        lines.append(f"- {n}")
    for w in a.warnings:
        lines.append(f"- **Warning:** {w}")
    lines += ["", "○ identifiable · ● weak (first-order dependent, not exactly) · ◎ combination · "
              "× unidentifiable · # computed", ""]
    return "\n".join(lines)


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}
