"""The one exception type of the package: a problem with an input file.

Every message names the file and, when it is known, the line (1-based), in
the form ``path:line: message`` that editors and terminals recognise.
"""
from __future__ import annotations

from pathlib import Path


class AnalysisError(Exception):
    """A missing, truncated, malformed or inconsistent input, or a request
    (stage, column) the inputs cannot satisfy."""

    def __init__(self, message: str, path: str | Path | None = None,
                 line: int | None = None) -> None:
        self.message = message
        self.path = None if path is None else Path(path)
        self.line = line
        if path is not None and line is not None:
            text = f"{path}:{line}: {message}"
        elif path is not None:
            text = f"{path}: {message}"
        else:
            text = message
        super().__init__(text)


def require_file(path: str | Path, what: str) -> Path:
    """Path of an existing, readable regular file, or AnalysisError."""
    p = Path(path)
    if not p.exists():
        raise AnalysisError(f"{what} not found", p)
    if not p.is_file():
        raise AnalysisError(f"{what} is not a regular file", p)
    return p
