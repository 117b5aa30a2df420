"""Bounds on what a user may give, each with its reason. Beyond them a value is a unit mistake
or a typo, and products of such values would overflow quietly (1e308 m prints numpy warnings
and then nonsense); the readers and the option parsers refuse them, naming the field."""
from __future__ import annotations

MAX_LENGTH = 1e3  # m: no arm, fixture or rod is a kilometre across
MAX_ANGLE = 1e3  # rad (≈ 159 turns): covers any multi-turn joint limit or offset
MAX_GAIN = 1e3  # a transducer gain corrects a scale near 1; |k| ≤ 1e3 and k ≠ 0
MAX_JOINTS = 100  # rows of a robot: the analysis is O(p³) in its 4·n parameters
MAX_ROBOT_FILE_BYTES = 16 * 2 ** 20  # a robot file (YAML or URDF) is a few kB; 16 MiB is no robot file
MAX_YAML_NODES = 100_000  # values of a robot file, aliases expanded: 100 joints x 12 fields, configurations and
# defaults take a few thousand; an alias bomb expands 445 bytes into 10^9
MAX_FIELD_CHARS = 100_000  # one CSV field: a number has at most a few dozen characters
MAX_LINE_CHARS = 1_000_000  # one CSV line (read with this bound, so /dev/zero or a file without line ends
# cannot fill the memory): the widest valid row, MAX_COLUMNS numbers, is ~30 kB
MAX_COLUMNS = 1_000  # CSV columns: q1..q100, the labels and measures, and a log's own columns (time, ...)
MAX_POSES = 10_000_000  # rows of a poses or data file: the analysis streams, but the poses are held
MAX_POINTS = 100  # unknown points of one experiment (3 unknowns each)
MAX_COMPLIANCE = 1.0  # rad/m: a joint that turns 1 rad per metre of gravity lever is not a stiff arm

__all__ = ["MAX_ANGLE", "MAX_COLUMNS", "MAX_COMPLIANCE", "MAX_FIELD_CHARS", "MAX_GAIN", "MAX_JOINTS", "MAX_LENGTH",
           "MAX_LINE_CHARS", "MAX_POINTS", "MAX_POSES", "MAX_ROBOT_FILE_BYTES", "MAX_YAML_NODES"]
