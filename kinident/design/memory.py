"""How much memory a candidate set needs, and how much the machine has: a selection that
cannot fit is refused before it starts (exit 2 with the figures), never killed by the kernel.

The selection holds, per candidate, copies of its scaled Jacobian rows (the method's
Jacobian, the scaled and projected ones, the candidates' blocks, the whitened blocks of the
exchange) and its d×d information (packed and unpacked), with k rows per pose, p robot and m
method unknowns, d = p + m. `bytes_per_candidate` counts JACOBIAN_COPIES of the k·(p + m)
numbers and INFORMATION_COPIES of the d² ones. For puma560 that is 35 kB (pose) and 32 kB
(fixed-point); the peak resident memory measured for 2,000 and 16,000 candidates
(benchmarks/bench_select.py) grew by 11 to 28 kB and 4 to 9 kB per candidate, depending on the
run. On the safe side on purpose: too high an estimate refuses a set that would fit, too low a
one lets the kernel kill the run.
"""
from __future__ import annotations

import os
from pathlib import Path

from ..errors import InputError

JACOBIAN_COPIES = 12
INFORMATION_COPIES = 4
OTHER_NUMBERS = 400  # joint values, kinematic walk, indices: per candidate
HEADROOM = 0.9  # of the available memory: the interpreter and the other processes need the rest


def bytes_per_candidate(k: int, p: int, m: int) -> int:
    d = p + m
    return 8 * (JACOBIAN_COPIES * k * (p + m) + INFORMATION_COPIES * d * d + OTHER_NUMBERS)


def available_memory() -> int | None:
    """Bytes this process may still allocate: the kernel's MemAvailable, capped by a cgroup
    memory limit (containers); None where neither can be read."""
    avail = None
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                avail = int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    for limit, usage in (("/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory.current"),
                         ("/sys/fs/cgroup/memory/memory.limit_in_bytes", "/sys/fs/cgroup/memory/memory.usage_in_bytes")):
        try:
            text = Path(limit).read_text().strip()
            if text != "max" and int(text) < 2 ** 60:
                free = int(text) - int(Path(usage).read_text().strip())
                avail = free if avail is None else min(avail, free)
        except (OSError, ValueError):
            continue
    if avail is None and hasattr(os, "sysconf"):
        try:
            avail = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (OSError, ValueError):
            pass
    return avail


def _size(n: float) -> str:
    for unit in ("bytes", "kB", "MB", "GB", "TB"):
        if n < 1000 or unit == "TB":
            return f"{n:.3g} {unit}"
        n /= 1000
    return f"{n:.3g} TB"


def check_candidates_memory(n: int, k: int, p: int, m: int, where: str) -> int:
    """The estimated bytes for `n` candidates; an InputError naming `where` when that is more
    than HEADROOM of the memory available."""
    need = n * bytes_per_candidate(k, p, m)
    avail = available_memory()
    if avail is not None and need > HEADROOM * avail:
        most = int(HEADROOM * avail // bytes_per_candidate(k, p, m))
        raise InputError(f"{n:,} candidates need about {_size(need)} ({_size(bytes_per_candidate(k, p, m))} each), "
                         f"more than the {_size(avail)} this machine has available; at most about {most:,} fit", where)
    return need


__all__ = ["available_memory", "bytes_per_candidate", "check_candidates_memory"]
