"""Writing URDFs.

`calibrated_urdf` writes the original file back with corrected joint origins: each moving
joint's origin becomes its calibrated placement with its offset folded in (planners ignore
<calibration> tags), the fixed joints before it left as they were; names, links, limits,
inertias, meshes, comments and everything else are untouched (lxml, which yourdfpy uses,
edits the file and prints the rest as it was). `robot_urdf` writes a new URDF for a robot from
a DH, MDH or Hayati file (ElementTree). Reading a URDF's kinematics is yourdfpy's
(`urdf.read_chain`); the XML libraries only edit and print.
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from ..errors import InputError
from ..model import Family, Joint, Robot, convert
from ..model.placements import motion_matrix, placement_matrix, rows_to_placements
from ..model.rotations import frame_matrix, rpy_from_rotation
from .output import write_text
from .urdf import read_chain, robot_from_chain


def _num(v: float, snap: float) -> str:
    """v to 15 significant digits (1e-15 relative: clears the rounding residue of composing
    transforms, 0.09999999999999998 -> 0.1); residue below `snap` (same unit) is 0."""
    v = float(v)
    return "0" if abs(v) < snap else f"{v:.15g}"


def _origin_attrs(T: np.ndarray, L: float) -> dict[str, str]:
    """xyz and rpy of a 4×4 transform as URDF text. Snapping: 1e-15·L for lengths, 1e-15 rad
    for angles, far below anything a URDF consumer resolves (and below the 1e-12 FK check)."""
    rpy = rpy_from_rotation(T[:3, :3])
    return {"xyz": " ".join(_num(v, 1e-15 * L) for v in T[:3, 3]), "rpy": " ".join(_num(v, 1e-15) for v in rpy)}


def _check_writable(robot: Robot, where: str) -> None:
    if robot.closed:
        raise InputError(f"{robot.name} is a closed loop (loop: closed): a URDF holds a tree, not a loop", where)
    bad = [i for i, j in enumerate(robot.joints, start=1) if j.gain != 1.0]
    if bad:
        raise InputError(f"joint gains (k{bad[0]} = {robot.joints[bad[0] - 1].gain:g}) cannot be written to a URDF",
                         where)


def _offset_motion(j: Joint) -> np.ndarray:
    return motion_matrix(j, j.theta if j.type == "R" else j.d)


def robot_urdf(robot: Robot, where: str = "--to urdf", *, tracker: np.ndarray | None = None,
               marker: np.ndarray | None = None) -> str:
    """A new URDF for `robot` (any convention). Its frames: the base link (`urdf_names["base"]`,
    default base_link) at the base frame, under an optional root link (`urdf_names["root"]`,
    turned by "root_rpy" from it); joint i (its `name`, default joint{i}) into its `link`
    (default link{i}), its origin the placement with the offset folded in; the tool link
    (default tool0) at the tool frame. A base frame other than the identity becomes a fixed joint
    from a link `world` into the top link. Its FK from the base link to the tool link is the
    robot's without its base. Joints without limits are continuous (revolute) or limited to
    ±reach (prismatic, since a URDF prismatic joint needs limits); effort and velocity are the
    joints' ratings, 0 where not given.

    The measurement frames, when given as 4×4 transforms: `tracker`, the base frame of a
    calibration (tracker coordinates of a point p0 of the base link: tracker·p0), as a link
    `tracker` fixed to the base link; `marker`, the measured point or frame in the tool link's
    frame, as a link `marker` fixed to the tool link. The FK from `tracker` to `marker` is then
    what the instrument measures."""
    _check_writable(robot, where)
    r = convert(robot, "urdf")
    L = r.reach
    names = robot.urdf_names
    base_link, tool_link, top = names.get("base", "base_link"), names.get("tool", "tool0"), names.get("root")
    root = ET.Element("robot", {"name": r.name})
    root.append(ET.Comment(f" written by identify from {robot.convention.upper()} robot {robot.name!r}"
                           + (f" ({robot.source})" if robot.source else "") + " "))
    turn = frame_matrix((0.0, 0.0, 0.0), names.get("root_rpy", (0.0, 0.0, 0.0)))
    base = frame_matrix(r.base_xyz, r.base_rpy)
    if not np.array_equal(base, np.eye(4)):
        ET.SubElement(root, "link", {"name": "world"})
        _joint(root, "base_joint", "fixed", "world", top or base_link, _origin_attrs(base @ np.linalg.inv(turn), L))
    if top:
        ET.SubElement(root, "link", {"name": top})
        _joint(root, f"{top}-{base_link}", "fixed", top, base_link, _origin_attrs(turn, L))
    ET.SubElement(root, "link", {"name": base_link})
    parent = base_link
    for i, (j, lim) in enumerate(zip(r.joints, r.limits), start=1):
        child = j.link or f"link{i}"
        ET.SubElement(root, "link", {"name": child})
        kind = "prismatic" if j.type == "P" else ("revolute" if j.limits is not None else "continuous")
        el = _joint(root, j.name or f"joint{i}", kind, parent, child,
                    _origin_attrs(placement_matrix(j) @ _offset_motion(j), L))
        ET.SubElement(el, "axis", {"xyz": " ".join(_num(v, 1e-15) for v in j.axis)})
        ratings = {"effort": _num(j.effort or 0.0, 0.0), "velocity": _num(j.velocity or 0.0, 0.0)}
        if kind != "continuous":
            ET.SubElement(el, "limit", {"lower": _num(lim[0], 0.0), "upper": _num(lim[1], 0.0), **ratings})
        elif j.effort is not None or j.velocity is not None:
            ET.SubElement(el, "limit", ratings)
        parent = child
    ET.SubElement(root, "link", {"name": tool_link})
    _joint(root, "tool_joint", "fixed", parent, tool_link, _origin_attrs(frame_matrix(r.tool_xyz, r.tool_rpy), L))
    if tracker is not None:
        ET.SubElement(root, "link", {"name": "tracker"})
        _joint(root, "tracker_joint", "fixed", base_link, "tracker", _origin_attrs(np.linalg.inv(tracker), L))
    if marker is not None:
        ET.SubElement(root, "link", {"name": "marker"})
        _joint(root, "marker_joint", "fixed", tool_link, "marker", _origin_attrs(marker, L))
    _unique(root, where)
    ET.indent(root, space="  ")
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _unique(root, where: str) -> None:
    """Every link and every joint named once (a URDF's names are its frames)."""
    for tag in ("link", "joint"):
        seen: set = set()
        for el in root.iter(tag):
            name = el.get("name")
            if name in seen:
                raise InputError(f"the URDF would have two {tag}s named {name!r}; rename one in the robot file", where)
            seen.add(name)


def _joint(root, name: str, kind: str, parent: str, child: str, origin: dict):
    el = ET.SubElement(root, "joint", {"name": name, "type": kind})
    ET.SubElement(el, "parent", {"link": parent})
    ET.SubElement(el, "child", {"link": child})
    ET.SubElement(el, "origin", origin)
    return el


def calibrated_urdf(source, robot: Robot, tip: str | None = None, root: str | None = None, *, tool: bool = False,
                    base: bool = False, tracker: bool = False, where: str = "--output-robot") -> str:
    """The URDF at `source` with the chain from `root` to `tip` set to `robot`'s parameter
    values: `robot` is that chain as `urdf.load_urdf` reads it ("urdf" convention, same moving
    joints), with changed placements and offsets (a calibration's result).

    Each moving joint J gets the origin O' with F·O' = P·M(offset), F the fixed joints between
    the previous moving joint and J (left as they are), P the robot's placement, M the motion
    by the offset; joints whose origin does not change keep their text. The base frame (in a
    calibration, the tracker's frame) is not part of the robot: `base=True` folds it into the
    first moving joint. The tool (a measured target, if the calibration estimated it) is not
    written unless `tool=True`, which sets the last fixed joint before the tip. The written
    file's FK from root to tip is then `kinident.fk(robot)` with the base (unless `base`) and
    the tool (unless `tool`) as the file had them. `tracker=True` writes the base frame as a new
    link `tracker` fixed to the chain's root instead (the root and its joints stay as they
    are): the FK from `tracker` to the tip is then `kinident.fk(robot)` with the tool as the
    file had it (or the robot's, with `tool`).

    `robot` may also be the chain in DH, MDH or Hayati rows (as `--convention` makes it): each
    URDF link then stays rigid with the frame right after its joint's motion
    (`placements.rows_to_placements`), so links and meshes follow the calibrated joint axes.
    """
    source = str(source)
    chain = read_chain(source, tip, root)
    _check_writable(robot, where)
    moving = chain.moving
    names = [j.name for j in robot.joints]
    if names != [j.name for j in moving]:
        raise InputError(f"the robot must be the URDF's chain (joints {', '.join(j.name for j in moving)}); "
                         f"got joints {', '.join(names)}", where)
    if robot.convention != "urdf":  # rows (--convention): the link geometry follows their joint axes
        nominal = robot_from_chain(chain)
        rows = convert(nominal, robot.convention)
        if [(j.type, j.beta is None) for j in rows.joints] != [(j.type, j.beta is None) for j in robot.joints]:
            raise InputError(f"the robot's {robot.convention} rows are not those of the URDF's chain", where)
        if not tool:  # the tool's own parameters (a marker) stay out; what the rows move is written
            robot = robot.with_values({p.name: v for p, v in zip(rows.parameters, rows.values)
                                       if p.family is Family.TOOL})
        robot, tool = rows_to_placements(nominal, rows, robot), True
    tree = _read_tree(source)
    elements = {el.get("name"): el for el in tree.getroot().findall("joint")}
    L = robot.reach
    fixed, trailing, k = np.eye(4), [], 0
    for j in chain.joints:
        if j.type == "fixed":
            fixed = fixed @ _matrix(j)
            trailing.append(j)
            continue
        rj = robot.joints[k]
        u = np.asarray(j.axis, dtype=float)
        if np.max(np.abs(np.asarray(rj.axis) - u / np.linalg.norm(u))) > 1e-12:
            raise InputError(f"joint {j.name}: the robot's axis {rj.axis} is not the URDF's {tuple(u)}", where)
        want = placement_matrix(rj) @ _offset_motion(rj)
        if k == 0 and base:
            want = frame_matrix(robot.base_xyz, robot.base_rpy) @ want
        _set(elements[j.name], np.linalg.solve(fixed, want), _matrix(j), L)
        fixed, trailing, k = np.eye(4), [], k + 1
    if tool:
        want = frame_matrix(robot.tool_xyz, robot.tool_rpy)
        if robot.tool_rpy is None:  # a tool point: keep the file's rotation
            want[:3, :3] = fixed[:3, :3]
        if not trailing:
            if not _same(want, np.eye(4), L):
                raise InputError(f"the tip moves on the last link (the tool's parameters, or DH's a_n, α_n), but the "
                                 f"URDF has no fixed joint between the last moving joint and {chain.tip!r} to hold it",
                                 where)
        else:
            pre = np.eye(4)
            for j in trailing[:-1]:
                pre = pre @ _matrix(j)
            _set(elements[trailing[-1].name], np.linalg.solve(pre, want), _matrix(trailing[-1]), L)
    frame = frame_matrix(robot.base_xyz, robot.base_rpy)
    if tracker:
        if base:
            raise ValueError("calibrated_urdf: base=True folds the base frame into the chain; tracker=True writes "
                             "it as a frame of its own: not both")
        _add_frame(tree.getroot(), "tracker", chain.root, np.linalg.inv(frame), L, where)
    return _print(tree)


def _add_frame(top, name: str, parent: str, origin: np.ndarray, L: float, where: str) -> None:
    """A link `name` fixed to `parent` by joint `name`_joint at `origin`, appended to the robot
    element in the file's own indentation."""
    if top.find(f"link[@name='{name}']") is not None or top.find(f"joint[@name='{name}_joint']") is not None:
        raise InputError(f"the URDF already has a link {name!r} (or a joint {name + '_joint'!r}); the calibrated "
                         f"frame would need that name", where)
    link = top.makeelement("link", {"name": name})
    joint = top.makeelement("joint", {"name": f"{name}_joint", "type": "fixed"})
    for tag, attrs in (("parent", {"link": parent}), ("child", {"link": name}), ("origin", _origin_attrs(origin, L))):
        joint.append(joint.makeelement(tag, attrs))
    indent = top.text if top.text and top.text.strip() == "" else "\n  "
    for el in (link, joint):
        last = top[-1] if len(top) else None
        if last is not None:
            el.tail, last.tail = last.tail, indent
        else:
            top.text, el.tail = indent, "\n"
        top.append(el)


def _print(tree) -> str:
    """The document as text: declaration, the nodes around the root (comments) each on its
    own line, the root as it was parsed."""
    from lxml import etree

    info, root = tree.docinfo, tree.getroot()
    parts = [f'<?xml version="{info.xml_version or "1.0"}" encoding="{info.encoding or "UTF-8"}"?>']
    if info.doctype:
        parts.append(info.doctype)
    before = reversed(list(root.itersiblings(preceding=True)))
    parts += [etree.tostring(n, encoding="unicode", with_tail=False) for n in (*before, root, *root.itersiblings())]
    return "\n".join(parts) + "\n"


def _matrix(j) -> np.ndarray:
    return np.eye(4) if j.origin is None else np.asarray(j.origin, dtype=float)


def _same(A: np.ndarray, B: np.ndarray, L: float) -> bool:
    """Equal to rounding: rotations to 1e-13, translations to 1e-13·L (a few hundred ulps of
    the composition F⁻¹·(F·O) that an unchanged joint goes through)."""
    return bool(np.max(np.abs(A[:3, :3] - B[:3, :3])) <= 1e-13 and np.max(np.abs(A[:3, 3] - B[:3, 3])) <= 1e-13 * L)


def _set(el, new: np.ndarray, old: np.ndarray, L: float) -> None:
    """Set joint element `el`'s <origin> to `new` unless it equals `old` to rounding."""
    if _same(new, old, L):
        return
    origin = el.find("origin")
    if origin is None:
        origin = el.makeelement("origin", {})
        after = el.find("child")
        at = list(el).index(after) + 1 if after is not None else len(el)
        origin.tail = after.tail if after is not None else None
        el.insert(at, origin)
    for key, value in _origin_attrs(new, L).items():
        origin.set(key, value)


def _read_tree(path: str):
    """The lxml tree of `path` for editing: comments, processing instructions, namespaces and
    the formatting of everything not edited are kept."""
    from lxml import etree

    return etree.parse(path, etree.XMLParser(remove_blank_text=False, remove_comments=False, resolve_entities=False))


def write_calibrated_urdf(source, robot: Robot, output, tip: str | None = None, root: str | None = None, *,
                          tool: bool = False, base: bool = False, tracker: bool = False,
                          option: str = "--output-robot") -> None:
    """`calibrated_urdf` written atomically to `output` (InputErrors name `option`)."""
    write_text(calibrated_urdf(source, robot, tip, root, tool=tool, base=base, tracker=tracker, where=option),
               str(output), option)


__all__ = ["calibrated_urdf", "robot_urdf", "write_calibrated_urdf"]
