"""The experiment file: `--config experiment.yaml` for analyze, poses, calibrate and simulate.

One source of truth: its keys are the commands' own options, by their long name (`holdout`
for --holdout, `poses_file` or `poses-file` for --poses-file, `robot` for ROBOT), read and
checked by the same argparse actions, so an option added to a command is a key at once. A key
is valid when a command that takes --config has the option; each command takes the keys it
has (analyze leaves calibrate's `data:` alone), so one file serves every command. The command
line overrides the file, and one of a pair of exclusive options there (--holdout) overrides the
file's other (validate:). What a run writes and how it shows it stays on the command line
(RUN_ONLY).

Keys may be grouped (GROUPS, the only table of them): `robot: {urdf: arm.urdf, tip: tool0}`,
`options: {base: free}`, `data: {file: grid.csv, joints: [...], position: [...], units: {...}}`
(the column mapping of io/data_map.py), `validate:` likewise (it inherits data's mapping).
Paths are relative to the file's folder. Every problem is an InputError naming the file and the
key; an unknown key names the nearest valid one.
"""
from __future__ import annotations

import argparse
import difflib
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any

from ..errors import InputError
from ..io import DataSpec, builtin_names, robot_path
from ..io.robot_file import load_yaml
from ..methods import Experiment, experiment, plan
from .arguments import INPUT_FILES, OPTION_FIELDS

RUN_ONLY = frozenset({"config", "output", "poses_out", "output_robot", "truth", "plots", "format", "ascii", "verbose"})
GROUPS = {
    "robot": {"name": "robot", "file": "robot", "urdf": "robot", "tip": "tip", "root": "root"},
    "options": {name: name for name in OPTION_FIELDS},
    "data": {"file": "data"},
    "validate": {"file": "validate"},
}
SETUP_NAMES = {"errors": "prior"}  # an option whose front-door argument has another name
SPECS = ("data", "validate")  # the groups that also hold a column mapping
MAPPING_KEYS = tuple(f.name for f in fields(DataSpec) if f.name not in ("file", "where"))
REPLACES = {"robot": ("tip", "root")}  # ROBOT on the command line replaces the file's whole robot
ROBOT_SUFFIXES = (".yaml", ".yml", ".urdf", ".xacro")


@dataclass(frozen=True, kw_only=True)
class ExperimentSetup:
    """The front door's arguments (kinident.experiment) from an experiment file."""

    robot: str | None = None
    method: str | None = None
    options: Mapping[str, Any] = field(default_factory=dict)
    fix: tuple[str, ...] | None = None
    seed: int = 0
    convention: str | None = None
    gains: bool = False
    compliance: bool = False
    tip: str | None = None
    root: str | None = None
    noise: str | None = None
    prior: str | None = None  # the file's `errors:`
    repeatability: str | None = None
    task_poses: str | None = None
    limits: tuple[str, ...] | None = None
    workspace: tuple[str, ...] | None = None
    poses: int | None = None
    poses_file: str | None = None
    angles: str = "rad"  # of poses_file's joint columns (q1_deg and q1_rad say their own)

    def _kw(self, overrides: dict) -> dict:
        kw = {f.name: getattr(self, f.name) for f in fields(self)}
        kw.update(overrides)
        kw["options"] = dict(kw["options"] or {})
        return kw

    def experiment(self, **overrides) -> Experiment:
        """kinident.experiment with these arguments (`overrides` replace some)."""
        kw = self._kw(overrides)
        return experiment(kw.pop("robot"), **kw)

    def plan(self, **overrides) -> Experiment:
        """kinident.plan with these arguments: the experiment before its poses (a calibration
        takes its poses from the data)."""
        kw = self._kw(overrides)
        for k in ("poses", "poses_file", "angles"):
            kw.pop(k)
        return plan(kw.pop("robot"), **kw)


@dataclass(frozen=True, kw_only=True)
class ExperimentFile:
    """An experiment file as a command reads it. `values`: option name -> value as the
    command-line option gives it (paths resolved; data and validate as DataSpecs); `keys`:
    option name -> where it was written ("exp.yaml: options.base"). `data`, `validate`: the
    column mappings, also when the file names no file (the command line then gives it)."""

    path: Path
    values: Mapping[str, Any]
    keys: Mapping[str, str]
    data: DataSpec | None = None
    validate: DataSpec | None = None

    @property
    def setup(self) -> ExperimentSetup:
        names = {f.name for f in fields(ExperimentSetup)}
        values = {SETUP_NAMES.get(k, k): v for k, v in self.values.items()}
        kw = {k: v for k, v in values.items() if k in names}
        kw["options"] = {k: v for k, v in self.values.items() if k in OPTION_FIELDS}
        for key in ("fix", "limits", "workspace"):
            if kw.get(key) is not None:
                kw[key] = tuple(kw[key])
        return ExperimentSetup(**kw)

    @property
    def settings(self) -> dict[str, Any]:
        """The other options given (noise, errors, holdout, solver, ...), by name."""
        names = {f.name for f in fields(ExperimentSetup)} | set(OPTION_FIELDS) | set(SPECS)
        return {k: v for k, v in self.values.items() if SETUP_NAMES.get(k, k) not in names}


