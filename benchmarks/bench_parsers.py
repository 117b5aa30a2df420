#!/usr/bin/env python3
"""Benchmark: how fast hostile inputs are refused (issue 18: parsers are bounded).

    python benchmarks/bench_parsers.py [--rows 10000001]

For each input it runs `python cli.py ...` in a fresh process and prints the wall time from
start to exit, the peak memory (the child's max RSS), the exit status and the stderr line; a
plain `identify show puma560` is the baseline (the imports). The issue's figures before the
fix: the YAML alias bomb 1.5 GB, the 60,000-column header 45 s, 20,000 fixed URDF joints
22-57 s, a data file of 10^7 + 1 rows 20.6 s and 977 MB. Reports only; no assertions.
"""
from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CLI = str(ROOT / "cli.py")
sys.path.insert(0, str(ROOT / "tests"))


def inputs(folder: Path, rows: int) -> dict:
    """name -> argv, the files written into `folder`."""
    from test_hostile_parsers import alias_bomb, urdf_chain  # the tests' own generators

    (folder / "bomb.yaml").write_text(alias_bomb(9))
    (folder / "wide.csv").write_text(",".join(f"c{k}" for k in range(60_000)) + "\n")
    (folder / "fixed.urdf").write_text(urdf_chain(6, 20_000))
    (folder / "m101.urdf").write_text(urdf_chain(101))
    with open(folder / "rows.csv", "w") as fh:  # q1..q6, x, y, z: a position data file
        fh.write("q1,q2,q3,q4,q5,q6,x,y,z\n")
        block = "0.1,0.2,0.3,0.4,0.5,0.6,0.5,0.1,0.3\n" * 100_000
        for _ in range(rows // 100_000):
            fh.write(block)
        fh.write("0.1,0.2,0.3,0.4,0.5,0.6,0.5,0.1,0.3\n" * (rows % 100_000))
    return {
        "baseline: show puma560": ["show", "puma560"],
        "YAML alias bomb (9 levels)": ["show", "bomb.yaml"],
        "CSV header of 60,000 columns": ["analyze", "puma560", "--poses-file", "wide.csv"],
        "URDF with 20,000 fixed joints (accepted)": ["show", "fixed.urdf"],
        "URDF with 101 moving joints": ["analyze", "m101.urdf"],
        f"data file of {rows:,} rows": ["calibrate", "puma560", "--method", "position", "--data", "rows.csv"],
    }


def one(argv: list[str], cwd: Path) -> tuple[float, float, int, str]:
    """(wall s, peak MiB, exit status, first stderr line) of one run; the peak from wait4's rusage."""
    with tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        p = subprocess.Popen([sys.executable, CLI, *argv], cwd=cwd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        err.seek(0)
        lines = err.read().decode().strip().splitlines()
    return wall, usage.ru_maxrss / 1024, p.returncode, (lines[0] if lines else "")[:110]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rows", type=int, default=10_000_001, help="rows of the data file (default 10^7 + 1)")
    args = ap.parse_args()
    print(f"python {platform.python_version()}, {platform.machine()}, {os.cpu_count()} CPUs")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name, argv in inputs(folder, args.rows).items():
            wall, mib, code, line = one(argv, folder)
            print(f"  {name:42s} {wall:7.2f} s, peak {mib:7.0f} MiB, exit {code}: {line}")


if __name__ == "__main__":
    main()
