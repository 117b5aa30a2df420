#!/usr/bin/env python3
"""Benchmark: the calibration targets (issue "Calibration"), measured and printed; no assertions.

    python benchmarks/bench_calibrate.py [--trials 200] [--repeat 7] [--only a,b,...] [--data DIR]

(a) accuracy: position calibration of 6R arms (PUMA 560, base known; UR5, tracker frame and
    reflector free) from 100 poses with 20 µm noise: validation RMS against the covariance-
    predicted floor (target: within 1.5×), Monte Carlo with --trials trials.
(b) convergence: --trials trials from errors of 1 cm and 1° (PUMA, position, 100 poses), gn, lm and
    the two SR rules on the same trials (target ≥ 99% for lm and SR); also the time of the whole
    run with all four solvers (target ≤ 30 s for 200 trials of 100 poses).
(c) speed: one lm solve for 100 poses (target ≤ 0.3 s), median of --repeat, after a warm-up.
(d) joint-readings-only methods (fixed-point, plane, closed-loop; PUMA, 100 poses, 20 µm):
    held-out contact spread / plane distance / loop error after calibration, per length row,
    against 2× the noise (target ≤ 2×).
(e) the notes' PUMA claim: ~1 cm before, 0.2–0.3 mm after, at which noise.
(f) predicted accuracy against Monte Carlo (target: within 20%) on the test robots and methods.
(g) chosen poses (identify poses) against random poses of the same count, same trials.
(h) real data: the UR5 laser-tracker set (--data DIR or $IDENTIFY_DATA/ur5-lasertracker or
    ../shared/data/ur5-lasertracker): held-out RMS on the 20 random poses.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import kinident  # noqa: E402
from kinident.blas import single_thread_blas  # noqa: E402
from kinident.estimation import montecarlo  # noqa: E402
from kinident.estimation.fit import fit  # noqa: E402
from kinident.estimation.parameter_set import fit_parameters  # noqa: E402
from kinident.estimation.simulate import perturb, simulate  # noqa: E402
from kinident.io.quantities import Sizes  # noqa: E402
from kinident.model import Family  # noqa: E402

SOLVERS = ["lm", "gn", "sr-nakamura", "sr-kelmar"]
MM = Sizes(1e-3, np.radians(0.1))
CM = Sizes(1e-2, np.radians(1.0))
NOISE = 2e-5


def um(x):
    return f"{x * 1e6:8.2f} µm"


def row(r):
    return (f"  {r['poses']:7s} {r['solver']:12s} converged {100 * r['converged']:6.2f}%  before median {um(r['before_median'])}"
            f"  after median {um(r['after_median'])} p95 {um(r['after_p95'])}  observed RMS {um(r['after_rms'])}"
            f"  predicted {um(r['predicted_rms'])}  predicted/observed {r['predicted_over_observed']:.3f}")


def mc(robot, method, options, poses, errors, trials, solvers, noise=NOISE, chosen=None, seed=0):
    exp = kinident.experiment(robot, method, options, poses=poses, seed=seed + 1)
    with single_thread_blas():
        return montecarlo.run(exp, trials, errors, (noise, noise / exp.model.reach), solvers, chosen, seed)


def bench_accuracy(trials):
    print(f"(a) accuracy: position, 100 poses, 20 µm, errors 1 mm / 0.1°, {trials} trials")
    for label, robot, options in (("PUMA 560", "puma560", {}), ("UR5 + tracker", "ur5", {"base": "free", "tool": "free"})):
        m = mc(robot, "position", options, 100, MM, trials, ["lm"])
        r = m.summary()[0]
        print(f"  {label}: observed RMS {um(r['after_rms'])}, predicted floor {um(r['predicted_rms'])}, ratio "
              f"observed/predicted {r['after_rms'] / r['predicted_rms']:.3f} (target ≤ 1.5); median {um(r['after_median'])}"
              f", p95 {um(r['after_p95'])}; converged {100 * r['converged']:.1f}%")


def bench_convergence(trials):
    print(f"(b) convergence and speed of the run: PUMA position, 100 poses, errors 1 cm / 1°, {trials} trials, "
          "all four solvers")
    t0 = time.perf_counter()
    m = mc("puma560", "position", {}, 100, CM, trials, SOLVERS)
    wall = time.perf_counter() - t0
    for r in m.summary():
        print(row(r))
    print(f"  wall time {wall:.1f} s for {trials} trials × 4 solvers (+ 1 reference fit each); target ≤ 30 s for 200")
    t0 = time.perf_counter()
    mc("puma560", "position", {}, 100, CM, trials, ["lm"])
    print(f"  wall time {time.perf_counter() - t0:.1f} s for {trials} trials, lm only (+ the reference fit)")
    for method, opts in (("pose", {}), ("fixed-point", {}), ("plane", {}), ("closed-loop", {})):
        t0 = time.perf_counter()
        mm = mc("puma560", method, opts, 100, CM, max(trials // 4, 10), SOLVERS)
        conv = ", ".join(f"{r['solver']} {100 * r['converged']:.0f}%" for r in mm.summary())
        print(f"  {method:12s} ({max(trials // 4, 10)} trials, {time.perf_counter() - t0:.1f} s): {conv}")


def bench_speed(repeat):
    print(f"(c) speed: one lm solve, PUMA position, 100 poses, 1 mm / 0.1° errors, median of {repeat}")
    for label, robot, options in (("PUMA 560", "puma560", {}), ("UR5 + tracker", "ur5", {"base": "free", "tool": "free"})):
        exp = kinident.experiment(robot, "position", options, poses=100, seed=1)
        rng = np.random.default_rng(0)
        data, obs = simulate(exp, perturb(exp, MM, rng), (NOISE, NOISE), rng)
        names = fit_parameters(kinident.analyze(exp, profiles=False)).names
        fit(data, obs, names, "lm")  # warm-up: scipy.optimize's import
        times = []
        with single_thread_blas():
            for _ in range(repeat):
                t0 = time.perf_counter()
                f = fit(data, obs, names, "lm")
                times.append(time.perf_counter() - t0)
        print(f"  {label}: median {1e3 * statistics.median(times):.1f} ms, min {1e3 * min(times):.1f} ms "
              f"({f.solution.iterations} iterations, {len(names)} parameters; target ≤ 300 ms)")
        t0 = time.perf_counter()
        kinident.calibrate(data, obs)
        print(f"  {label}: the whole calibrate() (analysis at the data's poses, fit, covariance, report data): "
              f"{1e3 * (time.perf_counter() - t0):.0f} ms")


def bench_joint_readings(repeat):
    print("(d) joint readings only: PUMA, 100 poses, 20 µm, errors 1 mm / 0.1°, 30% held out; figure per length row")
    for method in ("fixed-point", "multi-point", "multi-rod", "plane", "closed-loop"):
        vals = []
        for seed in range(repeat):
            exp = kinident.experiment("puma560", method, poses=100, seed=seed + 1)
            rng = np.random.default_rng(seed)
            data, obs = simulate(exp, perturb(exp, MM, rng), (NOISE, NOISE / exp.model.reach), rng)
            cal = kinident.calibrate(data, obs, holdout=0.3, seed=seed)
            v = cal.validation
            k = sum(u.value == "length" for u in data.row_units)
            vals.append((v.rms_before / np.sqrt(k), v.rms_after / np.sqrt(k), v.kind))
        after = statistics.median(v[1] for v in vals)
        print(f"  {method:12s} {vals[0][2]}: before {um(statistics.median(v[0] for v in vals))}, after {um(after)} "
              f"= {after / NOISE:.2f}× the noise (target ≤ 2×; median of {repeat} seeds)")


def bench_puma_claim(trials):
    print("(e) the PUMA claim: about 1 cm before, 0.2-0.3 mm after (position, 32 poses, errors 2.5 mm / 0.25°)")
    err = Sizes(2.5e-3, np.radians(0.25))
    for noise in (2e-5, 1e-4, 3e-4, 5e-4):
        m = mc("puma560", "position", {}, 32, err, trials, ["lm"], noise=noise)
        r = m.summary()[0]
        print(f"  noise {um(noise)}: before median {r['before_median'] * 1e3:.2f} mm, after median "
              f"{r['after_median'] * 1e3:.3f} mm (p95 {r['after_p95'] * 1e3:.3f} mm)")


def bench_prediction(trials):
    print(f"(f) predicted accuracy against Monte Carlo ({trials} trials, 20 µm, errors 1 mm / 0.1°; target within 20%)")
    cases = (("puma560", "position", {}, 100), ("ur5", "position", {"base": "free", "tool": "free"}, 100),
             ("puma560", "pose", {}, 60), ("stanford", "position", {"base": "free"}, 100),
             ("puma560", "fixed-point", {}, 100), ("puma560", "multi-rod", {}, 128),
             ("puma560", "plane", {}, 100), ("puma560", "closed-loop", {}, 100))
    for robot, method, opts, n in cases:
        r = mc(robot, method, opts, n, MM, trials, ["lm"]).summary()[0]
        print(f"  {robot:8s} {method:12s} {str(opts):34s} predicted {um(r['predicted_rms'])} observed "
              f"{um(r['after_rms'])} ratio {r['predicted_over_observed']:.3f} | held-parameter floor "
              f"{um(r['floor_rms'])}, √(pred² + floor²)/observed {r['expected_over_observed']:.3f}")


def bench_chosen(trials):
    print(f"(g) chosen against random poses, same count and trials ({trials} trials, 20 µm, 1 mm / 0.1°)")
    for robot, method, n in (("puma560", "position", 30), ("puma560", "fixed-point", 32)):
        sel = kinident.select_poses(robot, method, count=n, poses=1000, seed=1)
        m = mc(robot, method, {}, n, MM, trials, ["lm"], chosen=sel.experiment)
        for r in m.summary():
            print(row(r))


def bench_real(folder):
    from kinident.io import ur5_lasertracker, ur5_lasertracker_file
    from kinident.io.datasets import UR5_TOOL
    from kinident.methods import Points

    print(f"(h) real data, UR5 laser tracker ({folder})")
    grid = ur5_lasertracker(ur5_lasertracker_file(folder, "grid"))
    rand = ur5_lasertracker(ur5_lasertracker_file(folder, "random"))
    robot = dataclasses.replace(kinident.load_robot("ur5"), tool_xyz=UR5_TOOL)
    rms = lambda e: float(np.sqrt(np.mean(np.sum(e ** 2, axis=1))))  # noqa: E731
    print(f"  nominal: {rms(kinident.fk(robot, rand['Q'])[:, :3, 3] - rand['measured']) * 1e3:.3f} mm")
    for label, r, kw in (("geometric (all identifiable)", robot, {}),
                         ("+ weak (--include-weak)", robot, {"include_weak": True}),
                         ("+ compliance under gravity", robot.with_families(Family.COMPLIANCE), {}),
                         ("+ compliance + gains", robot.with_families(Family.COMPLIANCE, Family.GAIN), {})):
        exp = kinident.experiment(r, "position", {"base": "free", "tool": "free"}, poses=grid["Q"])
        t0 = time.perf_counter()
        cal = kinident.calibrate(exp, Points(grid["measured"]),
                                 validate=kinident.Measurements.of(exp.with_poses(rand["Q"]), Points(rand["measured"])),
                                 **kw)
        if label.startswith("geometric"):
            frames = [p.name for p in exp.free if p.family in (Family.BASE, Family.TOOL)]
            f = fit(exp, Points(grid["measured"]), frames)
            e = exp.with_poses(rand["Q"]).residual(Points(rand["measured"]), f.values).reshape(-1, 3)
            print(f"  base and tool alone: {rms(e) * 1e3:.3f} mm")
        print(f"  {label:30s}: {len(cal.estimated.names)} parameters, fit RMS {np.sqrt(np.mean(cal.after ** 2)) * 1e3:.4f}"
              f" mm, held-out {cal.validation.rms_after * 1e3:.4f} mm (target ≤ 0.100), {time.perf_counter() - t0:.1f} s,"
              f" {cal.result.message}")
        if label.startswith("+ compliance +") is False and "compliance" in label:
            for s in cal.structure:
                print(f"    residual vs {s.quantity}: RMS per quintile "
                      f"{' '.join(f'{x * 1e3:.3f}' for x in s.rms)} mm, corr x y z "
                      f"{' '.join(f'{c:+.2f}' for c in s.correlation)}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--only", default="a,b,c,d,e,f,g,h")
    ap.add_argument("--data", default=None)
    args = ap.parse_args()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# bench_calibrate  python {sys.version.split()[0]}  cores {os.cpu_count()}  load {load:.2f}")
    only = set(args.only.split(","))
    folder = Path(args.data or os.environ.get("IDENTIFY_DATA", ROOT.parent / "shared" / "data")) / "ur5-lasertracker" \
        if not args.data else Path(args.data)
    steps = {"a": lambda: bench_accuracy(args.trials), "b": lambda: bench_convergence(args.trials),
             "c": lambda: bench_speed(args.repeat), "d": lambda: bench_joint_readings(max(3, args.repeat // 2)),
             "e": lambda: bench_puma_claim(max(20, args.trials // 4)), "f": lambda: bench_prediction(args.trials // 2),
             "g": lambda: bench_chosen(max(20, args.trials // 4)),
             "h": lambda: bench_real(folder) if folder.is_dir() else print(f"(h) skipped: no data at {folder}")}
    for key in "abcdefgh":
        if key in only:
            t0 = time.perf_counter()
            steps[key]()
            print(f"    [{key}: {time.perf_counter() - t0:.1f} s]")


if __name__ == "__main__":
    main()
