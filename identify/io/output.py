"""Writing results: to stdout, or atomically to a file (never a partial file)."""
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
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
