"""Measured-data files: CSV with the joint readings q1..qn, the method's labels (group, rod)
and the measured values (x, y, z in metres; a unit quaternion qx, qy, qz, qw), SI units except
that joint angles may be in degrees (`angles="deg"`: real logs use degrees; a column `q1_deg`
says so itself). A column not named
here is skipped, and its name returned for the report to state: real logs carry timestamps and
the like, and a misspelt required column is still reported missing. Every problem is an
InputError naming the file and the row (header = row 1), before anything is computed or
written. A file with other column names or units is read through a DataSpec (data_map.py).
"""
from __future__ import annotations

from ..errors import InputError
from .bounds import MAX_POSES
from .data_map import ANGLE_UNITS, DataSpec, read_mapped
from .poses_file import poses_csv, read_poses


def read_data(path, n: int, labels: tuple[str, ...] = (), measured: tuple[str, ...] = (),
              optional: tuple[int, ...] = (), revolute: tuple[int, ...] = (), angles: str = "rad",
              allowed: tuple[str, ...] = (), max_rows: int = MAX_POSES):
    """(Q (N, n) in SI, {column: values}, [names of the columns skipped]) from a data file.
    `labels` and `measured` are the columns the method needs; `optional` joint indices (a
    passive hinge) may be absent;
    `revolute` lists the joint indices that `angles="deg"` converts; `allowed` columns are read
    when present. More than `max_rows` rows is an error, found at the first row beyond it.
    `path` may be a DataSpec: a file with its own column names and units (data_map.py), read
    into the same result."""
    if isinstance(path, DataSpec):
        return read_mapped(path, n, labels, measured, optional, revolute, angles, allowed, max_rows)
    if angles not in ANGLE_UNITS:
        raise InputError(f"expected rad or deg, got {angles!r}", "--angles")
    skipped: list[str] = []
    Q, cols = read_poses(str(path), n, tuple(labels) + tuple(measured), optional, allowed=tuple(allowed),
                         max_rows=max_rows, ignored=skipped, angles=angles, revolute=tuple(revolute))
    return Q, cols, skipped


def data_csv(columns: dict, degrees=()) -> str:
    """Data as CSV text (17 significant digits: reading it back gives the same floats);
    `degrees`: the joint columns written in degrees (`q1_deg`, read back exactly)."""
    return poses_csv(columns, degrees)


__all__ = ["ANGLE_UNITS", "data_csv", "read_data"]
