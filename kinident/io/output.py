"""Writing results without destroying what the user has.

- A regular file is written through a temporary file in its folder and an atomic rename, so a
  reader never sees a partial file; it is created with the user's umask (0644 under umask 022)
  and a replaced file keeps its mode (and, where we may, its owner).
- A symlink is written through: the file it points to is replaced, the link stays a link.
- A FIFO or a character device (/dev/null, /dev/stdout, a terminal) is opened and written to,
  never replaced by a regular file; block devices and sockets are refused.
- An output that names an input of the same run (robot file, poses file, candidates file) or
  another output of the run is refused, and so is a folder that cannot be written: all this is
  checked by `check_output` before any long work starts.
- Text is UTF-8 in files. On stdout it is encoded as the terminal or locale asks; where the
  marks ○ ● ◎ × cannot be encoded the whole text falls back to ASCII (`to_ascii`).
"""
from __future__ import annotations

import errno
import os
import signal
import stat
import sys
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from .text import MARKS, ascii_json, encodable, to_ascii

UTF8 = "utf-8"


@dataclass(frozen=True)
class Target:
    """Where one output goes: `path` as the user gave it, `real` the file actually written
    (the symlink's target), `special` True for a FIFO or character device (written in place)."""

    path: str
    option: str
    real: Path
    special: bool


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc)


def same_file(a, b) -> bool:
    """Do the paths name one file (hard links and symlinks included; by real path if either
    cannot be statted)?"""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return os.path.realpath(a) == os.path.realpath(b)


def check_output(output: str | None, option: str = "--output", inputs=(), others=()) -> Target | None:
    """Validate an output before the work starts. None (or "-") is stdout.

    `inputs`: (option, path) pairs the run reads; `others`: (option, path) pairs of its other
    outputs. Refused with an InputError naming `option`: an empty name, a folder, a block
    device or socket, an input of the run, another output of the run, a folder that does not
    exist or cannot be written (probed by creating and removing a temporary file there), an
    existing file that cannot be written.
    """
    if output is None or output == "-":
        return None
    where = f"{option} {output}"
    if not str(output).strip():
        raise InputError("empty file name", option)
    path = Path(output)
    real = Path(os.path.realpath(path))  # through symlinks: the file that would change
    try:
        st = os.stat(path)  # follows links, /dev/stdout's to a pipe too (its realpath does not exist)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"cannot use ({_why(exc)})", where) from None
    special = False
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise InputError("is a folder; give a file name", where)
        if stat.S_ISBLK(st.st_mode) or stat.S_ISSOCK(st.st_mode):
            raise InputError("is a block device or a socket; refusing to write a report there", where)
        special = stat.S_ISFIFO(st.st_mode) or stat.S_ISCHR(st.st_mode)
    if not special:
        for kind, pairs in (("an input", inputs), ("another output", others)):
            for opt, other in pairs:
                if other is None or other == "-":
                    continue
                other = Path(other)
                if os.path.realpath(other) == str(real) or (st is not None and other.exists() and same_file(real, other)):
                    raise InputError(f"is {kind} of this run ({opt} {other}); choose another file", where)
    if special:  # opened by the name given: a FIFO, a device, /dev/stdout
        if not os.access(path, os.W_OK):
            raise InputError("cannot write (permission denied)", where)
        return Target(str(output), option, path, True)
    folder = real.parent
    if not folder.is_dir():
        raise InputError("folder does not exist", where)
    if st is not None and not os.access(real, os.W_OK):
        raise InputError("the file exists and is read-only", where)
    try:  # the only sure test that the folder takes a new file (permissions, read-only mounts, /proc)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=f".{real.name}.", suffix=".probe")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"cannot write in folder {folder} ({_why(exc)})", where) from None
    return Target(str(output), option, real, False)


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


