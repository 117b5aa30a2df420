"""`identify poses ROBOT`: choose an optimal set of poses for a measurement method.

Candidates are random valid poses (`--candidates N`, made by the method: on the constraint
manifold for contact and closed-loop methods) or a poses file (`--candidates-file`, used as
given). The chosen poses (`--output`) are a poses file for `identify analyze --poses-file`;
the summary (stdout or `--summary`) compares them with random sets and the continuous bound.
"""
from __future__ import annotations

import json
import sys

import numpy as np

from ..errors import InputError
from ..poses.indices import NAMES as CRITERIA
from ..poses.indices import SOURCES
from ..report.output import check_output, write_text
from .method_args import add_method_arguments, attach_poses_file, prepare_setup

DEFAULT_CANDIDATES = 1000


def add_poses(sub) -> None:
    p = sub.add_parser("poses", help="choose an optimal set of poses (observability indices O1-O5)",
                       description="Choose --count poses of ROBOT for a measurement method from candidate "
                       "poses, maximising an observability index on the identifiable parameters; compare "
                       "with random sets and the continuous D-optimal bound.")
    add_method_arguments(p, poses=False)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--candidates", type=int, metavar="N",
                   help=f"number of random valid candidate poses (default {DEFAULT_CANDIDATES})")
    g.add_argument("--candidates-file", metavar="CSV", help="candidate poses (a poses file), used as given")
    c = p.add_mutually_exclusive_group()
    c.add_argument("--count", type=int, metavar="M", help="number of poses to choose (default: the method's)")
    c.add_argument("--min", action="store_true",
                   help="choose the smallest number of poses that gives the identifiable parameters full rank")
    p.add_argument("--criterion", choices=CRITERIA, default="O1", help="index to maximise (default O1)")
    p.add_argument("--format", choices=["md", "csv", "json"], default="md", help="summary format (default md)")
    p.add_argument("--output", metavar="CSV", help="write the chosen poses to this poses file")
    p.add_argument("--summary", metavar="FILE", help="write the summary to this file instead of stdout")
    p.set_defaults(run=run_poses)


class _Progress:
    """One overwritten status line on stderr, only when stderr is a terminal."""

    def __init__(self) -> None:
        self.on = bool(getattr(sys.stderr, "isatty", lambda: False)())
        self.shown = False

    def __call__(self, msg: str) -> None:
        if self.on:
            sys.stderr.write(f"\ridentify poses: {msg}\033[K")
            sys.stderr.flush()
            self.shown = True

    def done(self) -> None:
        if self.shown:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
            self.shown = False


def run_poses(args) -> int:
    from ..blas import single_thread_blas

    if args.seed < 0:
        raise InputError(f"must be >= 0, got {args.seed}", "--seed")
    check_output(args.summary, "--summary")
    check_output(args.output)
    progress = _Progress()
    try:
        with single_thread_blas():
            sel, method, source = _choose(args, progress)
    finally:
        progress.done()
    for w in sel.warnings:
        print(f"identify poses: warning: {w}", file=sys.stderr)
    if args.output:
        write_text(method.poses_file(sel.setup), args.output)
    write_text(summary(sel, args, source), args.summary, "--summary")
    return 0


def _choose(args, progress):
    """Candidates (made or read) and the selection on them."""
    from ..poses.select import min_full_rank, select_poses

    setup = prepare_setup(args, with_poses=False)
    method = setup.method
    if args.candidates_file:
        cands = attach_poses_file(setup, args.candidates_file)
        source = f"{cands.n_poses} from {args.candidates_file}"
    else:
        n = DEFAULT_CANDIDATES if args.candidates is None else args.candidates
        if n < 1:
            raise InputError(f"must be at least 1, got {n}", "--candidates")
        progress(f"making {n} candidate poses")
        cands = method.make_poses(setup, n, np.random.default_rng(args.seed))
        source = f"{n} random valid poses (seed {args.seed})"
    if args.min:
        count = min_full_rank(cands, progress=progress).count
    else:
        count = method.default_poses if args.count is None else args.count
    sel = select_poses(cands, count, args.criterion, seed=args.seed, progress=progress)
    return sel, method, source


def _fmt(v: float) -> str:
    return f"{v:.6g}"


