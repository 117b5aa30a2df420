"""Reading robot files (YAML) and the built-in models in `kinident/models/`.

The schema is documented in README.md. Every problem is an `InputError` naming the file and
the field, e.g. ``my.yaml: joints[2].alpha: not a number``. A key given twice is an error
(YAML would silently keep the last), and so is a magnitude beyond the bounds of `bounds.py`.
The file is bounded before it is parsed (MAX_ROBOT_FILE_BYTES, a regular file) and while it is
composed: more than MAX_YAML_NODES values, aliases expanded, is an alias bomb, refused at the
line where the count runs over; an alias to itself (a recursive structure) too.
"""
from __future__ import annotations

import math
from pathlib import Path

import yaml

from ..errors import InputError
from ..model import CONVENTIONS, Joint, Robot
from .bounds import (MAX_ANGLE, MAX_COMPLIANCE, MAX_GAIN, MAX_JOINTS, MAX_LENGTH, MAX_POINTS, MAX_ROBOT_FILE_BYTES,
                     MAX_YAML_NODES)
from .urdf import is_urdf, load_urdf

MODELS_DIR = Path(__file__).resolve().parent.parent / "models"
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3}
ANGLE_UNITS = {"deg": math.pi / 180.0, "rad": 1.0}
TOP_KEYS = {"name", "convention", "units", "joints", "base", "tool", "source", "configurations", "loop", "defaults",
            "urdf"}
JOINT_KEYS = {"type", "alpha", "a", "theta", "d", "beta", "limits", "passive", "gain", "compliance", "name", "link",
              "effort", "velocity"}
URDF_KEYS = {"root", "root_rpy", "base", "tool"}
MAX_RATING = 1e9  # N·m, N, rad/s or m/s: beyond this an effort or velocity rating is a typo
DEFAULT_KEYS = {"point", "points", "plane", "rod", "rods", "placement", "handle", "repeatability"}


class _Loader(yaml.SafeLoader):
    """SafeLoader that refuses a mapping key given twice, and counts the values it composes,
    each alias as the size of what it names, so that an alias bomb stops at MAX_YAML_NODES."""

    def __init__(self, stream) -> None:
        super().__init__(stream)
        self._total = 0
        self._sizes: dict = {}  # anchor -> values under it (absent while it is being composed)

    def _count(self, n: int, mark) -> None:
        self._total += n
        if self._total > MAX_YAML_NODES:
            raise yaml.composer.ComposerError(None, None, f"more than {MAX_YAML_NODES:,} values, aliases expanded: "
                                              "no robot file has so many (an alias bomb?)", mark)

    def compose_node(self, parent, index):
        event = self.peek_event()
        if isinstance(event, yaml.AliasEvent):
            if event.anchor in self.anchors:
                if event.anchor not in self._sizes:
                    raise yaml.composer.ComposerError(None, None, f"alias *{event.anchor} refers to the value it "
                                                      "is in (a recursive structure)", event.start_mark)
                self._count(self._sizes[event.anchor], event.start_mark)
            return super().compose_node(parent, index)
        before = self._total
        node = super().compose_node(parent, index)
        self._count(1, event.start_mark)
        if event.anchor is not None:
            self._sizes[event.anchor] = self._total - before
        return node


def _mapping(loader: _Loader, node, deep: bool = False):
    seen: dict = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r} is given twice (first on line {seen[key] + 1})", key_node.start_mark)
            seen[key] = key_node.start_mark.line
        except TypeError:  # an unhashable key: the standard constructor says so
            break
    return loader.construct_mapping(node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)


def builtin_names() -> list[str]:
    return sorted(p.stem for p in MODELS_DIR.glob("*.yaml"))


def _builtin(key: str) -> Path | None:
    """The built-in model file of a robot name, in any case (UR10, Puma560); None if none."""
    if "/" in key or "\\" in key or not key.strip() or key.startswith("."):
        return None
    path = MODELS_DIR / f"{key.lower()}.yaml"
    return path if path.is_file() else None


