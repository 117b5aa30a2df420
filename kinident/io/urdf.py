"""URDF robots in and out.

In: the serial chain from the root link (or `root`) to `tip`, parsed with yourdfpy (the
optional extra ``kinident[urdf]``, imported only here). Fixed joints fold into their
neighbours: those before a moving joint into its placement, those after the last one into the
tool frame. The result is a robot in convention "urdf" (`kinident.model.placements`): per
moving joint its placement x, y, z, roll, pitch, yaw and its offset, the parameters URDF-based
calibration tools use. Mimic joints and closed chains on the way are errors naming the joint;
a missing, branching or ambiguous tip is an error listing the candidate tips. Bounded before any
work: at most MAX_ROBOT_FILE_BYTES, link and joint names unique (a name given twice is an error
naming it: which one would a joint attach to?), at most MAX_JOINTS moving joints on the chain,
and the checks of the tree linear in its size (20,000 fixed joints are read in seconds).

Writing URDFs is `urdf_out`.
"""
from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model import Joint, Robot
from ..model.rotations import rpy_from_rotation
from .bounds import MAX_ANGLE, MAX_JOINTS, MAX_LENGTH, MAX_ROBOT_FILE_BYTES
from .text import and_more

URDF_SUFFIXES = (".urdf",)
MOVING = {"revolute": "R", "continuous": "R", "prismatic": "P"}
MAX_LISTED = 12  # candidate tips listed in an error message


@dataclass(frozen=True)
class Chain:
    """The joints of a URDF from `root` down to `tip` (yourdfpy Joint objects, in order)."""

    name: str
    root: str
    tip: str
    joints: tuple  # every joint on the path, fixed ones included
    path: str  # the file, for messages

    @property
    def moving(self) -> tuple:
        return tuple(j for j in self.joints if j.type in MOVING)


def is_urdf(name_or_path) -> bool:
    return str(name_or_path).lower().endswith(URDF_SUFFIXES)


