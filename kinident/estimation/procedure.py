"""The calibration's two steps, shared by `calibrate` and the Monte Carlo trials, so that what a
simulation scores is what a user runs.

1. `decide`: what is estimated, from the structure (consistent.py: the analysis at
   nominal-consistent poses, with the finite-move checks and the first-order ties), never from
   the noise or the robot's errors.
2. `fit_estimated`: the maximum a posteriori fit under the tolerance prior (prior.py), from the
   closed-form starts; for the plane and the closed loop, whose fits can stop in a local minimum,
   from STARTS more starts drawn from the prior when the first does not reach the noise.

The scale. A joint-readings experiment with no known length that pins it sees only the ratios of
the lengths: the ◎ parameter whose relation is a common scale of lengths (the "scale setter")
has no effect on the data at all. Held at nominal it would pin the scale by its own tolerance
(0.5 mm on an 82 mm d6 is 0.6 % of every length), or, when it is the setup's (a door loop's d
along the hinge axis, 0 by assumption), by an assumption; it is estimated under the prior
instead, which then alone decides the scale: where the robot's lengths deviate least from
nominal (a few 1e-4 for an arm's tolerances), and the report says so.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..analysis import Analysis, RelationKind, Status, analyze
from ..methods import JointReadings
from ..methods.closed_loop import ClosedLoop
from ..methods.plane import Plane
from .consistent import nominal_consistent
from .fit import Fit, fit
from .parameter_set import FitParameters, fit_parameters
from .prior import carrier_sizes

STARTS = 4  # more starts for the plane and the closed loop when the first fit does not reach the noise
REACHED = 1.5  # the fit reaches the noise when its RMS residual is below this × the stated noise
START_SEED = 20261221  # the extra starts are drawn from a fixed generator: the same data, the same result


@dataclass(frozen=True, kw_only=True)
class Decision:
    """What is estimated, and the analysis it was decided on."""

    analysis: Analysis
    parameters: FitParameters
    notes: tuple[str, ...] = ()
    prior_scale: str = ""  # what the scale setter scales, when it is estimated under the prior alone
    prior_setter: str = ""  # its name


def decide(exp, obs, include_weak: bool = False, progress=None) -> Decision:
    """The analysis at nominal-consistent poses and the parameters it says to estimate (the scale
    setter of a joint-readings experiment included, under the prior: module docstring)."""
    at, notes = nominal_consistent(exp, obs)
    analysis = analyze(at, progress=progress)
    est = fit_parameters(analysis, include_weak)
    setter = scale_setter(analysis) if exp.method.observes is JointReadings else None
    rel = analysis.parameter(setter).relation if setter is not None else None
    if rel is not None and np.isfinite(exp.prior_sd([nm for nm in rel.scaled if nm != setter])).any():
        # the prior of the robot's lengths in the scale decides it (the setter itself may be the
        # setup's, a door loop's d along the hinge axis, with no prior of its own)
        p = exp.model.parameter(setter)
        what = "all lengths" if rel.kind is RelationKind.SCALE else ", ".join(rel.scaled_symbols)
        order = {q.name: k for k, q in enumerate(exp.model.active_parameters)}
        held = {k: v for k, v in est.held.items() if k != setter}
        est = replace(est, estimated=tuple(sorted((*est.estimated, p), key=lambda q: order[q.name])), held=held)
        notes.append(f"no length pins the common scale of {what}: the data see only their ratios, so {p.symbol}, "
                     "which sets it, is estimated under the prior alone (the scale where the lengths deviate least "
                     "from nominal; its σ is the prior's)")
        return Decision(analysis=analysis, parameters=est, notes=tuple(notes), prior_scale=what,
                        prior_setter=setter)
    return Decision(analysis=analysis, parameters=est, notes=tuple(notes))


def scale_setter(analysis: Analysis) -> str | None:
    """The ◎ parameter whose relation is a common scale of lengths, if the experiment has one."""
    for p in analysis.parameters:
        if p.status is Status.COMBINATION and p.relation is not None and p.relation.kind.is_scale:
            return p.name
    return None


def fit_estimated(exp, obs, decision: Decision, solver: str = "lm", loss: str = "linear", log=None,
                  starts: bool = True) -> tuple[Fit, list[str]]:
    """The fit of the decided parameters under the prior (module docstring), and its notes."""
    est = decision.parameters
    prior = carrier_sizes(exp, est)
    f = fit(exp, obs, est.names, solver, loss, exp.noise, log, est=est, prior=prior)
    notes = []
    if starts and isinstance(exp.method, (Plane, ClosedLoop)) and not _reached(f):
        f, k = _best_of_starts(f, exp, obs, est, prior, solver, loss)
        notes.append(f"the fit did not reach the noise from the closed-form start; {STARTS} more starts drawn from "
                     f"the prior: the best is reported (start {k}; start 0 is the closed-form one)")
    return f, notes


def _reached(f: Fit) -> bool:
    noise = f.exp.noise
    if noise is None:
        return True  # nothing to compare with (the goodness-of-fit check says so)
    return f.length_rms <= REACHED * noise.length


def _best_of_starts(first: Fit, exp, obs, est, prior, solver, loss) -> tuple[Fit, int]:
    """The lowest-cost fit over the closed-form start and STARTS starts with the robot
    parameters drawn from the prior about nominal."""
    rng = np.random.default_rng(START_SEED)
    best, best_k = first, 0
    idx = np.array([exp.model.index(nm) for nm in est.names], dtype=int)
    for k in range(1, STARTS + 1):
        v = first.problem.v0.copy()
        draw = rng.standard_normal(len(idx)) * np.where(np.isfinite(prior), prior, 0.0)
        v[idx] = exp.model.values[idx] + draw
        f = fit(exp, obs, est.names, solver, loss, exp.noise, at=(v, first.problem.u0), est=est, prior=prior)
        if f.solution.converged and f.solution.cost < best.solution.cost:
            best, best_k = f, k
    return best, best_k


__all__ = ["Decision", "REACHED", "STARTS", "decide", "fit_estimated", "scale_setter"]
