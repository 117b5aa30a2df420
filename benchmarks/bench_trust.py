#!/usr/bin/env python3
"""Benchmark: calibration you can trust (issue 15), measured against an independent truth.

    python benchmarks/bench_trust.py [--only SUBSTRING] [--poses N] [--predict covariance|poses]

Prints, for the rows of issue 15's table and for every method on the generated arms (a random
MDH 6R with joint offsets and a random tip, a random DH 6R) and the built-ins (PUMA 560, UR5),
two data sets each: the tool-point RMS error against the truth at 300 random configurations
before (nominal) and after calibration (registered by a rigid motion for the joint-readings
methods, and "before" also for a free measuring frame), the tool's predicted accuracy, their
ratio, the scale (median calibrated/nominal and calibrated/true − 1 over lengths ≥ 0.1 m), the
warnings (shortened), the exit status, and which of the issue's requirements the run breaks.
The truth (tests/truth/) shares no kinematics with kinident. No assertions.
"""
from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from truth.cases import ISSUE_ROWS, fmt, generic_cases, verdict  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--only", help="run the cases whose name contains this")
    ap.add_argument("--poses", type=int, help="poses per data set (default: the cases')")
    ap.add_argument("--predict", choices=("covariance", "poses"), default="covariance",
                    help="fallback prediction while the calibrate report has none: the tool's covariance "
                         "prediction of the estimated set (default) or `identify poses --noise` at the data's poses")
    args = ap.parse_args()
    groups = [("issue 15's table", list(ISSUE_ROWS)), ("every method, two data sets", generic_cases(extended=True))]
    head = (f"{'case':44s} {'exit':>4s} {'before':>10s} {'after':>10s} {'predicted':>10s} {'ratio':>7s} "
            f"{'scale':>9s} {'vs true':>9s} {'largest Δ/e':>16s}  verdict / warnings")
    total, failing, start = 0, 0, time.perf_counter()
    for title, cases in groups:
        print(f"\n## {title}\n")
        print(head)
        for case in cases:
            if args.only and args.only not in case.name:
                continue
            if args.poses:
                case = dataclasses.replace(case, poses=args.poses)
            t0 = time.perf_counter()
            _, o = case.run(predict="poses" if args.predict == "poses" else True)
            dt = time.perf_counter() - t0
            bad = verdict(o)
            total += 1
            failing += bool(bad)
            ratio = "–" if o.ratio is None else f"{o.ratio:.3g}"
            scale = "–" if o.scale is None else f"{o.scale:.6f}"
            drift = "–" if o.drift is None else f"{o.drift:+.1e}"
            big = f"{o.largest[0]} {o.largest[1]:.3g}" if o.largest[0] else "–"
            print(f"{case.name:44s} {o.exit:4d} {fmt(o.before):>10s} {fmt(o.after):>10s} {fmt(o.predicted):>10s} "
                  f"{ratio:>7s} {scale:>9s} {drift:>9s} {big:>16s}  {'FAILS: ' + '; '.join(bad) if bad else 'holds'}"
                  f"  [{dt:.1f} s]")
            if o.warnings:
                print(f"{'':44s} warnings: {o.short_warnings(160)}")
    fallback = "identify poses --noise" if args.predict == "poses" else "the covariance prediction of the estimated set"
    print(f"\n{failing} of {total} runs break a requirement of issue 15; {time.perf_counter() - start:.0f} s in all. "
          f"Prediction: the calibrate report's predicted_accuracy if it has one, else {fallback}.")


if __name__ == "__main__":
    main()
