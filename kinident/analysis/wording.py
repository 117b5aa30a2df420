"""What the report says about question 2 (the estimated set) and about completeness: the
per-parameter fields and the notes, in one place so that the Markdown, CSV and JSON agree.

Words, not marks, answer question 2 (docs/analysis.md): ○ ● ◎ × keep their meaning in the
incremental table, and the "Estimated" column says "yes", "no: absorbed by …" (a ○ parameter
that left the set), "can be added alone" / "not even alone: absorbed by …" (a ● parameter), or
"undecided" with the refit's status. A row never says both "identifiable" and "not identifiable":
a ○ row that left the estimated set says "○ identifiable (first order)" in the table and "no:
absorbed" in the estimated column, two answers to two named questions.
"""
from __future__ import annotations

from .finite import DELTAS, STARTS
from .redundant import CHECK_POSES
from .refit_poses import MARGIN
from .status import Cause, FiniteMoves, Status
from .table import Explanation


def _sym(exp, names) -> list[str]:
    by = {p.name: p.symbol for p in (*exp.free, *exp.unknowns)}
    return [by.get(n, n) for n in names]


def absorbers(exp, v) -> str:
    """'D5 and a common scale of A2, A3, D4, point1_x, …' or the plain list of movers."""
    if not v.scale:
        return ", ".join(_sym(exp, v.absorbed_by))
    rest = [nm for nm in v.absorbed_by if nm not in v.scale]
    scale = "a common scale of " + ", ".join(_sym(exp, v.scale))
    return (", ".join(_sym(exp, rest)) + " and " + scale) if rest else scale


def estimated_text(exp, p) -> str:
    """The report's "Estimated" cell."""
    v = p.finite_check
    if p.status is Status.IDENTIFIABLE:
        if v is None:
            return "yes (finite moves not checked)" if p.estimated else ""
        if p.finite_moves is FiniteMoves.ABSORBED:
            return f"no: absorbed by {absorbers(exp, v)}"
        if p.finite_moves is FiniteMoves.UNDECIDED:
            return f"yes, undecided for finite moves ({v.message})"
        return "yes"
    if p.status in (Status.COMBINATION, Status.WEAK) and p.estimated:
        return "yes: kept instead of a partner (see the notes)"
    if p.status is Status.WEAK and v is not None:
        if p.finite_moves is FiniteMoves.IDENTIFIED:
            return "can be added alone (--include-weak)"
        if p.finite_moves is FiniteMoves.ABSORBED:
            return f"not even alone: absorbed by {absorbers(exp, v)}"
        return f"undecided alone ({v.message})"
    return ""


def _shown(exp, est, w: str):
    """(subject, its verdict): the absorbed move that shows `w` described twice."""
    by = est.twice[w]
    if by == w:
        return w, est.weak_alone[w]
    return by, next(s.dropped_verdict for s in est.swaps if s.kept == w)


def _twice_item(exp, est, w: str) -> str:
    by, v = _shown(exp, est, w)
    sym = _sym(exp, [w, by])
    return f"{sym[0]} (by {absorbers(exp, v)})" if by == w else f"{sym[0]} ({sym[1]} by {absorbers(exp, v)})"


def twice_explanation(exp, result, est) -> dict:
    """{name: Explanation} of the ● parameters described twice (redundant.py): what reproduces
    each, and why first order said ●."""
    out = {}
    rows = {p.name: p for p in result.parameters}
    for w in est.twice if est is not None else ():
        rel = rows[w].relation
        rel_txt = f" ({rel.symbols})" if rel is not None else ""
        by, v = _shown(exp, est, w)
        move = "it" if by == w else _sym(exp, [by])[0]
        out[w] = Explanation(cause=Cause.REDUNDANT, note=(
            f"the same motion described twice: a finite move of {move} is reproduced exactly, at every "
            f"configuration, by {absorbers(exp, v)}; the first-order relation{rel_txt} is not exact, the exact one "
            "is not linear"))
    return out


def finite_warnings(result, est) -> list[str]:
    if est is None:
        return []
    out = []
    stuck = [v for v in est.all_verdicts() if v.verdict is FiniteMoves.UNDECIDED]
    if stuck:
        out.append("finite-move checks undecided for " + ", ".join(
            f"{v.name} ({v.message}, {v.iterations} iterations)" for v in stuck)
            + ": their refits ended neither at the rounding floor nor clearly above it")
    return out


