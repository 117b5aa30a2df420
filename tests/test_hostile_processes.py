"""Hard to break, second round (issue 18): signals and streams, in real processes.

A signal case starts `python -W error cli.py ...` and sends SIGINT, SIGTERM or SIGHUP at a
moment it can tell without a clock where it can (the run blocked on a FIFO with its other
output staged, or blocked on a full stdout pipe with its files committed), else after a pause
into the work; it checks the exit status (128 + the signal), the one stderr line, that it
tells the truth about what was written, and the folder: no temporary file, no output unless
the line names it. No latency is asserted: that is benchmarks/bench_interrupt.py's.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_helpers import one_error_line

ROOT = Path(__file__).resolve().parent.parent
CLI = str(ROOT / "cli.py")
KIND = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated", signal.SIGHUP: "hung up"}
SEL = ["poses", "planar3r", "--method", "position", "--candidates", "100", "--count", "6"]
LONG = ["poses", "puma560", "--method", "fixed-point", "--candidates", "200000", "--count", "30"]


def start(args, cwd, stdout=subprocess.PIPE):
    return subprocess.Popen([sys.executable, "-W", "error", CLI, *args], cwd=cwd, stdout=stdout,
                            stderr=subprocess.PIPE)


def wait_for(folder: Path, test, proc) -> None:
    """Poll until `test(names in folder)` holds (the run reached its choke point), or fail if
    the process ends first; a guard of 120 s against a hang, not a timed assertion."""
    for _ in range(12_000):
        if test([p.name for p in folder.iterdir()]):
            return
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.01)
    raise AssertionError("the run never reached the point to interrupt")


def ended(proc, code: int, *needles: str) -> str:
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == code, err
    lines = err.decode().strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err.decode(), err
    for n in needles:
        assert n in lines[0], lines[0]
    return lines[0]


def temporaries(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if p.name.endswith((".tmp", ".probe"))]


@pytest.mark.parametrize("signals", [[signal.SIGINT], [signal.SIGTERM], [signal.SIGHUP],
                                     [signal.SIGTERM, signal.SIGINT], [signal.SIGINT, signal.SIGINT]])
def test_a_signal_while_outputs_are_staged_removes_them(tmp_path, signals):
    """The report goes to a FIFO nobody reads: the run waits there with the chosen poses staged
    as a temporary file. A signal (or two at once, the second during the clean-up) ends it."""
    os.mkfifo(tmp_path / "fifo")
    proc = start([*SEL, "--output", "fifo", "--poses-out", "s.csv"], tmp_path)
    wait_for(tmp_path, lambda names: any(n.startswith(".s.csv.") and n.endswith(".tmp") for n in names), proc)
    for s in signals:
        proc.send_signal(s)
    # Two at once: whichever the handler sees first ends the run (Python runs SIGINT's first).
    first = min(signals)
    ended(proc, 128 + first, KIND[first], "nothing written")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fifo"]


def test_a_signal_after_the_commit_says_what_was_written(tmp_path):
    """The data go to a stdout pipe nobody reads (1 MB, far more than the pipe holds) after the
    true robot was committed: a signal then must not say "nothing written"."""
    proc = start(["simulate", "planar3r", "--method", "position", "--poses", "20000", "--truth", "t.yaml"], tmp_path)
    wait_for(tmp_path, lambda names: "t.yaml" in names, proc)
    proc.send_signal(signal.SIGINT)
    line = ended(proc, 130, "interrupted", "t.yaml was already written (complete)", "stdout is incomplete")
    assert "nothing written" not in line and temporaries(tmp_path) == []
    from kinident import load_robot
    assert load_robot(str(tmp_path / "t.yaml")).n == 3  # complete: it reads back


@pytest.mark.parametrize("signals, code", [([signal.SIGTERM], 143), ([signal.SIGINT, signal.SIGINT], 130),
                                           ([signal.SIGHUP], 129)])
def test_a_signal_during_the_work_writes_nothing(tmp_path, signals, code):
    """Into the work (or, on a slow machine, the imports: the outcome is the same); two SIGINTs
    50 ms apart (they exited -2)."""
    proc = start([*LONG, "--output", "int.md", "--poses-out", "int.csv"], tmp_path)
    time.sleep(4)
    for s in signals:
        proc.send_signal(s)
        time.sleep(0.05)
    ended(proc, code, KIND[signals[0]], "nothing written")
    assert list(tmp_path.iterdir()) == []


def test_an_interrupted_monte_carlo_leaves_no_plots_folder(tmp_path):
    proc = start(["simulate", "puma560", "--method", "position", "--monte-carlo", "5000", "--plots", "new",
                  "--output", "mc.md"], tmp_path)
    time.sleep(4)
    proc.send_signal(signal.SIGINT)
    ended(proc, 130, "interrupted", "nothing written")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_to_a_monte_carlo_over_processes_ends_every_process(tmp_path, sig, code):
    """Ctrl-C reaches the whole process group (the workers too), SIGTERM the main process alone:
    either way one line, nothing written, and no worker left behind."""
    proc = subprocess.Popen([sys.executable, "-W", "error", CLI, "simulate", "puma560", "--method", "position",
                             "--monte-carlo", "5000", "--jobs", "2", "--output", "mc.md"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    time.sleep(6)  # into the trials (or, on a slow machine, the start: the outcome is the same)
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    ended(proc, code, KIND[sig], "nothing written")
    assert list(tmp_path.iterdir()) == []
    for _ in range(1200):  # the workers finish their trial and go; a guard of 60 s, not a timed assertion
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    raise AssertionError("a worker process outlived the run")


def run_shell(command: str, cwd) -> tuple[int, str]:
    p = subprocess.run(command, shell=True, cwd=cwd, capture_output=True, executable="/bin/bash")
    return p.returncode, p.stderr.decode()


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
@pytest.mark.parametrize("args", ["robots", "show puma560 --format json", "analyze planar3r --method position "
                                  "--no-profile --format csv", "analyze --help"])
def test_stdout_on_a_full_disk(tmp_path, args):
    code, err = run_shell(f"{sys.executable} -W error {CLI} {args} > /dev/full", tmp_path)
    assert code == 2, err
    one_error_line(err, "stdout: cannot write: no space left on device")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="no /dev/full")
def test_a_full_stderr_does_not_turn_an_error_into_a_crash(tmp_path):
    code, err = run_shell(f"{sys.executable} -W error {CLI} show nope.yaml 2> /dev/full", tmp_path)
    assert code == 2
    code, err = run_shell(f"{sys.executable} -W error {CLI} robots 2> /dev/full", tmp_path)
    assert code == 0


def test_the_python_api_commit_defers_a_ctrl_c(tmp_path):
    """Without the command's handlers (Python's own Ctrl-C), a SIGINT during the commit's renames
    is raised after them: both files are replaced, not one (signalled from inside the block)."""
    code = ("import os, signal\nfrom kinident.io import check_output\nfrom kinident.io.output import Staged\n"
            "s = Staged()\nfor n in ('a.md', 'b.md'):\n    s.add('new\\n', check_output(n))\n"
            "real = os.replace\n"
            "def slow(a, b):\n    real(a, b)\n    os.kill(os.getpid(), signal.SIGINT)\n"
            "os.replace = slow\ntry:\n    s.commit()\nexcept KeyboardInterrupt:\n    print('deferred')\n")
    for name in ("a.md", "b.md"):
        (tmp_path / name).write_text("old\n")
    p = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert p.stdout.strip() == "deferred", p.stderr
    assert [(tmp_path / n).read_text() for n in ("a.md", "b.md")] == ["new\n", "new\n"]
    assert temporaries(tmp_path) == []


@pytest.mark.parametrize("name, code, kind", [("SIGTERM", 143, "terminated"), ("SIGINT", 130, "interrupted")])
def test_a_signal_while_the_console_script_starts_is_one_line(name, code, kind):
    """The console script (kinident.console:main) installs its handlers before it imports the
    command line: a signal then ends the run with one line, no traceback."""
    import subprocess
    import sys
    prog = ("import os, signal, time\nfrom kinident import console\nconsole.install_early()\n"
            f"os.kill(os.getpid(), signal.{name})\ntime.sleep(10)\n")
    proc = subprocess.run([sys.executable, "-c", prog], capture_output=True, text=True, timeout=60)
    assert proc.returncode == code and proc.stderr == f"identify: {kind}: nothing written\n"


def test_the_start_up_handlers_use_the_runs_words():
    """console.py repeats io.interrupt.KIND (importing kinident.io at start-up would load numpy):
    the two must say the same for every signal."""
    from kinident import console
    from kinident.io import interrupt

    assert console._NAMES == interrupt.KIND
