"""Post-fit checks: a wrong calibration must not look like a good one. Each finding is a warning
that names the parameter and the remedy.

- Goodness of fit: the RMS residual per length row against the stated noise; above GOODNESS ×
  the noise the model misses something (or the noise is larger than stated).
- Score tests (Rao's Lagrange-multiplier test) for every parameter the fit held fixed (×, ◎, ●,
  known, the rod): would freeing it lower the data's misfit significantly? With c⊥ the held
  column projected off the estimated columns and r the weighted residual, at the final point, the
  statistic T = (c⊥ᵀr)² / (s²·‖c⊥‖²) is χ²(1) when the parameter is right; it is reported
  above the χ²(1) quantile at SCORE_P / (the number tested) (Bonferroni: the chance of any false
  alarm stays below SCORE_P), and when the move it implies, c⊥ᵀr/‖c⊥‖², is a tolerance (within
  prior.BEYOND × the prior): a larger one is the residual of other held parameters found along a
  direction the data barely see, not this parameter's error. A column within ABSORBED of the
  estimated ones is structurally taken up by them and not tested.
- Scale: the median ratio calibrated/nominal of the robot's lengths; beyond 1 ± SCALE_TOL a known
  length (the rod, a --fix) is wrong, or the data are another robot's.
- Beyond the prior: a correction of more than prior.BEYOND × its tolerance.
- The analysis at the calibrated robot: when its first-order rank differs from the nominal one,
  the parameters whose status changed (identified only through the errors found, so they stay
  nominal; or no longer identified, which questions the nominal geometry).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..analysis import Status, first_order
from ..errors import InputError
from ..io.text import and_more
from ..methods import JointReadings
from ..model.conventions import parallel_rows
from ..model.parameters import unit_scales
from .consistent import nominal_consistent
from .prior import BEYOND, beyond_prior, carrier_sizes, likely_cause
from .validation import at_values

GOODNESS = 1.5
SCORE_P = 1e-3
ABSORBED = 1e-6  # ‖c⊥‖ / ‖c‖ below this: the held column is in the span of the estimated ones
SCALE_TOL = 0.01
HELD_OUT = 3.0  # a held-out error beyond this × the predicted one is reported
FLOOR_DOMINATES = 2.0  # the floor above this × the noise part (and the repeatability) is reported
LITTLE_GAIN = 0.7  # a predicted accuracy above this × the prior's own (nothing calibrated) is reported
WEAK_POSTERIOR = 0.5  # an estimate whose σ is above this × its prior σ is mostly the prior's
NEAR_PARALLEL = 0.02  # |sin| between consecutive axes (≈ 1.1°) below which d is ill-conditioned (not exactly parallel)
MAX_NAMED = 6  # parameters named in one warning at most


def _chi2_1(p: float) -> float:
    """The χ²(1) quantile exceeded with probability p: z², z the two-sided normal quantile."""
    from scipy.special import erfcinv

    return float(2.0 * erfcinv(p) ** 2)


def _sym(exp, names) -> str:
    return and_more([exp.model.parameter(nm).symbol for nm in names[:MAX_NAMED]], len(names))


def goodness(f, length_rms: float) -> list[str]:
    noise = f.exp.noise
    if noise is None or length_rms <= GOODNESS * noise.length:
        return []
    return [f"the fit leaves {length_rms * 1e6:.3g} µm RMS per coordinate against the stated noise of "
            f"{noise.length * 1e6:.3g} µm: the model misses something (a parameter held fixed, see the score "
            "tests; joint compliance under gravity: --compliance; outliers: --loss huber), or the noise is larger "
            "than stated"]


def score_tests(f, est, statuses: dict) -> list[str]:
    """The held parameters whose release would lower the cost significantly (module docstring)."""
    exp, P = f.exp, f.problem
    env = exp.method.environment(exp)  # the setup's held parameters: structural, no tolerance to test
    held = [p.name for p in exp.model.active_parameters
            if p.name not in est.names and p.name not in exp.computed and p.name not in env]
    if not held or P.M <= P.size:
        return []
    MJ = exp.jacobian(P.obs, f.values, f.unknowns, tuple(est.names) + tuple(held))  # at the final point
    k = len(est.names)
    row = P.row[:, None]
    Je = np.hstack([MJ.robot[:, :k], MJ.unknowns]) * row * P.col[None, :]
    scale = unit_scales([exp.model.parameter(nm) for nm in held], P.L)
    Ch = MJ.robot[:, k:] * row * scale[None, :]
    r = exp.residual(P.obs, f.values, f.unknowns) * P.row  # the data's misfit (the likelihood's score)
    Qe, _ = np.linalg.qr(Je)
    Cp = Ch - Qe @ (Qe.T @ Ch)
    s2 = float(np.sum(f.residual ** 2)) / max(P.M - P.size, 1)
    norm_c, norm_p = np.linalg.norm(Ch, axis=0), np.linalg.norm(Cp, axis=0)
    testable = (norm_p > ABSORBED * np.maximum(norm_c, 1e-300)) & (norm_c > 0)
    if not testable.any() or s2 <= 0:
        return []
    score, denom = Cp.T @ r, np.where(testable, norm_p, 1.0) ** 2
    T = np.where(testable, score ** 2 / (s2 * denom), 0.0)
    bound = _chi2_1(SCORE_P / int(testable.sum()))
    sd = exp.prior_sd(held)
    moves = np.where(testable, score / denom, 0.0) * scale  # SI
    plausible = ~np.isfinite(sd) | (np.abs(moves) <= BEYOND * np.where(np.isfinite(sd), sd, 1.0))
    flagged = [(held[j], T[j], -moves[j]) for j in np.flatnonzero((T > bound) & plausible)]
    out = []
    for nm, t, si in sorted(flagged, key=lambda x: -x[1])[:MAX_NAMED]:
        p = exp.model.parameter(nm)
        st = statuses.get(nm)
        why = _remedy(exp, nm, st)
        out.append(f"{p.symbol} is held at {'its known value' if nm in exp.known else 'nominal'}, but freeing it "
                   f"would lower the cost significantly (score χ² = {t:.3g} against {bound:.3g}; it would move by "
                   f"about {_size(si, p)}): {why}")
    return out


def _size(v: float, p) -> str:
    if p.is_length:
        return f"{v * 1e3:.3g} mm"
    return f"{np.degrees(v):.3g}°" if p.unit.value == "angle" else f"{v:.3g} {p.unit.si}".rstrip()


def _remedy(exp, name: str, status) -> str:
    if name in exp.known:
        return "its known value is probably wrong (the rod length, a --fix): check it"
    if status is Status.WEAK:
        return "it is ● weak here; estimate it with --include-weak, or measure poses that separate it"
    if status is Status.COMBINATION:
        return "its tie to the parameters that carry it holds to first order only; estimate it instead of them"
    if status is Status.UNIDENTIFIABLE:
        return "the analysis finds no effect of it at nominal: the data hold an effect the model does not"
    return "it was absorbed for finite moves at nominal; the data disagree"


def scale_check(exp, values) -> list[str]:
    """All lengths scaled together: a wrong known length, or another robot's data."""
    if exp.method.observes is not JointReadings:
        return []
    env = exp.method.environment(exp)
    nominal = exp.model.values
    idx = [exp.model.index(p.name) for p in exp.model.active_parameters if p.is_length and p.name not in env
           and abs(nominal[exp.model.index(p.name)]) > 1e-3 * exp.model.reach]
    if not idx:
        return []
    ratio = float(np.median(values[idx] / nominal[idx]))
    if abs(ratio - 1.0) <= SCALE_TOL:
        return []
    known = [exp.model.parameter(nm) for nm in exp.known if exp.model.parameter(nm).is_length]
    ref = (f"the known {', '.join(f'{p.symbol} = {exp.known[p.name]:g} m' for p in known)} is probably wrong "
           "(is the robot file's last offset already the tip? a rod added to it scales every length)"
           if known else "the data are of another robot, or in other units")
    return [f"the lengths came back × {ratio:.4g} of nominal (median): {ref}"]