def _refit_poses(exp, est) -> str:
    """Which poses the refits used: all, or the D-optimal subset (refit_poses.py)."""
    r = est.refit
    if r is None or not r.partial:
        return f", on all {exp.n_poses} poses" if exp.n_poses else ""
    return (f", on {r.count} of the {exp.n_poses} poses: a D-optimal subset, {MARGIN:g} times the {r.full_rank} "
            "that give the estimated set full first-order rank")


def estimated_notes(exp, result, est) -> list[str]:
    if est is None:
        return []
    n_u = len(est.unknowns)
    unk = f" and the method's {n_u} unknowns" if n_u else ""
    ok = all(est.verdicts[nm].verdict is FiniteMoves.IDENTIFIED for nm in est.names + est.unknowns)
    out = [f"Estimated set: the {len(est.names)} identifiable parameters{unk}; "
           + ("every one is identified for finite moves" if ok else "see the Estimated column")
           + f" (each fixed at nominal ± {DELTAS[0]:g} and ± {DELTAS[1]:g} in scaled units, the rest refitted from "
           f"up to {STARTS} starts{_refit_poses(exp, est)}; docs/analysis.md)."]
    for nm in est.left:
        v = est.verdicts[nm]
        out.append(f"{_sym(exp, [nm])[0]} left the estimated set: a finite move of it is absorbed exactly by "
                   f"{absorbers(exp, v)}.")
    for s in est.swaps:
        k, j = _sym(exp, [s.kept, s.dropped])
        why = (f"a finite move of {k} is not absorbed by {j} (their tie holds to first order only)"
               if s.tie_verdict.verdict is not FiniteMoves.ABSORBED else
               f"{k} belongs to the measurement setup, {j} to the robot, which then keeps its nominal")
        out.append(f"{k} is kept instead of {j}: {why}, while {j} is absorbed exactly by "
                   f"{absorbers(exp, s.dropped_verdict)}.")
    if est.loose:
        out.append(f"{', '.join(_sym(exp, est.loose))}: tied to the estimated set at first order only (a finite move "
                   "is not absorbed exactly), and no swap mends it: held at nominal, its error is part of the floor.")
    bad_u = [u for u in est.unknowns if est.verdicts[u].verdict is FiniteMoves.ABSORBED]
    if bad_u:
        out.append(f"The method's unknowns {', '.join(bad_u)} are not identifiable for finite moves.")
    weak = list(est.weak_alone)
    if weak:
        alone = est.can_add_alone()
        never = [w for w in weak if est.weak_alone[w].verdict is FiniteMoves.ABSORBED and w not in est.twice]
        sw = {w: _sym(exp, [w])[0] for w in weak}
        if never:
            out.append("Weak parameters that cannot be added even alone: " + "; ".join(
                f"{sw[w]} (absorbed by {absorbers(exp, est.weak_alone[w])})" for w in never) + ".")
        if alone:
            txt = f"Weak parameters that can each be added alone (--include-weak): {', '.join(sw[w] for w in alone)}"
            if est.weak_groups:
                txt += "; not together: " + "; ".join(" with ".join(sw[w] for w in g) for g in est.weak_groups)
            elif est.weak_together:
                txt += "; also all together"
            out.append(txt + ".")
    if est.twice:
        out.append("Described twice (◎, first-order ● only; a finite move is reproduced exactly at "
                   f"{CHECK_POSES} random configurations within the limits, so no poses separate them): "
                   + "; ".join(_twice_item(exp, est, w) for w in est.twice) + ".")
    return out


def completeness_notes(exp, comp) -> list[str]:
    if comp is None:
        return []
    conv = exp.robot.convention
    txt = (f"Completeness: this parameterisation ({conv}) spans {comp.rank} of the {comp.complete_rank} directions "
           "a complete error model (6 per rigid segment, through the method's own equations) identifies at "
           "these poses")
    if comp.missing:
        txt += "; it lacks " + ", ".join(d.name for d in comp.missing)
    out = [txt + "."]
    others = []
    for c, info in comp.conventions.items():
        if info.get("rank") is None:
            others.append(f"{c}: not applicable ({info.get('why', '')})")
        else:
            lack = f", lacking {', '.join(info['missing'])}" if info["missing"] else ", complete"
            others.append(f"{c} {info['rank']} of {info['complete_rank']}{lack}")
    if others:
        out.append("The same poses in other conventions: " + "; ".join(others) + ".")
    return out


__all__ = ["completeness_notes", "estimated_notes", "estimated_text", "finite_warnings"]