def config_parsers() -> dict[str, argparse.ArgumentParser]:
    """The sub-command parsers that take --config, by command."""
    from . import build_parser

    return _commands(build_parser())


def _commands(parser) -> dict[str, argparse.ArgumentParser]:
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return {name: p for name, p in sub.choices.items() if any(a.dest == "config" for a in p._actions)}


def _actions(p: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    return {a.dest: a for a in p._actions if a.dest not in RUN_ONLY and a.dest not in ("help", argparse.SUPPRESS)}


def load_config(path, command: str | None = None) -> ExperimentFile:
    """Read an experiment file for `command` (analyze, poses, calibrate, simulate), or, with
    None, every key as the first of them that has it reads it. Every key is checked against
    every command that has it, so a bad file is refused whichever command reads it."""
    parsers = config_parsers()
    if command is not None and command not in parsers:
        raise ValueError(f"command must be one of {', '.join(parsers)}")
    label = str(path)
    doc = load_yaml(path, label, what="experiment file")
    if doc is None:
        raise InputError("empty experiment file (expected keys such as robot:, method:)", label)
    if not isinstance(doc, Mapping):
        raise InputError(f"expected a mapping of keys (robot:, method:, ...), got {type(doc).__name__}", label)
    actions: dict[str, dict] = {}
    for name, p in parsers.items():
        for dest, act in _actions(p).items():
            actions.setdefault(dest, {})[name] = (p, act)
    raw, keys, paths, maps = _flatten(doc, label, actions)
    for p in parsers.values():
        _exclusive(p, raw, keys)
    folder = Path(path).parent
    values = {}
    for dest, value in raw.items():
        where = keys[dest]
        if dest in paths:
            value = _resolve(value, folder, where)
        elif dest == "robot":
            _builtin(value, where)
        typed = {name: _typed(p, act, value, where) for name, (p, act) in actions[dest].items()}
        if dest in OPTION_FIELDS:
            _method_option(dest, typed[next(iter(typed))], where)
        chosen = command if command is not None else next(iter(typed))
        if chosen in typed:
            values[dest] = typed[chosen]
    specs = _specs(values, maps, label)
    for name, spec in specs.items():
        if spec is not None and spec.file is not None and name in values:
            values[name] = spec
    return ExperimentFile(path=Path(path), values=values, keys=keys, data=specs["data"], validate=specs["validate"])


def _flatten(doc, label, actions):
    """(option -> value, option -> "FILE: key", options whose value is a path, {group: mapping})."""
    raw, keys, paths, maps = {}, {}, set(INPUT_FILES), {g: {} for g in SPECS}

    def put(dest, key, value):
        if dest in raw:
            raise InputError(f"given twice (also as {keys[dest].rsplit(': ', 1)[1]})", f"{label}: {key}")
        if value is None:
            raise InputError("no value (give one, or leave the key out)", f"{label}: {key}")
        raw[dest], keys[dest] = value, f"{label}: {key}"

    for key, value in doc.items():
        name = _name(key, label)
        if name in GROUPS and (isinstance(value, Mapping) or name == "options"):
            if not isinstance(value, Mapping):
                raise InputError(f"expected a mapping of method options, got {_short(value)}", f"{label}: {key}")
            kinds = [k for k in value if _name(k, label) in ("name", "file", "urdf")] if name == "robot" else []
            if len(kinds) > 1:
                raise InputError(f"give one of name, file, urdf (got {', '.join(map(str, kinds))})", f"{label}: robot")
            for gkey, gvalue in value.items():
                gname, at = _name(gkey, f"{label}: {key}"), f"{name}.{gkey}"
                if gname in GROUPS[name] and GROUPS[name][gname] in actions:
                    put(GROUPS[name][gname], at, gvalue)
                    if name == "robot" and gname in ("file", "urdf"):
                        paths.add("robot")
                        if gname == "urdf" and not str(gvalue).lower().endswith(".urdf"):
                            raise InputError("a URDF file ends in .urdf", f"{label}: {at}")
                elif name in SPECS and gname in MAPPING_KEYS:
                    maps[name][gname] = gvalue
                else:
                    allowed = [*GROUPS[name], *(MAPPING_KEYS if name in SPECS else ())]
                    elsewhere = "; it is a key of its own, not of this group" if gname in actions else ""
                    raise InputError(f"unknown key{_near(gname, allowed)} ({name}: takes {', '.join(allowed)})"
                                     f"{elsewhere}", f"{label}: {at}")
        elif name in actions:
            put(name, key, value)
            if name == "robot" and isinstance(value, str) and ("/" in value or value.lower().endswith(ROBOT_SUFFIXES)):
                paths.add("robot")
        elif name in RUN_ONLY:
            raise InputError(f"an output setting: give --{name.replace('_', '-')} on the command line (an experiment "
                             "file holds the experiment, not where a run writes)", f"{label}: {key}")
        else:
            raise InputError(f"unknown key{_near(name, [*actions, *GROUPS])}", f"{label}: {key}")
    return raw, keys, paths, maps


def _specs(values, maps, label) -> dict[str, DataSpec | None]:
    """The data and validate DataSpecs (validate inherits data's mapping, its own keys first)."""
    data = None
    if "data" in values or maps["data"]:
        data = DataSpec(file=values.get("data"), **maps["data"], where=f"{label}: data")
    validate = None
    if "validate" in values or maps["validate"]:
        own = maps["validate"]
        units = {**(maps["data"].get("units") or {}), **(own.get("units") or {})} if "units" in own else None
        merged = {**maps["data"], **own, **({"units": units} if units is not None else {})}
        where = f"{label}: validate" if own else f"{label}: data"
        validate = DataSpec(file=values.get("validate"), **merged, where=where)
    return {"data": data, "validate": validate}


def _exclusive(p: argparse.ArgumentParser, raw, keys) -> None:
    for group in p._mutually_exclusive_groups:
        given = [a.dest for a in group._group_actions if a.dest in raw]
        if len(given) > 1:
            names = [keys[d].rsplit(": ", 1)[1] for d in given]
            raise InputError(f"give one of {' and '.join(names)}, not both (as on the command line)", keys[given[1]])


def _typed(p: argparse.ArgumentParser, action: argparse.Action, value, where: str):
    """The value as the option's argparse action reads it (type, choices), from YAML."""
    if action.nargs == 0:  # a flag
        if not isinstance(value, bool):
            raise InputError(f"expected true or false, got {_short(value)}", where)
        return value if action.const is not False else not value
    if isinstance(action, argparse._AppendAction):
        if isinstance(value, Mapping) and action.dest == "limits":  # limits: {q1: [-170, 170]}
            items = [f"{k}={_pair(v, f'{where}.{k}')}" for k, v in value.items()]
        elif isinstance(value, Mapping):  # fix: {D6: 0.1}
            items = [f"{k}={_text(v, where)}" for k, v in value.items()]
        else:
            items = [_text(v, where) for v in (value if isinstance(value, list) else [value])]
        return [_convert(p, action, text, where) for text in items]
    return _convert(p, action, _text(value, where), where)


def _convert(p, action, text: str, where: str):
    try:
        return p._get_values(action, [text])  # argparse's own conversion and choice check (stable since 3.2)
    except argparse.ArgumentError as exc:
        raise InputError(exc.message, where) from None


def _text(value, where: str) -> str:
    """A YAML value as the command line would spell it: lists comma-separated, a list of
    lists with `;` between them (points), numbers as Python writes them."""
    if isinstance(value, bool) or value is None:
        raise InputError(f"expected a value, got {_short(value)}", where)
    if isinstance(value, str):
        return value
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, list) and value:
        if all(isinstance(v, list) and v and not any(isinstance(x, (list, Mapping)) for x in v) for v in value):
            return ";".join(",".join(_text(x, where) for x in v) for v in value)
        if not any(isinstance(v, (list, Mapping)) for v in value):
            return ",".join(_text(v, where) for v in value)
    raise InputError(f"expected a value, a list of values or a list of such lists, got {_short(value)}", where)


