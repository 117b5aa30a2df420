"""The `identify` console script and `python -m kinident`: signal handlers first, then the rest.

Importing the command line takes a few hundred milliseconds (numpy, yaml, the commands). A
Ctrl-C (or SIGTERM, SIGHUP) in that window would print Python's traceback; here it ends the
run with the same one line and status as later (`kinident.io.interrupt`), since nothing can
have been written yet. Signals the caller ignores (nohup, a background job) stay ignored.
"""
from __future__ import annotations

import os
import signal
import sys

# io.interrupt.KIND's words, written again: importing kinident.io would load numpy, the very
# window these handlers cover (tests/test_hostile_processes.py checks the two agree)
_NAMES = {"SIGINT": "interrupted", "SIGTERM": "terminated", "SIGHUP": "hung up"}


def _starting(signum, frame) -> None:
    kind = _NAMES.get(signal.Signals(signum).name, "interrupted")
    os.write(2, f"identify: {kind}: nothing written\n".encode())
    os._exit(128 + signum)


def install_early() -> None:
    """The start-up handlers, for the signals the caller does not ignore."""
    for name in _NAMES:
        sig = getattr(signal, name, None)
        if sig is not None and signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, _starting)


def main() -> None:
    install_early()
    from .cli import entry  # installs the run's own handlers (kinident.io.interrupt)

    entry()


if __name__ == "__main__":  # pragma: no cover
    main()
    sys.exit(0)