def prior_check(exp, est, f) -> list[str]:
    names = list(est.names)
    idx = [exp.model.index(nm) for nm in names]
    delta = f.values[idx] - exp.model.values[idx]
    far = beyond_prior(names, delta, carrier_sizes(exp, est))  # a carrier of the setup's parameter: flat
    if not far:
        return []
    items = ", ".join(f"{exp.model.parameter(nm).symbol} by {_size(d, exp.model.parameter(nm))} ({abs(d) / e:.3g}× "
                      f"its tolerance)" for nm, d, e in far[:MAX_NAMED])
    return [f"corrections far beyond the prior (more than {BEYOND:g}× the --errors tolerance): {items}; not a robot's "
            f"tolerance — likely {likely_cause(exp, [nm for nm, _, _ in far])}"]


def calibrated_analysis(exp, obs, values, unknowns, decision) -> tuple[list[str], list[str]]:
    """(notes, warnings): the first-order statuses at the calibrated robot against those the set
    was decided on."""
    cal = replace(at_values(exp, values), unknown_values=unknowns)
    try:
        at, _ = nominal_consistent(cal, obs)
    except InputError:  # the poses cannot be carried onto the calibrated constraint: nothing to compare
        return [], []
    res = first_order(at)  # only which parameters are ○ is compared, and the rank
    after = {p.name: p.status for p in res.parameters}
    before = {p.name: p.status for p in decision.analysis.parameters}
    gained = [nm for nm, st in after.items() if st is Status.IDENTIFIABLE and before.get(nm) not in
              (Status.IDENTIFIABLE, None)]
    lost = [nm for nm, st in before.items() if st is Status.IDENTIFIABLE and after.get(nm) not in
            (Status.IDENTIFIABLE, None)]
    # Parameters that trade places at the same rank are a reshuffle of the incremental order (a
    # symmetry the errors broke lets a dependent parameter in, and a later one out): only a change
    # of the rank is reported.
    notes, warnings = [], []
    if res.rank > decision.analysis.rank and gained:
        notes.append(f"{_sym(exp, gained)}: identifiable at the calibrated robot but not at the nominal one — seen "
                     "only through the deviations the calibration found (axes no longer exactly parallel, a fitted "
                     "constraint tilted), so they stay nominal")
    if res.rank < decision.analysis.rank and lost:
        warnings.append(f"{_sym(exp, lost)}: identifiable at the nominal robot but not at the calibrated one — the "
                        "estimate rests on the nominal geometry; check the robot file against the robot")
    return notes, warnings


