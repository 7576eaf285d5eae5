"""Errors in robot and scene description files, with file, line, column and a fix.

``robots`` does not import ``tamp``; the framework turns a :class:`DescriptionError`
into its own ``InputError`` (same fields), so messages read the same everywhere.
"""

from __future__ import annotations


class DescriptionError(Exception):
    """A robot or scene description cannot be used."""

    def __init__(self, file: str, line: int | None, column: int | None, message: str, fix: str = ""):
        self.file = str(file)
        self.line = line
        self.column = column
        self.message = message
        self.fix = fix
        super().__init__(self.format())

    def format(self) -> str:
        where = self.file
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        text = f"{where}: error: {self.message}"
        if self.fix:
            text += f"\n    fix: {self.fix}"
        return text