def summary_data(sel, args, source: str) -> dict:
    """The summary as plain data (the json format, and the source of md and csv)."""
    s = sel.setup
    return {
        "robot": args.robot,
        "model": s.robot.name,
        "method": s.method.name,
        "candidates": source,
        "n_candidates": sel.n_candidates,
        "count": sel.count,
        "criterion": sel.criterion,
        "seed": sel.seed,
        "base_parameters": list(sel.base_names),
        "rank": sel.rank,
        "min_poses": sel.min_poses,
        "min_poses_lower_bound": sel.min_poses_lower,
        "chosen": [int(i) for i in sel.indices],
        "indices": {k: sel.indices_chosen[k] for k in CRITERIA},
        "random_sets": sel.random_sets,
        "random_median": {k: sel.random_median.get(k) for k in CRITERIA},
        "random_best": {k: sel.random_best.get(k) for k in CRITERIA},
        "continuous_logdet": sel.bound_logdet,
        "continuous_det": sel.bound_det,
        "continuous_O1": sel.bound_O1,
        "continuous_gap": sel.bound_gap,
        "d_efficiency": sel.d_efficiency,
        "d_efficiency_certified": sel.d_efficiency_certified,
        "warnings": list(sel.warnings),
    }


def summary(sel, args, source: str) -> str:
    data = summary_data(sel, args, source)
    if args.format == "json":
        return json.dumps(data, indent=2, ensure_ascii=False, allow_nan=True)
    if args.format == "csv":
        rows = ["key,value"]
        for k, v in data.items():
            if isinstance(v, dict):
                rows += [f"{k}_{kk},{_fmt(vv) if vv is not None else ''}" for kk, vv in v.items()]
            elif isinstance(v, list):
                rows.append(f"{k},{' '.join(str(x) for x in v)}")
            elif isinstance(v, float):
                rows.append(f"{k},{_fmt(v)}")
            else:
                text = str(v)
                rows.append(f"{k},\"{text}\"" if ("," in text or '"' in text) else f"{k},{text}")
        return "\n".join(rows)
    return _markdown(data)


def _markdown(d: dict) -> str:
    from ..report.symbols import symbol

    out = [f"# Poses for {d['model']}, method {d['method']}", ""]
    out.append(f"- candidates: {d['candidates']}")
    how = "greedy, DETMAX and Fedorov exchange" if d["criterion"] == "O1" else "greedy and exchange"
    out.append(f"- chosen: {d['count']} poses maximising {d['criterion']} ({how})")
    base = ", ".join(symbol(n) for n in d["base_parameters"])
    out.append(f"- identifiable (base) parameters: {len(d['base_parameters'])} ({base})")
    out.append(f"- rank of the chosen poses on them: {d['rank']} of {len(d['base_parameters'])}")
    proved = " (the minimum)" if d["min_poses"] == d["min_poses_lower_bound"] else \
        f" (greedy; no fewer than {d['min_poses_lower_bound']} can)"
    out.append(f"- smallest number of poses for full rank: {d['min_poses']}{proved}")
    out.append(f"- chosen candidates (0-based): {' '.join(str(i) for i in d['chosen'])}")
    out += ["", f"| index | chosen | median of {d['random_sets']} random sets | best random | what it measures |",
            "|---|---|---|---|---|"]
    for k in CRITERIA:
        med, best = d["random_median"][k], d["random_best"][k]
        out.append(f"| {k} | {_fmt(d['indices'][k])} | {_fmt(med) if med is not None else '-'} | "
                   f"{_fmt(best) if best is not None else '-'} | {SOURCES[k]} |")
    out += ["", f"Random sets: {d['random_sets']} sets of {d['count']} poses from the same candidates; "
            "best is each index's best value over them.", ""]
    eff = d["d_efficiency"]
    out.append(f"Continuous bound (D-optimal weights on the candidates, Titterington's multiplicative "
               f"algorithm): log det M* = {_fmt(d['continuous_logdet'])}, O1 ≤ {_fmt(d['continuous_O1'])} "
               f"for any number of poses.")
    out.append(f"D-efficiency of the chosen poses: {_fmt(eff)} (at least {_fmt(d['d_efficiency_certified'])} "
               "with the bound's remaining gap).")
    for w in d["warnings"]:
        out += ["", f"Warning: {w}"]
    return "\n".join(out)