def _pair(value, where: str) -> str:
    """A joint's limits as --limits spells them: [lower, upper] -> "lower:upper" (or text as is)."""
    if isinstance(value, list) and len(value) == 2 and not any(isinstance(v, (list, Mapping)) for v in value):
        return ":".join(_text(v, where) for v in value)
    if isinstance(value, str):
        return value
    raise InputError(f"expected [lower, upper] or \"lower:upper\", got {_short(value)}", where)


def _method_option(name: str, value, where: str) -> None:
    """A method option checked by its own parser, so that the error names the file's key."""
    f = OPTION_FIELDS[name][0]
    parse = f.metadata.get("parse")
    if parse is not None and not f.metadata["flag"]:
        parse(value, where)


def _resolve(value, folder: Path, where: str) -> str:
    if not isinstance(value, str) or not value.strip():
        raise InputError(f"expected a file name, got {_short(value)}", where)
    p = Path(value).expanduser()
    return str(p if p.is_absolute() else folder / p)


def _builtin(value, where: str) -> None:
    if isinstance(value, str) and robot_path(value) is None:
        near = difflib.get_close_matches(value.lower(), builtin_names(), n=1)
        raise InputError(f"unknown robot {value!r} ({f'did you mean {near[0]}? ' if near else ''}built-in robots are "
                         f"{', '.join(builtin_names())}; or give file: or urdf:)", where)


