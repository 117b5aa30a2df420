"""Writing results without destroying what the user has.

- A regular file is written through a temporary file in its folder and an atomic rename, so a
  reader never sees a partial file; it is created with the user's umask (0644 under umask 022)
  and a replaced file keeps its mode (and, where we may, its owner).
- A symlink is written through: the file it points to is replaced, the link stays a link.
- A FIFO or a character device (/dev/null, /dev/stdout, a terminal) is opened and written to,
  never replaced by a regular file; block devices and sockets are refused.
- An output that names an input of the same run (robot file, poses file, candidates file) or
  another output of the run is refused, and so is a folder, a name that ends in a slash (it
  names a folder) and a folder that cannot be written: all this is checked by `check_output`
  before any long work starts. Files in a folder that does not exist yet (`--plots NEWDIR`) are
  staged beside it and the folder is made when they are committed, so that an error or a
  signal leaves no empty folder.
- Signals (`interrupt`): temporary files are made, recorded, renamed and removed with signals
  held, so that an interrupt leaves none behind and the last line can say what was written.
- Text is UTF-8 in files. On stdout it is encoded as the terminal or locale asks; where the
  marks ○ ● ◎ × cannot be encoded the whole text falls back to ASCII (`to_ascii`). Control
  characters are escaped on stdout, on stderr and on a terminal given as a file (`printable`).
"""
from __future__ import annotations

import errno
import os
import stat
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ..errors import InputError
from . import interrupt
from .text import MARKS, ascii_json, encodable, printable, to_ascii

UTF8 = "utf-8"


@dataclass(frozen=True)
class Target:
    """Where one output goes: `path` as the user gave it, `real` the file actually written
    (the symlink's target), `special` True for a FIFO or character device (written in place),
    `new_folder` True when `real`'s folder is made at the commit (`check_new_folder`)."""

    path: str
    option: str
    real: Path
    special: bool
    new_folder: bool = False


def _why(exc: OSError) -> str:
    return exc.strerror or str(exc)


def _cannot_write(exc: OSError) -> str:
    """'cannot write: no space left on device'."""
    why = _why(exc)
    return f"cannot write: {why[:1].lower()}{why[1:]}"


def names_folder(output: str) -> bool:
    """Does the name say it is a folder: a trailing slash, or '.' or '..' last?"""
    text = str(output)
    return text.endswith(("/", os.sep)) or os.path.basename(text) in (".", "..")


def _conflict(real: Path, exists: bool, where: str, inputs, others) -> None:
    """Refuse `real` when it is an input of the run or another of its outputs (a link to one too)."""
    for kind, pairs in (("an input", inputs), ("another output", others)):
        for opt, other in pairs:
            if other is None or other == "-":
                continue
            other = Path(other)
            if os.path.realpath(other) == str(real) or (exists and other.exists() and same_file(real, other)):
                raise InputError(f"is {kind} of this run ({opt} {other}); choose another file", where)


def _probe(folder: Path, name: str, where: str) -> None:
    """The only sure test that the folder takes a new file (permissions, read-only mounts,
    /proc): create and remove a temporary file there, signals held so none is left."""
    try:
        with interrupt.held():
            fd, probe = tempfile.mkstemp(dir=folder, prefix=f".{name}.", suffix=".probe")
            os.close(fd)
            os.unlink(probe)
    except OSError as exc:
        raise InputError(f"cannot write in folder {folder} ({_why(exc)})", where) from None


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
    if names_folder(output):
        raise InputError("ends in a slash (or '.'), which names a folder; give a file name", where)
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
        _conflict(real, st is not None, where, inputs, others)
    if special:  # opened by the name given: a FIFO, a device, /dev/stdout
        if not os.access(path, os.W_OK):
            raise InputError("cannot write (permission denied)", where)
        return Target(str(output), option, path, True)
    folder = real.parent
    if not folder.is_dir():
        raise InputError("folder does not exist", where)
    if st is not None and not os.access(real, os.W_OK):
        raise InputError("the file exists and is read-only", where)
    _probe(folder, real.name, where)
    return Target(str(output), option, real, False)


