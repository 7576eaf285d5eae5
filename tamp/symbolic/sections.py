"""Small readers shared by the symbolic loaders: typed values, known keys, names, frozen plain data."""

from __future__ import annotations

import re
import types as _types
from typing import Any, Iterable, Mapping

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import Pos, YList, YMap, position_of
from .conditions_parse import NAME, _describe, number_fix

describe = _describe


# Words from PDDL and other planners that authors reach for, and what this format calls them.
ALIASES = {"precondition": "pre", "preconditions": "pre", "precond": "pre", "effects": "outcomes",
           "effect": "outcomes", "delete": "del", "remove": "del", "parameters": "params", "prob": "p",
           "probability": "p", "cost": "reward", "say": "speech", "utterance": "speech", "state": "init",
           "initial": "init", "goals": "goal", "name": "domain"}


def _unbalanced(value: Any) -> bool:
    return isinstance(value, str) and value.count("(") != value.count(")")


def flow_split(node: YMap, c: Collector, where: str, fix: str | None = None) -> bool:
    """Report (once) a flow mapping ``{add: fitted(s, f)}`` that YAML split at the atom's comma.

    Returns True when it did, so the caller skips the mapping instead of reporting its debris.
    """
    bad = [k for k, v in node.items() if _unbalanced(k) or _unbalanced(v)]
    # the debris of a split is a key without a value ("f)"); without one this is an ordinary typo
    if not bad or not any(v is None and _unbalanced(k) for k, v in node.items()):
        return False
    pieces = [str(k) if v is None else f"{k}: {v}" for k, v in node.items()]
    c.error(node.where_key(bad[0]), f"a YAML flow mapping {{...}} in {where} split an atom at its comma: it reads as "
                                    f"{', '.join(repr(p) for p in pieces)}",
            fix or "quote atoms that contain commas (add: [\"fitted(s, f)\"]) or write the mapping as a block, "
                   "one key per line:\n        add:\n          - fitted(s, f)")
    return True


def check_keys(node: YMap, known: Iterable[str], c: Collector, where: str) -> None:
    c.unknown_keys(node, known, where, ALIASES)


def want_map(value: Any, pos: Pos | None, c: Collector, what: str, example: str) -> YMap | None:
    if isinstance(value, YMap):
        return value
    c.error(position_of(value) or pos, f"{what} must be a mapping, found {describe(value)}", f"write it as {example}")
    return None


def want_list(value: Any, pos: Pos | None, c: Collector, what: str, example: str) -> YList | None:
    if isinstance(value, YList):
        return value
    c.error(position_of(value) or pos, f"{what} must be a list, found {describe(value)}", f"write it as {example}")
    return None


def want_name(value: Any, pos: Pos | None, c: Collector, what: str) -> str | None:
    if isinstance(value, str) and NAME.match(str(value)):
        return str(value)
    if isinstance(value, str):
        c.error(position_of(value) or pos, f"{what} '{value}' is not a valid name",
                "use letters, digits, '_' and '-', starting with a letter or '_'")
    else:
        fix = "quote it: \"on\" (YAML 1.1 reads on/off/yes/no unquoted as booleans)" if isinstance(value, bool) \
            else "write a name such as my_name"
        c.error(position_of(value) or pos, f"{what} must be a name, found {describe(value)}", fix)
    return None


def want_text(value: Any, pos: Pos | None, c: Collector, what: str) -> str | None:
    if isinstance(value, str):
        return str(value)
    c.error(position_of(value) or pos, f"{what} must be text, found {describe(value)}", "write it as a (quoted) string")
    return None


def want_number(value: Any, pos: Pos | None, c: Collector, what: str, example: str = "3") -> float | None:
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    fix = number_fix(value) or f"write a number such as {example}"
    c.error(position_of(value) or pos, f"{what} must be a number, found {describe(value)}", fix)
    return None


def want_int(value: Any, pos: Pos | None, c: Collector, what: str, minimum: int = 0) -> int | None:
    if isinstance(value, int) and not isinstance(value, bool) and value >= minimum:
        return int(value)
    c.error(position_of(value) or pos, f"{what} must be a whole number >= {minimum}, found {describe(value)}",
            f"write a whole number such as {max(minimum, 1) * 10}")
    return None


def want_bool(value: Any, pos: Pos | None, c: Collector, what: str) -> bool | None:
    if isinstance(value, bool):
        return value
    c.error(position_of(value) or pos, f"{what} must be true or false, found {describe(value)}", "write true or false")
    return None


def name_list(value: Any, pos: Pos | None, c: Collector, what: str, example: str) -> list[tuple[str, Pos | None]]:
    """A list of unique names with positions; problems reported."""
    lst = want_list(value, pos, c, what, example)
    out: list[tuple[str, Pos | None]] = []
    seen: dict[str, Pos | None] = {}
    for i, item in enumerate(lst or []):
        if isinstance(item, str) and not NAME.match(str(item)):
            c.error(lst.where(i), f"'{item}' in {what} is not a valid name",
                    f"use letters, digits, '_' and '-', starting with a letter (e.g. {_suggest(str(item))})")
            continue
        name = want_name(item, lst.where(i), c, f"an entry of {what}")
        if name is None:
            continue
        if name in seen:
            line = seen[name][0] if seen[name] else "?"
            c.error(lst.where(i), f"'{name}' appears twice in {what} (first at line {line})", "remove the repeated entry")
            continue
        seen[name] = lst.where(i)
        out.append((name, lst.where(i)))
    return out


def _suggest(text: str) -> str:
    return re.sub(r"\W+", "_", text.strip()).strip("_") or "name"


def suggested_name(text: str) -> str:
    """What an invalid name most likely meant ('right foot' -> 'right_foot')."""
    return _suggest(text)


def misspelled(node: YMap, key: str, known: Iterable[str]) -> bool:
    """Whether an unknown key of ``node`` is a misspelling of ``key`` (already reported by check_keys)."""
    known = list(known)
    for k in node:
        if k in known:
            continue
        if ALIASES.get(str(k)) == key or did_you_mean(k, known) == f" (did you mean '{key}'?)":
            return True
    return False


def freeze(value: Any) -> Any:
    """Plain, read-only data: mappings -> MappingProxyType, lists -> tuples, YStr -> str."""
    if isinstance(value, Mapping):
        return _types.MappingProxyType({str(k): freeze(v) for k, v in value.items()})
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    if isinstance(value, str):
        return str(value)
    return value


def thaw(value: Any) -> Any:
    """The inverse of :func:`freeze`: plain dicts and lists for ``yaml.safe_dump``."""
    if isinstance(value, Mapping):
        return {str(k): thaw(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [thaw(v) for v in value]
    if isinstance(value, str):
        return str(value)
    return value