def _name(key, where: str) -> str:
    if not isinstance(key, str):
        raise InputError(f"keys are option names, got {_short(key)}", where)
    return key.strip().replace("-", "_")


def _near(name: str, choices) -> str:
    near = difflib.get_close_matches(name, list(choices), n=1)
    return f"; did you mean {near[0]}?" if near else ""


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


# -- the command line -----------------------------------------------------------------------
def apply_config(parser: argparse.ArgumentParser, args: argparse.Namespace, argv) -> argparse.Namespace:
    """`args` with the experiment file's values where the command line gave none, and the
    required options checked (ROBOT, calibrate's --data: from either). Records in
    `args.config_keys` {option: "FILE: key"} for `relabel`."""
    commands = _commands(parser)
    sub = commands.get(getattr(args, "command", None))
    if sub is None:
        return args
    args.config_keys = {}
    if getattr(args, "config", None) is not None:
        _merge(sub, args, _given(args.command, argv), load_config(args.config, args.command))
    for dest in getattr(args, "required_options", ()):
        if getattr(args, dest, None) is None:
            option = "ROBOT" if dest == "robot" else f"--{dest.replace('_', '-')}"
            raise InputError(f"required (give it here, or {dest}: in an experiment file, --config)", option)
    return args


def _given(command: str, argv) -> set[str]:
    """The options the command line gave (parsed again with every default suppressed)."""
    from . import build_parser

    fresh = build_parser(list(argv))
    for act in _commands(fresh)[command]._actions:
        act.default = argparse.SUPPRESS
    ns = fresh.parse_args(argv)
    return set(vars(ns)) - {"command", "run", "required_options"}


def _merge(sub, args, given: set[str], cfg: ExperimentFile) -> None:
    exclusive = [{a.dest for a in g._group_actions} for g in sub._mutually_exclusive_groups]
    replaced = {d for key, deps in REPLACES.items() if key in given for d in deps}
    options = {a.dest: max(a.option_strings, key=len) for a in sub._actions if a.option_strings}
    for dest, value in cfg.values.items():
        if dest in given or dest in replaced or any(dest in g and g & given for g in exclusive):
            continue
        setattr(args, dest, value)
        args.config_keys[options.get(dest, str(value))] = cfg.keys[dest]
        if dest in INPUT_FILES:  # an error naming the file it names names the key too
            args.config_keys[str(value)] = cfg.keys[dest]
    templates = {"data": cfg.data, "validate": cfg.validate or cfg.data}
    for dest, template in templates.items():
        if dest in given and template is not None and getattr(args, dest, None) is not None:
            setattr(args, dest, template.with_file(getattr(args, dest)))
        spec = getattr(args, dest, None)
        if "angles" in given and isinstance(spec, DataSpec) and "joints" in spec.units:
            setattr(args, dest, replace(spec, units={**spec.units, "joints": args.angles}))


def relabel(exc: InputError, config_keys: Mapping[str, str]) -> str:
    """The error's message, naming the experiment file's key where it names an option (or the
    robot) that came from the file: `--base: ...` -> `exp.yaml: options.base: ...`."""
    where = exc.where
    if not where or not config_keys:
        return str(exc)
    message = str(exc)[len(where) + 2:]
    for option, key in config_keys.items():
        if not option.startswith("--"):  # ROBOT or an input file, by its value: keep the file it names
            if where == option:
                return f"{key}: {exc}"
        elif where == option or where.startswith(option + " "):
            return f"{key}{where[len(option):]}: {message}"
    return str(exc)


__all__ = ["ExperimentFile", "ExperimentSetup", "GROUPS", "RUN_ONLY", "apply_config", "config_parsers", "load_config",
           "relabel"]
