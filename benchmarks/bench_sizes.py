#!/usr/bin/env python3
"""Benchmark: issue 16's table ("Fast at every size"), one command per row, measured against target.

    python benchmarks/bench_sizes.py ROW [--repeat 5]      ROW: one of the names below, or all

  main       identify analyze puma560 --method fixed-point, whole process, against the bare
             `python -c "import numpy, scipy.linalg"` (the floor), interleaved; target <= 1.5x
  joints     analyze(position, 1,000 poses) for 6 (puma560), 12 and 30 joints (benchmarks/chains.py);
             targets <= 1 / 2 / 10 s
  million    analyze(puma560, pose, 10^6 poses); target <= 10 s and memory flat (the analysis'
             RSS growth at 10^6 poses no more than at 10^5)
  poses100k  identify poses ur10 --method position --count 30 --candidates 100000; targets <= 5 s,
             D-efficiency >= 0.995, peak <= 400 MiB
  poses      select_poses(puma560, pose, 30 of 1,000 / 10,000 candidates); targets <= 0.4 / 0.8 s
  plane      analyze(puma560, plane) at its default poses; target <= 0.5 s
  jacobian   jacobian(measure="pose") / fk at 10^4 poses for 12 and 30 joints, and for the PUMA at
             10^2 and 10^6 poses; target <= 2x
  calibrate  kinident.calibrate(exp, data) for UR10 position at 100 simulated poses (the experiment
             built once, outside the timing; the decision it keeps for the data reused, then
             dropped before each call); target <= 0.05 s warm; and the whole process
             `identify calibrate ur10 --method position --data DATA` against the floor; target <= 2x
  montecarlo identify simulate puma560 --method position --monte-carlo 200 (100 poses, the four
             solvers), whole process: wall and CPU (target: CPU about wall, one core per process),
             then --jobs 2 (target: the same bytes as --jobs 1, and faster on 2 cores)

Every figure is measured in a fresh subprocess (its peak RSS from getrusage is printed with it):
the median of --repeat runs of the timed call after one warm-up run in the same process (the
whole-process rows: the median of --repeat interleaved runs). Wall and CPU (user + system)
times are given: on a shared machine the wall time also counts the other processes. The child
processes run with bytecode caching allowed (PYTHONDONTWRITEBYTECODE dropped), as an installed
package runs. The load average is printed before and after each row. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
ENV["PYTHONPATH"] = os.pathsep.join([str(ROOT), str(ROOT / "benchmarks"), ENV.get("PYTHONPATH", "")])

# The child: times `call` (a Python expression after `setup`), --repeat times after a warm-up.
CHILD = r"""
import json, resource, statistics, sys, time
from kinident.blas import single_thread_blas
marks = []  # (time, message) of the last run's progress calls: where the time goes
def rec(message):
    marks.append((time.perf_counter(), str(message)))
{setup}
rss0 = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
walls, cpus, out = [], [], None
for k in range({repeat} + {warm}):
    t, c = time.perf_counter(), time.process_time()
    marks[:] = [(t, "start")]
    with single_thread_blas():
        out = {call}
    marks.append((time.perf_counter(), "end"))
    if k >= {warm}:
        walls.append(time.perf_counter() - t); cpus.append(time.process_time() - c)
print(json.dumps({{"wall": statistics.median(walls), "cpu": statistics.median(cpus), "rss_before_mb": rss0 / 1024,
                  "rss_peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "extra": {extra},
                  "stages": [[m, t1 - t0] for (t0, m), (t1, _) in zip(marks, marks[1:])]}}))
