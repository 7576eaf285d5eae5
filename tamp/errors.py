"""Problems found in user input, reported with file, line, column and a fix."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Problem:
    """One thing wrong (or suspicious) in an input file."""

    file: str
    line: int | None
    column: int | None
    message: str
    fix: str = ""
    severity: str = "error"  # "error" or "warning"

    def format(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        text = f"{where}: {self.severity}: {self.message}"
        if self.fix:
            text += f"\n    fix: {self.fix}"
        return text


class InputError(Exception):
    """Raised when an input file cannot be used; carries every problem found."""

    def __init__(self, problems: list[Problem] | Problem):
        self.problems = [problems] if isinstance(problems, Problem) else list(problems)
        super().__init__("\n".join(p.format() for p in self.problems))

    @classmethod
    def at(cls, file: str | Path, line: int | None, column: int | None, message: str, fix: str = "") -> "InputError":
        return cls(Problem(str(file), line, column, message, fix))


class Collector:
    """Gathers problems while checking a file, so one run reports them all."""

    def __init__(self, file: str | Path):
        self.file = str(file)
        self.problems: list[Problem] = []

    def error(self, pos: tuple[int, int] | None, message: str, fix: str = "") -> None:
        line, col = pos if pos else (None, None)
        self.problems.append(Problem(self.file, line, col, message, fix))

    def warning(self, pos: tuple[int, int] | None, message: str, fix: str = "") -> None:
        line, col = pos if pos else (None, None)
        self.problems.append(Problem(self.file, line, col, message, fix, "warning"))

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "error"]

    @property
    def warnings(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "warning"]

    def raise_if_errors(self) -> None:
        if self.errors:
            raise InputError(self.errors)