def check_new_folder(folder: str, names, option: str, inputs=(), others=()) -> list[Target]:
    """The targets of files `names` in `folder` (`--plots DIR`), checked as `check_output`
    checks one output. A folder that does not exist is made only when they are committed: its
    parent must be a folder that takes a new file, and the folder must not be named as an
    input or another output."""
    where = f"{option} {folder}"
    if not str(folder).strip():
        raise InputError("empty folder name", option)
    path = Path(folder)
    if path.exists() or path.is_symlink():
        if not path.is_dir():
            raise InputError("not a folder", where)
        return [check_output(str(path / name), option, inputs, others) for name in names]
    real = Path(os.path.realpath(path))
    _conflict(real, False, where, inputs, others)
    if not real.parent.is_dir():
        raise InputError("its parent folder does not exist", where)
    _probe(real.parent, real.name, where)
    return [Target(str(path / name), option, real / name, False, True) for name in names]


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
        """Stage `text` (or bytes: a PNG) for `target` (beside its folder if that is made at
        the commit: the same file system, so the rename stays atomic)."""
        if target.special:
            self._special.append((text, target))
            return
        folder = target.real.parent.parent if target.new_folder else target.real.parent
        try:
            with interrupt.held():  # a temporary file is recorded as soon as it exists
                fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{target.real.name}.", suffix=".tmp")
                self._temps.append((tmp, target))
        except OSError as exc:
            raise InputError(f"cannot write in folder {folder} ({_why(exc)})", f"{target.option} {target.path}") from None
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
            raise InputError(_cannot_write(exc), f"{target.option} {target.path}") from None

    def discard(self) -> None:
        with interrupt.held():  # a second signal must not leave half of them
            for tmp, _ in self._temps:
                try:
                    os.unlink(tmp)
                except OSError:
                    pass
            self._temps.clear()

    def commit(self) -> None:
        """Special files first (they are the ones that fail: /dev/full; not held, since a FIFO
        without a reader blocks), then the folders to make and the renames, signals held:
        every file is replaced, or none."""
        interrupt.check()
        for text, target in self._special:
            _write_special(text, target)
        made: list[Path] = []
        with interrupt.held():
            try:
                for tmp, target in self._temps:
                    if target.new_folder and not target.real.parent.is_dir():
                        target.real.parent.mkdir()
                        made.append(target.real.parent)
                    os.replace(tmp, target.real)
                    interrupt.wrote(target.path)
            except OSError as exc:
                self.discard()
                for folder in made:
                    try:
                        os.rmdir(folder)  # empty unless this commit put files there (then they stay)
                    except OSError:
                        pass
                raise InputError(_cannot_write(exc), f"{target.option} {target.path}") from None
            self._temps.clear()

    def __enter__(self) -> "Staged":
        return self

    def __exit__(self, kind, *rest) -> None:
        if kind is not None:
            self.discard()


FIFO_POLL = 0.05  # s between two tries to open a FIFO that has no reader yet


def _open_special(path: Path):
    """The file descriptor of a FIFO or a device, opened for writing. A FIFO without a reader
    is tried every FIFO_POLL seconds rather than waited for in open(2): a signal that comes
    just before a blocking open would not interrupt it, and the run could not end."""
    if not stat.S_ISFIFO(os.stat(path).st_mode):
        return os.open(path, os.O_WRONLY)
    while True:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
        except OSError as exc:
            if exc.errno != errno.ENXIO:  # ENXIO: no reader yet
                raise
            time.sleep(FIFO_POLL)
            continue
        os.set_blocking(fd, True)
        return fd


def _write_special(text: str | bytes, target: Target) -> None:
    """Write to a FIFO or a device in place; recorded once open (a FIFO waits for a reader)."""
    try:
        fd = _open_special(target.real)
        with (os.fdopen(fd, "wb") if isinstance(text, bytes) else
              os.fdopen(fd, "w", encoding=UTF8, newline="")) as fh:
            record = interrupt.wrote(target.path, complete=False)
            if not isinstance(text, bytes) and fh.isatty():  # a terminal given by name: /dev/tty
                text = printable(text)
            fh.write(text)
    except OSError as exc:
        if exc.errno == errno.EPIPE:
            raise BrokenPipeError(exc.errno, exc.strerror) from None
        raise InputError(_cannot_write(exc), f"{target.option} {target.path}") from None
    record[1] = True


def stdout_text(text: str, ascii: bool = False, json: bool = False, stream=None) -> str:
    """`text` as it can be shown on `stream` (default stdout), its control characters escaped
    (`printable`): ASCII when asked, or when the stream cannot encode the marks ○ ● ◎ ×;
    otherwise only the characters the stream cannot encode are spelled in ASCII."""
    stream = sys.stdout if stream is None else stream
    text = printable(text)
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
    if shown and sys.stdout is not None:  # None: stdout was closed before we started
        record = interrupt.wrote("stdout", complete=False)
        try:
            for text in shown:
                sys.stdout.write(text)
                sys.stdout.flush()
        except OSError as exc:
            if exc.errno in (errno.EPIPE, errno.EBADF):  # a reader that went away: quiet, as the CLI says
                raise
            raise StdoutError(_cannot_write(exc), "stdout") from None
        record[1] = True


class StdoutError(InputError):
    """stdout cannot take the report (a full disk): what is buffered for it can never be written."""


def write_text(text: str, output: str | None, option: str = "--output", ascii: bool = False,
               json: bool = False) -> None:
    """Print `text`, or write it to `output` (checked as `check_output` checks it)."""
    emit([(text, check_output(output, option), json)], ascii)


def write_bytes(data: bytes, output, option: str = "--output") -> None:
    """Write `data` (a PNG) to the file `output`, as `write_text` writes text."""
    with Staged() as staged:
        staged.add(data, check_output(str(output), option))
        staged.commit()


__all__ = ["Staged", "StdoutError", "Target", "check_new_folder", "check_output", "emit", "names_folder", "same_file",
           "stdout_text", "write_bytes", "write_text"]
