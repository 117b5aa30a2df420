"""Progress and warnings on stderr. Progress is one overwritten status line, shown only when
stderr is a terminal, and at most every INTERVAL seconds (a terminal is slow to write to).
Every line goes through `printable`: a name or a path with control characters is shown
escaped, on one line, never obeyed by the terminal."""
from __future__ import annotations

import sys
import time

from ..io import interrupt, printable, stdout_text

INTERVAL = 0.1  # s between two updates of the status line


class Progress:
    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        stream = sys.stderr
        self.on = stream is not None and bool(getattr(stream, "isatty", lambda: False)())
        self.shown = False
        self.last = 0.0

    def __call__(self, msg: str) -> None:
        interrupt.check()  # a signal some library swallowed still ends the run here
        if not self.on:
            return
        now = time.monotonic()
        if now - self.last < INTERVAL and self.shown:
            return
        self.last = now
        line = stdout_text(printable(f"{self.prefix}: {msg}", lines=False), stream=sys.stderr)
        _write(f"\r{line}\033[K")  # our own controls: back to the line's start, clear to its end
        self.shown = True

    def done(self) -> None:
        if self.shown:
            _write("\r\033[K")
            self.shown = False

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.done()


def _write(text: str) -> None:
    """Write to stderr; a stderr that cannot take it (closed, full, a hung-up terminal) has
    nowhere to report that, so it is dropped."""
    if sys.stderr is None:
        return
    try:
        sys.stderr.write(text)
        sys.stderr.flush()
    except (OSError, ValueError):
        pass


def say(command: str, kind: str, message: str) -> None:
    """One line on stderr, `identify COMMAND: KIND: MESSAGE` (`identify: KIND: MESSAGE` without
    a command), control characters escaped, in what stderr can encode."""
    head = f"identify {command}" if command else "identify"
    _write(stdout_text(printable(f"{head}: {kind}: {message}", lines=False), stream=sys.stderr) + "\n")


def warn(command: str, message: str) -> None:
    say(command, "warning", message)


def warn_unless_shown(command: str, warnings, fmt: str, target) -> None:
    """The report's warnings on stderr, unless a Markdown report, which lists them, is what
    stdout shows (target None): a report written to a file, or CSV/JSON, must not hide them."""
    if fmt == "md" and target is None:
        return
    for w in warnings:
        warn(command, w)


__all__ = ["Progress", "say", "warn", "warn_unless_shown"]
