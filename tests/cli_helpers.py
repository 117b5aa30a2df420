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
