"""Reading robot files (YAML) and the built-in models in `identify/models/`.

The schema is documented in README.md. Every problem is an `InputError` naming the file and
the field, e.g. ``my.yaml: joints[2].alpha: not a number``.
"""
from __future__ import annotations

import math
from pathlib import Path

import yaml

from ..errors import InputError
from ..model import CONVENTIONS, Joint, Robot
from .urdf import is_urdf, load_urdf

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}
ANGLE_UNITS = {"deg": math.pi / 180.0, "rad": 1.0}
TOP_KEYS = {"name", "convention", "units", "joints", "base", "tool", "source", "configurations", "loop"}
JOINT_KEYS = {"type", "alpha", "a", "theta", "d", "beta", "limits", "passive", "gain", "compliance"}


def builtin_names() -> list[str]:
    return sorted(p.stem for p in MODELS_DIR.glob("*.yaml"))


def load_robot(name_or_path, tip: str | None = None, root: str | None = None) -> Robot:
    """A built-in robot by name (see `identify robots`), a robot YAML file by path, or the
    chain from `root` to `tip` of a URDF file (`urdf.load_urdf`)."""
    key = str(name_or_path)
    if is_urdf(key):
        return load_urdf(key, tip, root)
    if key.lower().endswith(".xacro"):
        raise InputError("a xacro file: expand it to a URDF first (xacro robot.urdf.xacro > robot.urdf)", key)
    for option, value in (("--tip", tip), ("--root", root)):
        if value is not None:
            raise InputError(f"{option} applies to URDF robots (a .urdf file) only", option)
    builtin = MODELS_DIR / f"{key}.yaml"
    if "/" not in key and builtin.is_file():
        return _load_file(builtin, label=key)
    path = Path(key)
    if path.is_file():
        return _load_file(path, label=key)
    if path.suffix in (".yaml", ".yml") or "/" in key or path.exists():
        raise InputError("no such file", key)
    raise InputError(f"unknown robot; built-in robots are {', '.join(builtin_names())}, or give a YAML file", key)


def _load_file(path: Path, label: str) -> Robot:
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{label}: line {mark.line + 1}" if mark is not None else label
        problem = " ".join(str(getattr(exc, "problem", None) or exc).split())
        raise InputError(f"invalid YAML ({problem})", where) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read ({exc})", label) from None
    return robot_from_dict(doc, label)


def _number(value, where: str) -> float:
    if isinstance(value, str):  # YAML 1.1 reads 1e-3 (no dot) as a string
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"not a number ({value!r})", where)
    if not math.isfinite(value):
        raise InputError(f"must be finite, got {value!r}", where)
    return float(value)


def _vector(value, where: str, n: int = 3) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InputError(f"expected a list of {n} numbers, got {value!r}", where)
    return tuple(_number(v, f"{where}[{k}]") for k, v in enumerate(value))


def _check_keys(d, allowed: set, where: str) -> None:
    if not isinstance(d, dict):
        raise InputError(f"expected a mapping, got {type(d).__name__}", where)
    extra = sorted(set(map(str, d)) - allowed)
    if extra:
        at = f"{where}: {extra[0]}" if where.endswith((".yaml", ".yml")) or ":" not in where else f"{where}.{extra[0]}"
        raise InputError(f"unknown field {extra[0]!r} (allowed: {', '.join(sorted(allowed))})", at)


