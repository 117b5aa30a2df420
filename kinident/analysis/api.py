"""`kinident.analyze`: the analysis pipeline as one call, mirroring `identify analyze`."""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..blas import single_thread_blas
from ..errors import InputError
from ..methods import Experiment, experiment, only_experiment
from ..model import lookup
from ..version import __version__
from .causes import assign_causes, immobility_notes, reference_poses, reference_statuses
from .classify import ParameterStatus, classify
from .complete import Completeness, complement_directions, completeness, other_conventions, twist_columns
from .estimated import EstimatedSet, estimated_set
from .factor import accumulate, robot_columns, select
from .rank import RTOL
from .status import Status
from .structure import describe, snapped_experiment
from .wording import apply_estimated, completeness_notes, estimated_notes, finite_warnings
from .sweep import RankSweep, parse_counts, rank_sweep

# Well-spread poses used to tell "excitation" from structural causes: at least 64 (≥ 3 rows
# per pose against ≤ ~40 columns is generically full rank), at most REFERENCE_MAX.
REFERENCE_POSES = 64
TABLE_COLUMNS = ("name", "symbol", "status", "mark", "rank", "relation", "relation_kind", "group", "cause",
                 "estimated", "finite_moves", "absorbed_by", "profile_flat", "note", "known_value")
REFERENCE_MAX = 200


@dataclass
class Analysis:
    """The result of an identifiability analysis (fields as in the JSON report)."""

    robot: str
    method: str
    poses: int
    rank: int
    condition_number: float
    singular_values: np.ndarray
    parameters: list[ParameterStatus]
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    rank_tolerance: float = RTOL
    experiment: Experiment | None = field(default=None, repr=False)
    estimated: EstimatedSet | None = None  # question 2 (None without the finite-move checks)
    completeness: Completeness | None = None
    sweep: RankSweep | None = field(default=None, repr=False)  # rank against the number of poses

    @property
    def table(self):
        """The parameter table as a pandas DataFrame (pandas is imported only here)."""
        import pandas as pd

        rows = []
        for p in self.parameters:
            row = {k: v for k, v in _row(p).items() if k in TABLE_COLUMNS}
            row["absorbed_by"] = ", ".join(p.absorbed_by)
            if p.status is Status.KNOWN:  # one cell per column: the status it would have
                row["if_free"] = p.if_free.status.value if p.if_free is not None else None
            rows.append(row)
        return pd.DataFrame(rows, columns=[*TABLE_COLUMNS, "if_free"])

    def status(self, name: str) -> Status:
        return self.parameter(name).status

    def parameter(self, name: str) -> ParameterStatus:
        for p in self.parameters:
            if name in (p.name, p.symbol):
                return p
        raise KeyError(name)

    @property
    def complete_rank(self) -> int | None:
        return self.completeness.complete_rank if self.completeness is not None else None

    @property
    def missing_directions(self) -> list[str]:
        return [d.name for d in self.completeness.missing] if self.completeness is not None else []

    def to_dict(self) -> dict:
        """Everything the Markdown report says (the documented JSON schema)."""
        e = self.experiment
        out = {"robot": self.robot, "method": self.method, "poses": self.poses, "rank": self.rank,
               "complete_rank": self.complete_rank, "missing_directions": self.missing_directions,
               "condition_number": _finite(self.condition_number),
               "singular_values": [float(v) for v in self.singular_values],
               "rank_tolerance": self.rank_tolerance,
               "parameters": [_row(p) for p in self.parameters]}
        if self.completeness is not None:
            out["conventions"] = {"this": self.completeness.convention, **self.completeness.conventions}
        if self.estimated is not None:
            est = self.estimated
            out["estimated_set"] = {
                "parameters": list(est.names), "unknowns": list(est.unknowns), "left": list(est.left),
                "weak_alone": est.can_add_alone(), "weak_groups": [list(g) for g in est.weak_groups],
                "weak_together": list(est.weak_together)}
        if e is not None:
            out.update({"version": __version__, "seed": e.seed, "reach_L": e.model.reach, "convention": e.robot.convention,
                        "settings": _plain(e.settings), "options": _plain(e.options.given()),
                        "unknowns": [u.name for u in e.unknowns], "known": {k: float(v) for k, v in e.known.items()},
                        "poses_source": e.source})
        out["notes"] = list(self.notes)
        out["warnings"] = list(self.warnings)
        return out


def _plain(x):
    """Settings and options as plain JSON values."""
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, float)):
        return float(x)
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    return x


