"""JSON and CSV data files: size-limited, numbers finite and bounded, errors at their line or row."""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from .files import read_text
from .limits import LIMITS, Limits
from .problem import InputProblem


def read_json(path: str | Path, what: str, limits: Limits = LIMITS) -> Any:
    """The JSON value of ``path``; NaN / Infinity, huge integers and deep nesting are errors."""
    text = read_text(path, what, limits.max_text_bytes)

    def constant(name: str) -> float:
        raise ValueError(f"{name}, which JSON does not allow")

    def integer(digits: str) -> int:
        if len(digits.lstrip("-")) > limits.max_int_digits:
            raise ValueError(f"an integer of {len(digits.lstrip('-'))} digits (at most {limits.max_int_digits})")
        return int(digits)

    try:
        return json.loads(text, parse_constant=constant, parse_int=integer)
    except json.JSONDecodeError as exc:
        raise InputProblem(path, exc.lineno, exc.colno, f"the {what} is not valid JSON: {exc.msg}",
                           "fix the JSON syntax here, or regenerate the file") from None
    except ValueError as exc:
        raise InputProblem(path, None, None, f"the {what} holds {exc}", "write finite numbers of normal size") from None
    except RecursionError:
        raise InputProblem(path, None, None, f"the {what} is nested too deeply to read", "flatten the nesting") from None


def read_csv(path: str | Path, what: str, header: Sequence[str], limits: Limits = LIMITS) -> list[tuple[int, list[str]]]:
    """(line number, fields) of every data row of ``path``, whose first line must be ``header``."""
    text = read_text(path, what, limits.max_text_bytes)
    try:
        rows = list(csv.reader(io.StringIO(text, newline="")))
    except csv.Error as exc:
        raise InputProblem(path, None, None, f"the {what} is not valid CSV ({exc})", "regenerate the file") from None
    if not rows or [h.strip() for h in rows[0]] != list(header):
        raise InputProblem(path, 1, 1, f"the {what} must start with the header {','.join(header)}",
                           "regenerate the file or fix its first line")
    if len(rows) - 1 > limits.max_csv_rows:
        raise InputProblem(path, None, None, f"the {what} has {len(rows) - 1:,} rows; the limit is {limits.max_csv_rows:,}",
                           "use a smaller file")
    out = []
    for line, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise InputProblem(path, line, None, f"row {line} has {len(row)} fields, the header {len(header)}",
                               "give every row one value per column")
        out.append((line, row))
    if not out:
        raise InputProblem(path, None, None, f"the {what} has no data rows", "regenerate the file")
    return out


def numbers(path: str | Path, rows: list[tuple[int, list[str]]], header: Sequence[str], columns: slice) -> np.ndarray:
    """The ``columns`` of ``rows`` as a float array; text or a non-finite number names its row and column."""
    out = np.empty((len(rows), len(header[columns])))
    first = columns.start or 0
    for i, (line, row) in enumerate(rows):
        for j, text in enumerate(row[columns]):
            try:
                value = float(text)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise InputProblem(path, line, first + j + 1, f"column {header[first + j]} of row {line} is {text!r}, "
                                   "not a finite number", "write a number here, or regenerate the file")
            out[i, j] = value
    return out
