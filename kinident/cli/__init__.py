"""Layer 8, the command line: `identify robots | show | jacobian | analyze | poses | convert`.

User errors (InputError, bad options) exit 2 with one line on stderr; anything else is an
internal error and exits 1, also without a traceback unless IDENTIFY_DEBUG is set. Ctrl-C
prints one line and exits 130 with nothing written; a closed stdout or a reader that went
away (`identify robots | head -1`) ends quietly with exit 0.
"""
from __future__ import annotations

import argparse
import errno
import os
import re
import sys

from ..errors import InputError
from ..io import stdout_text
from ..version import __version__
from .commands import REGISTRY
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
        self.exit(2, f"{self.prog}: error: {message}\n")

    def _print_message(self, message, file=None):  # help and errors on any terminal encoding
        if message:
            file = file or sys.stderr
            if file is not None:
                file.write(stdout_text(message, stream=file))


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="identify", description="Which kinematic parameters can your measurement "
                     "method identify? Jacobians, rank analysis, pose selection, calibration. The reference "
                     "cases it reproduces are in docs/reference-tables.md.",
                     epilog="examples:\n  identify analyze puma560 --method fixed-point\n"
                     "  identify COMMAND --help      (each command's options and examples)")
    parser.add_argument("--version", action="version", version=f"identify {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for register in REGISTRY:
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
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except KeyboardInterrupt:
        print("identify: interrupted; nothing written", file=sys.stderr)
        return 130
    try:
        code = int(args.run(args) or 0)
        if sys.stdout is not None:
            sys.stdout.flush()
        return code
    except InputError as exc:
        say(args.command, "error", str(exc))
        return 2
    except KeyboardInterrupt:
        say(args.command, "interrupted", "nothing written")
        return 130
    except BrokenPipeError:
        _quiet_stdout()
        return 0
    except OSError as exc:
        if exc.errno == errno.EBADF:  # stdout closed under us: as quiet as a closed pipe
            _quiet_stdout()
            return 0
        return _internal(args, exc)
    except Exception as exc:  # an internal error: ours, not the user's
        return _internal(args, exc)


def _internal(args, exc: BaseException) -> int:
    if os.environ.get("IDENTIFY_DEBUG"):
        raise exc
    say(args.command, "internal error", f"{type(exc).__name__}: {exc} (set IDENTIFY_DEBUG=1 for a traceback)")
    return 1
