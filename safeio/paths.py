"""Paths named inside a file: they must stay in the domain folder unless the domain allows otherwise."""

from __future__ import annotations

import os
from pathlib import Path

from .problem import InputProblem

MAX_NAME = 255  # bytes of one path component on common file systems
MAX_PATH = 4096


def confined(value: object, base: str | Path, source: str | Path, pos: tuple[int, int] | None, what: str,
             allow_outside: bool = False, within: str | Path | None = None) -> tuple[Path, str | None]:
    """``value`` (a relative or absolute path written in ``source`` at ``pos``) resolved against ``base``.

    Returns (path, warning): the path must resolve (symlinks followed) inside ``within`` (default
    ``base``); with ``allow_outside`` a path outside is returned with a warning instead of an error.
    """
    line, col = pos if pos else (None, None)
    if not isinstance(value, str) or not value.strip():
        raise InputProblem(source, line, col, f"{what}: expected a path, got {value!r}", "write a path relative to the domain folder")
    if "\x00" in value:
        raise InputProblem(source, line, col, f"{what}: the path contains a NUL byte", "remove the NUL (\\0) from the path")
    if len(value.encode()) > MAX_PATH or any(len(part.encode()) > MAX_NAME for part in Path(value).parts):
        raise InputProblem(source, line, col, f"{what}: the path is too long (a name over {MAX_NAME} bytes or a path "
                           f"over {MAX_PATH})", "use shorter file names")
    inside = Path(os.path.realpath(within if within is not None else base))
    path = Path(os.path.realpath(Path(base) / value))
    if path == inside or inside in path.parents:
        return path, None
    message = f"{what}: {value} resolves to {path}, outside the domain folder {inside}"
    if allow_outside:
        return path, message
    raise InputProblem(source, line, col, message,
                       "keep the file inside the domain folder, or set 'allow_outside_paths: true' in the domain")
