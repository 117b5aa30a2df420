"""Serial chains of any number of revolute joints for the size benchmarks (issue 16).

`chain(n)` writes nothing: it returns a `Robot` built from a robot-file mapping. The rows cycle
through the axis arrangements of a 6R arm (twists 0, -90, 0, -90, 90, -90 degrees, as the PUMA's)
with link lengths and offsets that differ from row to row, so the chain has parallel-axis groups,
a wrist-like triple and generic rows, like the arms the tool is meant for; the reach grows with n.
"""
from __future__ import annotations

from kinident.io.robot_file import robot_from_dict

TWISTS = (0, -90, 0, -90, 90, -90)
LENGTHS = (0.0, 0.0, 0.43, 0.12, 0.0, 0.0)
OFFSETS = (0.0, 0.0, 0.02, 0.43, 0.0, 0.0)


def chain_mapping(n: int) -> dict:
    joints = []
    for i in range(n):
        k = i % 6
        grow = 1.0 + 0.1 * (i // 6)  # later modules differ from the first
        a = LENGTHS[k] * grow + (0.05 if k in (0, 1) and i >= 6 else 0.0)
        joints.append({"type": "R", "alpha": TWISTS[k], "a": round(a, 4), "d": round(OFFSETS[k] * grow, 4),
                       "theta": 0, "limits": [-160, 160]})
    return {"name": f"chain{n}", "convention": "mdh", "units": {"length": "m", "angle": "deg"},
            "joints": joints, "defaults": {"point": [0.6, -0.4, 0.3]}}


def chain(n: int):
    return robot_from_dict(chain_mapping(n), f"chain{n}")