"""


def child(setup: str, call: str, repeat: int, extra: str = "None", warm: int = 1) -> dict:
    code = CHILD.format(setup=setup, call=call, repeat=repeat, extra=extra, warm=warm)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=ENV, cwd=ROOT)
    if r.returncode:
        raise SystemExit(f"benchmark child failed:\n{r.stderr[-2000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def load() -> str:
    return "load average " + " ".join(f"{x:.1f}" for x in os.getloadavg())


def verdict(ok: bool) -> str:
    return "met" if ok else "NOT met"


def show(what: str, r: dict, target: float, unit: str = "s") -> None:
    print(f"  {what:44s} {r['wall']:8.3f} {unit} wall  {r['cpu']:8.3f} {unit} CPU  peak {r['rss_peak_mb']:6.0f} MiB  "
          f"target <= {target:g} {unit}: {verdict(r['wall'] <= target)} (CPU {verdict(r['cpu'] <= target)})")


STAGE_WORDS = 4  # stages are grouped by the first words of their progress message ("trial 3/200" -> "trial")


def show_stages(r: dict, top: int = 5) -> None:
    """Where a row's time went: its progress messages' stages (the time until the next message),
    grouped by their first words, the largest first (why a target is missed, and by what)."""
    import re

    total: dict[str, float] = {}
    for message, sec in r.get("stages", []):
        key = " ".join(re.sub(r"[0-9][0-9,./]*", "#", message).split()[:STAGE_WORDS])
        total[key] = total.get(key, 0.0) + sec
    if len(total) > 1:
        parts = sorted(total.items(), key=lambda kv: -kv[1])[:top]
        print("    where the time went: " + "; ".join(f"{k} {v:.2f} s" for k, v in parts))


def run_child(cmd: list[str]) -> tuple[float, float, float, bytes, bytes, int]:
    """(wall s, CPU s, peak RSS MiB, stdout, stderr, exit code) of one process and the processes
    it waited for, from its own rusage (os.wait4; the output goes through temporary files so that
    nothing reaps the child before)."""
    import tempfile

    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        t = time.perf_counter()
        p = subprocess.Popen(cmd, cwd=ROOT, env=ENV, stdout=fo, stderr=fe)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0), fe.seek(0)
        return wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024, fo.read(), fe.read(), p.returncode


def whole_process(cmd: list[str], repeat: int) -> tuple[dict, dict]:
    """(floor, command): median wall, CPU and the peak RSS of --repeat interleaved runs of the bare
    `python -c "import numpy, scipy.linalg"` and of `cmd`, after one run that writes the bytecode."""
    bare = [sys.executable, "-c", "import numpy, scipy.linalg"]
    subprocess.run(cmd, cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL, check=True)
    runs = {0: [], 1: []}
    for _ in range(repeat):
        for key, c in ((0, bare), (1, cmd)):
            runs[key].append(run_child(c)[:3])
    return tuple({"wall": statistics.median(r[0] for r in runs[k]), "cpu": statistics.median(r[1] for r in runs[k]),
                  "rss": max(r[2] for r in runs[k])} for k in (0, 1))


def show_ratio(floor: dict, run: dict, target: float) -> None:
    print(f"  floor {floor['wall']:.3f} s wall, {floor['cpu']:.3f} s CPU, peak {floor['rss']:.0f} MiB; command "
          f"{run['wall']:.3f} s wall, {run['cpu']:.3f} s CPU, peak {run['rss']:.0f} MiB")
    w, c = run["wall"] / floor["wall"], run["cpu"] / floor["cpu"]
    print(f"  ratio {w:.2f} wall, {c:.2f} CPU; target <= {target:g}: {verdict(w <= target)} (CPU {verdict(c <= target)})")


def row_main(repeat: int) -> None:
    print(f"main job: identify analyze puma560 --method fixed-point, whole process ({repeat} interleaved runs)")
    cmd = [sys.executable, "-m", "kinident", "analyze", "puma560", "--method", "fixed-point"]
    show_ratio(*whole_process(cmd, repeat), 1.5)


def row_joints(repeat: int) -> None:
    print("analyze, position method, 1,000 random valid poses (seed 0), finite-move checks included")
    for n, target in ((6, 1.0), (12, 2.0), (30, 10.0)):
        robot = "'puma560'" if n == 6 else f"chain({n})"
        setup = (f"import kinident\nfrom chains import chain\n"
                 f"exp = kinident.experiment({robot}, 'position', poses=1000, seed=0)")
        r = child(setup, "kinident.analyze(exp, progress=rec)", repeat if n < 30 else max(1, repeat // 3),
                  extra="{'rank': out.rank, 'refit_poses': out.estimated.refit.count}")
        show(f"{n} joints (rank {r['extra']['rank']}, refits on {r['extra']['refit_poses']} poses)", r, target)
        show_stages(r)


def row_million(repeat: int) -> None:
    print("analyze(puma560, 'pose') at 10^5 and 10^6 random poses (seed 0), finite-move checks included")
    growth = {}
    for n in (100_000, 1_000_000):
        setup = f"import kinident\nexp = kinident.experiment('puma560', 'pose', poses={n}, seed=0)"
        r = child(setup, "kinident.analyze(exp, progress=rec)", 1, warm=0)
        growth[n] = r["rss_peak_mb"] - r["rss_before_mb"]
        what = f"{n:,} poses (RSS {r['rss_before_mb']:.0f} MiB before, +{growth[n]:.0f})"
        if n == 1_000_000:
            show(what, r, 10.0)
            show_stages(r)
        else:  # no target of its own: the linearity reference
            print(f"  {what:44s} {r['wall']:8.3f} s wall  {r['cpu']:8.3f} s CPU  peak {r['rss_peak_mb']:6.0f} MiB")
    print(f"  memory: the analysis adds {growth[1_000_000]:.0f} MiB at 10^6 poses, {growth[100_000]:.0f} MiB at 10^5 "
          f"(the poses themselves are in 'before'); flat: {verdict(growth[1_000_000] <= max(1.2 * growth[100_000], growth[100_000] + 50))}")


def row_poses100k(repeat: int) -> None:
    print("identify poses ur10 --method position --count 30 --candidates 100000 (in one process: candidates, "
          "selection, summary)")
    setup = "from kinident.design import select_poses"
    r = child(setup, "select_poses('ur10', 'position', count=30, poses=100_000, progress=rec)", 1, warm=0,
              extra="out.d_efficiency")
    show("time", r, 5.0)
    show_stages(r)
    print(f"  D-efficiency {r['extra']:.4f} (target >= 0.995: {verdict(r['extra'] >= 0.995)}); peak "
          f"{r['rss_peak_mb']:.0f} MiB (target <= 400: {verdict(r['rss_peak_mb'] <= 400)})")


def row_poses(repeat: int) -> None:
    print("select_poses(puma560, 'pose', 30 poses) from N random candidates (made outside the timing)")
    for n, target in ((1000, 0.4), (10_000, 0.8)):
        setup = f"import kinident\nfrom kinident.design import select_poses\nexp = kinident.experiment('puma560', 'pose', poses={n})"
        r = child(setup, "select_poses(exp, count=30, progress=rec)", repeat, extra="out.d_efficiency")
        show(f"{n:,} candidates (D-eff {r['extra']:.4f})", r, target)
        show_stages(r)


def row_plane(repeat: int) -> None:
    print("analyze(puma560, 'plane') at its 32 default poses, finite-move checks included")
    setup = "import kinident\nexp = kinident.experiment('puma560', 'plane')"
    show("plane analysis", child(setup, "kinident.analyze(exp)", repeat), 0.5)


def row_jacobian(repeat: int) -> None:
    print("jacobian(robot, Q, 'pose') / fk(robot, Q), random poses within the limits (seed 0)")
    for label, robot, n in (("chain12", "chain(12)", 10_000), ("chain30", "chain(30)", 10_000),
                            ("puma560", "kinident.load_robot('puma560')", 100),
                            ("puma560", "kinident.load_robot('puma560')", 1_000_000)):
        setup = (f"import numpy as np, kinident\nfrom chains import chain\nr = {robot}\n"
                 f"Q = np.random.default_rng(0).uniform(r.limits[:, 0], r.limits[:, 1], ({n}, r.n))")
        number = 200 if n <= 100 else 1
        reps = repeat if n < 1_000_000 else max(1, repeat // 2)
        loop = f"[f(r, Q) for _ in range({number})]"
        t_fk = child(setup + "\nf = kinident.fk", loop, reps)
        t_j = child(setup + "\nf = lambda r, Q: kinident.jacobian(r, Q, 'pose')", loop, reps)
        ratio, cratio = t_j["wall"] / t_fk["wall"], t_j["cpu"] / t_fk["cpu"]
        print(f"  {label:10s} {n:>9,} poses: FK {t_fk['wall'] / number * 1e3:9.3f} ms, Jacobian "
              f"{t_j['wall'] / number * 1e3:9.3f} ms; ratio {ratio:.2f} wall, {cratio:.2f} CPU; peak "
              f"{t_j['rss_peak_mb']:.0f} MiB; target <= 2: {verdict(ratio <= 2)} (CPU {verdict(cratio <= 2)})")


def row_calibrate(repeat: int) -> None:
    import tempfile

    print("calibrate: UR10, position method, 100 poses simulated by identify simulate (seed 0, 20 µm noise)")
    with tempfile.TemporaryDirectory() as tmp:
        data = str(Path(tmp) / "data.csv")
        subprocess.run([sys.executable, "-m", "kinident", "simulate", "ur10", "--method", "position", "--poses", "100",
                        "--output", data], cwd=ROOT, env=ENV, check=True)
        setup = f"import kinident\nexp = kinident.plan('ur10', 'position')\ndata = {data!r}"
        r = child(setup, "kinident.calibrate(exp, data)", repeat, extra="len(out.estimated.names)")
        show(f"one calibrate call, warm ({r['extra']} estimated)", r, 0.05)
        # the same, with the decision the experiment keeps for these data dropped first (Experiment.memo):
        # what a first calibration of new data costs in a warm process
        r = child(setup, "(exp.memo.clear(), kinident.calibrate(exp, data))[1]", repeat)
        show("  the same, its analysis paid again", r, 0.05)
        print(f"  whole process: identify calibrate ur10 --method position --data DATA ({repeat} interleaved runs)")
        cmd = [sys.executable, "-m", "kinident", "calibrate", "ur10", "--method", "position", "--data", data]
        show_ratio(*whole_process(cmd, repeat), 2.0)


def row_montecarlo(repeat: int) -> None:
    import hashlib

    print("Monte Carlo: identify simulate puma560 --method position --monte-carlo 200 --format json (one run each)")
    digests = {}
    for jobs in (1, 2):
        cmd = [sys.executable, "-m", "kinident", "simulate", "puma560", "--method", "position", "--monte-carlo", "200",
               "--format", "json"] + (["--jobs", str(jobs)] if jobs > 1 else [])
        wall, cpu, rss, out, err, code = run_child(cmd)
        if code:
            print(f"  --jobs {jobs}: failed: {err.decode().strip().splitlines()[-1]}")
            continue
        digests[jobs] = hashlib.sha256(out).hexdigest()[:16]
        if jobs == 1:
            one = wall
            print(f"  --jobs 1: {wall:.2f} s wall, {cpu:.2f} s CPU peak {rss:.0f} MiB (CPU/wall {cpu / wall:.2f}; target <= about 1: "
                  f"{verdict(cpu / wall <= 1.1)}); report sha256 {digests[jobs]}")
        else:
            print(f"  --jobs {jobs}: {wall:.2f} s wall, {cpu:.2f} s CPU (all processes), peak {rss:.0f} MiB, {one / wall:.2f}x faster than --jobs 1; "
                  f"report sha256 {digests[jobs]}: the same bytes: {verdict(digests[jobs] == digests[1])}")


ROWS = {"main": row_main, "joints": row_joints, "million": row_million, "poses100k": row_poses100k,
        "poses": row_poses, "plane": row_plane, "jacobian": row_jacobian, "calibrate": row_calibrate,
        "montecarlo": row_montecarlo}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("row", choices=[*ROWS, "all"])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    print(f"python {sys.version.split()[0]}, {os.cpu_count()} CPUs; {load()}")
    for name in (ROWS if args.row == "all" else [args.row]):
        ROWS[name](args.repeat)
        print(f"  ({load()})")


if __name__ == "__main__":
    main()
