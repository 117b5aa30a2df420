"""Question 2, the estimated set: the ○ parameters plus the method's unknowns, which is what a
calibration estimates. Is every one of them identifiable for finite moves, with all the others
of the set free? And which ● parameters could be added to it, alone or together?

1. Every member is tested (finite.py): fixed at nominal ± δ, the rest of the set refitted.
   An absorbed robot parameter leaves the set (the first in table order, as the incremental
   table excludes parameters as they appear); the others that were absorbed are tested again
   against the smaller set, until none is. Fewer free parameters can only make absorption
   harder, so members found identified stay identified.
2. Each ● parameter w is tested alone: w fixed at nominal ± δ, the estimated set refitted. If
   every such refit stays above the floor, w can be added alone (`--include-weak`); if one is
   absorbed, the report names what moves (the PUMA one-point wrist: α5 is absorbed by D5 and
   a common scale of the lengths, because the rod pins the scale at first order only).
   Testing w itself is enough: an exact dependency of the enlarged set that moves w is seen by
   fixing w, and one that does not move w was already one of the estimated set.
3. First-order ties (ties.py): a ◎ parameter whose tie to a kept partner holds to first order
   only is kept instead of that partner, when the partner is then absorbed exactly.
4. Groups: every pair of ● parameters that can be added alone is tested together (each fixed in
   turn, the other free); a pair with an absorbed member cannot be added together. If no pair
   conflicts, all of them are tested together.
5. Described twice (redundant.py): a ● parameter absorbed even alone, by robot and setup
   parameters only, whose absorbing values give the same tool point at every configuration, is
   the same motion described twice; the table marks it ◎ (cause: redundant).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations

from .finite import Test, Verdict, run
from .redundant import described_twice
from .refit_poses import RefitPoses, refit_poses
from .status import FiniteMoves, Status
from .ties import first_order_ties


@dataclass
class EstimatedSet:
    names: list[str]  # robot parameters in the set, table order
    unknowns: list[str]  # the method's unknowns (always estimated)
    verdicts: dict[str, Verdict]  # members, absorbed ex-members and unknowns
    left: list[str] = field(default_factory=list)  # robot parameters that left the set
    weak_alone: dict[str, Verdict] = field(default_factory=dict)  # each ●, added alone
    weak_groups: list[tuple[str, ...]] = field(default_factory=list)  # ● that cannot be added together
    weak_together: tuple[str, ...] = ()  # ● that can all be added together (when no group conflicts)
    swaps: list = field(default_factory=list)  # ties.Swap: ◎ parameters kept instead of a partner
    loose: list = field(default_factory=list)  # ◎ parameters whose tie holds to first order only, unmended
    refit: RefitPoses | None = None  # the poses the refits ran on (refit_poses.py)
    twice: dict[str, str] = field(default_factory=dict)  # ● described twice -> whose absorbed move shows it

    def can_add_alone(self) -> list[str]:
        return [w for w, v in self.weak_alone.items() if v.verdict is FiniteMoves.IDENTIFIED]

    def all_verdicts(self):
        yield from self.verdicts.values()
        yield from self.weak_alone.values()


def estimated_set(exp, result, progress=None) -> EstimatedSet:
    E = [p.name for p in result.parameters if p.status is Status.IDENTIFIABLE]
    W = [p.name for p in result.parameters if p.status is Status.WEAK]
    W0 = list(W)
    U = [p.name for p in exp.unknowns]
    poses = refit_poses(exp, E)
    tests = [Test(nm, tuple(x for x in E if x != nm)) for nm in E + U] + [Test(w, tuple(E)) for w in W]
    got = {(t.name, t.free): v for t, v in zip(tests, run(exp, tests, progress, poses))}
    verdicts = {t.name: got[(t.name, t.free)] for t in tests[: len(E) + len(U)]}
    weak = {t.name: got[(t.name, t.free)] for t in tests[len(E) + len(U):]}
    left: list[str] = []
    for _ in range(len(E)):
        absorbed = [nm for nm in E if verdicts[nm].verdict is FiniteMoves.ABSORBED]
        if not absorbed:
            break
        out = absorbed[0]
        E.remove(out)
        left.append(out)
        again = [nm for nm in absorbed[1:]] + [u for u in U if verdicts[u].verdict is FiniteMoves.ABSORBED]
        tests = [Test(nm, tuple(x for x in E if x != nm)) for nm in again] + [Test(w, tuple(E)) for w in W]
        for t, v in zip(tests, run(exp, tests, progress, poses)):
            (verdicts if t.name not in W else weak)[t.name] = v
    swaps, loose = first_order_ties(exp, result, E, weak, progress)  # ties.py: ◎ ties that hold to first order only
    if swaps:
        order = {nm: k for k, nm in enumerate(exp.names)}
        E.sort(key=order.__getitem__)
        for s in swaps:
            left.append(s.dropped)
            verdicts[s.dropped], verdicts[s.kept] = s.dropped_verdict, s.kept_verdict
            weak.pop(s.kept, None)
        W = [w for w in W if w in weak]
        for t, v in zip([Test(w, tuple(E)) for w in W], run(exp, [Test(w, tuple(E)) for w in W], progress)):
            weak[t.name] = v
    est = EstimatedSet(E, U, verdicts, left, weak, swaps=swaps, loose=loose, refit=poses)
    alone = est.can_add_alone()
    pairs = list(combinations(alone, 2))
    if pairs:
        tests = [Test(a, tuple(E) + (b,)) for a, b in pairs] + [Test(b, tuple(E) + (a,)) for a, b in pairs]
        res = run(exp, tests, progress, poses)
        n = len(pairs)
        for i, (a, b) in enumerate(pairs):
            if res[i].verdict is FiniteMoves.ABSORBED or res[n + i].verdict is FiniteMoves.ABSORBED:
                est.weak_groups.append((a, b))
    if len(alone) >= 2 and not est.weak_groups:
        if len(alone) > 2:
            tests = [Test(w, tuple(E) + tuple(x for x in alone if x != w)) for w in alone]
            res = run(exp, tests, progress, poses)
            if any(v.verdict is FiniteMoves.ABSORBED for v in res):
                est.weak_groups.append(tuple(alone))
        if not est.weak_groups:
            est.weak_together = tuple(alone)
    est.twice = described_twice(exp, est, W0)
    return est


__all__ = ["EstimatedSet", "estimated_set"]
