"""Progress and warnings on stderr. Progress is one overwritten status line, shown only when
stderr is a terminal, and at most every INTERVAL seconds (a terminal is slow to write to)."""
from __future__ import annotations

import sys
import time

from ..io import stdout_text

INTERVAL = 0.1  # s between two updates of the status line


class Progress:
    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        stream = sys.stderr
        self.on = stream is not None and bool(getattr(stream, "isatty", lambda: False)())
        self.shown = False
        self.last = 0.0

    def __call__(self, msg: str) -> None:
        if not self.on:
            return
        now = time.monotonic()
        if now - self.last < INTERVAL and self.shown:
            return
        self.last = now
        sys.stderr.write(stdout_text(f"\r{self.prefix}: {msg}\033[K", stream=sys.stderr))
        sys.stderr.flush()
        self.shown = True

    def done(self) -> None:
        if self.shown:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
            self.shown = False

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc) -> None:
        self.done()


def say(command: str, kind: str, message: str) -> None:
    """One line on stderr, `identify COMMAND: KIND: MESSAGE`, in what stderr can encode."""
    if sys.stderr is not None:
        sys.stderr.write(stdout_text(f"identify {command}: {kind}: {message}\n", stream=sys.stderr))
        sys.stderr.flush()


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
