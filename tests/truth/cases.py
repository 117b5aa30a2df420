"""The truth-based cases: every method on generated and built-in robots, two data sets each, and
the rows of issue 15's table. Shared by tests/test_trust.py and benchmarks/bench_trust.py.

A case names a robot (a generator), a method with its variant, and a data seed; the seed draws
the true robot's errors and the data, so each seed is a fresh true robot and data set.
"""
from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass

import numpy as np

from . import arms
from .experiments import METHODS, Setup, environment, make_setup, measure
from .run import Outcome, evaluate

POSES = 48  # per data set: ≥ 1.5× the ~27 parameters of a 6R joint-readings fit; ~1 s a run
ROBOT_SEED = 2015  # the random arms: the same arms in every run
AFTER_OVER_BEFORE = 1.1  # calibrated error ≤ 1.1 × the uncalibrated error (issue 15)
RATIO = (0.25, 3.0)  # measured / predicted (issue 15)
# Lengths keep their scale: the median of calibrated/true over the lengths ≥ 0.1 m within 1e-3.
# An estimated length matches the truth to its σ (≲ 50 µm at 10 µm noise: ≤ 5e-4 of 0.1 m); one
# held nominal is off by its own error (0.5 mm: 5e-3 of 0.1 m), but the median ignores a
# minority of those; a rescaling of all lengths (the issue's ×0.002 and ×(d6 + 0.1)/d6) is far
# outside. calibrated/nominal, the issue's figure, moves by the true errors themselves (~1e-3).
SCALE_TOL = 1e-3
# Where no known length pins the scale (a joint-readings experiment sees only the ratios of the
# lengths), the scale rests on the tolerance prior: about e/‖φ‖ ≈ 1e-3 for 0.5 mm errors on an
# arm's ~0.5 m of lengths, which no tool can better; where the data barely determine the lengths
# (nearly parallel axes), their median moves by their σ. A run that says so in a warning naming
# the scale or the barely determined parameters passes within SCALE_WARNED, which still catches
# every rescaling the issue reports (×0.002, ×(d6 + 0.1)/d6).
SCALE_WARNED = 5e-3
# Corrections within the prior (issue 15, item 2: warn on corrections far beyond it): no link
# parameter moves more than 10 error sizes (0.5 mm, 0.05°) from nominal. The truth's errors are
# N(0, e²): 6e already has odds of 2e-9; a ◎ partner it legitimately carries (D2 + D3) adds about
# one more e. The near-axis marker's θ6 + 100000/13·tool_y moves θ6 by thousands.
CORRECTION_TOL = 10.0
MARKER = (1.3e-4, 0.0, 0.1)  # m: the near-axis marker of the issue (θ6 + 100000/13·tool_y)
D6_TIP = 0.12  # m: a d6 that already reaches the tip (the "d6 already the tip" row)


def robot(kind: str) -> arms.Arm:
    """The nominal robot of a case: a built-in's name, or one of the generated arms."""
    rng = np.random.default_rng(ROBOT_SEED)
    if kind == "random-mdh":  # generic MDH 6R with joint offsets and a random tip
        return arms.random_arm(rng, "mdh", "random-mdh")
    if kind == "random-dh":
        return arms.random_arm(np.random.default_rng(ROBOT_SEED + 1), "dh", "random-dh")
    if kind == "random-mdh-axis":  # the same arm, the tip on the last axis (the notes' rod only)
        return arms.random_arm(rng, "mdh", "random-mdh-axis", tip=False)
    if kind == "random-mdh-d6tip":  # its d6 is the tip: no tool, no rod declared
        arm = arms.random_arm(rng, "mdh", "random-mdh-d6tip", tip=False)
        return arm.with_values({"d6": D6_TIP})
    if kind == "puma560-marker":
        return arms.read_robot("puma560").with_values(dict(zip(("tool_x", "tool_y", "tool_z"), MARKER)))
    return arms.read_robot(kind)


@functools.lru_cache(maxsize=None)
def environment_of(kind: str, method: str, rod: float, plane_tilt: float) -> tuple[dict, dict]:
    """The environment (point, plane, placement) of a robot and method, chosen once."""
    return environment(method, robot(kind), np.random.default_rng(ROBOT_SEED), rod, plane_tilt)


@dataclass(frozen=True)
class Case:
    name: str
    robot: str
    method: str
    seed: int
    base: str = "known"
    tool: str = "known"
    rod: float | None = 0.1  # --rod passed (None: not passed)
    true_rod: float | None = None  # the rod physically on the arm (default: `rod`, or none)
    plane_tilt: float = 30.0  # degrees: the plane's normal within this of the base z axis
    poses: int = POSES

    @property
    def physical_rod(self) -> float:
        return self.true_rod if self.true_rod is not None else (self.rod if self.rod is not None else 0.0)

    def setup(self) -> Setup:
        """The nominal robot, the environment (the same for every data set of a robot and
        method), and the true robot of this data set."""
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, 15]))
        env = environment_of(self.robot, self.method, self.physical_rod, self.plane_tilt)
        return make_setup(self.method, robot(self.robot), rng, base=self.base, tool=self.tool, rod=self.rod,
                          true_rod=self.true_rod, label=self.name, plane_tilt=self.plane_tilt, env=env)

    def run(self, predict=True) -> tuple[Setup, Outcome]:
        s = self.setup()
        data = measure(s, self.poses, np.random.default_rng(np.random.SeedSequence([self.seed, 16])))
        return s, evaluate(s, data, predict=predict)