def robot_from_dict(doc, label: str = "<robot>") -> Robot:
    """Validate a parsed robot document and build the `Robot` (converting to SI)."""
    if not isinstance(doc, dict):
        raise InputError("expected a mapping with name, convention and joints", label)
    _check_keys(doc, TOP_KEYS, label)
    at = lambda field: f"{label}: {field}"  # noqa: E731
    name = doc.get("name", Path(label).stem)
    if not isinstance(name, str) or not name:
        raise InputError("must be a non-empty string", at("name"))
    conv = doc.get("convention", "mdh")
    if conv == "urdf":
        raise InputError("a robot in URDF placements is a URDF file: give the .urdf itself", at("convention"))
    if conv not in CONVENTIONS:
        raise InputError(f"unknown convention {conv!r} (use {', '.join(c for c in CONVENTIONS if c != 'urdf')})",
                         at("convention"))
    units = doc.get("units") or {}
    _check_keys(units, {"length", "angle"}, at("units"))
    lu, au = units.get("length", "m"), units.get("angle", "deg")
    if lu not in LENGTH_UNITS:
        raise InputError(f"unknown length unit {lu!r} (use m or mm)", at("units.length"))
    if au not in ANGLE_UNITS:
        raise InputError(f"unknown angle unit {au!r} (use deg or rad)", at("units.angle"))
    L, A = LENGTH_UNITS[lu], ANGLE_UNITS[au]

    rows = doc.get("joints")
    if rows is None:
        raise InputError("missing (a list of joint rows is required)", at("joints"))
    if not isinstance(rows, list) or not rows:
        raise InputError("must be a non-empty list of joint rows", at("joints"))
    joints = []
    for i, row in enumerate(rows):
        w = f"joints[{i}]"
        _check_keys(row, JOINT_KEYS, at(w))
        jtype = row.get("type", "R")
        if jtype not in ("R", "P"):
            raise InputError(f"unknown joint type {jtype!r} (use R or P)", at(f"{w}.type"))
        vals = {}
        for key, unit in (("a", L), ("d", L), ("alpha", A), ("theta", A)):
            if key not in row and not (key == "d" and "beta" in row):
                raise InputError("missing", at(f"{w}.{key}"))
            if key in row:
                vals[key] = _number(row[key], at(f"{w}.{key}")) * unit
        beta = None
        if "beta" in row:
            if conv != "hayati":
                raise InputError("beta is only allowed with convention: hayati", at(f"{w}.beta"))
            if "d" in row:
                raise InputError("a Hayati row has beta instead of d, not both", at(f"{w}.d"))
            if jtype != "R":
                raise InputError("a Hayati row must be revolute", at(f"{w}.type"))
            beta = _number(row["beta"], at(f"{w}.beta")) * A
        limits = None
        if "limits" in row:
            lo, hi = _vector(row["limits"], at(f"{w}.limits"), 2)
            if lo >= hi:
                raise InputError(f"reversed or empty limits [{lo:g}, {hi:g}]", at(f"{w}.limits"))
            unit = A if jtype == "R" else L
            limits = (lo * unit, hi * unit)
        passive = row.get("passive", False)
        if not isinstance(passive, bool):
            raise InputError("must be true or false", at(f"{w}.passive"))
        gain = _number(row["gain"], at(f"{w}.gain")) if "gain" in row else 1.0
        compliance = 0.0
        if "compliance" in row:  # file units: angle per length (deg/mm in a deg, mm file)
            if jtype != "R":
                raise InputError("only a revolute joint has a compliance", at(f"{w}.compliance"))
            compliance = _number(row["compliance"], at(f"{w}.compliance")) * A / L
        joints.append(Joint(jtype, vals["a"], vals.get("d", 0.0), vals["alpha"], vals["theta"], beta, limits, passive,
                            gain, compliance))

    kw = {}
    for part in ("base", "tool"):
        if part in doc and doc[part] is not None:
            _check_keys(doc[part], {"xyz", "rpy"}, at(part))
            if "xyz" in doc[part]:
                kw[f"{part}_xyz"] = tuple(v * L for v in _vector(doc[part]["xyz"], at(f"{part}.xyz")))
            if "rpy" in doc[part]:
                kw[f"{part}_rpy"] = tuple(v * A for v in _vector(doc[part]["rpy"], at(f"{part}.rpy")))
    source = doc.get("source", "")
    if not isinstance(source, str):
        raise InputError("must be a string", at("source"))
    configs = {}
    raw = doc.get("configurations") or {}
    if not isinstance(raw, dict):
        raise InputError("expected a mapping of name: [joint values]", at("configurations"))
    for cname, q in raw.items():
        qv = _vector(q, at(f"configurations.{cname}"), len(joints))
        configs[str(cname)] = tuple(v * (A if j.type == "R" else L) for v, j in zip(qv, joints))
    loop = doc.get("loop", None)
    if loop not in (None, "closed"):
        raise InputError("the only loop kind is 'closed' (the tool frame closes on the base frame)", at("loop"))
    return Robot(name=name, convention=conv, joints=tuple(joints), source=source, configurations=configs,
                 closed=loop == "closed", units={"length": lu, "angle": au}, **kw)