def _parse(path: str):
    """The yourdfpy model of a URDF file (no meshes, no scene graph)."""
    try:
        import yourdfpy
    except ImportError:
        raise InputError("reading URDF files needs yourdfpy: pip install 'kinident[urdf]'", path) from None
    if not Path(path).is_file():
        raise InputError("no such file" if not Path(path).exists() else "not a regular file", path)
    size = Path(path).stat().st_size
    if size == 0:
        raise InputError("empty file: not a URDF robot", path)
    if size > MAX_ROBOT_FILE_BYTES:
        raise InputError(f"{size:,} bytes is no robot file (at most {MAX_ROBOT_FILE_BYTES:,})", path)
    records: list[logging.LogRecord] = []

    class _Keep(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            records.append(record)

    log = logging.getLogger("yourdfpy")
    handler, propagate = _Keep(logging.ERROR), log.propagate
    log.addHandler(handler)
    log.propagate = False  # yourdfpy logs XML errors and then recovers: they are ours to report
    model, problem = None, None
    try:
        # A non-finite rpy makes trimesh's sin/cos warn; _origin refuses it with the joint's name.
        with warnings.catch_warnings(), np.errstate(invalid="ignore", over="ignore"):
            warnings.simplefilter("ignore", RuntimeWarning)
            model = yourdfpy.URDF.load(path, build_scene_graph=False, load_meshes=False)
    except (ValueError, TypeError, AttributeError, KeyError, IndexError, SyntaxError) as exc:  # lxml's are SyntaxErrors
        problem = (f"not a valid URDF ({type(exc).__name__}: {exc}); a joint or link may lack a required element "
                   "or attribute, or hold a non-number")
    except OSError as exc:
        problem = f"cannot read ({exc})"
    finally:
        log.removeHandler(handler)
        log.propagate = propagate
    if records:  # the XML error first: what yourdfpy made of a recovered file does not matter
        raise InputError(f"not well-formed XML ({records[0].getMessage()})", path)
    if problem:
        raise InputError(problem, path)
    if model.robot is None or not model.robot.links:
        raise InputError("no links: not a URDF robot", path)
    return model


def read_chain(path, tip: str | None = None, root: str | None = None) -> Chain:
    """The chain of the URDF at `path` from `root` (default: the tree's root above `tip`) to
    `tip` (default: the only leaf link, if there is one)."""
    path = str(path)
    model = _parse(path).robot
    links = [lk.name for lk in model.links]
    for kind, names in (("link", links), ("joint", [j.name for j in model.joints])):
        twice = _twice(names)
        if twice:
            raise InputError(f"given twice ({kind} names must be unique)", f"{path}: {kind} {twice}")
    known = set(links)
    parent_joint: dict[str, object] = {}
    children: dict[str, list] = {lk: [] for lk in links}
    for j in model.joints:
        for end in (j.parent, j.child):
            if end not in known:
                raise InputError(f"names link {end!r}, which the file does not define", f"{path}: joint {j.name}")
        if j.child in parent_joint:
            raise InputError(f"closes a loop: link {j.child!r} is already the child of joint "
                             f"{parent_joint[j.child].name!r} (closed chains are not supported)",
                             f"{path}: joint {j.name}")
        parent_joint[j.child] = j
        children[j.parent].append(j)
    _no_cycle(parent_joint, path)
    if root is not None and root not in known:
        raise InputError(f"no link named {root!r}; links: {_listing(links)}", "--root")
    top = root if root is not None else None
    below = _below(top, links, parent_joint, children)
    leaves = [lk for lk in below if not children[lk]]
    if tip is None:
        if len(leaves) != 1:
            raise InputError(f"give the chain's tip link; candidate tips: {_listing(leaves)}", "--tip")
        tip = leaves[0]
    elif tip not in known:
        joint = next((j for j in model.joints if j.name == tip), None)
        hint = (f"{tip!r} is a joint; its child link is {joint.child!r}" if joint is not None
                else f"no link named {tip!r}")
        raise InputError(f"{hint}; candidate tips: {_listing(leaves)}", "--tip")
    path_joints = []
    link = tip
    while link in parent_joint and link != root:
        j = parent_joint[link]
        path_joints.append(j)
        link = j.parent
    if root is not None and link != root:
        raise InputError(f"{tip!r} is not below the root {root!r}: the chain would branch at a common ancestor; "
                         f"candidate tips below {root!r}: {_listing(leaves)}", "--tip")
    chain = Chain(model.name or Path(path).stem, link, tip, tuple(reversed(path_joints)), path)
    for j in chain.joints:
        where = f"{path}: joint {j.name}"
        if j.mimic is not None:
            raise InputError(f"mimics joint {j.mimic.joint!r}: mimic joints are not supported on the chain", where)
        if j.type not in MOVING and j.type != "fixed":
            raise InputError(f"is a {j.type} joint: only revolute, continuous, prismatic and fixed joints can be "
                             "on the chain", where)
    if not chain.moving:
        raise InputError(f"no moving joint between {chain.root!r} and {tip!r}; candidate tips: {_listing(leaves)}",
                         "--tip")
    if len(chain.moving) > MAX_JOINTS:
        raise InputError(f"{len(chain.moving)} moving joints from {chain.root!r} to {tip!r}; at most {MAX_JOINTS} "
                         "(the analysis is cubic in the parameters)", path)
    return chain


def _twice(names) -> str | None:
    """The first name given twice (in file order), or None."""
    seen = set()
    for name in names:
        if name in seen:
            return name
        seen.add(name)
    return None


def _no_cycle(parent_joint: dict, path: str) -> None:
    """A cycle of parents (every link of it has a parent): a closed chain. Each link is
    walked up from once: a walk stops at a link an earlier walk cleared, so this is linear."""
    cleared: set = set()
    for start in parent_joint:
        walk, link = set(), start
        while link in parent_joint and link not in cleared:
            if link in walk:
                raise InputError("closes a loop of links (closed chains are not supported)",
                                 f"{path}: joint {parent_joint[link].name}")
            walk.add(link)
            link = parent_joint[link].parent
        cleared |= walk


def _below(top, links, parent_joint, children) -> list[str]:
    """Links of the subtree under `top` (None: every link), in file order."""
    if top is None:
        return list(links)
    out, stack = set(), [top]
    while stack:
        lk = stack.pop()
        out.add(lk)
        stack += [j.child for j in children[lk]]
    return [lk for lk in links if lk in out]


def _listing(names) -> str:
    names = list(names)
    if not names:
        return "none"
    return and_more(names[:MAX_LISTED], len(names))


def _origin(j, where: str) -> np.ndarray:
    """The joint's origin as a 4x4; refused when not finite or farther than MAX_LENGTH (a
    unit mistake: products of such values overflow, io/bounds.py)."""
    O = np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)
    if not np.all(np.isfinite(O)):
        raise InputError("origin is not finite (xyz and rpy must be numbers)", where)
    if np.abs(O[:3, 3]).max() > MAX_LENGTH:
        raise InputError(f"origin xyz {O[:3, 3].tolist()} is beyond the bound of {MAX_LENGTH:g} m", where)
    return O


