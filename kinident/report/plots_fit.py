"""The figures of `identify calibrate` and `identify simulate --monte-carlo` (matplotlib,
imported only when a figure is made); the data come from the estimation layer.

- calibration: `residuals_figure` (before and after, on log scales, so that the after-fit
  residuals are seen next to the before-fit ones), `parameters_figure` (each correction in
  multiples of its σ, so that one big correction does not hide the rest; Δ ± σ as text).
- Monte Carlo: `monte_carlo_figure`, one figure with a shared accuracy axis: the validation RMS
  of every trial per pose set and solver, and the predicted against the observed RMS.
"""
from __future__ import annotations

import numpy as np

from .plot_base import AFTER, BEFORE, DISPLAY, display, display_for, figure

MARKERS = ("o", "s", "D", "^", "v", "P")
COLOURS = ("#1565c0", "#c62828", "#2e7d32", "#6a1b9a", "#ef6c00", "#00838f")
SIGMA_LINEAR = 3.0  # |Δ/σ| below this on a linear scale, beyond it logarithmic (symlog)


def _norms(r) -> np.ndarray:
    r = np.asarray(r, dtype=float)
    return np.linalg.norm(r, axis=1) if r.ndim == 2 else np.abs(r)


def residuals_figure(before, after, title: str, unit: str = "m", bins: int = 30):
    """Residuals before and after a calibration: per-pose residual norms (N,) or residual rows
    (N, k) in SI `unit`. Left, their distributions on log-spaced bins; right, the value per pose
    on a log scale. Exact zeros are drawn at a tenth of the smallest nonzero value."""
    f, shown = display_for(unit, np.r_[_norms(before), _norms(after)]) if unit == "m" else display(unit)
    b, a = _norms(before) * f, _norms(after) * f
    both = np.r_[b, a]
    floor = both[both > 0].min(initial=1.0) / 10.0
    b, a = np.maximum(b, floor), np.maximum(a, floor)
    fig, axes = figure(11, 4.2, 1, 2)
    ax1, ax2 = axes[0]
    edges = np.geomspace(min(b.min(initial=1.0), a.min(initial=1.0)) / 1.05,
                         max(b.max(initial=1.0), a.max(initial=1.0)) * 1.05, bins + 1)
    rms = lambda v: np.sqrt(np.mean(v ** 2)) if v.size else float("nan")  # noqa: E731
    ax1.hist(b, bins=edges, color=BEFORE, alpha=0.6, label=f"before (RMS {rms(b):.3g} {shown})")
    ax1.hist(a, bins=edges, color=AFTER, alpha=0.7, label=f"after (RMS {rms(a):.3g} {shown})")
    ax1.set_xscale("log")
    ax1.set_xlabel(f"residual per pose ({shown}, log scale)")
    ax1.set_ylabel("poses")
    ax1.set_title("distribution")
    ax1.legend(fontsize=9)
    k = np.arange(1, b.size + 1)
    ax2.semilogy(k, b, ".", color=BEFORE, label="before")
    ax2.semilogy(k, a, ".", color=AFTER, label="after")
    ax2.set_xlabel("pose (fit order)")
    ax2.set_ylabel(f"residual ({shown}, log scale)")
    ax2.set_title("per pose")
    ax2.legend(fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(True, which="major", alpha=0.3)
    fig.suptitle(title)
    return fig


def parameters_figure(symbols, delta, sigma, units, title: str):
    """Each correction Δ (estimate − nominal) in multiples of its standard deviation σ, on one
    axis for every unit (Δ/σ has none): linear within ±3, logarithmic beyond (symlog), so that
    a correction of 300σ and one of 0.5σ are both seen. The error bar is ±1σ; Δ ± σ in display
    units (`units` per parameter: 'm', 'rad' or '' for gains) is written at the right."""
    delta, sigma = np.asarray(delta, dtype=float), np.asarray(sigma, dtype=float)
    z = np.where(sigma > 0, delta / np.where(sigma > 0, sigma, 1.0), 0.0)
    n = len(symbols)
    fig, ax = figure(9, 1.4 + 0.27 * n)
    ax = ax[0, 0]
    y = np.arange(n)
    ax.errorbar(z, y, xerr=np.ones(n), fmt="o", color=AFTER, ecolor="#616161", capsize=3)
    ax.axvline(0.0, color="black", lw=0.8)
    for s in (-SIGMA_LINEAR, SIGMA_LINEAR):
        ax.axvline(s, color="#9e9e9e", lw=0.8, ls="--")
    ax.set_xscale("symlog", linthresh=SIGMA_LINEAR)
    top = max(float(np.abs(z).max(initial=0.0)) * 2.0, 2.0 * SIGMA_LINEAR)
    ax.set_xlim(-top, top)
    ticks = [0.0, SIGMA_LINEAR] + [10.0 ** k for k in range(1, int(np.log10(top)) + 1)]
    ticks = sorted({-t + 0.0 for t in ticks} | set(ticks))
    ax.set_xticks(ticks, [f"{t:g}" for t in ticks])
    ax.minorticks_off()
    for yy, d, s_, u in zip(y, delta, sigma, units):
        f, shown = DISPLAY[u]
        ax.annotate(f"{d * f:+.3g} ± {s_ * f:.2g} {shown}", (1.01, yy), xycoords=("axes fraction", "data"),
                    va="center", fontsize=8, color="#424242")
    ax.set_yticks(y, list(symbols), fontsize=9)
    ax.set_ylim(n - 0.5, -0.5)
    ax.set_xlabel(f"Δ / σ (the correction in multiples of its σ; dashed: ±{SIGMA_LINEAR:g}σ, log scale beyond)")
    ax.set_ylabel("parameter")
    ax.grid(True, axis="x", alpha=0.3)
    ax.set_title(title)
    return fig


def monte_carlo_figure(rms_by_group: dict, predicted, observed, labels, title: str, unit: str = "m"):
    """One figure, one accuracy axis (y, shared): left, the validation RMS of every converged
    trial per (pose set, solver) `rms_by_group` {label: (K,)}, as boxes with the trials; right,
    the predicted against the observed RMS per (pose set, solver), with y = x. Coinciding points
    are one, with one legend entry ("random: lm, gn")."""
    names = list(rms_by_group)
    values = [np.asarray(rms_by_group[k], dtype=float) for k in names]
    f, shown = display_for(unit, np.concatenate([*values, np.ravel(predicted), np.ravel(observed)]))
    fig, axes = figure(12, 5.2, 1, 2, sharey=True, gridspec_kw={"width_ratios": [max(len(names), 2), 3]})
    box, acc = axes[0]
    data = [v * f for v in values]
    box.boxplot(data, showfliers=False)
    rng = np.random.default_rng(0)  # jitter only: the same data give the same picture
    for i, d in enumerate(data, start=1):
        box.plot(i + rng.uniform(-0.12, 0.12, d.size), d, ".", alpha=0.5, color=AFTER)
    box.set_xticks(range(1, len(names) + 1), [_label(k) for k in names], rotation=30, ha="right", fontsize=9)
    box.set_xlabel("pose set: solver")
    box.set_ylabel(f"validation RMS ({shown})")
    box.set_title("every trial")
    p, o = np.asarray(predicted, dtype=float) * f, np.asarray(observed, dtype=float) * f
    top = max(p.max(initial=0.0), o.max(initial=0.0), max((d.max(initial=0.0) for d in data), default=0.0)) * 1.1
    top = top or 1.0
    spots: dict = {}  # points that coincide (solvers reaching the same minimum) are one, named once
    for x, y, t in zip(p, o, labels):
        spots.setdefault((round(float(x) / top, 3), round(float(y) / top, 3)), [x, y, []])[2].append(t)
    for k, (x, y, ts) in enumerate(spots.values()):
        acc.plot([x], [y], MARKERS[k % len(MARKERS)], ms=8, color=COLOURS[k % len(COLOURS)], label=_joined(ts))
    acc.plot([0, top], [0, top], "--", color="black", lw=1, label="observed = predicted")
    acc.set_xlim(0, top)
    acc.set_ylim(0, top)
    acc.set_xlabel(f"predicted RMS ({shown})")
    acc.set_ylabel(f"observed RMS ({shown})")
    acc.yaxis.set_tick_params(labelleft=True)
    acc.set_title("predicted against observed")
    acc.legend(loc="upper left", fontsize=9)
    for ax in (box, acc):
        ax.grid(True, alpha=0.3)
    fig.suptitle(title)
    return fig


def _label(key) -> str:
    return f"{key[0]}: {key[1]}" if isinstance(key, tuple) else str(key)


def _joined(labels: list) -> str:
    """The labels of coinciding points: ("random", "lm"), ("random", "gn") -> "random: lm, gn"
    (one group name each, in order); plain texts as they are."""
    groups: dict = {}
    for t in labels:
        head, name = t if isinstance(t, tuple) else (str(t), None)
        groups.setdefault(head, []).extend([] if name is None else [name])
    return "; ".join(f"{h}: {', '.join(names)}" if names else h for h, names in groups.items())


# -- the figures of a result ------------------------------------------------------------------
def calibration_figures(cal) -> dict:
    """{file stem: Figure} for a `Calibration`: residuals before and after, Δ/σ per estimated
    parameter (the method's unknowns, starts rather than nominal values, are left out)."""
    e = cal.experiment
    name = f"{e.model.name} / {e.method.name}, {e.n_poses} poses"
    figs = {"residuals": residuals_figure(cal.before, cal.after, f"Residuals before and after calibration: {name}")}
    est = [p for p in cal.parameters if p.estimated and p.sigma is not None]
    if est:
        figs["parameters"] = parameters_figure([p.parameter.symbol for p in est], [p.delta for p in est],
                                               [p.sigma for p in est], [p.parameter.unit.si for p in est],
                                               f"Corrections in multiples of σ: {name}")
    return figs


def monte_carlo_figures(mc) -> dict:
    """{file stem: Figure} for a `MonteCarlo`: one figure (module docstring)."""
    rms = {(s.name, st.solver): st.validation_rms for s in mc.sets for st in s.solvers}  # all trials: a bad fit stays visible
    rows = mc.summary()
    fig = monte_carlo_figure(rms, [r["predicted_rms"] for r in rows], [r["after_rms"] for r in rows],
                             [(r["poses"], r["solver"]) for r in rows],
                             f"Monte Carlo: {mc.robot} / {mc.method}, {mc.trials} trials")
    return {"monte-carlo": fig}


__all__ = ["calibration_figures", "monte_carlo_figure", "monte_carlo_figures", "parameters_figure",
           "residuals_figure"]
