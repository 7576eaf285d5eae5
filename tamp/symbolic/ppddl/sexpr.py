"""S-expressions with positions: the syntax layer of PDDL / PPDDL (case-insensitive, ';' comments)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from safeio import LIMITS, InputProblem, read_text

from ...errors import InputError


@dataclass(frozen=True)
class Sym:
    text: str  # lower case
    line: int
    col: int


@dataclass(frozen=True)
class SList:
    items: tuple["Node", ...]
    line: int
    col: int

    def head(self) -> str:
        return self.items[0].text if self.items and isinstance(self.items[0], Sym) else ""


Node = Sym | SList


def parse_file(path: Path) -> list[Node]:
    """Every top-level expression of ``path``; unbalanced parentheses are an :class:`InputError`."""
    try:
        text = read_text(path, "PPDDL file", LIMITS.max_text_bytes)
    except InputProblem as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None
    stack: list[tuple[list, int, int]] = [([], 1, 1)]
    line, col, i = 1, 1, 0
    while i < len(text):
        ch = text[i]
        if ch == ";":
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        if ch == "\n":
            line, col, i = line + 1, 1, i + 1
            continue
        if ch.isspace():
            col, i = col + 1, i + 1
            continue
        if ch == "(":
            stack.append(([], line, col))
        elif ch == ")":
            if len(stack) == 1:
                raise InputError.at(path, line, col, "')' without a matching '('", "remove it or add the missing '('")
            items, l0, c0 = stack.pop()
            stack[-1][0].append(SList(tuple(items), l0, c0))
        else:
            start = i
            while i < len(text) and not text[i].isspace() and text[i] not in "();":
                i += 1
            stack[-1][0].append(Sym(text[start:i].lower(), line, col))
            col += i - start
            continue
        col, i = col + 1, i + 1
    if len(stack) > 1:
        _, l0, c0 = stack[-1]
        raise InputError.at(path, l0, c0, "this '(' is never closed", "add the missing ')'")
    return stack[0][0]
