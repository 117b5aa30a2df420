#!/usr/bin/env python3
"""Benchmark: batched FK, analytic identification Jacobian and central differences.

    python benchmarks/bench_jacobian.py [--poses 10000] [--repeat 7] [--seed 0]

For random (seeded) poses of the built-in `puma560` (Craig MDH, 24 parameters) it prints the
median wall time of several repeats (timeit) of robot.fk(Q), jacobian(robot, Q, measure) and
numeric_jacobian(robot, Q, measure), for measure = position and pose, and the ratios against
the targets:

    analytic Jacobian   <= 3x FK
    central differences >= 15x slower than the analytic Jacobian
    anchor: ~18 ms for 10,000 poses x 24 parameters (position)

Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import platform
import sys
import timeit
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from kinident import fk, jacobian, load_robot, numeric_jacobian  # noqa: E402

TARGET_JAC_OVER_FK = 3.0
TARGET_FD_OVER_JAC = 15.0
ANCHOR_MS = 18.0


def median_time(fn, repeat: int) -> float:
    fn()  # warm up (imports, caches)
    return float(np.median(timeit.Timer(fn).repeat(repeat=repeat, number=1)))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)

    robot = load_robot("puma560")
    lim = robot.limits
    Q = np.random.default_rng(args.seed).uniform(lim[:, 0], lim[:, 1], (args.poses, robot.n))
    p = len(robot.parameter_names)
    print(f"robot {robot.name} ({robot.convention}, {robot.n} joints, {p} parameters, "
          f"{len(robot.steps)} elementary steps), {args.poses} poses (seed {args.seed}), "
          f"median of {args.repeat} repeats")
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}")

    t_fk = median_time(lambda: fk(robot, Q), args.repeat)
    print(f"\nFK                       {t_fk * 1e3:8.2f} ms")
    for measure in ("position", "pose"):
        t_j = median_time(lambda: jacobian(robot, Q, measure), args.repeat)
        t_fd = median_time(lambda: numeric_jacobian(robot, Q, measure), max(3, args.repeat // 2))
        r_jfk, r_fdj = t_j / t_fk, t_fd / t_j
        ok = lambda b: "ok" if b else "MISSED"  # noqa: E731
        print(f"\nmeasure = {measure}")
        print(f"  analytic Jacobian      {t_j * 1e3:8.2f} ms"
              + (f"   (anchor ~{ANCHOR_MS:.0f} ms for 10,000 poses x 24 parameters)" if measure == "position" else ""))
        print(f"  central differences    {t_fd * 1e3:8.2f} ms")
        print(f"  Jacobian / FK          {r_jfk:8.2f} x   target <= {TARGET_JAC_OVER_FK:g}x   {ok(r_jfk <= TARGET_JAC_OVER_FK)}")
        print(f"  central diff / Jacobian{r_fdj:8.2f} x   target >= {TARGET_FD_OVER_JAC:g}x  {ok(r_fdj >= TARGET_FD_OVER_JAC)}")


if __name__ == "__main__":
    main()
