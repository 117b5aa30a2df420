"""Helpers shared by the CLI tests: run `identify ARGV` in-process, read Markdown tables back."""
from __future__ import annotations

from kinident.cli import main


def run(argv, capsys):
    """(exit code, stdout, stderr) of `identify ARGV`, argparse's SystemExit included."""
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def markdown_rows(md: str) -> dict[str, list[str]]:
    """The table rows of a Markdown text by their first cell, each row's cells stripped
    (the cells are padded, so rows are compared by content, not as strings)."""
    rows = {}
    for line in md.splitlines():
        if line.startswith("|") and not set(line) <= set("|-: "):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows[cells[0]] = cells[1:]
    return rows


def snapshot(folder) -> dict:
    """Everything under `folder`: each file's bytes, each link's target, each folder; equal
    snapshots before and after a run mean nothing written, the inputs unchanged, no temporary
    file and no new folder left."""
    import os
    from pathlib import Path

    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = Path(root) / name
            rel = str(p.relative_to(folder))
            if p.is_symlink():
                out[rel] = ("link", os.readlink(p))
            elif p.is_dir():
                out[rel] = ("folder",)
            elif p.is_file():
                out[rel] = ("file", p.read_bytes())
            else:
                out[rel] = ("special",)
    return out


def one_error_line(err: str, *needles: str) -> str:
    """The one stderr line of a refused run: an error, no traceback, no internal error, no raw
    control character (the terminal is not an input channel), with each needle in it."""
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1, err
    line = lines[0]
    assert "error:" in line and "internal error" not in line and "Traceback" not in err, err
    assert not any(ord(c) < 32 or 0x7f <= ord(c) <= 0x9f for c in line), repr(line)
    for n in needles:
        assert n in line, line
    return line


def refused(argv, folder, capsys, *needles) -> str:
    """Run `identify ARGV` in `folder` (the current directory) and check the bad case: exit 2,
    one stderr line naming the needles, nothing on stdout, the folder exactly as before."""
    before = snapshot(folder)
    code, out, err = run(argv, capsys)
    assert code == 2, err
    line = one_error_line(err, *needles)
    assert out == ""
    assert snapshot(folder) == before
    return line