def robot_path(name_or_path) -> Path | None:
    """The file `load_robot` reads for this name or path (None for a `Robot` or nothing found)."""
    if not isinstance(name_or_path, (str, Path)):
        return None
    key = str(name_or_path)
    builtin = _builtin(key)
    if builtin is not None:
        return builtin
    path = Path(key)
    return path if path.exists() else None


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
    builtin = _builtin(key)
    if builtin is not None:
        return _load_file(builtin, label=key)
    path = Path(key)
    if path.is_file():
        return _load_file(path, label=key)
    if path.exists():
        raise InputError("not a regular file", key)
    if path.suffix in (".yaml", ".yml") or "/" in key:
        raise InputError("no such file", key)
    raise InputError(f"unknown robot; built-in robots are {', '.join(builtin_names())}, or give a YAML file", key)


def load_yaml(path, label: str | None = None, what: str = "robot file"):
    """A YAML document read safely: at most MAX_ROBOT_FILE_BYTES, SafeLoader, a key given twice
    refused; every problem an InputError naming `label` (default the path) and the line."""
    path, label = Path(path), str(path) if label is None else label
    try:
        if path.stat().st_size > MAX_ROBOT_FILE_BYTES:
            raise InputError(f"{path.stat().st_size:,} bytes is no {what} (at most {MAX_ROBOT_FILE_BYTES:,})", label)
        text = path.read_bytes().decode("utf-8-sig")
        return yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{label}: line {mark.line + 1}" if mark is not None else label
        problem = " ".join(str(getattr(exc, "problem", None) or exc).split())
        raise InputError(f"invalid YAML ({problem})", where) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not UTF-8 text (byte {exc.object[exc.start]:#04x} at offset {exc.start})", label) from None
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror or exc})", label) from None
    except RecursionError:
        raise InputError("invalid YAML (nested too deeply)", label) from None


def _load_file(path: Path, label: str) -> Robot:
    return robot_from_dict(load_yaml(path, label), label)


def _number(value, where: str) -> float:
    if isinstance(value, str):  # YAML 1.1 reads 1e-3 (no dot) as a string
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"not a number ({_short(value)})", where)
    try:
        value = float(value)
    except OverflowError:
        raise InputError("must be finite, got a number too large for a float", where) from None
    if not math.isfinite(value):
        raise InputError(f"must be finite, got {value!r}", where)
    return value


def _short(value) -> str:
    text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _scaled(value, unit: float, bound: float, unit_name: str, where: str) -> float:
    """A number in file units, converted to SI and bounded (|SI value| <= bound)."""
    v = _number(value, where)
    if abs(v * unit) > bound:
        raise InputError(f"{v:g} {unit_name} is beyond ±{bound / unit:g} {unit_name}; is the unit right?", where)
    return v * unit + 0.0


def _vector(value, where: str, n: int = 3) -> tuple:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise InputError(f"expected a list of {n} numbers, got {_short(value)}", where)
    return tuple(value)


def _check_keys(d, allowed: set, where: str) -> None:
    if not isinstance(d, dict):
        raise InputError(f"expected a mapping, got {type(d).__name__}", where)
    extra = sorted(set(map(str, d)) - allowed)
    if extra:
        at = f"{where}: {extra[0]}" if where.endswith((".yaml", ".yml")) or ":" not in where else f"{where}.{extra[0]}"
        raise InputError(f"unknown field {extra[0]!r} (allowed: {', '.join(sorted(allowed))})", at)


class _Units:
    def __init__(self, lu: str, au: str) -> None:
        self.lu, self.au, self.L, self.A = lu, au, LENGTH_UNITS[lu], ANGLE_UNITS[au]

    def length(self, v, where: str) -> float:
        return _scaled(v, self.L, MAX_LENGTH, self.lu, where)

    def angle(self, v, where: str) -> float:
        return _scaled(v, self.A, MAX_ANGLE, self.au, where)

    def lengths(self, v, where: str, n: int = 3) -> tuple[float, ...]:
        return tuple(self.length(x, f"{where}[{k}]") for k, x in enumerate(_vector(v, where, n)))


