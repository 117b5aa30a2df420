"""What a calibration estimates: ONE function, `fit_parameters`, turns an analysis at the data's
own poses into the parameters to estimate and the regroupings, so that the rule lives in one place.

From the analysis' two questions (docs/analysis.md):
- ○ identifiable and in the analysis' estimated set (question 2: identified for finite moves,
  with all the others of the set free): estimated. A ○ parameter that left that set (absorbed
  exactly by the others for finite moves) is held nominal, and the report says what absorbs it.
- ● weak (dependent at first order only): estimated only with `include_weak`, and then only
  those the analysis found can be added alone; of a group that cannot be added together, the
  first in table order is added and the others held. Otherwise held nominal, and its
  first-order effect is carried by the partners its relation names.
- ◎ combination: held nominal; each kept partner j of its relation (column k = Σ b_j·column j)
  carries it, since the data see φ_j + b_j·φ_k: "D2 carries D2 + D3". A scale relation (all
  lengths) has no carrier: the parameter sets the scale and stays nominal.
- × unidentifiable: held nominal. Known (`--fix`, the method's rod): at their values.
  Computed (a passive joint's angle): not a parameter of the fit.
The method's own unknowns (points, plane) are always estimated (the analysis projects them out).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..analysis import FiniteMoves, RelationKind, Status
from ..analysis.relations import coefficient
from ..model import Parameter


@dataclass(frozen=True)
class Regrouping:
    """A kept parameter and the ◎ (or excluded ●) parameters whose effect it carries."""

    carrier: Parameter
    carried: tuple[tuple[Parameter, float], ...]  # (parameter, b): the data see carrier + b·parameter

    @property
    def text(self) -> str:
        terms = "".join(_term(b, p.symbol) for p, b in self.carried)
        return f"{self.carrier.symbol} carries {self.carrier.symbol}{terms}"


def _term(b: float, symbol: str) -> str:
    op = "+" if b >= 0 else "−"
    c = abs(b)
    return f" {op} {symbol}" if abs(c - 1.0) < 1e-9 else f" {op} {coefficient(c)}·{symbol}"


@dataclass(frozen=True)
class FitParameters:
    estimated: tuple[Parameter, ...]  # robot parameters to estimate, table order
    regroupings: tuple[Regrouping, ...]
    held: dict  # name -> why it stays at its nominal or known value
    statuses: dict  # name -> Status, for every row of the analysis

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.estimated)


def fit_parameters(analysis, include_weak: bool = False) -> FitParameters:
    """The parameters to estimate and the regroupings, from `analysis` (kinident.analyze at
    the data's poses). This is the one place that decides; see the module docstring."""
    estimated, held, statuses = [], {}, {}
    carried: dict[str, list] = {}
    records = {p.name: p.parameter for p in analysis.parameters}
    q2 = analysis.estimated  # question 2; None when the analysis skipped the finite-move checks
    left = set(q2.left) if q2 is not None else set()
    weak_ok = _weak_to_add(q2) if (q2 is not None and include_weak) else None
    for row in analysis.parameters:
        p, st = row.parameter, row.status
        statuses[p.name] = st
        if st in (Status.COMBINATION, Status.WEAK) and q2 is not None and p.name in q2.names:  # kept instead of a partner (ties.py)
            estimated.append(p)
        elif st is Status.IDENTIFIABLE and p.name in left:
            movers = ", ".join(records[m].symbol if m in records else m
                               for m in q2.verdicts[p.name].absorbed_by) if p.name in q2.verdicts else ""
            held[p.name] = "○ but absorbed for finite moves" + (f" by {movers}" if movers else "") + ": stays nominal"
        elif st is Status.IDENTIFIABLE or (st is Status.WEAK and include_weak and
                                           (weak_ok is None or p.name in weak_ok)):
            estimated.append(p)
        elif st is Status.WEAK and include_weak:
            held[p.name] = _why_not_weak(q2, p.name, weak_ok, records)
        elif st is Status.KNOWN:
            held[p.name] = "known"
        elif st is Status.COMPUTED:
            held[p.name] = "computed by the method"
        elif st is Status.UNIDENTIFIABLE:
            held[p.name] = "× unidentifiable: stays nominal"
        elif row.relation is not None and row.relation.kind is RelationKind.SCALE:
            held[p.name] = "◎ sets the scale of all lengths: stays nominal"
        else:
            mark = "◎" if st is Status.COMBINATION else "● weak (estimated with --include-weak)"
            partners = row.relation.partners if row.relation is not None else {}
            names = ", ".join(records[nm].symbol for nm in partners) if partners else "none"
            held[p.name] = f"{mark}: stays nominal; carried by {names}"
            for nm, b in partners.items():
                carried.setdefault(nm, []).append((p, float(b)))
    est_names = {p.name for p in estimated}
    regroup = tuple(Regrouping(records[nm], tuple(items)) for nm, items in carried.items() if nm in est_names)
    return FitParameters(tuple(estimated), regroup, held, statuses)


def _why_not_weak(q2, name: str, added: set[str], records: dict) -> str:
    symbol = lambda nm: records[nm].symbol if nm in records else nm  # noqa: E731
    v = q2.weak_alone.get(name)
    if v is None or v.verdict is not FiniteMoves.IDENTIFIED:
        by = ", ".join(symbol(m) for m in v.absorbed_by) if v is not None else ""
        return "● absorbed for finite moves even alone" + (f" (by {by})" if by else "") + ": stays nominal"
    partners = sorted({m for g in q2.weak_groups if name in g for m in g if m != name and m in added})
    return f"● cannot be added together with {', '.join(symbol(m) for m in partners)}: stays nominal"


def _weak_to_add(q2) -> set[str]:
    """The ● parameters that can be added alone, less those that would complete a conflicting
    group with one added before them (table order)."""
    out: list[str] = []
    for w in q2.can_add_alone():
        if not any(set(g) <= {*out, w} for g in q2.weak_groups):
            out.append(w)
    return set(out)


__all__ = ["FitParameters", "Regrouping", "fit_parameters"]
