"""First-order ties: a ◎ or ● relation that holds at first order but not for finite moves, and
which side of it to keep.

A relation col_k = b·col_j with a huge coefficient is a tie at first order only. The textbook
case is a tracker's marker 0.13 mm off the last joint axis: θ6 moves the marker along the same
direction as tool_y, so tool_y "duplicates θ6 − 100000/13·tool_y" and is excluded as it appears;
but 0.5 mm of tool_y would need θ6 to turn 3.8 rad, far beyond the first order, so θ6 cannot
absorb it — whereas tool_x and tool_y absorb any turn of θ6 exactly (the marker is a point on
the flange). Keeping θ6 and dropping tool_y leaves a real tool_y error in the robot.

So the estimated set's choice is checked for finite moves (finite.py): every ◎ parameter k, and
a ● one whose partner j would have to move more than TIE_MOVE of its trust region to follow a
move δ of k (δ the finite check's larger step), is tested — fixed at ±δ, the estimated set
refitted (for a ● parameter that is its "added alone" test). If that is absorbed, the tie holds
and nothing changes. If not, the sides are swapped when the swap is exact the other way: with k
kept instead of j, j is absorbed for finite moves and k identified; a ◎ tie that no swap mends
is reported (it stays nominal, and its error is part of the floor).

The setup's side. When k is a parameter of the measurement setup (a tracker frame's base_z, the
marker's tool_y: `Method.environment`) tied to a robot parameter j (D1 + base_z), the sides are
swapped whenever that is exact, even if the tie holds: then j, which the setup duplicates, stays
at nominal (its tolerance prior's mean), and the setup's frame, unknown anyway, takes the fit.
"""
from __future__ import annotations

from dataclasses import dataclass

from .finite import ANGLE_BOUND, DELTAS, LENGTH_BOUND, Test, Verdict, run
from .status import FiniteMoves, RelationKind, Status

TIE_MOVE = 0.3  # of the partner's trust region (finite.py): below it a relation is well inside the first order


@dataclass(frozen=True, kw_only=True)
class Swap:
    """k kept instead of j: j is absorbed exactly by the set with k; k's tie to j is first order."""

    kept: str  # k, the ◎ parameter now estimated
    dropped: str  # j, its partner now held
    dropped_verdict: Verdict  # j fixed at ±δ, the set with k refitted: absorbed
    kept_verdict: Verdict  # k fixed at ±δ, the set with k refitted: identified
    tie_verdict: Verdict  # k fixed at ±δ, the set with j refitted: not absorbed


def _required_move(exp, k: str, j: str, b: float) -> float:
    """The partner's move (scaled units, as a fraction of its trust region) that follows a move
    of k by the finite check's larger step."""
    pk, pj = exp.model.parameter(k), exp.model.parameter(j)
    scale = lambda p: p.unit.scale(exp.model.reach)  # noqa: E731
    bound = LENGTH_BOUND if pj.is_length else ANGLE_BOUND
    return abs(b) * max(DELTAS) * scale(pk) / scale(pj) / bound


def first_order_ties(exp, result, E: list[str], weak: dict, progress=None) -> tuple[list[Swap], list[str]]:
    """(swaps, loose): the swaps that make every dropped ◎ or ● parameter absorbed for finite
    moves (module docstring), and the ◎ parameters whose tie holds to first order only with no
    swap to mend it (they stay nominal: a floor). `E` is the estimated set (robot parameters),
    updated in place; `weak`: the ● parameters' verdicts added alone to E."""
    env = exp.method.environment(exp)
    candidates = []
    for p in result.parameters:
        rel = p.relation
        if p.status not in (Status.COMBINATION, Status.WEAK) or rel is None or rel.kind is not RelationKind.LINEAR:
            continue
        partners = [j for j in rel.partners if j in E]
        far = [j for j in partners if _required_move(exp, p.name, j, rel.partners[j]) > TIE_MOVE]
        setup = p.name in env and any(j not in env for j in partners)  # the setup's parameter tied to the robot's
        if far or setup or (p.status is Status.COMBINATION and partners):
            first = [j for j in partners if j not in env] if setup else far
            order = sorted(first, key=lambda j: -abs(rel.partners[j])) + [j for j in partners if j not in first]
            candidates.append((p.name, order, setup))
    if not candidates:
        return [], []
    swaps, loose = [], []
    fresh = [k for k, _, _ in candidates if k not in weak]
    tested = dict(zip(fresh, run(exp, [Test(k, tuple(E)) for k in fresh], progress)))
    for k, order, setup in candidates:
        tie = weak.get(k) or tested[k]
        if tie.verdict is FiniteMoves.ABSORBED and not setup:
            continue
        for j in order if tie.verdict is not FiniteMoves.ABSORBED else [j for j in order if j not in env]:
            if j not in E:
                continue
            swapped = [k if x == j else x for x in E]
            vj, vk = run(exp, [Test(j, tuple(swapped)), Test(k, tuple(x for x in swapped if x != k))], progress)
            if vj.verdict is FiniteMoves.ABSORBED and vk.verdict is FiniteMoves.IDENTIFIED:
                E[:] = swapped
                swaps.append(Swap(kept=k, dropped=j, dropped_verdict=vj, kept_verdict=vk, tie_verdict=tie))
                break
        else:
            if tie.verdict is not FiniteMoves.ABSORBED and result_status(result, k) is Status.COMBINATION:
                loose.append(k)
    return swaps, loose


def result_status(result, name: str):
    return next(p.status for p in result.parameters if p.name == name)


__all__ = ["Swap", "TIE_MOVE", "first_order_ties"]