def robot_from_dict(doc, label: str = "<robot>") -> Robot:
    """Validate a parsed robot document and build the `Robot` (converting to SI)."""
    if not isinstance(doc, dict):
        raise InputError("expected a mapping with name, convention and joints", label)
    _check_keys(doc, TOP_KEYS, label)
    at = lambda field: f"{label}: {field}"  # noqa: E731
    name = doc.get("name", Path(label).stem)
    if not isinstance(name, str) or not name.strip():
        raise InputError("must be a non-empty string", at("name"))
    conv = doc.get("convention", "mdh")
    if conv not in CONVENTIONS or conv == "urdf":  # URDF placements come from a .urdf file, not YAML
        raise InputError(f"unknown convention {_short(conv)} (use {', '.join(c for c in CONVENTIONS if c != 'urdf')})",
                         at("convention"))
    units = doc.get("units") or {}
    _check_keys(units, {"length", "angle"}, at("units"))
    lu, au = units.get("length", "m"), units.get("angle", "deg")
    if not isinstance(lu, str) or lu not in LENGTH_UNITS:  # a list or a mapping is no unit (nor hashable)
        raise InputError(f"unknown length unit {_short(lu)} (use m or mm)", at("units.length"))
    if not isinstance(au, str) or au not in ANGLE_UNITS:
        raise InputError(f"unknown angle unit {_short(au)} (use deg or rad)", at("units.angle"))
    u = _Units(lu, au)

    rows = doc.get("joints")
    if rows is None:
        raise InputError("missing (a list of joint rows is required)", at("joints"))
    if not isinstance(rows, list) or not rows:
        raise InputError("must be a non-empty list of joint rows", at("joints"))
    if len(rows) > MAX_JOINTS:
        raise InputError(f"{len(rows)} joints; at most {MAX_JOINTS} (the analysis is cubic in the parameters)",
                         at("joints"))
    joints = [_joint(row, i, conv, u, at) for i, row in enumerate(rows)]

    kw = {}
    for part in ("base", "tool"):
        if part in doc and doc[part] is not None:
            _check_keys(doc[part], {"xyz", "rpy"}, at(part))
            if "xyz" in doc[part]:
                kw[f"{part}_xyz"] = u.lengths(doc[part]["xyz"], at(f"{part}.xyz"))
            if "rpy" in doc[part]:
                rpy = _vector(doc[part]["rpy"], at(f"{part}.rpy"))
                kw[f"{part}_rpy"] = tuple(u.angle(v, at(f"{part}.rpy[{k}]")) for k, v in enumerate(rpy))
    source = doc.get("source", "")
    if not isinstance(source, str):
        raise InputError("must be a string", at("source"))
    configs = {}
    raw = doc.get("configurations") or {}
    if not isinstance(raw, dict):
        raise InputError("expected a mapping of name: [joint values]", at("configurations"))
    for cname, q in raw.items():
        w = at(f"configurations.{cname}")
        qv = _vector(q, w, len(joints))
        configs[str(cname)] = tuple((u.angle if j.type == "R" else u.length)(v, f"{w}[{k}]")
                                    for k, (v, j) in enumerate(zip(qv, joints)))
    loop = doc.get("loop", None)
    if loop not in (None, "closed"):
        raise InputError("the only loop kind is 'closed' (the tool frame closes on the base frame)", at("loop"))
    defaults = _defaults(doc.get("defaults"), u, at)
    names = _urdf_names(doc.get("urdf"), joints, u, at)
    return Robot(name=name, convention=conv, joints=tuple(joints), source=source, configurations=configs,
                 closed=loop == "closed", defaults=defaults, units={"length": lu, "angle": au}, urdf_names=names, **kw)


