"""Safe YAML loading that keeps (line, column) of every mapping value and list item.

Only plain data is constructed (:class:`safeio.PlainLoader`, a ``yaml.SafeLoader`` with limits on
size, nesting, aliases and integers); positions live on :class:`PMap` / :class:`PList` so checks
can point at the offending value.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from safeio import LIMITS, InputProblem, PlainLoader, read_text
from safeio.yamlcore import PlainDataError

from .errors import DescriptionError

Pos = tuple[int, int]


class PMap(dict):
    """A mapping that remembers where it and each of its values came from."""

    pos: Pos | None = None

    def __init__(self, *args: Any, **kwargs: Any):
        super().__init__(*args, **kwargs)
        self.value_pos: dict[Any, Pos] = {}
        self.key_pos: dict[Any, Pos] = {}

    def where(self, key: Any = None) -> Pos | None:
        if key is None:
            return self.pos
        return self.value_pos.get(key, self.pos)

    def where_key(self, key: Any) -> Pos | None:
        return self.key_pos.get(key, self.pos)


class PList(list):
    """A sequence that remembers where each item came from."""

    pos: Pos | None = None

    def __init__(self, *args: Any):
        super().__init__(*args)
        self.item_pos: list[Pos] = []

    def where(self, index: int | None = None) -> Pos | None:
        if index is None or index >= len(self.item_pos):
            return self.pos
        return self.item_pos[index]


class _Loader(PlainLoader):
    pass


def _p(mark: Any) -> Pos:
    return (mark.line + 1, mark.column + 1)


def _mapping(loader: _Loader, node: yaml.MappingNode) -> PMap:
    out = PMap()
    out.pos = _p(node.start_mark)
    loader.flatten_mapping(node)
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if isinstance(key, (list, dict)):
            raise yaml.constructor.ConstructorError(None, None, "a mapping key must be a plain value", key_node.start_mark)
        if key in out:
            raise yaml.constructor.ConstructorError(None, None, f"duplicate key {key!r}", key_node.start_mark)
        out[key] = loader.construct_object(value_node, deep=True)
        out.key_pos[key] = _p(key_node.start_mark)
        out.value_pos[key] = _p(value_node.start_mark)
    return out


def _sequence(loader: _Loader, node: yaml.SequenceNode) -> PList:
    out = PList(loader.construct_object(child, deep=True) for child in node.value)
    out.pos = _p(node.start_mark)
    out.item_pos = [_p(child.start_mark) for child in node.value]
    return out


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _sequence)


def load_yaml(path: str | Path, what: str) -> PMap:
    """Parse a YAML mapping file; any problem is a :class:`DescriptionError` naming the place."""
    path = Path(path)
    try:
        text = read_text(path, what, LIMITS.max_text_bytes)
    except InputProblem as exc:
        raise DescriptionError(exc.file, exc.line, exc.column, exc.message,
                               "check the path or the name" if "not found" in exc.message else exc.fix) from None
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader subclass
    except PlainDataError as exc:
        line, col = _p(exc.problem_mark)
        raise DescriptionError(str(path), line, col, exc.problem, exc.fix) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line, col = _p(mark) if mark is not None else (None, None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise DescriptionError(str(path), line, col, f"YAML error: {problem}",
                               "fix the YAML syntax here (indentation, quotes, brackets); only plain data is allowed") from None
    if not isinstance(data, PMap):
        raise DescriptionError(str(path), 1, 1, f"the {what} must be a YAML mapping (key: value lines)",
                               "see robots/panda.yaml for an example")
    return data
