#!/usr/bin/env python3
"""Benchmark: `identify analyze` end to end, and analysis time against the number of poses.

    python benchmarks/bench_analyze.py [--runs 7] [--counts 10,100,1000,10000] [--repeat 3]
                                       [--blas-threads N]

(a) `python cli.py analyze puma560 --method fixed-point` (with the finite-move checks of the
    estimated set) as a subprocess from the repository root (stdout to /dev/null): wall time
    from interpreter start to the printed table, `--runs` runs, median and min, interleaved
    with the bare `python -c "import numpy, scipy.linalg"` measured the same way. Targets:
    median <= 1.0 s and <= 2x the bare import's median.
(b) in-process `analyze(experiment)` with profiles=False and with profiles, for poses made by
    `kinident.experiment("puma560", "position", poses=count)`; prints the time per pose, which should stay roughly
    constant once the fixed costs (the 200-pose reference analysis, imports) are amortised.
    Without profiles: best of `--repeat`; with profiles: one run (it is the slow part).

`--blas-threads N` sets OPENBLAS_NUM_THREADS/OMP_NUM_THREADS/MKL_NUM_THREADS for (a) and (b)
before numpy is imported. On a loaded 2-core machine multi-threaded BLAS can make the
profile refits' small SVDs (scipy's trf, (3N+p) x p) tens of times slower; compare with 1.

Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

TARGET_CLI_S = 1.0


def bench_cli(runs: int) -> None:
    cmd = [sys.executable, str(ROOT / "cli.py"), "analyze", "puma560", "--method", "fixed-point"]
    bare = [sys.executable, "-c", "import numpy, scipy.linalg"]
    env = dict(os.environ)
    times, base, cpu, cpu0 = [], [], [], []
    for _ in range(runs):  # interleaved, so that both see the same load
        for c, out, cpu_out in ((bare, base, cpu0), (cmd, times, cpu)):
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t0 = time.perf_counter()
            subprocess.run(c, cwd=ROOT, stdout=subprocess.DEVNULL, check=True, env=env)
            out.append(time.perf_counter() - t0)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu_out.append(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime)
    med, med0 = statistics.median(times), statistics.median(base)
    print(f"(a) identify analyze puma560 --method fixed-point  ({runs} runs, subprocess, stdout -> /dev/null)")
    print(f"    median {med:.3f} s   min {min(times):.3f} s   max {max(times):.3f} s   "
          f"target <= {TARGET_CLI_S:.1f} s median: {'met' if med <= TARGET_CLI_S else 'NOT met'}")
    print(f"    bare 'import numpy, scipy.linalg': median {med0:.3f} s; ratio {med / med0:.2f} "
          f"(target <= 2): {'met' if med <= 2 * med0 else 'NOT met'}")
    c, c0 = statistics.median(cpu), statistics.median(cpu0)
    print(f"    CPU time (user + sys, less sensitive to the load): {c:.3f} s against {c0:.3f} s bare, "
          f"ratio {c / c0:.2f}")


def bench_poses(counts: list[int], repeat: int) -> None:
    import numpy as np

    from kinident import analyze, experiment

    print(f"\n(b) analyze(puma560, 'position') against the number of poses "
          f"(no profiles: best of {repeat}; profiles: one run)")
    print(f"    {'poses':>6} {'no profiles':>12} {'per pose':>10} {'profiles':>10} {'per pose':>10}  rank")
    analyze("puma560", "position", poses=10, profiles=True)  # warm up imports and caches
    for n in counts:
        exp = experiment("puma560", "position", poses=n, seed=0)
        row = []
        for profiles in (False, True):
            best = np.inf
            for _ in range(1 if profiles else repeat):
                t0 = time.perf_counter()
                a = analyze(exp, profiles=profiles)
                best = min(best, time.perf_counter() - t0)
            row.append(best)
        print(f"    {n:>6} {row[0] * 1e3:10.1f} ms {row[0] / n * 1e6:7.1f} µs {row[1] * 1e3:8.1f} ms "
              f"{row[1] / n * 1e6:7.1f} µs  {a.rank}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--counts", default="10,100,1000,10000")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--blas-threads", type=int, help="BLAS/OpenMP threads (default: the environment's)")
    args = ap.parse_args(argv)
    if args.blas_threads:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ[var] = str(args.blas_threads)
    import numpy as np

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"python {platform.python_version()}, numpy {np.__version__}, {platform.machine()}, "
          f"{os.cpu_count()} CPUs, load average {load:.1f}, BLAS threads "
          f"{os.environ.get('OPENBLAS_NUM_THREADS', 'default')}")
    bench_cli(args.runs)
    bench_poses([int(c) for c in args.counts.split(",")], args.repeat)


if __name__ == "__main__":
    main()
