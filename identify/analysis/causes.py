"""Why a parameter is not identifiable: detectors that look at the mechanism's geometry, the
poses and the Jacobian — never at the robot's name. Each sets `cause` and a plain note with
the remedy.

- linear-entry: the relation scales every length (the notes' cause 1).
- parallel-axis: translations along consecutive parallel joint axes (d_i against d_{i+1}).
- four-bar: translations along link x axes that stay parallel in every pose of a closed loop.
- immobility: the parameter sits next to a joint that does not move in these poses.
- excitation: a large set of well-spread poses makes it identifiable.
- no-effect: no effect on the measurement at any order.
- second-order: the ● case, dependent at first order only.
- redundant: an exact dependency none of the above explains (e.g. a free base frame that
  duplicates the first link's parameters).
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..kinematics import walk
from ..model import Family
from .classify import first_order_statuses
from .status import Cause, Status

IMMOBILE = 1e-9  # rad or m: a joint whose readings span less than this does not move
PARALLEL = 1e-9  # |sin| between two world axes below which they are parallel (exact geometry)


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


def _parallel_translations(setup, names: list[str], axis: int | None) -> bool:
    """All named parameters are translations (along `axis` if given) with world axes parallel
    in every pose."""
    robot = setup.model
    w = walk(robot, setup.Q[: min(len(setup.Q), 64)], record=True)
    dirs = []
    for nm in names:
        k, s = _step_of(robot, nm)
        if s is None or s.kind != "P" or (axis is not None and s.axis != axis):
            return False
        dirs.append(np.broadcast_to(w.step_axis[k], w.origin.shape))
    return all(np.all(np.linalg.norm(np.cross(dirs[0], d), axis=1) < PARALLEL) for d in dirs[1:])


def assign_causes(setup, result, reference: dict | None) -> None:
    """Fill `cause` and `note` of every parameter of a classification `result`.
    `reference`: name -> independent (bool) in an analysis with many well-spread poses (or None)."""
    still = immobile_joints(setup)
    fused = {nm: i for i in still for nm in fused_parameters(setup.model, i)}
    for p in result.parameters:
        rel = p.relation
        if p.status is Status.IDENTIFIABLE:
            continue
        if p.name in fused and (reference is None or reference.get(p.name)):
            p.cause = Cause.IMMOBILITY
            p.note = (f"joint {fused[p.name] + 1} does not move in these poses: move it, or merge its "
                      "neighbouring links into one virtual link")
        elif reference is not None and reference.get(p.name):
            p.cause = Cause.EXCITATION
            p.note = ("these poses do not excite it; it is ○ with a large set of well-spread poses: "
                      "measure more or better-spread poses")
        elif p.status is Status.UNIDENTIFIABLE:
            p.cause = Cause.NO_EFFECT
            p.note = "no effect on the measurement, at any order"
        elif p.status is Status.WEAK:
            p.cause = Cause.SECOND_ORDER
            rel_txt = f" ({rel.symbols})" if rel else ""
            p.note = (f"dependent at first order{rel_txt} but not exactly: the residual along the relation "
                      f"grows like ε^{p.order}; converges, but not completely calibrated")
        elif rel is not None and rel.kind == "scale":
            p.cause = Cause.LINEAR_ENTRY
            p.note = ("the lengths enter linearly, so the whole geometry can be scaled: fix one length "
                      f"({p.symbol} here) or use two rods of known lengths (multi-rod)")
        elif rel is not None and _parallel_translations(setup, [p.name, *rel.partners], axis=2) \
                and all(abs(abs(c) - 1) < 1e-6 for c in rel.partners.values()):
            p.cause = Cause.PARALLEL_AXIS
            p.note = f"parallel consecutive axes: only {rel.symbols} is identifiable"
            if all(setup.model.parameter(nm).family is Family.D for nm in [p.name, *rel.partners]):
                p.note += "; Hayati's β (--convention hayati) removes this"
        elif rel is not None and setup.model.closed and _parallel_translations(setup, [p.name, *rel.partners], 0):
            p.cause = Cause.FOUR_BAR
            p.note = f"parallelogram loop: links stay parallel, only {rel.symbols} is identifiable"
        else:
            p.cause = Cause.REDUNDANT
            p.note = (f"duplicates {rel.symbols}: the same motion is described twice" if rel else
                      "duplicates other parameters")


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


__all__ = ["assign_causes", "fused_parameters", "immobile_joints", "reference_poses", "reference_statuses"]
