"""Study-file errors: each names the file, the line, the field and what was expected."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass
class Problem:
    """One thing wrong in a study file."""

    file: Path | str
    line: int | None
    field: str
    message: str

    def __str__(self) -> str:
        where = f"{_printable(self.file)}:{self.line}" if self.line else _printable(self.file)
        return f"{where}: {_clip(self.field, 80) or '(top level)'}: {_clip(self.message, 300)}"


def _clip(text: object, limit: int) -> str:
    """One line of at most ``limit`` characters: a message must never echo a huge input."""
    text = " ".join(_printable(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _printable(text: object) -> str:
    """Control characters shown as '?': an error message must not drive the terminal."""
    return "".join(c if c.isprintable() or c in " \t\n" else "?" for c in str(text))


class StudyError(Exception):
    """One or more problems in study files; the CLI prints them and exits 2."""

    def __init__(self, problems: list[Problem]):
        self.problems = problems
        super().__init__("\n".join(str(p) for p in problems))
