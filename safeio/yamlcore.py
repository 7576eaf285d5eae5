"""A ``yaml.SafeLoader`` that builds plain data only, within limits of size, depth and number length.

- nesting deeper than ``max_yaml_depth`` and documents whose aliases expand to more than
  ``max_yaml_nodes`` values (an alias bomb) stop at composition, before anything is built;
- an integer with more than ``max_int_digits`` digits is refused before Python converts it;
- a tagged value the tag cannot hold (``!!int abc``, ``!!bool maybe``) is an error at its place;
- a tag that would build an object (``!!python/...``) is refused by the safe constructor.

Subclasses add their own node types (with positions) through ``add_constructor``; every limit
violation raises :class:`PlainDataError`, a ``yaml.MarkedYAMLError`` with a ``fix``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.events import AliasEvent

from .limits import LIMITS, Limits
from .problem import InputProblem


class PlainDataError(yaml.MarkedYAMLError):
    """A YAML document that is well formed but outside what tamp reads; ``fix`` says what to change."""

    def __init__(self, problem: str, mark: Any, fix: str):
        super().__init__(problem=problem, problem_mark=mark)
        self.fix = fix


class PlainLoader(yaml.SafeLoader):
    limits: Limits = LIMITS

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._depth = 0
        self._values = 0
        self._anchored: dict[str, int] = {}

    def compose_node(self, parent: Any, index: Any) -> Any:
        event = self.peek_event()
        if isinstance(event, AliasEvent):
            node = super().compose_node(parent, index)
            self._count(self._anchored.get(event.anchor, 1), event.start_mark)
            return node
        self._depth += 1
        if self._depth > self.limits.max_yaml_depth:
            raise PlainDataError(f"the lists and mappings are nested too deeply (more than {self.limits.max_yaml_depth} levels)",
                                 event.start_mark, "flatten the nesting (tamp files need only a few levels)")
        before = self._values
        self._count(1, event.start_mark)
        node = super().compose_node(parent, index)
        self._depth -= 1
        if getattr(event, "anchor", None):
            self._anchored[event.anchor] = self._values - before
        return node

    def _count(self, n: int, mark: Any) -> None:
        self._values += n
        if self._values > self.limits.max_yaml_nodes:
            raise PlainDataError(f"the document expands to more than {self.limits.max_yaml_nodes:,} values "
                                 "(aliases (*name) repeat what their anchor (&name) holds)", mark,
                                 "write the data out without nested aliases, or split the file")

    def construct_scalar(self, node: Any) -> Any:
        value = super().construct_scalar(node)
        if isinstance(value, str) and not value.isascii():
            try:
                value.encode("utf-8")
            except UnicodeEncodeError:  # a lone surrogate from an escape such as "\ud800"
                raise PlainDataError("the text holds an escape that is not a character (a lone UTF-16 surrogate)",
                                     node.start_mark, "write the character itself, or remove the escape") from None
        return value

    def construct_object(self, node: Any, deep: bool = False) -> Any:
        try:
            return super().construct_object(node, deep)
        except yaml.YAMLError:
            raise
        except (ValueError, TypeError, KeyError, AttributeError, OverflowError, IndexError) as exc:
            raise PlainDataError(f"{node.value!r} is not a valid {node.tag.rsplit(':', 1)[-1]} value ({exc})"
                                 if isinstance(node, yaml.ScalarNode) else f"invalid {node.tag} value ({exc})",
                                 node.start_mark, "write a plain value, or a value the tag can hold") from None


def _construct_int(loader: PlainLoader, node: yaml.ScalarNode) -> int:
    digits = sum(ch.isdigit() for ch in str(node.value))
    if digits > loader.limits.max_int_digits:
        raise PlainDataError(f"an integer of {digits} digits; tamp reads integers of at most "
                             f"{loader.limits.max_int_digits} digits", node.start_mark, "use a smaller number")
    return loader.construct_yaml_int(node)


PlainLoader.add_constructor("tag:yaml.org,2002:int", _construct_int)


def load_yaml_text(text: str, source: str | Path, loader: type[PlainLoader] = PlainLoader) -> Any:
    """Parse ``text`` with ``loader``; any problem is an :class:`InputProblem` at its line and column."""
    try:
        return yaml.load(text, Loader=loader)  # noqa: S506 - PlainLoader is a SafeLoader subclass
    except PlainDataError as exc:
        mark = exc.problem_mark
        raise InputProblem(source, mark.line + 1, mark.column + 1, exc.problem, exc.fix) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (None, None)
        raise InputProblem(source, line, col, f"YAML error: {exc.problem or exc}",
                           "fix the YAML syntax here (indentation, quotes, brackets); only plain data is allowed") from None
    except yaml.YAMLError as exc:
        raise InputProblem(source, None, None, f"YAML error: {exc}", "save the file as UTF-8 YAML text") from None
