"""The analysis table: one row per parameter, built once from what each step found — the
incremental table (classify.py), the causes (causes.py), the finite-move checks (estimated.py)
and the rounding check (structure.py) — and its plain-data form for the JSON and CSV reports.
"""
from __future__ import annotations

from dataclasses import dataclass, fields

from .classify import FirstOrder
from .status import Cause, FiniteMoves, Status

TABLE_COLUMNS = ("name", "symbol", "status", "mark", "rank", "relation", "relation_kind", "group", "cause",
                 "estimated", "finite_moves", "absorbed_by", "note", "known_value")


@dataclass(frozen=True, kw_only=True)
class Explanation:
    """Why a parameter is not identifiable (causes.py)."""

    cause: Cause
    note: str


@dataclass(frozen=True, kw_only=True)
class ParameterStatus(FirstOrder):
    """One row of the analysis table: the incremental table's row (FirstOrder; a known or
    computed parameter has no relation of its own) with its cause and the finite-move answer."""

    cause: Cause | None = None
    note: str = ""
    estimated: bool = False  # in the estimated set (question 2)
    finite_moves: FiniteMoves | None = None  # the finite-move check's answer (None: not tested)
    absorbed_by: tuple = ()  # the parameters (and method unknowns) that moved to absorb it
    finite_check: object = None  # the finite-move Verdict (status, message, iterations)
    rounding_note: str = ""  # a structure that holds only within the rounding of nominal values
    known_value: float | None = None  # SI, for a known parameter
    if_free: "ParameterStatus | None" = None  # for a known parameter: its status were it unknown

    @property
    def mark(self) -> str:
        return self.status.mark


def table_row(first: FirstOrder, why: Explanation | None = None, est=None, rounding_note: str = "") -> ParameterStatus:
    """The row of a free parameter: its first-order status, its cause, and (with `est`, the
    estimated set) the finite-move answer."""
    v, estimated = None, False
    if est is not None:
        if first.name in est.names:
            v, estimated = est.verdicts[first.name], True
        elif first.name in est.left:
            v = est.verdicts[first.name]
        elif first.name in est.weak_alone:
            v = est.weak_alone[first.name]
    row = {f.name: getattr(first, f.name) for f in fields(FirstOrder)}
    if est is not None and first.name in est.twice:  # ● at first order, exactly redundant (redundant.py)
        row["status"] = Status.COMBINATION  # `why` then says so (wording.twice_explanation)
    return ParameterStatus(**row, cause=why.cause if why else None,
                           note=why.note if why else "", estimated=estimated,
                           finite_moves=v.verdict if v is not None else None,
                           absorbed_by=v.absorbed_by if v is not None else (), finite_check=v,
                           rounding_note=rounding_note)


def row_dict(p: ParameterStatus) -> dict:
    """A row as plain data (the JSON report's `parameters` items)."""
    out = {"name": p.name, "symbol": p.symbol, "status": p.status.value, "mark": p.mark, "rank": p.rank,
           "relation": p.relation.text if p.relation else None,
           "relation_kind": p.relation.kind.value if p.relation else None, "group": p.group,
           "cause": p.cause.value if p.cause else None, "note": p.note,
           "estimated": bool(p.estimated),
           "finite_moves": p.finite_moves.value if p.finite_moves not in (None, FiniteMoves.UNDECIDED) else None,
           "absorbed_by": list(p.absorbed_by)}
    v = p.finite_check
    if v is not None:
        out["finite_check"] = {"verdict": v.verdict.value, "status": v.status, "message": v.message,
                               "iterations": v.iterations, "converged": v.converged, "scale": list(v.scale),
                               "leftover": [{"delta": d, "sign": int(sg), "rms": r} for d, sg, r in v.leftover]}
    if p.rounding_note:
        out["rounding_note"] = p.rounding_note
    if p.status is Status.KNOWN:
        out["known_value"] = p.known_value
        out["if_free"] = row_dict(p.if_free) if p.if_free is not None else None
    return out


__all__ = ["Explanation", "ParameterStatus", "TABLE_COLUMNS", "row_dict", "table_row"]
