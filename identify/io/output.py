"""Writing results: to stdout, or atomically to a file (never a partial file); text or bytes."""
from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

from ..errors import InputError


def check_output(output: str | None, option: str = "--output") -> Path | None:
    """The folder `output` will be written in; an InputError naming `option` if it is missing.
    Commands call it before long work, so that a typo fails at once."""
    if not output or output == "-":
        return None
    path = Path(output)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise InputError("folder does not exist", f"{option} {output}")
    return folder


def write_text(text: str, output: str | None, option: str = "--output") -> None:
    """Print `text`, or write it to `output` through a temporary file and an atomic rename."""
    folder = check_output(output, option)
    if folder is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    path = Path(output)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text if text.endswith("\n") else text + "\n")
        _usual_mode(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_bytes(data: bytes, output, option: str = "--output") -> None:
    """Write `data` to the file `output` through a temporary file and an atomic rename."""
    path = Path(output)
    folder = check_output(str(path), option)
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        _usual_mode(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _usual_mode(path: str) -> None:
    """The mode a plain open() would give (0666 less the umask), not mkstemp's private 0600."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)