def _variant(method: str, extended: bool = False) -> list[dict]:
    """The method's variants: position with a known frame and marker, and with both free; pose
    with a free measuring frame. `extended` (the benchmark) adds the mixed ones."""
    if method == "position":
        more = [dict(base="free"), dict(tool="free")] if extended else []
        return [dict(), dict(base="free", tool="free"), *more]
    if method == "pose":
        return [dict(base="free"), *([dict()] if extended else [])]
    return [dict()]


GENERIC_ROBOTS = ("random-mdh", "random-dh", "puma560", "ur5")


def generic_cases(robots=GENERIC_ROBOTS, seeds=(1, 2), extended: bool = False) -> list[Case]:
    out = []
    for r in robots:
        for m in METHODS:
            for v in _variant(m, extended):
                tag = "".join(f"-{k}-{x}" for k, x in v.items())
                for s in seeds:
                    out.append(Case(f"{m}{tag}-{r}-{s}", r, m, s, **v))
    return out


# The rows of issue 15's table, each its own case (the issue's plane cases are on a horizontal
# plane, where a UR arm's a1 and d2 are ×: the plane_tilt 0).
ISSUE_ROWS = (
    Case("plane-ur5-horizontal-1", "ur5", "plane", 1, plane_tilt=0.0),
    Case("plane-ur5-horizontal-2", "ur5", "plane", 2, plane_tilt=0.0),
    Case("plane-generic6r", "random-mdh", "plane", 3, plane_tilt=0.0),
    Case("closed-loop-generic6r", "random-mdh", "closed-loop", 3),
    Case("closed-loop-ur5-dh", "ur5", "closed-loop", 3),
    Case("fixed-point-generic6r", "random-mdh-axis", "fixed-point", 3),
    Case("fixed-point-d6-is-the-tip", "random-mdh-d6tip", "fixed-point", 3, rod=None, true_rod=0.0),
    *(Case(f"position-puma-marker-near-axis-{s}", "puma560-marker", "position", s, base="free", tool="free")
      for s in (1, 2, 3)),
)


def verdict(o: Outcome) -> list[str]:
    """The issue's requirements a run breaks, each with its numbers ([] when it holds)."""
    if o.exit != 0:
        return [f"exit {o.exit}: {re.sub(r'/[^ :]*/', '', o.error)[:200]}"]
    bad = []
    if not o.after <= AFTER_OVER_BEFORE * o.before:
        bad.append(f"after {fmt(o.after)} > {AFTER_OVER_BEFORE}× before {fmt(o.before)}")
    if not _scale_holds(o):
        bad.append(f"scale: median calibrated/true − 1 = {o.drift:+.2e} (calibrated/nominal {o.scale:.6g})")
    name, size = o.largest
    if size > CORRECTION_TOL and not o.warnings:
        bad.append(f"{name} corrected by {size:.3g} error sizes (> {CORRECTION_TOL:g}) and no warning")
    r = o.ratio
    if not (r is not None and RATIO[0] <= r <= RATIO[1]) and not o.warnings:
        bad.append(f"measured/predicted = {'–' if r is None else f'{r:.3g}'} (after {fmt(o.after)}, "
                   f"predicted {fmt(o.predicted)}) outside {RATIO[0]}–{RATIO[1]} and no warning")
    return bad


def _scale_holds(o: Outcome) -> bool:
    if o.drift is None:
        return False
    warned = any("scale" in w or "barely determine" in w for w in o.warnings)
    return abs(o.drift) <= (SCALE_WARNED if warned else SCALE_TOL)


def brief(o: Outcome) -> str:
    """One line for an expected failure: which requirements break, and the figures."""
    if o.exit != 0:
        return verdict(o)[0][:160]
    keys = []
    if not o.after <= AFTER_OVER_BEFORE * o.before:
        keys.append("worse than nominal")
    if not _scale_holds(o):
        keys.append("scale")
    if o.largest[1] > CORRECTION_TOL and not o.warnings:
        keys.append("correction beyond the prior")
    r = o.ratio
    if not (r is not None and RATIO[0] <= r <= RATIO[1]) and not o.warnings:
        keys.append("measured/predicted")
    return (f"{', '.join(keys)}: before {fmt(o.before)}, after {fmt(o.after)}, predicted {fmt(o.predicted)}, "
            f"calibrated/true − 1 {o.drift:+.1e}, {o.largest[0]} moved {o.largest[1]:.3g} error sizes, "
            f"{len(o.warnings)} warnings")


def fmt(x: float | None) -> str:
    """A length in µm or mm, for tables and messages."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "–"
    if math.isinf(x):
        return "∞"
    if abs(x) >= 1.0:
        return f"{x:.3g} m"
    return f"{x * 1e6:.1f} µm" if abs(x) < 1e-3 else f"{x * 1e3:.3g} mm"


__all__ = ["AFTER_OVER_BEFORE", "CORRECTION_TOL", "Case", "GENERIC_ROBOTS", "ISSUE_ROWS", "METHODS", "POSES", "RATIO",
           "SCALE_TOL", "brief", "fmt", "generic_cases", "robot", "verdict"]
