"""The error every safe reader raises."""

from __future__ import annotations

from pathlib import Path


class InputProblem(ValueError):
    """A file that cannot be used: where (file, line, column; or an array / row in ``line``'s place) and the fix."""

    def __init__(self, file: str | Path, line: int | None, column: int | None, message: str, fix: str = ""):
        self.file = str(file)
        self.line = line
        self.column = column
        self.message = message
        self.fix = fix
        where = self.file + (f":{line}" if line is not None else "") + (f":{column}" if line is not None and column is not None else "")
        super().__init__(f"{where}: error: {message}" + (f"\n    fix: {fix}" if fix else ""))
