"""Layer 8, the command line: `identify robots | show | jacobian | analyze | poses | convert`.

User errors (InputError, bad options) exit 2 with one line on stderr; anything else is an
internal error and exits 1, also without a traceback unless IDENTIFY_DEBUG is set. A signal
(Ctrl-C, SIGTERM, SIGHUP: `kinident.io.interrupt`) prints one line and exits 128 + its number
(130, 143, 129), its staged files removed; the line says "nothing written" unless outputs
were already in place, and then names them. A closed stdout or a reader that went away
(`identify robots | head -1`) ends quietly with exit 0.
"""
from __future__ import annotations

import argparse
import errno
import os
import re
import sys

from ..errors import InputError
from ..io import StdoutError, printable, stdout_text
from ..io import interrupt
from ..version import __version__
from .commands import COMMANDS, registrations
from .config import apply_config, relabel
from .progress import say

# argparse takes "-0.6,0.4,0.3" for an option name; any token that starts like a negative
# number is a value here (no option of ours starts with a digit).
_NEGATIVE = re.compile(r"^-\.?\d")


def _shell_lines(line: str, width: int) -> list[str]:
    """An example command broken at spaces into lines of at most `width`, continued with " \\"
    (a shell reads them as one command)."""
    if len(line) <= width:
        return [line]
    lead = line[: len(line) - len(line.lstrip())]
    out, cur = [], ""
    for word in line.split():
        if cur and len(lead) + len(cur) + len(word) + 3 > width:
            out.append(lead + cur + " \\")
            cur = "    " + word
        else:
            cur = f"{cur} {word}" if cur else word
    return out + [lead + cur]


class _Formatter(argparse.HelpFormatter):
    """Descriptions reflowed as usual; an epilog's indented lines (the examples) kept as written."""

    def _fill_text(self, text, width, indent):
        parts = []
        for para in text.split("\n\n"):
            if any(line.startswith("  ") for line in para.splitlines()):
                parts.append("\n".join(indent + ln for line in para.splitlines() for ln in _shell_lines(line, width)))
            else:
                parts.append(super()._fill_text(para, width, indent))
        return "\n\n".join(parts)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE

    def error(self, message: str):  # one line, exit 2 (argparse prints the whole usage)
        self.exit(2, f"{self.prog}: error: {printable(message, lines=False)}\n")

    def _print_message(self, message, file=None):  # help and errors on any terminal encoding
        if message:
            file = file or sys.stderr
            if file is not None:
                file.write(stdout_text(message, stream=file))


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser; with `argv` naming a command first, only that command is registered (its
    modules alone are imported: the same parse, a faster start)."""
    parser = _Parser(prog="identify", description="Which kinematic parameters can your measurement "
                     "method identify? Jacobians, rank analysis, pose selection, calibration. The reference "
                     "cases it reproduces are in docs/reference-tables.md.",
                     epilog="examples:\n  identify analyze puma560 --method fixed-point\n"
                     "  identify COMMAND --help      (each command's options and examples)")
    parser.add_argument("--version", action="version", version=f"identify {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    first = argv[0] if argv else None
    for register in registrations([first] if first in COMMANDS else None):
        register(sub)
    return parser


def _quiet_stdout() -> None:
    """After EPIPE: point stdout at /dev/null so that the flush at exit does not fail again."""
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)
    except (OSError, AttributeError, ValueError):
        pass


def main(argv: list[str] | None = None) -> int:
    """Run `identify ARGV`; the exit status. Signals are handled for the run and the handlers
    put back after it (`entry`, the process's, keeps them until the process exits)."""
    previous = interrupt.install()
    try:
        return _main(argv)
    except KeyboardInterrupt as exc:  # the run's one signal, raised while its last line was printed
        return _late(exc)
    finally:
        interrupt.finish(previous)


def entry() -> None:
    """The `identify` command: `main` with the signal handlers installed for the whole process,
    so that a signal after the run, while the interpreter exits, changes nothing."""
    interrupt.install()
    code = main()
    interrupt.ignore()
    sys.exit(code)


_FINAL: dict = {}  # the exit status of the line printed last, should a signal cut the exit path


def _end(code: int, command: str, kind: str, message: str) -> int:
    """Print the run's last line and record its status together (signals held)."""
    with interrupt.held():
        say(command, kind, message)
        _FINAL["code"] = code
    return code


def _late(exc: KeyboardInterrupt) -> int:
    if "code" in _FINAL:
        return _FINAL["code"]
    return _interrupted("", exc)


def _interrupted(command: str, exc: KeyboardInterrupt) -> int:
    kind = exc.kind if isinstance(exc, interrupt.Interrupted) else "interrupted"
    code = exc.code if isinstance(exc, interrupt.Interrupted) else 130
    return _end(code, command, kind, interrupt.summary())


def _main(argv: list[str] | None) -> int:
    interrupt.begin()
    _FINAL.clear()
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        parser = build_parser(argv)
        args = parser.parse_args(argv)
    except KeyboardInterrupt as exc:
        return _interrupted("", exc)
    except OSError as exc:  # help or an error message on a stream that cannot take it
        return _stream_error(exc, "")
    try:
        args = apply_config(parser, args, argv)  # the experiment file (--config) under the command line
        code = int(args.run(args) or 0)
        if sys.stdout is not None:
            sys.stdout.flush()
        interrupt.finish({})  # done: a signal now changes nothing
        return code
    except StdoutError as exc:
        _quiet_stdout()  # what is buffered for stdout can never be written: do not try again at exit
        return _end(2, args.command, "error", str(exc))
    except InputError as exc:
        return _end(2, args.command, "error", relabel(exc, getattr(args, "config_keys", {})))
    except KeyboardInterrupt as exc:
        return _interrupted(args.command, exc)
    except BrokenPipeError:
        _quiet_stdout()
        return 0
    except OSError as exc:
        if exc.errno == errno.EBADF:  # stdout closed under us: as quiet as a closed pipe
            _quiet_stdout()
            return 0
        if exc.errno == errno.ENOSPC or exc.errno == errno.EIO:  # the final flush of stdout
            return _stream_error(exc, args.command)
        return _internal(args, exc)
    except Exception as exc:  # an internal error: ours, not the user's
        if interrupt.STATE.raised is not None:  # a signal some code wrapped (an import's __set_name__)
            return _interrupted(args.command, interrupt.Interrupted(interrupt.STATE.raised))
        return _internal(args, exc)


def _stream_error(exc: OSError, command: str) -> int:
    if exc.errno in (errno.EPIPE, errno.EBADF):
        _quiet_stdout()
        return 0
    _quiet_stdout()
    why = exc.strerror or str(exc)
    return _end(2, command, "error", f"stdout: cannot write: {why[:1].lower()}{why[1:]}")


def _internal(args, exc: BaseException) -> int:
    if os.environ.get("IDENTIFY_DEBUG"):
        raise exc
    return _end(1, args.command, "internal error",
                f"{type(exc).__name__}: {exc} (set IDENTIFY_DEBUG=1 for a traceback)")
