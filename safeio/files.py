"""Open only regular files, read at most a size limit, never block on a FIFO or a device."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from .problem import InputProblem

_KINDS = ((stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISSOCK, "a socket"), (stat.S_ISDIR, "a directory"))


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def read_bytes(path: str | Path, what: str, limit: int) -> bytes:
    """The whole content of the regular file ``path`` (symlinks followed), at most ``limit`` bytes."""
    path = Path(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except FileNotFoundError:
        raise InputProblem(path, None, None, f"{what} not found", "check the path") from None
    except IsADirectoryError:
        raise InputProblem(path, None, None, f"expected a {what}, found a directory", "give the path of a file") from None
    except (OSError, ValueError) as exc:  # ValueError: a NUL byte in the name
        reason = getattr(exc, "strerror", None) or str(exc)
        raise InputProblem(_short(path), None, None, f"cannot open {what}: {reason}", "check the path and permissions") from None
    try:
        info = os.fstat(fd)  # of what was opened, so a swap after a check cannot slip through
        if not stat.S_ISREG(info.st_mode):
            target = f" (it points to {os.path.realpath(path)})" if path.is_symlink() else ""
            raise InputProblem(path, None, None, f"the {what} is {_kind(info.st_mode)}{target}, not a regular file",
                               "give the path of an ordinary file")
        if info.st_size > limit:
            raise InputProblem(path, None, None, f"the {what} has {info.st_size:,} bytes; the limit is {limit:,}",
                               "use a smaller file, or raise the limit (TAMP_LIMIT_* environment variables)")
        with os.fdopen(fd, "rb", closefd=True) as f:
            fd = -1
            data = f.read(limit + 1)
    finally:
        if fd >= 0:
            os.close(fd)
    if len(data) > limit:  # it grew while we read it
        raise InputProblem(path, None, None, f"the {what} is larger than the limit of {limit:,} bytes", "use a smaller file")
    return data


def read_text(path: str | Path, what: str, limit: int) -> str:
    """UTF-8 text of ``path`` (see :func:`read_bytes`); NUL bytes and other encodings are errors."""
    raw = read_bytes(path, what, limit)
    if b"\x00" in raw:
        line = raw[: raw.index(b"\x00")].count(b"\n") + 1
        raise InputProblem(path, line, None, f"the {what} contains NUL bytes: it is binary, not text",
                           "give the path of a text file")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        col = exc.start - (raw.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InputProblem(path, line, col, f"the {what} is not UTF-8 text (byte 0x{raw[exc.start]:02x})",
                           "save the file as UTF-8") from None


def _short(path: Path) -> str:
    text = str(path).replace("\x00", "\\0")
    return text if len(text) <= 200 else text[:100] + "..." + text[-60:]