def prediction_checks(exp, predicted, baseline) -> list[str]:
    """What the prediction says the calibration cannot do: parameters it cannot see that leave
    most of the error (the floor), and a calibration predicted to gain little over nominal
    (`baseline`: the same prediction with nothing estimated, the prior's own error)."""
    out = []
    if predicted is None or not np.isfinite(predicted.rms):
        return out
    if predicted.floor_rms > FLOOR_DOMINATES * max(predicted.noise_rms, predicted.repeatability) and predicted.floor_parts:
        top = [nm for nm, s in predicted.floor_parts if s >= 0.25 * predicted.floor_parts[0][1]]
        out.append(f"the parameters this experiment cannot see stay at nominal, and their tolerance leaves "
                   f"{predicted.floor_rms * 1e3:.3g} mm over the workspace (most from {_sym(exp, top)}), against "
                   f"{predicted.noise_rms * 1e3:.3g} mm from the noise: `identify analyze` says why each is not seen; "
                   "another method or more varied poses would see them")
    if baseline is not None and np.isfinite(baseline.rms) and predicted.rms > LITTLE_GAIN * baseline.rms:
        out.append(f"the calibration is predicted to gain little: {baseline.rms * 1e3:.3g} mm before (the tolerance "
                   f"prior alone) and {predicted.rms * 1e3:.3g} mm after; this experiment cannot calibrate this robot "
                   "much better than its tolerances (more poses, a known length, or another method)")
    return out


def weakly_determined(exp, est, sd, prior, skip=()) -> list[str]:
    """Estimated robot parameters the data barely pin: posterior σ above WEAK_POSTERIOR × the
    prior's (their estimates rest on the prior more than on the data)."""
    names = [nm for nm, s, e in zip(est.names, sd, prior)
             if nm not in skip and np.isfinite(e) and e > 0 and s > WEAK_POSTERIOR * e]
    if not names:
        return []
    remedy = "more or better-spread poses (identify poses) would pin them"
    near = []
    if exp.robot.convention in ("dh", "mdh"):  # Hayati's β for nearly parallel axes (Hayati & Mirmirani 1985)
        near = [i for i in parallel_rows(exp.robot, NEAR_PARALLEL) if i not in parallel_rows(exp.robot)]
    if near:
        remedy = (f"axes {', '.join(f'{i - 1} and {i}' for i in near)} are nearly parallel, where d is ill-conditioned: "
                  "Hayati's parameters (--convention hayati) describe them well; or " + remedy)
    return [f"the data barely determine {_sym(exp, names)} (σ above {WEAK_POSTERIOR:g}× their tolerance): their "
            f"estimates rest on the prior; {remedy}"]


def held_out_check(validation, predicted, noise_length: float) -> list[str]:
    """External measurements: the held-out tool-point error against the prediction (with the
    held-out points' own noise, 3 coordinates of it)."""
    if validation is None or predicted is None or not np.isfinite(predicted.rms):
        return []
    expected = float(np.sqrt(predicted.rms ** 2 + 3.0 * noise_length ** 2))
    measured = validation.rms_after
    if not np.isfinite(measured) or measured <= HELD_OUT * expected:
        return []
    return [f"the held-out error, {measured * 1e3:.3g} mm RMS, is {measured / expected:.3g}× what the prediction and "
            f"the noise give ({expected * 1e3:.3g} mm): the model misses an effect (compliance: --compliance; a "
            "parameter held fixed: see the score tests), the robot's repeatability (--repeatability) or a drift"]


__all__ = ["ABSORBED", "GOODNESS", "HELD_OUT", "MAX_NAMED", "SCALE_TOL", "SCORE_P", "calibrated_analysis", "goodness",
           "held_out_check", "prediction_checks", "weakly_determined",
           "prior_check", "scale_check", "score_tests"]
