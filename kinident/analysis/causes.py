"""Why a parameter is not identifiable: detectors that look at the mechanism's geometry, the
poses and the Jacobian — never at the robot's name. Each gives a cause and a plain note with
the remedy (an `Explanation`). In the order they are tried:

- immobility: the parameter sits next to a joint that does not move in these poses (its
  readings span less than IMMOBILE); the note gives the joint's travel.
- excitation: a large set of well-spread poses makes it identifiable.
- absorbed: its column lies in the span of the method's own unknowns (the unknown point takes up
  d1 and θ1 of a fixed-point experiment; an unknown plane takes up d1): the note names them.
- no-effect: no effect on the measurement at any order.
- second-order: the ● case, dependent at first order only.
- linear-entry: the relation is a common scale of all lengths, or of a subset of them.
- parallel-axis: the relation group is made of translations along joint axes that are parallel
  in every pose (a chain D2 + D3 + D4 is one group, and one combination).
- four-bar: translations along link x axes that stay parallel in every pose of a closed loop.
- redundant: an exact dependency none of the above explains (a free base frame that duplicates
  the first link's parameters).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..kinematics import walk
from ..kinematics.ik import TOL as IK_TOL
from .classify import classify, first_order_statuses
from .rank import RTOL, orthonormal_basis
from .relations import combination
from .status import Cause, RelationKind, Status
from .table import Explanation

IMMOBILE = 1e-9  # rad or m: a joint whose readings span less than this does not move
ROUNDING_TRAVEL = IK_TOL  # rad or m: a travel below the IK's own tolerance is its rounding, printed as 0
PARALLEL = 1e-9  # |sin| between two world axes below which they are parallel (exact geometry)
ABSORBED = 1e-6  # an unknown whose share of the absorbed column is below this is not named


def immobile_joints(setup) -> list[int]:
    robot = setup.model
    Q = setup.Q
    return [i for i in range(robot.n) if not robot.joints[i].passive and np.ptp(Q[:, i]) < IMMOBILE]


def fused_parameters(robot, joint: int) -> set[str]:
    """Parameters of the steps between the neighbours of an immobile joint: fixed to each other."""
    var_steps = [k for k, s in enumerate(robot.steps) if s.joint >= 0]
    by_joint = {robot.steps[k].joint: k for k in var_steps}
    lo = by_joint.get(joint - 1, -1)
    hi = by_joint.get(joint + 1, len(robot.steps))
    names = robot.all_parameter_names
    return {names[robot.steps[k].param] for k in range(lo + 1, hi) if robot.steps[k].param >= 0}


def _step_of(robot, name):
    at = robot.index(name)
    for k, s in enumerate(robot.steps):
        if s.param == at:
            return k, s
    return None, None


_WALKS: dict = {}  # one recorded walk per experiment being explained (64 poses)


def _walk_of(setup):
    key = id(setup)
    if key not in _WALKS or _WALKS[key][0] is not setup:
        _WALKS.clear()  # keep only the experiment at hand
        _WALKS[key] = (setup, walk(setup.model, setup.Q[: min(len(setup.Q), 64)], record=True))
    return _WALKS[key][1]


def _parallel_translations(setup, names: list[str], axis: int | None) -> bool:
    """All named parameters are translations (along `axis` if given) with world axes parallel
    in every pose."""
    robot = setup.model
    w = _walk_of(setup)
    dirs = []
    for nm in names:
        k, s = _step_of(robot, nm)
        if s is None or s.kind != "P" or (axis is not None and s.axis != axis):
            return False
        dirs.append(np.broadcast_to(w.step_axis[k], w.origin.shape))
    return all(np.all(np.linalg.norm(np.cross(dirs[0], d), axis=1) < PARALLEL) for d in dirs[1:])


def absorbing_unknowns(setup, F, k: int) -> list[str]:
    """The method unknowns that take up free parameter k's column entirely (empty if they do
    not: its raw column is not in their span, or it has no effect at all)."""
    if F.m == 0:
        return []
    raw = F.R[:, F.m + k]
    smax = float(np.linalg.norm(F.R, 2)) if F.R.size else 0.0
    if np.linalg.norm(raw) <= RTOL * smax:
        return []  # no effect at all, with or without the unknowns
    U = orthonormal_basis(F.R[:, : F.m])
    if np.linalg.norm(raw - U @ (U.T @ raw)) > RTOL * smax:
        return []
    c, *_ = np.linalg.lstsq(F.R[:, : F.m], raw, rcond=None)
    share = np.abs(c) * np.linalg.norm(F.R[:, : F.m], axis=0)
    return [setup.unknowns[j].name for j in np.flatnonzero(share > ABSORBED * share.max())]


def _group_rows(result, gid):
    return [p for p in result.parameters if p.group == gid]


def _group_combination(result, gid) -> str | None:
    """The one identifiable combination of a group with a single kept member (D1 + D2 − D3 − D4)."""
    rows = _group_rows(result, gid)
    kept = [p for p in rows if p.status is Status.IDENTIFIABLE]
    dep = [p for p in rows if p.relation is not None]
    if len(kept) != 1 or any(set(p.relation.partners) != {kept[0].name} for p in dep):
        return None
    terms = [(kept[0].symbol, 1.0)] + [(p.symbol, p.relation.partners[kept[0].name]) for p in dep]
    return combination(terms)


def scale_note(setup, p, known_lengths: list[str]) -> str:
    rel = p.relation
    what = "all lengths" if rel.kind is RelationKind.SCALE else ", ".join(rel.scaled_symbols)
    scaled = list(rel.scaled_symbols) if p.symbol in rel.scaled_symbols else [*rel.scaled_symbols, p.symbol]
    head = (f"the lengths enter linearly: {', '.join(scaled)} can be scaled together without changing the "
            f"measurements{' (all lengths)' if rel.kind is RelationKind.SCALE else ''}, and a change of {p.symbol} is one of "
            "that scale")
    if known_lengths:
        ref = (f"the known {', '.join(known_lengths)} {'does' if len(known_lengths) == 1 else 'do'} not pin this "
               f"scale of {what}: ")
    else:
        ref = "no length is known: "
    return (f"{head}; only their ratios are identifiable; {ref}give one of them as known (--fix NAME=VALUE), or "
            "measure with two known, different lengths (rods of known lengths: --method multi-rod)")


def explain(setup, result, reference: dict | None, comp=None, reference_exp=None, only=None) -> dict:
    """name -> Explanation (cause and note) of every parameter of a classification `result`
    that is not identifiable.
    `reference`: name -> independent (bool) in an analysis with many well-spread poses (or None).
    `comp`: the completeness analysis (for the convention remedies it can vouch for);
    `reference_exp`: the reference poses themselves (a joint that the method never moves, such
    as a SCARA's quill on contact poses, is immobile there too: the cause is still immobility).
    `only`: explain only these parameters (names)."""
    try:
        return _explain(setup, result, reference, comp, reference_exp, only)
    finally:
        _WALKS.clear()  # the cached walk must not keep the experiment alive


def _explain(setup, result, reference, comp, reference_exp, only) -> dict:
    still = immobile_joints(setup)
    fused = {nm: i for i in still for nm in fused_parameters(setup.model, i)}
    ref_still = set(immobile_joints(reference_exp)) if reference_exp is not None else set()
    pos = {nm: k for k, nm in enumerate(setup.names)}
    F = result.factor
    known_lengths = [setup.model.parameter(nm).symbol for nm in setup.known if setup.model.parameter(nm).is_length]
    rows = [p for p in result.parameters if only is None or p.name in only]
    parallel = any(p.relation is not None and p.relation.kind is RelationKind.LINEAR for p in rows)
    hayati = _hayati_gain(setup, result, comp) if parallel else ""
    out = {}
    for p in rows:
        rel = p.relation
        if p.status is Status.IDENTIFIABLE:
            continue
        absorbed = absorbing_unknowns(setup, F, pos[p.name]) if F is not None and rel is None else []
        if p.name in fused and (reference is None or reference.get(p.name)):
            i = fused[p.name]
            cause = Cause.IMMOBILITY
            note = (f"joint {i + 1} does not move in these poses ({travel_text(setup, i)}): move it, or merge "
                    "its neighbouring links into one virtual link")
        elif reference is not None and reference.get(p.name):
            cause = Cause.EXCITATION
            note = ("these poses do not excite it; it is identifiable with a large set of well-spread poses: "
                    "measure more or better-spread poses")
        elif absorbed:
            cause = Cause.ABSORBED
            note = (f"absorbed by the method's unknowns ({', '.join(absorbed)}): its effect is the same at every "
                    "pose as a change of them")
        elif p.status is Status.UNIDENTIFIABLE:
            cause = Cause.NO_EFFECT
            note = "no effect on the measurement, at any order"
        elif p.status is Status.WEAK:
            cause = Cause.SECOND_ORDER
            rel_txt = f" ({rel.symbols})" if rel else ""
            note = (f"dependent at first order{rel_txt} but not exactly: the residual along the relation "
                    f"grows like ε^{p.order}; converges, but not completely calibrated")
        elif rel is not None and rel.kind.is_scale:
            cause = Cause.LINEAR_ENTRY
            note = scale_note(setup, p, known_lengths)
        elif rel is not None and _parallel_translations(setup, [r.name for r in _group_rows(result, p.group)], 2):
            cause = Cause.PARALLEL_AXIS
            combo = _group_combination(result, p.group) or rel.symbols
            note = f"translations along parallel joint axes: only {combo} is identifiable"
            if hayati:
                note += f"; {hayati}"
        elif rel is not None and setup.model.closed and _parallel_translations(setup, [p.name, *rel.partners], 0):
            cause = Cause.FOUR_BAR
            note = f"parallelogram loop: links stay parallel, only {rel.symbols} is identifiable"
        elif p.name in fused and fused[p.name] in ref_still:  # the method itself never moves that joint
            i = fused[p.name]
            cause = Cause.IMMOBILITY
            note = (f"joint {i + 1} does not move in these poses ({travel_text(setup, i)}), nor "
                    "in any this method makes: merge its neighbouring links into one virtual link")
        else:
            cause = Cause.REDUNDANT
            note = (f"duplicates {rel.symbols}: the same motion is described twice" if rel else
                    "duplicates other parameters")
        out[p.name] = Explanation(cause=cause, note=note)
    return out


def _hayati_gain(setup, result, comp) -> str:
    """The Hayati remedy, said only when it is true at these poses: Hayati's parameterisation has
    a higher rank and none of its own relations is a parallel-axis one (it cannot replace a
    prismatic row's d, for one, so a SCARA's quill keeps its parallel-axis dependency)."""
    if comp is None or setup.robot.convention == "hayati" or "hayati" not in comp.experiments:
        return ""
    h = comp.conventions["hayati"]
    if h.get("rank") is None or h["rank"] <= result.rank:
        return ""
    hexp = comp.experiments["hayati"]
    hres = classify(hexp, F=comp.factors.get("hayati"), higher=False)  # the factor of its own pass
    for q in hres.parameters:
        if q.relation is not None and _parallel_translations(hexp, [q.name, *q.relation.partners], 2):
            return ""
    return f"Hayati's β (--convention hayati) removes this (rank {h['rank']} there, {result.rank} here)"


def reference_poses(setup, count: int):
    """`count` fresh, well-spread valid poses of the experiment (None if the method cannot make
    them, e.g. an unreachable target)."""
    try:
        return setup.make_poses(count, np.random.default_rng(12345))
    except InputError:  # no reference, so no excitation cause
        return None


def reference_statuses(reference, order: list[str] | None = None) -> dict | None:
    """First-order independence (name -> bool) at the reference poses (None: no reference)."""
    return None if reference is None else first_order_statuses(reference, order)


def travel_text(setup, i: int) -> str:
    """'travel 3e-05 rad' (m for a prismatic joint); 'travel 0' when it is rounding only."""
    travel = float(np.ptp(setup.Q[:, i]))
    unit = "m" if setup.model.joints[i].type == "P" else "rad"
    return "travel 0" if travel < ROUNDING_TRAVEL else f"travel {travel:.2g} {unit}"


def immobility_notes(setup) -> list[str]:
    """One line per joint that does not move in these poses, with its travel."""
    out = []
    for i in immobile_joints(setup):
        out.append(f"Joint {i + 1} does not move in these poses ({travel_text(setup, i)}): "
                   "the parameters next to it are fused (immobility).")
    return out


__all__ = ["absorbing_unknowns", "immobility_notes", "explain", "fused_parameters", "immobile_joints", "reference_poses",
           "reference_statuses", "scale_note"]
