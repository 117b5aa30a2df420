#!/usr/bin/env python3
"""Benchmark: how fast Ctrl-C (or SIGTERM) is honoured in long work (issue 9: within a second,
one line, exit 130, nothing written; issue 18: SIGTERM alike, exit 143).

    python benchmarks/bench_interrupt.py [--repeat 3] [--delays 2,4,6] [--signal INT|TERM]

For each long command below it starts `python cli.py ...` in a fresh process, sends the signal
after each delay (seconds: during the imports, the pose making, the analysis or the selection)
and prints the time from the signal to the process's exit, its exit status and stderr lines,
and whether any output file was left. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import platform
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLI = str(Path(__file__).resolve().parent.parent / "cli.py")
TARGET_S = 1.0
COMMANDS = {
    "poses, 200,000 candidates": ["poses", "puma560", "--method", "fixed-point", "--candidates", "200000",
                                  "--count", "30", "--output", "out.md", "--poses-out", "out.csv"],
    "analyze, 10^6 poses": ["analyze", "puma560", "--method", "position", "--poses", "1000000", "--no-profile",
                            "--output", "out.md"],
}


def one(args: list[str], delay: float, sig: int = signal.SIGINT) -> tuple[float, int, int, bool]:
    """(latency s, exit status, stderr lines, an output left) of one interrupted run."""
    with tempfile.TemporaryDirectory() as tmp:
        proc = subprocess.Popen([sys.executable, CLI, *args], cwd=tmp, stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
        time.sleep(delay)
        sent = time.perf_counter()
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
        latency = time.perf_counter() - sent
        left = any(Path(tmp).iterdir())
    return latency, proc.returncode, len(err.decode().strip().splitlines()), left


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--delays", default="2,4,6")
    ap.add_argument("--signal", default="INT", choices=("INT", "TERM", "HUP"))
    args = ap.parse_args()
    sig = getattr(signal, f"SIG{args.signal}")
    delays = [float(d) for d in args.delays.split(",")]
    print(f"python {platform.python_version()}, {platform.machine()}; SIG{args.signal} after {args.delays} s, "
          f"{args.repeat} runs each; target <= {TARGET_S:g} s")
    for name, argv in COMMANDS.items():
        for delay in delays:
            runs = [one(argv, delay, sig) for _ in range(args.repeat)]
            lat = [r[0] for r in runs]
            codes = sorted({r[1] for r in runs})
            lines = sorted({r[2] for r in runs})
            left = any(r[3] for r in runs)
            print(f"  {name:28s} after {delay:4.1f} s: latency median {statistics.median(lat):.3f} s, max "
                  f"{max(lat):.3f} s ({'met' if max(lat) <= TARGET_S else 'MISSED'}); exit {codes}, stderr lines "
                  f"{lines}, output left: {'yes' if left else 'no'}")


if __name__ == "__main__":
    main()