class Staged:
    """Outputs staged as temporary files and committed together, so that an interrupt or an
    error before the commit leaves every output as it was."""

    def __init__(self) -> None:
        self._temps: list[tuple[str, Target]] = []
        self._special: list[tuple[str, Target]] = []

    def add(self, text: str | bytes, target: Target) -> None:
        """Stage `text` (or bytes: a PNG) for `target`."""
        if target.special:
            self._special.append((text, target))
            return
        folder = target.real.parent
        try:
            fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{target.real.name}.", suffix=".tmp")
        except OSError as exc:
            raise InputError(f"cannot write in folder {folder} ({_why(exc)})", f"{target.option} {target.path}") from None
        self._temps.append((tmp, target))
        try:
            with (os.fdopen(fd, "wb") if isinstance(text, bytes) else
                  os.fdopen(fd, "w", encoding=UTF8, newline="")) as fh:
                fh.write(text)
                fh.flush()
                os.fsync(fh.fileno())
            try:
                old = os.stat(target.real)
                os.chmod(tmp, stat.S_IMODE(old.st_mode))
                if (old.st_uid, old.st_gid) != (os.getuid(), os.getgid()):
                    try:
                        os.chown(tmp, old.st_uid, old.st_gid)
                    except OSError:
                        pass  # not ours to give away: the new file stays the writer's
            except FileNotFoundError:
                os.chmod(tmp, 0o666 & ~_umask())
        except OSError as exc:
            self.discard()
            raise InputError(f"cannot write ({_why(exc)})", f"{target.option} {target.path}") from None

    def discard(self) -> None:
        for tmp, _ in self._temps:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        self._temps.clear()

    def commit(self) -> None:
        """Special files first (they are the ones that fail: /dev/full), then the renames."""
        for text, target in self._special:
            _write_special(text, target)
        with deferred_interrupt():
            try:
                for tmp, target in self._temps:
                    os.replace(tmp, target.real)
            except OSError as exc:
                self.discard()
                raise InputError(f"cannot write ({_why(exc)})", f"{target.option} {target.path}") from None
            self._temps.clear()

    def __enter__(self) -> "Staged":
        return self

    def __exit__(self, kind, *rest) -> None:
        if kind is not None:
            self.discard()


def _write_special(text: str | bytes, target: Target) -> None:
    try:
        with (open(target.real, "wb") if isinstance(text, bytes) else
              open(target.real, "w", encoding=UTF8, newline="")) as fh:
            fh.write(text)
    except OSError as exc:
        if exc.errno == errno.EPIPE:
            raise BrokenPipeError(exc.errno, exc.strerror) from None
        raise InputError(f"cannot write ({_why(exc)})", f"{target.option} {target.path}") from None


@contextmanager
def deferred_interrupt():
    """Hold a Ctrl-C until the block is done (the renames of a commit), then raise it."""
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        yield
        return
    caught = []
    try:
        previous = signal.signal(signal.SIGINT, lambda *a: caught.append(a))
    except ValueError:  # not the main thread: signals go elsewhere
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if caught:
            raise KeyboardInterrupt


def stdout_text(text: str, ascii: bool = False, json: bool = False, stream=None) -> str:
    """`text` as it can be shown on `stream` (default stdout): ASCII when asked, or when the
    stream cannot encode the marks ○ ● ◎ ×; otherwise only the characters the stream cannot
    encode are spelled in ASCII."""
    stream = sys.stdout if stream is None else stream
    encoding = getattr(stream, "encoding", None) or UTF8
    if ascii or not encodable(MARKS, encoding):
        return ascii_json(text) if json else to_ascii(text)
    if encodable(text, encoding):
        return text
    return ascii_json(text) if json else to_ascii(text, keep=encoding)


def emit(outputs, ascii: bool = False) -> None:
    """Write every (text, target, json) of a run: files staged and committed together, then
    stdout (target None). `ascii` spells files and stdout in ASCII (`--ascii`). Bytes (a PNG)
    go to their file as they are."""
    with Staged() as staged:
        shown = []
        for text, target, is_json in outputs:
            if isinstance(text, bytes):
                staged.add(text, target)
                continue
            text = text if text.endswith("\n") else text + "\n"
            if target is None:
                shown.append(stdout_text(text, ascii, is_json))
            else:
                staged.add((ascii_json(text) if is_json else to_ascii(text)) if ascii else text, target)
        staged.commit()
    for text in shown:
        if sys.stdout is None:  # stdout was closed before we started: nothing to show
            return
        sys.stdout.write(text)
        sys.stdout.flush()


def write_text(text: str, output: str | None, option: str = "--output", ascii: bool = False,
               json: bool = False) -> None:
    """Print `text`, or write it to `output` (checked as `check_output` checks it)."""
    emit([(text, check_output(output, option), json)], ascii)


def write_bytes(data: bytes, output, option: str = "--output") -> None:
    """Write `data` (a PNG) to the file `output`, as `write_text` writes text."""
    with Staged() as staged:
        staged.add(data, check_output(str(output), option))
        staged.commit()


__all__ = ["Staged", "Target", "check_output", "deferred_interrupt", "emit", "same_file", "stdout_text",
           "write_bytes", "write_text"]
