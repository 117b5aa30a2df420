"""The robot model: joints in DH, modified DH (Craig), Hayati or URDF-placement form, plus base
and tool.

Everything here is SI (metres, radians). A robot is compiled (`compile.py`) into a flat
sequence of elementary transforms ("steps"), each a rotation or translation about one local
axis and each owning one parameter record; kinematics and Jacobians walk that sequence, so
every convention and every parameter family is handled by the same code.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Literal, get_args

import numpy as np

from .compile import Layout, Step, compile_robot
from .parameters import OPTIONAL_FAMILIES, PLACEMENT_FAMILIES, Family, Parameter

CONVENTIONS = ("dh", "mdh", "hayati", "urdf")
JointType = Literal["R", "P"]  # revolute, prismatic
JOINT_TYPES = get_args(JointType)


@dataclass(frozen=True)
class Joint:
    """One link/joint row. For MDH/Hayati `a`, `alpha` (and `beta`) are a_{i-1}, alpha_{i-1}.

    `beta` is not None only for a Hayati row, which then has no `d` parameter.
    `passive` marks an unsensed joint (a hinge closing a loop): its angle is computed.

    Convention "urdf" (a URDF joint's placement): the joint frame sits at `x, y, z` in the
    previous link's frame, turned by the constant `frame_rpy` (the URDF origin's rpy, R =
    Rz(yaw)·Ry(pitch)·Rx(roll)) and then by the parameters `roll, pitch, yaw` about its own
    axes (Rz(yaw)·Ry(pitch)·Rx(roll), 0 as read: the rotation a calibration corrects, free of
    the gimbal lock a URDF origin with pitch ±90° would put into its own rpy); it turns (R) or
    slides (P) along the unit vector `axis` of that frame by q + `theta` (or q + `d`); `a`,
    `alpha` stay 0.

    Names and ratings for a URDF written from the robot, none of them kinematics (so not compared):
    `name` is the joint's name (the URDF joint's, or a robot file's), `link` its child link's,
    `effort` (N·m or N) and `velocity` (rad/s or m/s) its ratings; empty or None: not given.
    """

    type: JointType = "R"
    a: float = 0.0
    d: float = 0.0
    alpha: float = 0.0
    theta: float = 0.0
    beta: float | None = None
    limits: tuple[float, float] | None = None
    passive: bool = False
    gain: float = 1.0  # joint transducer gain k_i: θ_i = k_i·q_i + offset (a parameter when on)
    compliance: float = 0.0  # c_i, rad per metre of gravity lever: the joint's deflection (kinematics/fk.py)
    x: float = 0.0  # the placement of convention "urdf" (see above)
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0
    frame_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    name: str = ""
    link: str = field(default="", compare=False)
    effort: float | None = field(default=None, compare=False)
    velocity: float | None = field(default=None, compare=False)

    def labels(self) -> dict:
        """The joint's names and ratings (`name`, `link`, `effort`, `velocity`), for a conversion
        that builds a new row of the same joint."""
        return {"name": self.name, "link": self.link, "effort": self.effort, "velocity": self.velocity}

    def __post_init__(self) -> None:
        if self.type not in JOINT_TYPES:
            raise ValueError(f"joint type must be one of {', '.join(JOINT_TYPES)}, got {self.type!r}")

    @property
    def placement(self) -> tuple[float, ...]:
        """(x, y, z, roll, pitch, yaw) of a "urdf" joint: its placement parameters."""
        return (self.x, self.y, self.z, self.roll, self.pitch, self.yaw)


@dataclass(frozen=True)
class Robot:
    """A serial robot. `families` switches on parameter families beyond the link parameters:
    any of Family.GAIN (θ = k·q + offset), Family.BASE (6) and Family.TOOL (3 for a point, 6
    for a frame) and Family.COMPLIANCE (joint compliance under gravity, c_i per revolute joint).
    `units` remembers the file's units ({"length": "mm", "angle": "deg"}), so that a robot
    written back (kinident.io.robot_writer) keeps them. `urdf_names` names the frames of a URDF
    written from the robot (io/urdf_out.py): "base" (the link at the base frame, default
    base_link), "tool" (default tool0) and, optionally, "root", a link above "base" turned by
    "root_rpy" (rad) from it, as ur_description's REP-103 base_link is from UR's base frame."""

    name: str
    convention: str
    joints: tuple[Joint, ...]
    base_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    base_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tool_rpy: tuple[float, float, float] | None = None  # None: the tool is a point
    families: frozenset = frozenset()
    closed: bool = False  # the tool frame closes a loop on the base frame (e.g. a four-bar)
    source: str = ""
    configurations: dict = field(default_factory=dict, compare=False, hash=False)
    defaults: dict = field(default_factory=dict, compare=False, hash=False)  # method option defaults
    units: dict = field(default_factory=dict, compare=False, hash=False)  # the file's units (writing back)
    urdf_names: dict = field(default_factory=dict, compare=False, hash=False)  # URDF frame names (writing)

    def __post_init__(self) -> None:
        if self.convention not in CONVENTIONS:
            raise ValueError(f"unknown convention {self.convention!r}")
        if self.convention != "hayati" and any(j.beta is not None for j in self.joints):
            raise ValueError(f"{self.name}: beta is only allowed in a hayati robot")
        if self.convention == "urdf":
            if any(j.a != 0.0 or j.alpha != 0.0 or j.beta is not None for j in self.joints):
                raise ValueError(f"{self.name}: a urdf robot places its joints by x, y, z, roll, pitch, yaw")
            if any(abs(math.hypot(*j.axis) - 1.0) > 1e-12 for j in self.joints):
                raise ValueError(f"{self.name}: joint axes must be unit vectors")
        elif any(any(j.placement) or any(j.frame_rpy) or j.axis != (0.0, 0.0, 1.0) for j in self.joints):
            raise ValueError(f"{self.name}: placements and axes are only allowed in a urdf robot")
        bad = set(self.families) - set(OPTIONAL_FAMILIES)
        if bad:
            raise ValueError(f"not an optional parameter family: {sorted(f.value for f in bad)}")

    # -- sizes and parameters ------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints (passive ones included)."""
        return len(self.joints)

    @cached_property
    def passive_joints(self) -> tuple[int, ...]:
        """Indices of the joints no encoder reads (a door's hinge): absent from poses files."""
        return tuple(i for i, j in enumerate(self.joints) if j.passive)

    @cached_property
    def revolute_joints(self) -> tuple[int, ...]:
        """Indices of the revolute joints: the angle columns of poses files (q1_deg: degrees)."""
        return tuple(i for i, j in enumerate(self.joints) if j.type == "R")

    @cached_property
    def _layout(self) -> Layout:
        return compile_robot(self)

    @property
    def parameters(self) -> tuple[Parameter, ...]:
        """Every parameter the model has, active or not, in table order."""
        return self._layout.parameters

    @property
    def all_parameter_names(self) -> tuple[str, ...]:
        return self._layout.names

    @property
    def values(self) -> np.ndarray:
        """Nominal values of `parameters` (SI), a fresh copy."""
        return self._layout.values.copy()

    @property
    def steps(self) -> tuple[Step, ...]:
        return self._layout.steps

    @cached_property
    def active_parameters(self) -> tuple[Parameter, ...]:
        """The parameters of the link families plus the switched-on families, in the reference tables'
        order (docs/reference-tables.md): a, d, alpha, theta, beta (or a "urdf" robot's placements and offsets),
        gains, base, tool."""
        on = {Family.A, Family.D, Family.ALPHA, Family.THETA, Family.BETA, *PLACEMENT_FAMILIES} | set(self.families)
        return tuple(p for p in self.parameters if p.family in on)

    @cached_property
    def parameter_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.active_parameters)

    @cached_property
    def parameter_index(self) -> np.ndarray:
        """Positions of `parameter_names` inside `all_parameter_names`."""
        return np.array([self._layout.index[nm] for nm in self.parameter_names], dtype=int)

    def index(self, name: str) -> int:
        """Position of parameter `name` in `all_parameter_names`."""
        return self._layout.index[name]

    def parameter(self, name: str) -> Parameter:
        return self._layout.parameters[self._layout.index[name]]

    def nominal(self) -> dict[str, float]:
        return dict(zip(self.all_parameter_names, self._layout.values.tolist()))

    def joint_variable(self, i: int) -> Parameter:
        """The parameter whose step carries joint variable q_{i+1} (0-based i): θ offset of a
        revolute joint, d of a prismatic one. Its Jacobian column is the joint's."""
        return self.parameters[self._layout.joint_param[i]]

    @property
    def limits(self) -> np.ndarray:
        """(n, 2) joint limits in SI; ±π (revolute) or ±reach (prismatic) where none given."""
        out = np.empty((self.n, 2))
        for i, j in enumerate(self.joints):
            if j.limits is not None:
                out[i] = j.limits
            elif j.type == "R":
                out[i] = (-np.pi, np.pi)
            else:
                out[i] = (-self.reach, self.reach)
        return out

    @cached_property
    def reach(self) -> float:
        """Characteristic length L: the sum of |a|, |d| and placement distances over rows, and
        the tool's (an upper bound on the distance from the first axis to the tip). Used to
        scale angles against lengths."""
        total = sum(abs(j.a) + abs(j.d) + math.hypot(j.x, j.y, j.z) for j in self.joints)
        total += float(np.linalg.norm(self.tool_xyz))
        return total if total > 0 else 1.0

    # -- derived robots --------------------------------------------------------------------
    def with_families(self, *families: Family) -> "Robot":
        """A copy with these optional families switched on (in addition to those already on)."""
        return replace(self, families=self.families | frozenset(families))

    def with_values(self, values: dict[str, float]) -> "Robot":
        """A copy with some parameters changed (by name, SI)."""
        unknown = sorted(set(values) - set(self.all_parameter_names))
        if unknown:
            raise ValueError(f"unknown parameter(s) {unknown}")
        joints = list(self.joints)
        frames = {Family.BASE: [*self.base_xyz, *self.base_rpy],
                  Family.TOOL: [*self.tool_xyz, *(self.tool_rpy or (0.0, 0.0, 0.0))]}
        for name, value in values.items():
            p = self.parameter(name)
            if p.family in frames:
                frames[p.family][self._layout.frame_slot[name]] = float(value)
            else:
                joints[p.joint - 1] = replace(joints[p.joint - 1], **{p.family.value: float(value)})
        b, t = frames[Family.BASE], frames[Family.TOOL]
        return replace(self, joints=tuple(joints), base_xyz=tuple(b[:3]), base_rpy=tuple(b[3:]),
                       tool_xyz=tuple(t[:3]), tool_rpy=None if self.tool_rpy is None else tuple(t[3:]))


__all__ = ["CONVENTIONS", "JOINT_TYPES", "Joint", "JointType", "Robot", "Step"]
