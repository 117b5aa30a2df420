"""`kinident.analyze`: the analysis pipeline as one call, mirroring `identify analyze`."""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..blas import single_thread_blas
from ..errors import InputError
from ..io.text import plain
from ..methods import Experiment, as_experiment
from ..model import lookup
from ..version import __version__
from .causes import explain, immobility_notes, reference_poses, reference_statuses
from .classify import classify
from .complete import Completeness, complement_directions, completeness, other_conventions, twist_columns
from .estimated import EstimatedSet, estimated_set
from .factor import accumulate, robot_columns, select
from .rank import RTOL
from .status import RelationKind, Status
from .structure import describe, snapped_experiment
from .sweep import RankSweep, parse_counts, rank_sweep
from .table import TABLE_COLUMNS, ParameterStatus, row_dict, table_row
from .wording import completeness_notes, estimated_notes, finite_warnings, twice_explanation

# Well-spread poses used to tell "excitation" from structural causes: at least 64 (≥ 3 rows
# per pose against ≤ ~40 columns is generically full rank), at most REFERENCE_MAX.
REFERENCE_POSES = 64
REFERENCE_MAX = 200


@dataclass(frozen=True, kw_only=True)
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
            row = {k: v for k, v in row_dict(p).items() if k in TABLE_COLUMNS}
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
               "parameters": [row_dict(p) for p in self.parameters]}
        if self.completeness is not None:
            out["conventions"] = {"this": self.completeness.convention, **self.completeness.conventions}
        if self.estimated is not None:
            est = self.estimated
            out["estimated_set"] = {
                "parameters": list(est.names), "unknowns": list(est.unknowns), "left": list(est.left),
                "weak_alone": est.can_add_alone(), "weak_groups": [list(g) for g in est.weak_groups],
                "weak_together": list(est.weak_together),
                "described_twice": {k: list(v) for k, v in est.twice.items()},
                "refit_poses": est.refit.count if est.refit is not None else None}
        if e is not None:
            out.update({"version": __version__, "seed": e.seed, "reach_L": e.model.reach, "convention": e.robot.convention,
                        "settings": plain(e.settings), "options": plain(e.options.given()),
                        "unknowns": [u.name for u in e.unknowns], "known": {k: float(v) for k, v in e.known.items()},
                        "poses_source": e.source})
        out["notes"] = list(self.notes)
        out["warnings"] = list(self.warnings)
        return out


def _finite(x: float):
    return float(x) if np.isfinite(x) else None


def analyze(exp, method=None, options=None, *, order=None, profiles: bool = True, sweep=None, progress=None,
            **setup) -> Analysis:
    """Which parameters can the experiment's method identify on its robot at its poses?

    `exp`: an `Experiment` (`kinident.experiment`); or, for convenience, a robot (name, path or
    `Robot`) built into one with `method`, `options` and `setup`, the keywords of
    `kinident.experiment`. `order` changes the incremental order (code names or table symbols,
    each free parameter once). `profiles` runs the finite-move checks (the estimated set,
    question 2). `progress`, if given, is called with a short message during every step that
    can take more than a few seconds. `sweep`: pose counts ('4,8,16' or a sequence) for the
    rank against the number of poses, at the first k poses of the experiment (whose default
    pose count is then the largest).
    """
    counts = parse_counts(sweep) if sweep is not None else None
    exp = as_experiment(exp, method, options, {**setup, "progress": progress},
                        **({"poses": counts[-1]} if counts is not None else {}))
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
        why = explain(exp, result, reference_statuses(reference, result.order), comp, reference)
        est = None
        if profiles:
            say("finite-move checks")
            est = estimated_set(exp, result, progress)
        rounding = _rounding_notes(given, result, order, progress) if snaps else {}
        rows = _all_rows(exp, result, why, est, rounding, reference, F, len(dirs), known, progress)
    warnings = list(exp.warnings) + list(result.warnings) + finite_warnings(result, est)
    notes = (list(exp.notes) + ([describe(given.robot, snaps)] if snaps else []) + immobility_notes(exp)
             + completeness_notes(exp, comp) + estimated_notes(exp, result, est))
    swept = rank_sweep(exp, counts) if counts is not None else None
    if swept is not None:
        notes.append(swept.text())
    return Analysis(robot=exp.model.name, method=exp.method.name, poses=exp.n_poses, rank=result.rank,
                    condition_number=result.condition_number, singular_values=result.singular_values,
                    parameters=rows, warnings=warnings, notes=notes, experiment=exp, estimated=est,
                    completeness=comp, sweep=swept)


