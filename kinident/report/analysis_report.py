"""The analysis report in Markdown (the reference tables' layout), CSV or JSON."""
from __future__ import annotations

import re

from ..analysis import Analysis, Status
from ..analysis.rank import RTOL
from ..analysis.wording import estimated_text
from .tables import csv_text, fitted_table, json_text


def status_text(p) -> str:
    """'○ identifiable', or for a known parameter '= known (if unknown: ◎ combination)'."""
    text = f"{p.mark} {p.status.value}"
    if p.status is Status.KNOWN and p.if_free is not None:
        text += f" (if unknown: {p.if_free.mark} {p.if_free.status.value})"
    return text


def note_text(p) -> str:
    note = p.note
    if p.rounding_note:
        note = (note + "; " if note else "") + p.rounding_note
    return note


def _verdict(col: int, text: str) -> str:
    """What an "Estimated" cell keeps in the table when its reasons move under it ("no",
    "not even alone"); a note keeps nothing."""
    head = re.split(r"[:(,]", text)[0].strip()
    return head if col == 3 and len(head) <= 16 else ""


def to_json(a: Analysis) -> str:
    return json_text(a.to_dict())


def to_csv(a: Analysis) -> str:
    rows = [[p.name, p.symbol, p.status.value, p.mark, p.rank, p.relation.text if p.relation else "",
             p.cause.value if p.cause else "", note_text(p), str(bool(p.estimated)).lower(),
             p.finite_moves.value if p.finite_moves else "", " ".join(p.absorbed_by),
             "" if p.group is None else p.group] for p in a.parameters]
    return csv_text(["name", "symbol", "status", "mark", "rank", "relation", "cause", "note",
                     "estimated", "finite_moves", "absorbed_by", "group"], rows)


def to_markdown(a: Analysis) -> str:
    e = a.experiment
    lines = [f"# {a.robot}: {a.method}", ""]
    if e is not None:
        unknowns = f" + {len(e.unknowns)} of the method ({', '.join(p.name for p in e.unknowns)})" if e.unknowns else ""
        known = f"; {len(e.known)} known" if e.known else ""
        lines += [f"Measures: {e.method.measures}. Poses: {a.poses}. Unknowns: {len(e.free)} robot parameters"
                  f"{unknowns}{known}.", ""]
        if e.settings.get("tip"):  # issue 15: the tip a report used, in its first lines
            lines += [f"Tip: {e.settings['tip']}.", ""]
        names = [j.name for j in e.model.joints if j.name]
        if names:  # a URDF chain: which joint each index is
            lines += ["Joints: " + ", ".join(f"{i} = {nm}" for i, nm in enumerate(names, start=1)) + ".", ""]
    if a.estimated is not None and e is not None:
        lines.append(fitted_table(["Parameter", "Status", "Rank", "Estimated", "Note"],
                                  [[p.symbol, status_text(p), p.rank, estimated_text(e, p), note_text(p)]
                                   for p in a.parameters], movable=(4, 3), keep=_verdict))
    else:
        lines.append(fitted_table(["Parameter", "Status", "Rank", "Note"],
                                  [[p.symbol, status_text(p), p.rank, note_text(p)] for p in a.parameters],
                                  movable=(3,)))
    # Below the rank tolerance a singular value is rounding noise; print it as ≈0 so that the
    # report does not depend on the BLAS build.
    smax = a.singular_values[0] if len(a.singular_values) else 0.0
    sv = ", ".join(f"{v:.4g}" if v > RTOL * smax else "≈0" for v in a.singular_values)
    cond = f"{a.condition_number:.4g}" if a.condition_number != float("inf") else "∞"
    n_free = sum(p.status not in (Status.KNOWN, Status.COMPUTED) for p in a.parameters)
    comp = "" if a.complete_rank is None else f"; a complete error model: {a.complete_rank}"
    lines += ["", f"- Rank: **{a.rank}** of {n_free} (first order; σ counts if σ > {RTOL:g}·σ_max{comp})",
              f"- Condition number (σ_max / σ_rank): {cond}", f"- Singular values (scaled): {sv}"]
    if e is not None:
        lines.append("- Scaling: length rows and columns by the robot's reach L = "
                     f"{e.model.reach:.4g} m, so lengths are in units of L and angles in radians.")
    counts: dict[str, int] = {}
    for p in a.parameters:
        counts[p.mark] = counts.get(p.mark, 0) + 1
    lines.append("- Marks: " + ", ".join(f"{s.mark} {counts[s.mark]}" for s in Status if s.mark in counts))
    for n in a.notes:
        lines.append(f"- {n}")
    for w in a.warnings:
        lines.append(f"- **Warning:** {w}")
    lines += ["", "○ identifiable · ● weak (first-order dependent, not exactly) · ◎ combination · "
              "× unidentifiable · # computed · = known. Estimated: in the set a calibration estimates, "
              "checked for finite moves (docs/analysis.md).", ""]
    return "\n".join(lines)


FORMATS = {"md": to_markdown, "csv": to_csv, "json": to_json}

__all__ = ["FORMATS", "note_text", "status_text", "to_csv", "to_json", "to_markdown"]
