#!/usr/bin/env python3
"""Benchmark: URDF robots — reading the chain, FK and Jacobian in the placements against the
same robot in Hayati rows, and the 27-parameter analysis.

    python benchmarks/bench_urdf.py [--poses 10000] [--repeat 7]

For the UR5 test fixture (tests/fixtures/ur5.urdf, tip `marker`) it prints the median wall time
of several repeats of: load_urdf (yourdfpy parsing and the chain), convert to Hayati, fk and
jacobian (position) for random poses in both parameterisations, and kinident.analyze of the
27-parameter case (32 poses, without and with the profile checks); and the ratios

    placements / Hayati, per FK and per Jacobian column (the placements walk ~14 elementary
    steps per joint, three of them constant, against 4 for a Hayati row)

Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import platform
import sys
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import kinident  # noqa: E402
from kinident.io import load_urdf  # noqa: E402

URDF = str(ROOT / "tests" / "fixtures" / "ur5.urdf")
OPTIONS = {"base": "free", "tool": "free"}


def median_time(fn, repeat: int) -> float:
    fn()
    return float(np.median(timeit.Timer(fn).repeat(repeat=repeat, number=1)))


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=10_000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args(argv)
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}; "
          f"median of {args.repeat} repeats")

    t_load = median_time(lambda: load_urdf(URDF, "marker"), args.repeat)
    urdf = load_urdf(URDF, "marker").with_families(kinident.Family.BASE, kinident.Family.TOOL)
    t_conv = median_time(lambda: kinident.convert(urdf, "hayati"), args.repeat)
    hay = kinident.convert(urdf, "hayati")
    print(f"\nload_urdf (yourdfpy + chain)   {t_load * 1e3:8.2f} ms")
    print(f"convert to Hayati (geometry)   {t_conv * 1e3:8.2f} ms")

    Q = np.random.default_rng(0).uniform(-np.pi, np.pi, (args.poses, 6))
    rows = {}
    for name, r in (("placements", urdf), ("hayati", hay)):
        t_fk = median_time(lambda: kinident.fk(r, Q), args.repeat)
        t_j = median_time(lambda: kinident.jacobian(r, Q, "position"), args.repeat)
        p = len(r.parameter_names)
        rows[name] = (t_fk, t_j, p)
        print(f"\n{name}: {len(r.steps)} elementary steps, {p} parameters, {args.poses} poses")
        print(f"  FK                           {t_fk * 1e3:8.2f} ms")
        print(f"  Jacobian (position)          {t_j * 1e3:8.2f} ms   ({t_j / p * 1e3:.3f} ms per column)")
    (fu, ju, pu), (fh, jh, ph) = rows["placements"], rows["hayati"]
    print(f"\nplacements / Hayati: FK {fu / fh:.2f}x, Jacobian per column {(ju / pu) / (jh / ph):.2f}x")

    for profiles in (False, True):
        t = median_time(lambda: kinident.analyze(URDF, "position", OPTIONS, tip="marker", profiles=profiles),
                        max(3, args.repeat // 2))
        print(f"analyze, 27-parameter case, 32 poses, profiles={profiles}: {t:8.2f} s")


if __name__ == "__main__":
    main()
