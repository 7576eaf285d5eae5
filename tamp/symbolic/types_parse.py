"""Read ``types:``: a list of type names, where ``- car: vehicle`` declares car as a subtype of vehicle.

Objects of a subtype are objects of every ancestor type: a parameter or predicate argument of
type vehicle accepts a car. PDDL's ``car - vehicle`` is recognised and answered with this syntax.
"""

from __future__ import annotations

import re
from typing import Any

from ..errors import Collector
from ..yamlsource import Pos, YList, YMap
from .conditions_parse import NAME, yaml11_trap
from .sections import describe, name_list

_PDDL_SUBTYPE = re.compile(r"^\s*([A-Za-z_][\w\-]*(?:\s+[A-Za-z_][\w\-]*)*)\s+-\s+([A-Za-z_][\w\-]*)\s*$")
EXAMPLE = "types: [shoe, foot] (a subtype as - car: vehicle)"


def read_type_hierarchy(node: YMap, c: Collector) -> tuple[list[str] | None, dict[str, str]]:
    """The declared types and their parents (subtype -> parent); None for the names when the section
    is missing or broken (reported), so uses are not checked."""
    if "types" not in node:
        return None, {}
    raw = node["types"]
    if not isinstance(raw, YList):
        name_list(raw, node.where("types"), c, "types:", EXAMPLE)
        return None, {}
    plain = YList()
    plain.pos, plain.flow_style = raw.pos, raw.flow_style
    declared: list[tuple[str, Pos | None, Any]] = []  # (type, position, parent as written)
    for i, item in enumerate(raw):
        pos = raw.where(i)
        if isinstance(item, YMap):
            for key, parent in item.items():
                if not _valid(key, item.where_key(key), c, "a subtype in types:") or \
                        not _valid(parent, item.where(key), c, f"the parent type of '{key}'"):
                    continue
                declared.append((str(key), item.where_key(key), str(parent)))
            continue
        if isinstance(item, str) and _PDDL_SUBTYPE.match(item):
            m = _PDDL_SUBTYPE.match(item)
            children, parent = m.group(1).split(), m.group(2)
            c.error(pos, f"'{item}' in types: is PDDL's way to write subtypes; in tamp a subtype is a one-key mapping",
                    "write one line per subtype under types:\n" + "".join(f"        - {ch}: {parent}\n" for ch in children)
                    + f"      and declare {parent} itself too (- {parent})")
            continue
        plain.append(item)
        plain.item_pos.append(pos)
    names = [(n, p, None) for n, p in name_list(plain, raw.pos, c, "types:", EXAMPLE)]
    if len(names) != len(plain):
        return None, {}
    seen: dict[str, Pos | None] = {}
    parents: dict[str, str] = {}
    for name, pos, parent in names + declared:
        if name in seen:
            c.error(pos, f"the type '{name}' is declared twice in types: (first at line {seen[name][0] if seen[name] else '?'})",
                    "declare each type once (a subtype only as - sub: parent)")
            continue
        seen[name] = pos
        if parent is not None:
            parents[name] = parent
    ok = True
    for name, pos, parent in declared:
        if parent not in seen:
            c.error(pos, f"the parent type '{parent}' of '{name}' is not declared in types:",
                    f"add - {parent} to types: (or - {parent}: <its parent>)")
            ok = False
        elif _cyclic(name, parents):
            c.error(pos, f"the type '{name}' is its own ancestor in types: ({' -> '.join(_chain(name, parents))})",
                    "remove one of the parent links so that the types form a tree")
            ok = False
    return (list(seen) if ok else None), parents


def _valid(value: Any, pos: Pos | None, c: Collector, what: str) -> bool:
    if isinstance(value, str) and NAME.match(value):
        return True
    c.error(pos, f"{what} must be a name, found {describe(value)}", "write a name such as vehicle" + yaml11_trap(value))
    return False


def _chain(name: str, parents: dict[str, str]) -> list[str]:
    chain = [name]
    while chain[-1] in parents and parents[chain[-1]] not in chain:
        chain.append(parents[chain[-1]])
    return chain + [parents.get(chain[-1], "")]


def _cyclic(name: str, parents: dict[str, str]) -> bool:
    seen, t = set(), name
    while t in parents:
        if t in seen:
            return True
        seen.add(t)
        t = parents[t]
    return False
