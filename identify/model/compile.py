"""Compiling a robot into parameter records, nominal values and elementary steps.

Each step is a rotation ('R') or translation ('P') along one local axis whose amount is one
parameter's value, plus gain·q for the step that carries a joint variable. The order of the
parameters is the notes' table order: all a, all d, all alpha, all theta, then beta, gains,
base and tool, then the joint compliances (the non-geometric family, last: its step is the
joint's own rotation, which `stiff` points from).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import FRAME_AXES, Family, Parameter, frame_parameter, link_parameter

X, Y, Z = 0, 1, 2


@dataclass(frozen=True)
class Step:
    """An elementary transform: rotation ('R') or translation ('P') along local `axis`.

    Its amount is values[param] (+ gain·q[joint] when it carries a joint variable, + the
    gravity deflection values[stiff]·τ(q) of a revolute joint: kinematics/fk.py).
    """

    kind: str
    axis: int
    param: int
    joint: int = -1
    gain: int = -1
    stiff: int = -1


@dataclass(frozen=True)
class Layout:
    parameters: tuple[Parameter, ...]
    values: np.ndarray
    steps: tuple[Step, ...]
    index: dict  # name -> position
    joint_param: tuple[int, ...]  # per joint: the parameter whose step carries q
    frame_slot: dict  # base/tool parameter name -> 0..5 (x, y, z, roll, pitch, yaw)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.parameters)


def compile_robot(robot) -> Layout:
    """Parameter records (table order), nominal values and the step sequence of `robot`."""
    dh = robot.convention == "dh"
    groups: dict[Family, list[tuple[Parameter, float]]] = {f: [] for f in (
        Family.A, Family.D, Family.ALPHA, Family.THETA, Family.BETA, Family.GAIN)}
    rec: list[dict[Family, Parameter]] = []
    for i, j in enumerate(robot.joints, start=1):
        r = i if dh else i - 1  # MDH/Hayati rows hold a_{i-1}, alpha_{i-1}, beta_{i-1}
        row = {Family.A: link_parameter(Family.A, r, i), Family.ALPHA: link_parameter(Family.ALPHA, r, i),
               Family.THETA: link_parameter(Family.THETA, i, i), Family.GAIN: link_parameter(Family.GAIN, i, i)}
        if j.beta is None:
            row[Family.D] = link_parameter(Family.D, i, i)
        else:
            row[Family.BETA] = link_parameter(Family.BETA, r, i)
        values = {Family.A: j.a, Family.D: j.d, Family.ALPHA: j.alpha, Family.THETA: j.theta,
                  Family.BETA: j.beta, Family.GAIN: j.gain}
        for fam, p in row.items():
            groups[fam].append((p, values[fam]))
        rec.append(row)
    pv = [pv for g in groups.values() for pv in g]
    pv += [(frame_parameter(Family.BASE, ax), v) for ax, v in zip(FRAME_AXES, (*robot.base_xyz, *robot.base_rpy))]
    tool_n = 3 if robot.tool_rpy is None else 6
    pv += [(frame_parameter(Family.TOOL, ax), v)
           for ax, v in zip(FRAME_AXES[:tool_n], (*robot.tool_xyz, *(robot.tool_rpy or ())))]
    compliance = {i: link_parameter(Family.COMPLIANCE, i, i) for i, j in enumerate(robot.joints, start=1)
                  if j.type == "R"}
    pv += [(p, robot.joints[i - 1].compliance) for i, p in compliance.items()]
    # The gravity deflection acts when the family is on or the robot gives a compliance; otherwise
    # the records exist (stable value vectors) but no step reads them.
    compliant = Family.COMPLIANCE in robot.families or any(j.compliance for j in robot.joints)
    params = tuple(p for p, _ in pv)
    values = np.array([v for _, v in pv], dtype=float)
    at = {p.name: k for k, p in enumerate(params)}
    frame_slot = {frame_parameter(fam, ax).name: k for fam in (Family.BASE, Family.TOOL)
                  for k, ax in enumerate(FRAME_AXES)}

    def P(name, axis, joint=-1, gain=-1):
        return Step("P", axis, at[name], joint, gain)

    def R(name, axis, joint=-1, gain=-1):
        return Step("R", axis, at[name], joint, gain)

    steps: list[Step] = [P("base_x", X), P("base_y", Y), P("base_z", Z),
                         R("base_yaw", Z), R("base_pitch", Y), R("base_roll", X)]  # Txyz·Rz·Ry·Rx
    joint_param = []
    for i, (j, row) in enumerate(zip(robot.joints, rec), start=1):
        q, g = i - 1, at[row[Family.GAIN].name]
        revolute = j.type == "R"
        rot = R(row[Family.THETA].name, Z, q if revolute else -1, g if revolute else -1)
        if revolute and compliant:
            rot = Step("R", Z, rot.param, rot.joint, rot.gain, at[compliance[i].name])
        a, al = row[Family.A].name, row[Family.ALPHA].name
        if Family.D in row:
            tz = P(row[Family.D].name, Z, -1 if revolute else q, -1 if revolute else g)
        elif not revolute:  # checked before tz is needed as the joint's step
            raise ValueError(f"joint {i}: a Hayati row must be revolute")
        joint_param.append(rot.param if revolute else tz.param)
        if dh:  # Paul: Rz(θ)·Tz(d)·Tx(a)·Rx(α)
            steps += [rot, tz, P(a, X), R(al, X)]
        elif Family.D in row:  # Craig: Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i)·Tz(d_i)
            steps += [R(al, X), P(a, X), rot, tz]
        else:  # Hayati row: Rx(α_{i-1})·Ry(β_{i-1})·Tx(a_{i-1})·Rz(θ_i), no d_i
            steps += [R(al, X), R(row[Family.BETA].name, Y), P(a, X), rot]
    steps += [P("tool_x", X), P("tool_y", Y), P("tool_z", Z)]
    if tool_n == 6:
        steps += [R("tool_yaw", Z), R("tool_pitch", Y), R("tool_roll", X)]
    return Layout(params, values, tuple(steps), at, tuple(joint_param), frame_slot)


__all__ = ["Layout", "Step", "compile_robot"]