def _row(p: ParameterStatus) -> dict:
    out = {"name": p.name, "symbol": p.symbol, "status": p.status.value, "mark": p.mark, "rank": p.rank,
           "relation": p.relation.text if p.relation else None,
           "relation_kind": p.relation.kind if p.relation else None, "group": p.group,
           "cause": p.cause.value if p.cause else None, "note": p.note,
           "estimated": bool(p.estimated), "finite_moves": p.finite_moves if p.finite_moves != "undecided" else None,
           "absorbed_by": list(p.absorbed_by), "profile_flat": bool(p.profile_flat)}
    v = p.finite_check
    if v is not None:
        out["finite_check"] = {"verdict": v.verdict, "status": v.status, "message": v.message,
                               "iterations": v.iterations, "converged": v.converged, "scale": list(v.scale),
                               "leftover": [{"delta": d, "sign": int(sg), "rms": r} for d, sg, r in v.leftover]}
    if p.rounding_note:
        out["rounding_note"] = p.rounding_note
    if p.status is Status.KNOWN:
        out["known_value"] = p.known_value
        out["if_free"] = _row(p.if_free) if p.if_free is not None else None
    return out


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


def analyze(robot, method=None, options=None, *, poses=None, poses_file=None, group=None, rod=None, seed: int = 0,
            fix=None, convention: str | None = None, gains: bool = False, order=None,
            profiles: bool = True, progress=None, tip: str | None = None, root: str | None = None,
            sweep=None) -> Analysis:
    """Which parameters can `method` identify on `robot` with these poses?

    `robot` is a robot (name, path or `Robot`) built into an experiment with the other
    arguments (see `kinident.experiment`), or an `Experiment` itself. `order` changes the
    incremental order (code names or table symbols, each free parameter once). `profiles`
    runs the finite-move checks (the estimated set, question 2). `progress`, if given, is called
    with a short message during every step that can take more than a few seconds.
    `sweep`: pose counts ('4,8,16' or a sequence) for the rank against the number of poses, at
    the first k poses of the experiment (whose default pose count is then the largest).
    """
    counts = parse_counts(sweep) if sweep is not None else None
    if counts is not None and poses is None and poses_file is None and not isinstance(robot, Experiment):
        poses = counts[-1]
    if isinstance(robot, Experiment):
        only_experiment(method=method, options=options, poses=poses, poses_file=poses_file, group=group, rod=rod,
                        fix=fix, convention=convention, gains=gains or None, seed=seed or None, tip=tip,
                        root=root)
        exp = robot
    else:
        exp = experiment(robot, method, options, fix=fix, poses=poses, poses_file=poses_file, group=group, rod=rod,
                         seed=seed, convention=convention, gains=gains, tip=tip, root=root)
    order = parse_order(order, exp) if order is not None else None
    say = progress if progress is not None else (lambda msg: None)
    with single_thread_blas():
        given, (exp, snaps) = exp, snapped_experiment(exp)
        dirs = complement_directions(exp.model, exp.Q[0]) if exp.n_poses else []
        say("first-order factor")
        known = [p.name for p in exp.model.active_parameters if p.name in exp.known]
        F = accumulate(exp, robot_columns(exp, twist_columns(exp, dirs), also=known), progress)
        result = classify(exp, order=order, F=F, progress=progress)
        comp = completeness(exp, F, dirs)
        if comp.complete_rank > comp.rank:
            comp.conventions = other_conventions(exp, comp, progress)
        needs_ref = any(p.status is not Status.IDENTIFIABLE for p in result.parameters) or exp.known
        reference = reference_poses(exp, max(REFERENCE_POSES, min(exp.n_poses, REFERENCE_MAX))) if needs_ref else None
        assign_causes(exp, result, reference_statuses(reference, result.order), comp, reference)
        est = None
        if profiles:
            say("finite-move checks")
            est = estimated_set(exp, result, progress)
            apply_estimated(result, est)
        rows = _all_rows(exp, result, reference, comp, F, len(dirs), known, progress)
        if snaps:
            _rounding_notes(given, result, order, progress)
    warnings = list(exp.warnings) + list(result.warnings) + finite_warnings(result, est)
    notes = list(exp.notes) + ([describe(given.robot, snaps)] if snaps else []) + immobility_notes(exp) + completeness_notes(exp, comp) + estimated_notes(exp, result, est)
    swept = rank_sweep(exp, counts) if counts is not None else None
    if swept is not None:
        notes.append(swept.text())
    return Analysis(robot=exp.model.name, method=exp.method.name, poses=exp.n_poses, rank=result.rank,
                    condition_number=result.condition_number, singular_values=result.singular_values,
                    parameters=rows, warnings=warnings, notes=notes, experiment=exp, estimated=est,
                    completeness=comp, sweep=swept)


