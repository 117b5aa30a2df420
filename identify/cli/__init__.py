"""Layer 8, the command line: `identify robots | show | jacobian | analyze | poses | convert`.

User errors (InputError, bad options) exit 2 with one line on stderr; anything else is an
internal error and exits 1, also without a traceback unless IDENTIFY_DEBUG is set.
"""
from __future__ import annotations

import argparse
import os
import sys

from ..errors import InputError
from ..version import __version__
from .commands import REGISTRY


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # one line, exit 2 (argparse prints the whole usage)
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="identify", description="Which kinematic parameters can your measurement "
                     "method identify? Jacobians, rank analysis, pose selection.")
    parser.add_argument("--version", action="version", version=f"identify {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser, metavar="COMMAND")
    for register in REGISTRY:
        register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args) or 0)
    except InputError as exc:
        print(f"identify {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:
        return 0
    except Exception as exc:  # an internal error: ours, not the user's
        if os.environ.get("IDENTIFY_DEBUG"):
            raise
        print(f"identify {args.command}: internal error: {type(exc).__name__}: {exc} "
              "(set IDENTIFY_DEBUG=1 for a traceback)", file=sys.stderr)
        return 1
