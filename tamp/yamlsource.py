"""Safe YAML loading that remembers where every value came from.

Mappings load as :class:`YMap` and sequences as :class:`YList`; both record the
1-based (line, column) of each key and value, and strings load as :class:`YStr`
which carries its own position. Reading and parsing go through :mod:`safeio`: regular files
only, a size limit, alias-expansion and nesting limits, bounded integers, tagged values checked;
a ``!!python/...`` tag is reported as an error and never constructed. Numbers must be finite:
:func:`load_file` checks it when asked (``finite=True``), :func:`tamp.kinds.load_domain` after the kind's
own per-field checks (:func:`check_finite`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import functools
import logging
import math
import os

import yaml

from safeio import LIMITS, InputProblem, PlainLoader, confined, read_bytes
from safeio.yamlcore import PlainDataError

from .errors import InputError

Pos = tuple[int, int]
log = logging.getLogger(__name__)


class YStr(str):
    """A string that knows the (line, column) it was read from."""

    pos: Pos | None = None

    def __new__(cls, value: str, pos: Pos | None = None):
        obj = super().__new__(cls, value)
        obj.pos = pos
        return obj


class YMap(dict):
    """A mapping with the positions of its keys and values."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.pos: Pos | None = None
        self.key_pos: dict[Any, Pos] = {}
        self.value_pos: dict[Any, Pos] = {}

    def where(self, key: Any = None) -> Pos | None:
        """Position of the value under ``key`` (or of the mapping itself)."""
        if key is None:
            return self.pos
        return self.value_pos.get(key, self.key_pos.get(key, self.pos))

    def where_key(self, key: Any) -> Pos | None:
        return self.key_pos.get(key, self.pos)


class YList(list):
    """A sequence with the position of each item."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.pos: Pos | None = None
        self.item_pos: list[Pos] = []
        self.flow_style: bool = False

    def where(self, index: int | None = None) -> Pos | None:
        if index is None or index >= len(self.item_pos):
            return self.pos
        return self.item_pos[index]


def _pos(mark) -> Pos:
    return (mark.line + 1, mark.column + 1)


def position_of(value: Any, container: Any = None, key: Any = None) -> Pos | None:
    """Best known position of ``value``: its own, else the container's record of it."""
    own = getattr(value, "pos", None)
    if own is not None:
        return own
    if isinstance(container, (YMap, YList)):
        return container.where(key)
    return None


class _Loader(PlainLoader):
    """SafeLoader that builds YMap / YList / YStr with positions."""


def _construct_mapping(loader: _Loader, node: yaml.MappingNode) -> YMap:
    result = YMap()
    result.pos = _pos(node.start_mark)
    loader.flatten_mapping(node)
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, "a mapping key must be a plain value, not a list or mapping", key_node.start_mark
            )
        if key in result:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (it already appears at line {result.key_pos[key][0]})",
                key_node.start_mark,
            )
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_pos[key] = _pos(key_node.start_mark)
        result.value_pos[key] = _pos(value_node.start_mark)
    return result


def _construct_sequence(loader: _Loader, node: yaml.SequenceNode) -> YList:
    result = YList(loader.construct_object(child, deep=True) for child in node.value)
    result.pos = _pos(node.start_mark)
    result.item_pos = [_pos(child.start_mark) for child in node.value]
    result.flow_style = bool(node.flow_style)
    return result


def _construct_str(loader: _Loader, node: yaml.ScalarNode) -> YStr:
    return YStr(loader.construct_scalar(node), _pos(node.start_mark))


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_sequence)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SCALAR_TAG, _construct_str)


def _problem_position(exc: yaml.YAMLError) -> Pos | None:
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    if mark is not None:
        return _pos(mark)
    if isinstance(exc, yaml.reader.ReaderError):
        return None
    return None


def _describe(exc: yaml.YAMLError) -> tuple[str, str]:
    """A readable message and a fix for a YAML-level error."""
    text = getattr(exc, "problem", None) or str(exc)
    if isinstance(exc, PlainDataError):
        return text, exc.fix
    if isinstance(exc, yaml.reader.ReaderError):
        return (
            f"the file is not readable text ({exc.reason}: byte 0x{exc.character:02x} at offset {exc.position})"
            if isinstance(exc.character, int)
            else f"the file is not readable text ({exc.reason})",
            "save the file as UTF-8 text; it looks like binary data",
        )
    if isinstance(exc, yaml.constructor.ConstructorError):
        if "could not determine a constructor for the tag" in str(exc):
            tag = str(exc).split("tag", 1)[1].split("\n")[0].strip(" '")
            return (
                f"YAML tag {tag} is not allowed (tamp only reads plain data, never objects)",
                "remove the tag and write the value as plain YAML",
            )
        if "duplicate key" in text:
            return text, "remove or rename one of the two entries"
        return text, "check the YAML at this place"
    if "found character '\\t'" in str(exc):
        return "a tab character is used for indentation", "indent with spaces, not tabs"
    if "mapping values are not allowed" in str(exc):
        return (
            "a ':' appears where YAML does not expect a key (often a missing space after ':' or a missing quote)",
            "quote the value, or put a space after each ':' and check the indentation",
        )
    return f"YAML syntax error: {text}", "fix the YAML syntax at this place (indentation, brackets, quotes)"


