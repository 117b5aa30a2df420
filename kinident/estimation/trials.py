"""Independent trials over worker processes, with a result that does not depend on how many.

Each trial is a function of the shared context and its index alone (its random draws come from
a SeedSequence of the index), so the trials can run anywhere and in any order; the results come
back in trial order, every trial on one BLAS thread (blas.py), in this process for jobs = 1 and
in `jobs` worker processes otherwise (concurrent.futures over processes: the trials hold the
interpreter, so threads would not run them side by side). The workers are spawned (a fresh
interpreter each: forking a process that runs BLAS threads is unsafe), and the context is sent
to each once, when it starts. Workers ignore SIGINT: a Ctrl-C reaches the whole process group, and this process ends the run
cleanly (io/interrupt.py) where a worker would print its traceback; SIGTERM and SIGHUP keep
their default, so that a worker can still be stopped on its own. When this process ends the
run, the trials not started are cancelled and the running ones (one per worker) finish first.
"""
from __future__ import annotations

import signal
from collections.abc import Callable, Iterator

from ..blas import single_thread_blas
from ..errors import InputError

MAX_JOBS = 256  # a bound on the worker processes asked for (each holds its own copy of the context)

_WORKER: dict = {}  # in a worker process: the trial function and its context


def check_jobs(jobs) -> int:
    if isinstance(jobs, bool) or not isinstance(jobs, int) or not 1 <= jobs <= MAX_JOBS:
        raise InputError(f"must be a whole number from 1 to {MAX_JOBS}, got {jobs!r}", "--jobs")
    return jobs


def run_trials(trial: Callable, context, trials: int, jobs: int = 1, progress=None) -> Iterator:
    """trial(context, t) for t = 0..trials-1, in that order (module docstring)."""
    jobs = min(check_jobs(jobs), max(trials, 1))
    if jobs == 1:
        for t in range(trials):
            if progress:
                progress(f"trial {t + 1}/{trials}")
            with single_thread_blas():
                yield trial(context, t)
        return
    import multiprocessing  # only for processes: a calibration need not load them
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"), initializer=_start,
                             initargs=(trial, context)) as pool:
        # one trial a task: a signal then waits for one trial per worker, not a batch of them
        for t, result in enumerate(pool.map(_run, range(trials))):
            if progress:
                progress(f"trial {t + 1}/{trials} ({jobs} processes)")
            yield result


def _start(trial: Callable, context) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the whole group: this process ends the run
    _WORKER["trial"], _WORKER["context"] = trial, context


def _run(t: int):
    with single_thread_blas():
        return _WORKER["trial"](_WORKER["context"], t)


__all__ = ["MAX_JOBS", "check_jobs", "run_trials"]
