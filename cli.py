#!/usr/bin/env python3
"""Run `identify` from a checkout: `python cli.py analyze puma560 --method fixed-point`.

The installed console script is `identify` (kinident.console:main); this file only forwards. From a
checkout whose dependencies are not installed it says so in one line instead of a traceback.
A signal while the modules load (SIGINT, SIGTERM) ends with one line, as later.
"""
import signal
import sys


class _Signal(KeyboardInterrupt):
    pass


_CAUGHT: list = []


def _early(signum, frame):  # the first signal ends the run; a second must not cut its last line
    if not _CAUGHT:
        _CAUGHT.append(signum)
        raise _Signal(signum)


if __name__ == "__main__":
    for name in ("SIGINT", "SIGTERM", "SIGHUP"):
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, _early)
    try:
        from kinident.cli import entry
    except ModuleNotFoundError as exc:
        if exc.name and exc.name.split(".")[0] != "kinident":
            sys.exit(f"identify: the dependency {exc.name!r} is missing; install the tool first: "
                     "python3 -m pip install .  (see README.md)")
        raise
    except BaseException:  # a signal while the modules load (perhaps wrapped): one line, as later
        if not _CAUGHT:
            raise
        signum = _CAUGHT[0]
        kind = {signal.SIGINT: "interrupted", signal.SIGTERM: "terminated"}.get(signum, "hung up")
        print(f"identify: {kind}: nothing written", file=sys.stderr)
        for name in ("SIGINT", "SIGTERM", "SIGHUP"):  # exiting: a later signal changes nothing
            if hasattr(signal, name):
                signal.signal(getattr(signal, name), signal.SIG_IGN)
        sys.exit(128 + signum)
    entry()
