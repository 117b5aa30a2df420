"""Bounds on what a user may give, each with its reason. Beyond them a value is a unit mistake
or a typo, and products of such values would overflow quietly (1e308 m prints numpy warnings
and then nonsense); the readers and the option parsers refuse them, naming the field."""
from __future__ import annotations

MAX_LENGTH = 1e3  # m: no arm, fixture or rod is a kilometre across
MAX_ANGLE = 1e3  # rad (≈ 159 turns): covers any multi-turn joint limit or offset
MAX_GAIN = 1e3  # a transducer gain corrects a scale near 1; |k| ≤ 1e3 and k ≠ 0
MAX_JOINTS = 100  # rows of a robot: the analysis is O(p³) in its 4·n parameters
MAX_ROBOT_FILE_BYTES = 16 * 2 ** 20  # a robot file is a few kB; 16 MiB is no robot file
MAX_FIELD_CHARS = 100_000  # one CSV field: a number has at most a few dozen characters
MAX_POINTS = 100  # unknown points of one experiment (3 unknowns each)
MAX_COMPLIANCE = 1.0  # rad/m: a joint that turns 1 rad per metre of gravity lever is not a stiff arm

__all__ = ["MAX_ANGLE", "MAX_COMPLIANCE", "MAX_FIELD_CHARS", "MAX_GAIN", "MAX_JOINTS", "MAX_LENGTH", "MAX_POINTS",
           "MAX_ROBOT_FILE_BYTES"]
