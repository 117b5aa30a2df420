"""Progress on stderr: one overwritten status line, shown only when stderr is a terminal."""
from __future__ import annotations

import sys


class Progress:
    def __init__(self, prefix: str) -> None:
        self.prefix = prefix
        self.on = bool(getattr(sys.stderr, "isatty", lambda: False)())
        self.shown = False

    def __call__(self, msg: str) -> None:
        if self.on:
            sys.stderr.write(f"\r{self.prefix}: {msg}\033[K")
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


__all__ = ["Progress"]
