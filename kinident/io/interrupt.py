"""Signals end a run cleanly: SIGINT (Ctrl-C), SIGTERM and SIGHUP alike.

The handler raises `Interrupted` (a KeyboardInterrupt) wherever the run is, so that the `with`
blocks that staged outputs discard them on the way out. Three rules keep that clean:

- `held()` defers a signal over the few steps that must not be cut: creating a temporary file
  and recording it, the renames of a commit, removing temporaries, printing the last line. The
  signal is raised when the block ends.
- A run is ended by one signal: once it has been raised, later signals are ignored, so that a
  second Ctrl-C cannot cut the clean-up short (it would leave a file or print a traceback).
- `written` records what the run has put in place, so that the last line can say what is
  true: nothing written, or which outputs were already complete (or incomplete: stdout, a FIFO).

`install` returns the handlers it replaced; signals ignored by the caller (nohup, a background
job) stay ignored. Only the main thread can install handlers; elsewhere this is a no-op.
"""
from __future__ import annotations

import signal
from contextlib import contextmanager

SIGNALS = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
KIND = {"SIGINT": "interrupted", "SIGTERM": "terminated", "SIGHUP": "hung up"}


class Interrupted(KeyboardInterrupt):
    """A signal ended the run; `code` is the exit status a shell reports for it (128 + signal)."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = int(signum)

    @property
    def code(self) -> int:
        return 128 + self.signum

    @property
    def kind(self) -> str:
        return KIND.get(signal.Signals(self.signum).name, "interrupted")


class _State:
    def __init__(self) -> None:
        self.held = 0  # depth of held() blocks
        self.pending: int | None = None  # a signal that came while held
        self.raised: int | None = None  # the signal that ends this run
        self.over = False  # the run has ended: signals change nothing now
        self.written: list[list] = []  # [path, complete] of each output put in place


STATE = _State()


def _handler(signum, frame) -> None:
    s = STATE
    if s.raised is not None or s.over:
        return
    if s.held:
        s.pending = s.pending or signum
        return
    s.raised = signum
    raise Interrupted(signum)


def begin() -> None:
    """A new run: nothing written, no signal yet."""
    global STATE
    STATE = _State()


def install() -> dict:
    """Our handler for SIGINT, SIGTERM and SIGHUP (where not ignored); {signal: previous
    handler} of those replaced ({} when ours is already in place, or not the main thread)."""
    previous = {}
    try:
        for sig in SIGNALS:
            current = signal.getsignal(sig)
            if current is _handler or current is signal.SIG_IGN:
                continue
            previous[sig] = signal.signal(sig, _handler)
    except ValueError:  # not the main thread: signals are delivered elsewhere
        pass
    return previous


def finish(previous: dict) -> None:
    """The run is over: later signals are ignored, and the handlers `install` replaced are
    put back (none when the process keeps ours until it exits)."""
    STATE.over = True
    for sig, handler in previous.items():
        signal.signal(sig, handler if handler is not None else signal.SIG_DFL)


def ignore() -> None:
    """Ignore our signals from now on: the process is exiting (the interpreter's finalization
    puts back the default handlers, but keeps an ignored signal ignored)."""
    STATE.over = True
    try:
        for sig in SIGNALS:
            if signal.getsignal(sig) is _handler:
                signal.signal(sig, signal.SIG_IGN)
    except ValueError:
        pass


def _defer(signum, frame) -> None:
    STATE.pending = STATE.pending or signum


@contextmanager
def held():
    """Defer a signal until the block is done, then raise it (if it is the run's first). Used
    from Python, without our handlers, a Ctrl-C is deferred too (Python's own handler is
    swapped for the block) and raised as the KeyboardInterrupt it would have been."""
    s = STATE
    swapped = None
    if not s.held and signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        try:
            swapped = signal.signal(signal.SIGINT, _defer)
        except ValueError:  # not the main thread: signals go elsewhere
            pass
    s.held += 1
    try:
        yield
    finally:
        s.held -= 1
        if swapped is not None:
            signal.signal(signal.SIGINT, swapped)
        if not s.held and s.pending is not None:
            signum, s.pending = s.pending, None
            if swapped is not None:
                raise KeyboardInterrupt
            if s.raised is None and not s.over:
                s.raised = signum
                raise Interrupted(signum)


def check() -> None:
    """Raise the run's signal again if some library swallowed it: nothing is committed after it."""
    if STATE.raised is not None and not STATE.over:
        raise Interrupted(STATE.raised)


def wrote(path: str, complete: bool = True) -> list:
    """Record an output put in place (or begun: `complete` False); the record, to complete."""
    entry = [path, complete]
    STATE.written.append(entry)
    return entry


def summary() -> str:
    """What this run has written, for the last line: "nothing written", or the outputs."""
    done = [p for p, ok in STATE.written if ok]
    partial = [p for p, ok in STATE.written if not ok]
    parts = []
    if done:
        parts.append(f"{_and(done)} {'was' if len(done) == 1 else 'were'} already written (complete)")
    if partial:
        parts.append(f"{_and(partial)} {'is' if len(partial) == 1 else 'are'} incomplete")
    return "; ".join(parts) or "nothing written"


def _and(names: list[str]) -> str:
    return names[0] if len(names) == 1 else ", ".join(names[:-1]) + " and " + names[-1]


__all__ = ["Interrupted", "SIGNALS", "STATE", "begin", "check", "finish", "held", "ignore", "install", "summary",
           "wrote"]