def _label(value, where: str) -> str:
    """A URDF name: a non-empty string without spaces (a link or joint name)."""
    if not isinstance(value, str) or not value or any(c.isspace() for c in value) or any(c in value for c in "<>&\"'"):
        raise InputError(f"expected a name without spaces or <>&\"' (a URDF joint or link name), got {_short(value)}",
                         where)
    return value


def _urdf_names(raw, joints: list, u: "_Units", at) -> dict:
    """`urdf:` (the frame names of a URDF written from the robot), checked together with the
    joints' names and links: every joint name and every link name once."""
    out: dict = {}
    if raw is not None:
        _check_keys(raw, URDF_KEYS, at("urdf"))
        for key in ("root", "base", "tool"):
            if key in raw:
                out[key] = _label(raw[key], at(f"urdf.{key}"))
        if "root_rpy" in raw:
            if "root" not in out:
                raise InputError("needs urdf.root (the link it turns the base link from)", at("urdf.root_rpy"))
            rpy = _vector(raw["root_rpy"], at("urdf.root_rpy"))
            out["root_rpy"] = tuple(u.angle(v, at(f"urdf.root_rpy[{k}]")) for k, v in enumerate(rpy))
    links = [(out.get("root"), "urdf.root"), (out.get("base", "base_link"), "urdf.base")]
    links += [(j.link or f"link{i}", f"joints[{i - 1}].link") for i, j in enumerate(joints, start=1)]
    links += [(out.get("tool", "tool0"), "urdf.tool")]
    _once([(v, w) for v, w in links if v], at, "link")
    _once([(j.name, f"joints[{i}].name") for i, j in enumerate(joints) if j.name], at, "joint")
    return out


def _once(names: list, at, what: str) -> None:
    """Each (name, field) name once; the second use is the error."""
    seen: dict = {}
    for v, where in names:
        if v in seen:
            raise InputError(f"the {what} name {v!r} is also {seen[v]}'s", at(where))
        seen[v] = where


def _joint(row, i: int, conv: str, u: _Units, at) -> Joint:
    w = f"joints[{i}]"
    _check_keys(row, JOINT_KEYS, at(w))
    jtype = row.get("type", "R")
    if jtype not in ("R", "P"):
        raise InputError(f"unknown joint type {_short(jtype)} (use R or P)", at(f"{w}.type"))
    vals = {}
    for key in ("a", "d", "alpha", "theta"):
        if key not in row and not (key == "d" and "beta" in row):
            raise InputError("missing", at(f"{w}.{key}"))
        if key in row:
            vals[key] = (u.length if key in ("a", "d") else u.angle)(row[key], at(f"{w}.{key}"))
    beta = None
    if "beta" in row:
        if conv != "hayati":
            raise InputError("beta is only allowed with convention: hayati", at(f"{w}.beta"))
        if "d" in row:
            raise InputError("a Hayati row has beta instead of d, not both", at(f"{w}.d"))
        if jtype != "R":
            raise InputError("a Hayati row must be revolute", at(f"{w}.type"))
        beta = u.angle(row["beta"], at(f"{w}.beta"))
    limits = None
    if "limits" in row:
        conv_q = u.angle if jtype == "R" else u.length
        lo, hi = (conv_q(v, at(f"{w}.limits[{k}]")) for k, v in enumerate(_vector(row["limits"], at(f"{w}.limits"), 2)))
        if lo >= hi:
            raise InputError(f"reversed or empty limits {list(row['limits'])}", at(f"{w}.limits"))
        limits = (lo, hi)
    passive = row.get("passive", False)
    if not isinstance(passive, bool):
        raise InputError("must be true or false", at(f"{w}.passive"))
    gain = 1.0
    if "gain" in row:
        gain = _number(row["gain"], at(f"{w}.gain"))
        if gain == 0.0 or abs(gain) > MAX_GAIN:
            raise InputError(f"a gain must be nonzero and within ±{MAX_GAIN:g}, got {gain:g}", at(f"{w}.gain"))
    compliance = 0.0
    if "compliance" in row:  # file units: angle per length (deg/mm in a deg, mm file)
        if jtype != "R":
            raise InputError("only a revolute joint has a compliance", at(f"{w}.compliance"))
        # Bounded (MAX_COMPLIANCE, 1 rad per metre of gravity lever): a real joint deflects ~1e-4 rad/m.
        compliance = _scaled(row["compliance"], u.A / u.L, MAX_COMPLIANCE, f"{u.au}/{u.lu}", at(f"{w}.compliance"))
    labels = {key: _label(row[key], at(f"{w}.{key}")) for key in ("name", "link") if key in row}
    for key in ("effort", "velocity"):  # ratings for a URDF: N·m or N; velocity in file units per second
        if key in row:
            unit = 1.0 if key == "effort" else (u.A if jtype == "R" else u.L)
            v = _number(row[key], at(f"{w}.{key}"))
            if v < 0 or v * unit > MAX_RATING:
                raise InputError(f"must be between 0 and {MAX_RATING / unit:g}, got {v:g}", at(f"{w}.{key}"))
            labels[key] = v * unit + 0.0
    return Joint(jtype, vals["a"], vals.get("d", 0.0), vals["alpha"], vals["theta"], beta, limits, passive, gain,
                 compliance, **labels)


