"""Error types. `InputError` is the user's fault (exit 2); anything else is ours (exit 1)."""
from __future__ import annotations


class InputError(ValueError):
    """Bad user input. The message names the file, field, row or option at fault."""

    def __init__(self, message: str, where: str | None = None) -> None:
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)