def _all_rows(exp: Experiment, result, reference, comp=None, F=None, n_twists=0, known=(),
              progress=None) -> list[ParameterStatus]:
    """The table: the classified free parameters, the known ones (with the status each would
    have were it unknown) and the computed ones, in the incremental order."""
    by_name = {p.name: p for p in result.parameters}
    if_free = {}
    if exp.known:
        freed = replace(exp, known={})
        Ff = None
        if F is not None:  # the known columns were folded in with the others: no second pass
            at = {nm: k for k, nm in enumerate(exp.names)}
            at.update({nm: F.p + n_twists + k for k, nm in enumerate(known)})
            Ff = select(F, freed, [at[nm] for nm in freed.names])
        loose = classify(freed, order=_order_with(freed, result.order), F=Ff, progress=progress)
        ref = reference_statuses(replace(reference, known={}) if reference is not None else None, loose.order)
        assign_causes(freed, loose, ref, None, reference, only=set(exp.known))
        if_free = {p.name: p for p in loose.parameters if p.name in exp.known}
    rows, rank = [], 0
    for p in exp.model.active_parameters:
        if p.name in by_name:
            continue
        if p.name in exp.known:
            free = if_free.get(p.name)
            note = f"known: {exp.known[p.name]:g} {p.unit.si}".rstrip()
            if free is not None and free.relation is not None and free.relation.kind in ("scale", "partial-scale"):
                note += "; " + _reference_note(free, result)
            elif free is not None and free.note:
                note += f"; if unknown: {free.note}"
            row = ParameterStatus(p, Status.KNOWN, 0, note=note, known_value=exp.known[p.name], if_free=free)
        else:
            row = ParameterStatus(p, Status.COMPUTED, 0, note="computed from the loop: a passive joint's variable")
        by_name[p.name] = row
    for name in _order_with(exp, result.order, computed=True):
        row = by_name[name]
        if row.status in (Status.KNOWN, Status.COMPUTED):
            row.rank = rank
        rank = row.rank
        rows.append(row)
    return rows


def _rounding_notes(given: Experiment, result, order, progress=None) -> None:
    """Rows whose status holds only within the rounding of the nominal values say so."""
    raw = {p.name: p for p in classify(given, order=order, progress=progress).parameters}
    for p in result.parameters:
        q = raw.get(p.name)
        if q is not None and q.status is not p.status:
            p.rounding_note = (f"holds only within the rounding of the nominal values; at the values exactly as "
                               f"given: {q.status.value}")


def _reference_note(free: ParameterStatus, result) -> str:
    """A known length whose if-unknown relation is a scale: does knowing it pin that scale?"""
    others = [q.symbol for q in result.parameters
              if q.relation is not None and q.relation.kind in ("scale", "partial-scale")]
    what = "all lengths" if free.relation.kind == "scale" else ", ".join(free.relation.scaled_symbols)
    head = f"the length reference: were it unknown, a change of it would be a common scale of {what}"
    if others:
        return head + f"; known, it does not pin that scale: {', '.join(others)} take{'s' * (len(others) == 1)} its place"
    return head + "; known, it pins that scale (to first order; the Estimated column says what holds for finite moves)"


def _order_with(exp: Experiment, order: list[str], computed: bool = False) -> list[str]:
    """`order` (of free parameters) with the model's other active parameters put back at their
    table positions relative to it."""
    names = [p.name for p in exp.model.active_parameters
             if computed or p.name not in exp.computed]
    free = [nm for nm in order if nm in names]
    slots = iter(free)
    return [next(slots) if nm in set(free) else nm for nm in names]


def parse_order(order, exp: Experiment) -> list[str]:
    """'a0,d1,...' or a list (code names or table symbols) -> code names, each free parameter once."""
    items = [t.strip() for t in order.split(",")] if isinstance(order, str) else list(order)
    out = []
    for key in items:
        p = lookup(exp.free, str(key))
        if p is None:
            known = lookup(exp.model.parameters, str(key))
            why = "it is known or computed, not an unknown" if known is not None else "unknown parameter"
            raise InputError(f"{key!r}: {why}", "--order")
        if p.name in out:
            raise InputError(f"{key!r} is listed twice", "--order")
        out.append(p.name)
    missing = [p.symbol for p in exp.free if p.name not in out]
    if missing:
        raise InputError(f"must list every unknown parameter once; missing {', '.join(missing)}", "--order")
    return out


__all__ = ["Analysis", "analyze", "parse_order"]
