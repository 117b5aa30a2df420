"""`identify analyze ROBOT --method M`: the ○ ● ◎ × table."""
from __future__ import annotations

import sys

from ..errors import InputError
from ..report.output import write_text
from .method_args import add_method_arguments, prepare_setup


def add_analyze(sub) -> None:
    p = sub.add_parser("analyze", help="which parameters can a method identify?",
                       description="Identifiability analysis: rank, SVD, relations, higher-order and profile "
                       "checks, causes. Prints the notes' ○ ● ◎ × table.")
    add_method_arguments(p)
    p.add_argument("--order", help="incremental order: comma-separated parameter names (default table order)")
    p.add_argument("--no-profile", action="store_true", help="skip the nonlinear profile checks")
    p.add_argument("--format", choices=["md", "csv", "json"], default="md")
    p.add_argument("--output", help="write the report to this file (atomically) instead of stdout")
    p.set_defaults(run=run_analyze)


def run_analyze(args) -> int:
    from ..analysis.api import analyze
    from ..report.analysis_report import FORMATS
    setup = prepare_setup(args)
    order = parse_order(args.order, setup.names) if args.order else None
    if sys.stderr.isatty():
        print(f"analysing {setup.robot.name} / {setup.method.name} with {setup.n_poses} poses…", file=sys.stderr)
    result = analyze(None, setup=setup, order=order, profiles=not args.no_profile)
    write_text(FORMATS[args.format](result), args.output)
    if args.format != "md":
        for w in result.warnings:
            print(f"identify analyze: warning: {w}", file=sys.stderr)
    return 0


def parse_order(text: str, names) -> list[str]:
    """'a0,d1,...' (code names or the notes' symbols) -> code names, each parameter once."""
    from ..report.symbols import symbol

    by_symbol = {symbol(nm): nm for nm in names}
    order = []
    for key in (t.strip() for t in text.split(",")):
        name = key if key in names else by_symbol.get(key)
        if name is None:
            raise InputError(f"unknown parameter {key!r}", "--order")
        if name in order:
            raise InputError(f"{key!r} is listed twice", "--order")
        order.append(name)
    missing = [nm for nm in names if nm not in order]
    if missing:
        raise InputError(f"must list every parameter once; missing {', '.join(missing)}", "--order")
    return order
