"""A calibrated (or true) robot as a file, for `calibrate --output-robot` and `simulate --truth`.

Three forms: a robot YAML file (the input's schema and units, base and tool as fitted); a new URDF
for a robot file; the input URDF with corrected joint origins. A URDF describes the robot, not
the measurement: a fitted base frame (a tracker's) and a fitted tool (a marker) stay out of it,
unless `frames` asks for them (`calibrate --marker`; always for `simulate --truth`). They are
then fixed frames: a link `tracker` at the base frame, fixed to the base link, and the measured
point at the tip (the input URDF's tip link, whose fixed joint is set) or at a link `marker`
fixed to the tool link (a new URDF). The FK from `tracker` to the measured point is then what
the method's model predicts for the instrument, rod included.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..io import calibrated_urdf, check_robot_output, is_urdf, robot_urdf, robot_yaml
from ..kinematics import fk
from ..model import Family, Robot
from ..model.rotations import frame_matrix, rpy_from_rotation


def check_robot_target(source: str, path: str | None, option: str, frames: bool = False) -> None:
    """Before any work: the output's format must suit the input (a URDF comes back as a URDF),
    and the measurement frames need a URDF."""
    if path is None:
        if frames:
            raise InputError("writes the fitted frames into the calibrated URDF: give --output-robot ROBOT.urdf",
                             "--marker")
        return
    if is_urdf(source) and not is_urdf(path):
        raise InputError("a URDF robot is written back as a URDF (.urdf)", f"{option} {path}")
    if not is_urdf(path):
        check_robot_output(path, option)
        if frames:
            raise InputError("a robot YAML file always holds the fitted base and tool (base:, tool:); the "
                             "measurement frames are for a URDF (.urdf)", "--marker")


def robot_text(exp, values: np.ndarray, source: str, path: str, *, tip: str | None = None, root: str | None = None,
               frames: bool = False, comment: str = "", option: str = "--output-robot") -> str:
    """The robot of experiment `exp` at model values `values` as the text of file `path`
    (module docstring). `source` is the ROBOT argument (a URDF is written back into itself)."""
    user = exp.method.user_robot(exp, values)
    if is_urdf(source):
        if frames:
            user = replace(user, **_tool_fields(_marker(exp, values, replace(user, tool_xyz=(0.0, 0.0, 0.0),
                                                                             tool_rpy=None)), exp.model))
        return calibrated_urdf(source, user, tip, root, tool=frames, tracker=frames, where=option)
    if is_urdf(path):
        robot = _description(exp, user)
        if not frames:
            return robot_urdf(robot, option)
        return robot_urdf(robot, option, tracker=frame_matrix(user.base_xyz, user.base_rpy),
                          marker=_marker(exp, values, robot))
    return robot_yaml(user, comment=comment)


def _description(exp, user: Robot) -> Robot:
    """The user's robot with the measurement frames the calibration fitted (a free base or tool)
    back at the robot file's: the robot, not the instrument."""
    own = exp.robot
    kw = {}
    if Family.BASE in exp.model.families:
        kw.update(base_xyz=own.base_xyz, base_rpy=own.base_rpy)
    if Family.TOOL in exp.model.families:
        kw.update(tool_xyz=own.tool_xyz, tool_rpy=own.tool_rpy)
    return replace(user, **kw)


def _chain(robot: Robot, q: np.ndarray) -> np.ndarray:
    """FK without the base frame: the tool frame in the base link's coordinates."""
    return np.linalg.solve(frame_matrix(robot.base_xyz, robot.base_rpy), fk(robot, q[None])[0])


def _marker(exp, values: np.ndarray, robot: Robot) -> np.ndarray:
    """The measured frame (the method model's tool, rod included) in the frame of `robot`'s tool
    (4×4): the same at every joint value, since the two differ only past the last joint."""
    model = exp.model.with_values(dict(zip(exp.model.all_parameter_names, values)))
    if model.n != robot.n:
        raise InputError(f"the {exp.method.name} method's model is not a serial arm with a marker", "--marker")
    q = np.zeros(robot.n)
    return np.linalg.solve(_chain(robot, q), _chain(model, q))


def _tool_fields(M: np.ndarray, model: Robot) -> dict:
    """A 4×4 as a robot's tool: a point (the rotation left to the file) when the model's is one."""
    rpy = None if model.tool_rpy is None else rpy_from_rotation(M[:3, :3])
    return {"tool_xyz": tuple(float(v) + 0.0 for v in M[:3, 3]), "tool_rpy": rpy}


__all__ = ["check_robot_target", "robot_text"]
