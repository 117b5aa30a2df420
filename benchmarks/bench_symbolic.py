#!/usr/bin/env python3
"""Benchmark: the symbolic identification Jacobian (sympy) and its compiled numpy form.

    python benchmarks/bench_symbolic.py [--robots puma560,ur5] [--poses 1000] [--seed 0]

For each robot it prints the wall time and size (sympy operation count) of

* the nominal Jacobian (values substituted exactly, only q symbolic, tidied): the form the
  `jacobian --symbolic` report prints;
* the same on a "calibrated" copy of the robot (every angle moved by 0.01°, every length by
  0.1 mm, so that no cos(π/2) drops out): the worst case a user meets;
* the all-symbolic Jacobian compiled with `lambdify_jacobian`, and its evaluation on N poses
  against the numeric `kinident.jacobian` (ratio), with their largest difference.

Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from kinident import jacobian, load_robot  # noqa: E402
from kinident.kinematics.symbolic import lambdify_jacobian, symbolic_jacobian  # noqa: E402
from kinident.model import Unit  # noqa: E402


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def calibrated(robot):
    """Every angle parameter +1.745e-4 rad (0.01°), every length +1e-4 m: nothing stays round."""
    moved = {p.name: robot.nominal()[p.name] + (1.745e-4 if p.unit is Unit.ANGLE else 1e-4)
             for p in robot.parameters if p.unit in (Unit.ANGLE, Unit.LENGTH)}
    return robot.with_values(moved)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", default="puma560,ur5")
    ap.add_argument("--poses", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    import sympy

    print(f"python {platform.python_version()}, sympy {sympy.__version__}, numpy {np.__version__}")
    for name in args.robots.split(","):
        robot = load_robot(name)
        p = len(robot.parameter_names)
        J, t_nom = timed(lambda: symbolic_jacobian(robot, nominal=True))
        ops_nom = sum(sympy.count_ops(e) for e in J)
        Jc, t_cal = timed(lambda: symbolic_jacobian(calibrated(robot), nominal=True))
        ops_cal = sum(sympy.count_ops(e) for e in Jc)
        f, t_comp = timed(lambda: lambdify_jacobian(robot))
        rng = np.random.default_rng(args.seed)
        lo, hi = robot.limits.T
        Q = lo + (hi - lo) * rng.random((args.poses, robot.n))
        f(Q[:2])  # warm up
        Js, t_sym = timed(lambda: f(Q))
        Jn, t_num = timed(lambda: jacobian(robot, Q, "position"))
        diff = float(np.max(np.abs(Js - Jn)))
        print(f"\n{name}: {p} parameters, position rows")
        print(f"  nominal symbolic Jacobian      {t_nom:7.2f} s  {ops_nom:8d} ops")
        print(f"  'calibrated' symbolic Jacobian {t_cal:7.2f} s  {ops_cal:8d} ops  "
              f"({t_cal / t_nom:.1f}x time, {ops_cal / max(ops_nom, 1):.1f}x size)")
        print(f"  lambdify_jacobian (compile)    {t_comp:7.2f} s")
        print(f"  evaluate {args.poses} poses: compiled {1e3 * t_sym:.1f} ms, numeric "
              f"{1e3 * t_num:.1f} ms (compiled/numeric {t_sym / t_num:.1f}x), max |diff| {diff:.1e}")


if __name__ == "__main__":
    main()