def _defaults(raw, u: _Units, at) -> dict:
    """The robot's own method defaults (`defaults:`), in file units, to SI. Each is what the
    method option of the same name takes (README.md, "Robot files")."""
    if raw is None:
        return {}
    w = "defaults"
    _check_keys(raw, DEFAULT_KEYS, at(w))
    out: dict = {}
    if "point" in raw:
        out["point"] = u.lengths(raw["point"], at(f"{w}.point"))
    if "points" in raw:
        pts = raw["points"]
        if not isinstance(pts, list) or not pts or len(pts) > MAX_POINTS:
            raise InputError(f"expected a list of 1 to {MAX_POINTS} points [x, y, z]", at(f"{w}.points"))
        out["points"] = tuple(u.lengths(p, at(f"{w}.points[{k}]")) for k, p in enumerate(pts))
    if "plane" in raw:
        nx, ny, nz, h = _vector(raw["plane"], at(f"{w}.plane"), 4)
        normal = tuple(_scaled(v, 1.0, MAX_LENGTH, "", at(f"{w}.plane[{k}]")) for k, v in enumerate((nx, ny, nz)))
        if not any(normal):
            raise InputError("the normal must not be zero", at(f"{w}.plane"))
        out["plane"] = (*normal, u.length(h, at(f"{w}.plane[3]")))
    for key in ("rod", "handle", "repeatability"):
        if key in raw:
            v = u.length(raw[key], at(f"{w}.{key}"))
            if v < 0:
                raise InputError("must not be negative", at(f"{w}.{key}"))
            out[key] = v
    if "rods" in raw:
        rods = raw["rods"]
        if not isinstance(rods, list) or len(rods) < 2:
            raise InputError("expected a list of at least two rod lengths", at(f"{w}.rods"))
        vals = tuple(u.length(v, at(f"{w}.rods[{k}]")) for k, v in enumerate(rods))
        if min(vals) < 0 or len(set(vals)) != len(vals):
            raise InputError("rod lengths must be different and not negative", at(f"{w}.rods"))
        out["rods"] = vals
    if "placement" in raw:
        a0, l0, t1, d1 = _vector(raw["placement"], at(f"{w}.placement"), 4)
        p = at(f"{w}.placement")
        out["placement"] = (u.angle(a0, f"{p}[0]"), u.length(l0, f"{p}[1]"), u.angle(t1, f"{p}[2]"),
                            u.length(d1, f"{p}[3]"))
    return out


__all__ = ["builtin_names", "load_robot", "load_yaml", "robot_from_dict", "robot_path"]