def _axis(j, where: str) -> tuple[float, float, float]:
    u = np.asarray(j.axis if j.axis is not None else (1.0, 0.0, 0.0), dtype=float)
    n = float(np.linalg.norm(u))
    if not np.all(np.isfinite(u)) or n == 0.0:
        raise InputError(f"axis {u.tolist()} is not a direction", where)
    u = u / n  # URDF axes are unit vectors; a slightly long one is normalised
    return tuple(float(v) + 0.0 for v in u)


def _limits(j, where: str, kind: str):
    lim = j.limit
    if j.type == "continuous" or lim is None or lim.lower is None or lim.upper is None:
        return None
    lo, hi = float(lim.lower), float(lim.upper)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise InputError("limits must be finite", where)
    bound, unit = (MAX_ANGLE, "rad") if kind == "revolute" else (MAX_LENGTH, "m")
    if max(abs(lo), abs(hi)) > bound:
        raise InputError(f"limits [{lo:g}, {hi:g}] are beyond the bound of {bound:g} {unit}", where)
    if lo >= hi:
        raise InputError(f"limits [{lo:g}, {hi:g}] leave the {kind} joint no motion", where)
    return (lo, hi)


def _ratings(j) -> dict:
    """The joint's effort and velocity limits, where the file gives finite ones."""
    lim = j.limit
    out = {}
    for key in ("effort", "velocity"):
        v = getattr(lim, key, None) if lim is not None else None
        if v is not None and math.isfinite(float(v)):
            out[key] = float(v)
    return out


def robot_from_chain(chain: Chain) -> Robot:
    """The chain as a "urdf" robot: fixed joints folded into the next moving joint's placement
    (or into the tool after the last one); the origin's rotation as the constant `frame_rpy`,
    the rotation parameters and offsets 0; the base frame the identity (the root)."""
    joints: list[Joint] = []
    fixed = np.eye(4)
    for j in chain.joints:
        where = f"{chain.path}: joint {j.name}"
        if j.type == "fixed":
            fixed = fixed @ _origin(j, where)
            continue
        kind = MOVING[j.type]
        O = fixed @ _origin(j, where)
        fixed = np.eye(4)
        x, y, z = (float(v) + 0.0 for v in O[:3, 3])
        joints.append(Joint(kind, limits=_limits(j, where, "revolute" if kind == "R" else "prismatic"),
                            x=x, y=y, z=z, frame_rpy=rpy_from_rotation(O[:3, :3]), axis=_axis(j, where), name=j.name,
                            link=j.child, **_ratings(j)))
    return Robot(name=chain.name, convention="urdf", joints=tuple(joints),
                 tool_xyz=tuple(float(v) + 0.0 for v in fixed[:3, 3]), tool_rpy=rpy_from_rotation(fixed[:3, :3]),
                 source=f"URDF {Path(chain.path).name}, {chain.root} to {chain.tip}",
                 urdf_names=_names(chain, joints))


def _names(chain: Chain, joints: list) -> dict:
    """The chain's root and tip as the base and tool links of a URDF written from it; a tip that
    is the last moving joint's own link is not a tool link of its own."""
    if joints and joints[-1].link == chain.tip:
        return {"base": chain.root}
    return {"base": chain.root, "tool": chain.tip}


def load_urdf(path, tip: str | None = None, root: str | None = None) -> Robot:
    """The serial chain of a URDF file from `root` to `tip` as a "urdf" robot."""
    return robot_from_chain(read_chain(path, tip, root))


def urdf_fk(path, Q, tip: str | None = None, root: str | None = None) -> np.ndarray:
    """yourdfpy's own forward kinematics of the chain, root to tip, at joint values Q (N, n) of
    its moving joints: (N, 4, 4). A reference for checks (one yourdfpy call per pose), not
    for the analysis."""
    import yourdfpy

    chain = read_chain(path, tip, root)
    model = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    names = [j.name for j in chain.moving]
    Q = np.atleast_2d(np.asarray(Q, dtype=float))
    out = np.empty((Q.shape[0], 4, 4))
    for k, q in enumerate(Q):
        model.update_cfg(dict(zip(names, q.tolist())))
        out[k] = model.get_transform(frame_to=chain.tip, frame_from=chain.root)
    return out


__all__ = ["Chain", "MOVING", "is_urdf", "load_urdf", "read_chain", "robot_from_chain", "urdf_fk"]
