"""Typed field readers for description files: each failure names the file, line and fix."""

from __future__ import annotations

import math
from typing import Any, Sequence

from .errors import DescriptionError
from .yamlnodes import PList, PMap

MAX_MAGNITUDE = 1e6  # metres, radians, seconds, pixels: nothing in a description is larger


class Fields:
    """Reads values out of one :class:`PMap` of one file, raising precise errors."""

    def __init__(self, file: str, node: PMap, where: str = ""):
        self.file = file
        self.node = node
        self.where = where  # e.g. "objects.shoe" for messages

    def fail(self, key: Any, message: str, fix: str) -> DescriptionError:
        pos = self.node.where(key) if key is not None else self.node.pos
        line, col = pos if pos else (None, None)
        prefix = f"{self.where}.{key}" if self.where and key is not None else (key or self.where)
        return DescriptionError(self.file, line, col, f"{prefix}: {message}" if prefix else message, fix)

    def unknown_keys(self, allowed: Sequence[str]) -> None:
        for key in self.node:
            if key not in allowed:
                pos = self.node.where_key(key) or (None, None)
                close = [a for a in allowed if a[:3] == str(key)[:3]]
                hint = f"did you mean '{close[0]}'? " if close else ""
                raise DescriptionError(self.file, pos[0], pos[1], f"unknown key '{key}'" + (f" in {self.where}" if self.where else ""),
                                       f"{hint}allowed keys: {', '.join(allowed)}")

    def has(self, key: str) -> bool:
        return key in self.node

    def required(self, key: str, example: str) -> Any:
        if key not in self.node:
            line, col = self.node.pos or (None, None)
            what = f"{self.where}: " if self.where else ""
            raise DescriptionError(self.file, line, col, f"{what}missing required key '{key}'", f"add a line such as `{key}: {example}`")
        return self.node[key]

    def string(self, key: str, example: str, default: str | None = None) -> str:
        value = self.required(key, example) if default is None else self.node.get(key, default)
        if not isinstance(value, str) or not value.strip():
            raise self.fail(key, f"expected a name, got {value!r}", f"write it as `{key}: {example}`")
        return value

    def number(self, key: str, example: str, default: float | None = None, positive: bool = False,
               maximum: float = MAX_MAGNITUDE) -> float:
        value = self.required(key, example) if default is None else self.node.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(key, f"expected a number, got {value!r}", f"write it as `{key}: {example}`")
        if not math.isfinite(value) or abs(value) > maximum:
            raise self.fail(key, f"{value} is not a finite number of sensible size (|x| <= {maximum:g})",
                            f"write it as `{key}: {example}`")
        if positive and value <= 0:
            raise self.fail(key, f"must be positive, got {value}", f"use a value > 0 such as {example}")
        return float(value)

    def vector(self, key: str, n: int | None, example: str, default: Sequence[float] | None = None,
               positive: bool = False, value: Any = None) -> tuple[float, ...]:
        if value is None:
            value = self.required(key, example) if default is None else self.node.get(key, default)
        if not isinstance(value, (list, tuple)) or any(isinstance(v, bool) or not isinstance(v, (int, float)) for v in value):
            raise self.fail(key, f"expected a list of numbers, got {value!r}", f"write it as `{key}: {example}`")
        if any(not math.isfinite(v) or abs(v) > MAX_MAGNITUDE for v in value):
            raise self.fail(key, f"every value must be a finite number of sensible size (|x| <= {MAX_MAGNITUDE:g})",
                            f"write it as `{key}: {example}`")
        if n is not None and len(value) != n:
            raise self.fail(key, f"expected {n} numbers, got {len(value)}", f"give exactly {n} values, e.g. `{key}: {example}`")
        if positive and any(v <= 0 for v in value):
            raise self.fail(key, "every value must be positive", "replace zero or negative entries by limits > 0")
        return tuple(float(v) for v in value)

    def mapping(self, key: str, example: str, required: bool = True) -> "Fields | None":
        if key not in self.node and not required:
            return None
        value = self.required(key, example)
        if not isinstance(value, PMap):
            raise self.fail(key, f"expected a mapping, got {value!r}", f"write it as `{key}: {example}`")
        return Fields(self.file, value, f"{self.where}.{key}" if self.where else key)

    def names(self, key: str, example: str, default: Sequence[str] | None = None) -> tuple[str, ...]:
        value = self.required(key, example) if default is None else self.node.get(key, list(default))
        if not isinstance(value, list) or any(not isinstance(v, str) for v in value):
            raise self.fail(key, f"expected a list of names, got {value!r}", f"write it as `{key}: {example}`")
        return tuple(value)

    def item_error(self, key: str, index: int, message: str, fix: str) -> DescriptionError:
        value = self.node.get(key)
        pos = value.where(index) if isinstance(value, PList) else self.node.where(key)
        line, col = pos if pos else (None, None)
        return DescriptionError(self.file, line, col, f"{key}[{index}]: {message}", fix)