def first_order(exp: Experiment):
    """The incremental table at first order only (classify.Classification: the rank and the ○
    parameters are analyze's; ◎ and ● are not told apart, no finite-move checks, no causes), on
    the experiment as analyze takes it (rounding snapped). For checks that ask only which
    parameters are identifiable (the analysis at a calibrated robot)."""
    with single_thread_blas():
        return classify(snapped_experiment(exp)[0], higher=False)


def _all_rows(exp: Experiment, result, why: dict, est, rounding: dict, reference, F=None, n_twists=0, known=(),
              progress=None) -> list[ParameterStatus]:
    """The table: the classified free parameters, the known ones (with the status each would
    have were it unknown) and the computed ones, in the incremental order; each row built once."""
    why = {**why, **twice_explanation(exp, result, est)}
    by_name = {p.name: table_row(p, why.get(p.name), est, rounding.get(p.name, "")) for p in result.parameters}
    if_free = _if_free(exp, result, reference, F, n_twists, known, progress) if exp.known else {}
    free_rows = [p for p in _order_with(exp, result.order, computed=True)]
    rank = 0
    rows = []
    for name in free_rows:
        row = by_name.get(name)
        if row is None:
            p = exp.model.parameter(name)
            if name in exp.known:
                free = if_free.get(name)
                note = f"known: {exp.known[name]:g} {p.unit.si}".rstrip()
                if free is not None and free.relation is not None and free.relation.kind.is_scale:
                    note += "; " + _reference_note(free, result)
                elif free is not None and free.note:
                    note += f"; if unknown: {free.note}"
                row = ParameterStatus(parameter=p, status=Status.KNOWN, rank=rank, note=note,
                                      known_value=exp.known[name], if_free=free)
            else:
                row = ParameterStatus(parameter=p, status=Status.COMPUTED, rank=rank,
                                      note="computed from the loop: a passive joint's variable")
        rank = row.rank
        rows.append(row)
    return rows


def _if_free(exp: Experiment, result, reference, F, n_twists, known, progress) -> dict[str, ParameterStatus]:
    """The known parameters' rows were they unknown (the same poses; no second pass over them)."""
    freed = replace(exp, known={})
    Ff = None
    if F is not None:  # the known columns were folded in with the others
        at = {nm: k for k, nm in enumerate(exp.names)}
        at.update({nm: F.p + n_twists + k for k, nm in enumerate(known)})
        Ff = select(F, freed, [at[nm] for nm in freed.names])
    loose = classify(freed, order=_order_with(freed, result.order), F=Ff, progress=progress)
    ref = reference_statuses(replace(reference, known={}) if reference is not None else None, loose.order)
    why = explain(freed, loose, ref, None, reference, only=set(exp.known))
    return {p.name: table_row(p, why.get(p.name)) for p in loose.parameters if p.name in exp.known}


def _rounding_notes(given: Experiment, result, order, progress=None) -> dict[str, str]:
    """Rows whose status holds only within the rounding of the nominal values say so."""
    raw = {p.name: p for p in classify(given, order=order, progress=progress).parameters}
    out = {}
    for p in result.parameters:
        q = raw.get(p.name)
        if q is not None and q.status is not p.status:
            out[p.name] = (f"holds only within the rounding of the nominal values; at the values exactly as "
                           f"given: {q.status.value}")
    return out


def _reference_note(free: ParameterStatus, result) -> str:
    """A known length whose if-unknown relation is a scale: does knowing it pin that scale?"""
    others = [q.symbol for q in result.parameters if q.relation is not None and q.relation.kind.is_scale]
    what = "all lengths" if free.relation.kind is RelationKind.SCALE else ", ".join(free.relation.scaled_symbols)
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


__all__ = ["Analysis", "analyze", "first_order", "parse_order"]