def load_text(text: str, source: str | Path) -> Any:
    """Parse YAML text; raise :class:`InputError` naming ``source`` on any problem."""
    try:
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 - _Loader is a SafeLoader subclass
    except RecursionError:
        raise InputError.at(source, None, None, "the YAML is nested too deeply to read",
                            "flatten the nested lists or mappings (tamp files need only a few levels)") from None
    except yaml.YAMLError as exc:
        message, fix = _describe(exc)
        pos = _problem_position(exc)
        raise InputError.at(source, pos[0] if pos else None, pos[1] if pos else None, message, fix) from None
    return data


def load_file(path: str | Path, what: str = "file", finite: bool = False) -> Any:
    """Read and parse a YAML file. Empty, unreadable, oversized and special files are errors;
    with ``finite`` every number must be finite (without, the caller checks numbers per field)."""
    path = Path(path)
    try:
        raw = read_bytes(path, what, LIMITS.max_text_bytes)
    except InputProblem as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None
    if b"\x00" in raw:
        raise InputError.at(path, 1, 1, "the file contains NUL bytes: it is binary, not YAML",
                            "give the path of a YAML text file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise InputError.at(path, line, None, f"the file is not UTF-8 text (byte 0x{raw[exc.start]:02x})",
                            "save the file as UTF-8") from None
    data = load_text(text, path)
    if data is None:
        raise InputError.at(path, 1, 1, f"the {what} is empty", f"write the {what}'s content (see README, authoring guide)")
    if finite:
        check_finite(data, path)
    return data


def check_finite(node: Any, source: str | Path) -> None:
    """Raise :class:`InputError` at the first NaN or infinite number in a loaded document."""
    stack: list[tuple[Any, Pos | None, str]] = [(node, getattr(node, "pos", None), "")]
    seen: set[int] = set()
    while stack:
        value, pos, where = stack.pop()
        if isinstance(value, float) and not math.isfinite(value):
            raise InputError.at(source, *(pos or (None, None)), f"{where or 'a value'}: {value} is not a finite number",
                                "write a finite number")
        if id(value) in seen or not isinstance(value, (YMap, YList)):
            continue
        seen.add(id(value))
        if isinstance(value, YMap):
            stack += [(v, value.where(k), f"{where}.{k}" if where else str(k)) for k, v in value.items()]
        else:
            stack += [(v, value.where(i), f"{where}[{i}]") for i, v in enumerate(value)]


# ---------------------------------------------------------------------------------- paths in files
def domain_folder(source: str | Path) -> Path:
    """The domain folder a file belongs to: the nearest of its folder and two above that holds a domain.yaml."""
    folder = Path(source).parent
    for candidate in (folder, folder.parent, folder.parent.parent):
        if (candidate / "domain.yaml").is_file():
            return candidate
    return folder


def allows_outside_paths(folder: Path) -> bool:
    """Whether ``folder``'s domain.yaml says ``allow_outside_paths: true``."""
    try:
        info = os.stat(folder / "domain.yaml")
    except OSError:
        return False
    return _allows_outside(str(folder / "domain.yaml"), info.st_mtime_ns, info.st_size)


@functools.lru_cache(maxsize=64)
def _allows_outside(path: str, mtime_ns: int, size: int) -> bool:
    try:
        node = load_file(path, "domain file")
    except InputError:
        return False
    return isinstance(node, YMap) and node.get("allow_outside_paths") is True


def inside_domain(value: Any, source: str | Path, pos: Pos | None, what: str) -> Path:
    """The path ``value`` written in ``source`` (relative to its folder), which must resolve inside the
    domain folder; with the domain's ``allow_outside_paths: true`` a path outside is a logged warning."""
    folder = domain_folder(source)
    try:
        path, warning = confined(value, Path(source).parent, source, pos, what, allows_outside_paths(folder), folder)
    except InputProblem as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None
    if warning and (str(source), warning) not in _warned:  # once per process, not on every load
        _warned.add((str(source), warning))
        log.warning("%s: %s (allowed by allow_outside_paths)", source, warning)
    return path


_warned: set[tuple[str, str]] = set()
