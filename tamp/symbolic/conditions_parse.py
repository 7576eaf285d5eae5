"""Parse atoms and conditions written as strings (``fitted(s, f)``, ``not near(f)``, ``a != b``).

Used by the domain loader and by scenario loading. Every problem goes to a
:class:`tamp.errors.Collector` with the position of the offending string; the
parsers return ``None`` for a part they could not read, so checking goes on and
all problems are reported at once.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import Pos, YList, YMap, position_of
from .model import And, Atom, CondEffect, Condition, Eq, Exists, Forall, Lit, Not, Or, is_subtype

NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$")
_ATOM = re.compile(r"^([A-Za-z_][A-Za-z0-9_\-]*)\s*(?:\((.*)\))?$", re.S)


@dataclass(frozen=True)
class Scope:
    """What names a condition may use: predicates, objects and (inside an action) parameters."""

    predicates: Mapping[str, tuple[str, ...]]
    objects: Mapping[str, str]
    params: Mapping[str, str] = field(default_factory=dict)
    what: str = ""  # e.g. "action 'approach_foot'" for messages
    variables: bool = False  # sensing patterns: unknown terms are variables typed by the predicate
    # Names whose declaration was already reported as broken: uses of them are not reported again,
    # so one mistake gives one message (the domain is not built either way).
    broken_predicates: frozenset[str] = frozenset()
    broken_terms: frozenset[str] = frozenset()
    any_predicate: bool = False  # the predicates: section itself is broken
    any_term: bool = False  # the objects: section itself is broken
    parents: Mapping[str, str] = field(default_factory=dict)  # subtype -> parent type
    types: frozenset[str] | None = None  # declared types (quantified variables are checked against them)

    @classmethod
    def of(cls, domain: Any, params: Mapping[str, str] | None = None, what: str = "") -> "Scope":
        """The scope of a loaded :class:`SymbolicDomain` (for scenario events and tests)."""
        return cls(dict(domain.predicates), dict(domain.objects), dict(params or {}), what,
                   parents=dict(domain.type_parents), types=frozenset(domain.types))

    def type_of(self, term: str) -> str | None:
        if term in self.params:
            return self.params[term]
        return self.objects.get(term)


def _where(scope: Scope) -> str:
    return f" in {scope.what}" if scope.what else ""


def _names_hint(scope: Scope) -> str:
    known = list(scope.params) + list(scope.objects)
    return ", ".join(known) if known else "(none declared)"


def _check_term(term: str, expected: str | None, scope: Scope, pos: Pos | None, c: Collector, atom_text: str) -> bool:
    if not NAME.match(term):
        c.error(pos, f"'{term}' in '{atom_text}' is not a valid name", "use letters, digits and '_' (a name starts with a letter)")
        return False
    if term in scope.broken_terms:
        return False
    actual = scope.type_of(term)
    if actual is None:
        if scope.variables:
            return True
        if scope.any_term:
            return False
        kind = "a parameter or an object" if scope.params or scope.what.startswith("action") else "an object"
        c.error(pos, f"'{term}' in '{atom_text}' is not {kind}{_where(scope)}{did_you_mean(term, list(scope.params) + list(scope.objects))}",
                f"use one of: {_names_hint(scope)}; or declare it under {'params:' if scope.params else 'objects:'}")
        return False
    if expected is not None and not is_subtype(actual, expected, scope.parents):
        what = "parameter" if term in scope.params else "object"
        fitting = [n for n, t in {**scope.objects, **scope.params}.items() if is_subtype(t, expected, scope.parents)]
        c.error(pos, f"type mismatch in '{atom_text}': {what} '{term}' is a {actual}, but this argument must be a {expected}",
                f"use a {expected} here ({', '.join(fitting) or 'none declared'})")
        return False
    return True


def parse_atom(text: Any, scope: Scope | None = None, collector: Collector | None = None, *,
               pos: Pos | None = None, source: str | Path = "<text>", domain: Any = None,
               container: Any = None) -> Atom | None:
    """Read ``pred(a, b)``; check the predicate, arity, names and types against ``scope`` when given.

    ``domain`` (a :class:`SymbolicDomain`) is a shortcut for ``Scope.of(domain)``; ``container``
    (the YList holding ``text``) supplies the position. Without a collector, problems raise
    :class:`InputError` at once (naming ``source``).
    """
    c = collector if collector is not None else Collector(source)
    if scope is None and domain is not None:
        scope = Scope.of(domain)
    if pos is None and isinstance(container, YList) and text in container:
        pos = container.where(container.index(text))
    pos = pos or position_of(text)
    atom = _parse_atom(text, scope, c, pos)
    if collector is None:
        c.raise_if_errors()
    return atom


def _parse_atom(text: Any, scope: Scope | None, c: Collector, pos: Pos | None) -> Atom | None:
    if not isinstance(text, str):
        c.error(pos, f"expected an atom such as 'pred(a, b)', found {_describe(text)}", "write the atom as a string: pred(arg1, arg2)")
        return None
    s = str(text).strip()
    if s.count("(") != s.count(")"):
        missing = "')'" if s.count("(") > s.count(")") else "'('"
        c.error(pos, f"malformed atom '{s}': missing {missing}", "write it as pred(arg1, arg2); in a [..] flow list quote it or use a block list")
        return None
    m = _ATOM.match(s)
    if not m:
        c.error(pos, f"malformed atom '{s}'", "write it as pred(arg1, arg2) with names made of letters, digits and '_'")
        return None
    name, inner = m.group(1), m.group(2)
    terms = tuple(t.strip() for t in inner.split(",")) if inner is not None and inner.strip() else ()
    if any(t == "" for t in terms):
        c.error(pos, f"malformed atom '{s}': an argument is empty", "remove the extra ',' or write the missing argument")
        return None
    if scope is None:
        bad = [t for t in terms if not NAME.match(t)]
        if bad:
            c.error(pos, f"'{bad[0]}' in '{s}' is not a valid name", "use letters, digits and '_'")
            return None
        return Atom(name, terms)
    if name not in scope.predicates and (name in scope.broken_predicates or scope.any_predicate):
        return None
    if name not in scope.predicates:
        c.error(pos, f"unknown predicate '{name}' in '{s}'{_where(scope)}{did_you_mean(name, scope.predicates)}",
                f"declare it under predicates: or use one of: {', '.join(scope.predicates) or '(none declared)'}")
        return None
    arg_types = scope.predicates[name]
    if len(terms) != len(arg_types):
        c.error(pos, f"'{name}' takes {len(arg_types)} argument(s) ({', '.join(arg_types) or 'none'}) but '{s}' gives {len(terms)}",
                f"write {name}({', '.join(arg_types)}) with one name per argument")
        return None
    actual = [scope.type_of(t) for t in terms]
    if len(terms) > 1 and None not in actual and list(actual) != list(arg_types) \
            and sorted(actual) == sorted(arg_types) and not scope.variables:
        c.error(pos, f"the arguments of '{s}' are in the wrong order: {name} takes ({', '.join(arg_types)}), "
                     f"these are ({', '.join(actual)})",
                f"reorder them to match {name}({', '.join(arg_types)})")
        return None
    ok = True
    for term, expected in zip(terms, arg_types):
        ok = _check_term(term, expected, scope, pos, c, s) and ok
    return Atom(name, terms) if ok else None


def parse_literal(text: Any, scope: Scope | None = None, collector: Collector | None = None, *,
                  pos: Pos | None = None, source: str | Path = "<text>", domain: Any = None) -> tuple[Atom, bool] | None:
    """Read ``pred(a)`` or ``not pred(a)``: the atom and whether it is positive (scenario ``set:`` lists)."""
    c = collector if collector is not None else Collector(source)
    if scope is None and domain is not None:
        scope = Scope.of(domain)
    pos = pos or position_of(text)
    result = None
    if isinstance(text, str):
        s, positive = _strip_not(str(text).strip())
        atom = _parse_atom(s, scope, c, pos)
        result = (atom, positive) if atom is not None else None
    else:
        c.error(pos, f"expected an atom such as 'pred(a)' or 'not pred(a)', found {_describe(text)}", "write the atom as a string")
    if collector is None:
        c.raise_if_errors()
    return result


def _strip_not(s: str) -> tuple[str, bool]:
    positive = True
    while s.startswith("not ") or s.startswith("not(") or s.startswith("!"):
        s = s[1:] if s.startswith("!") else s[3:]
        s = s.strip()
        if s.startswith("(") and s.endswith(")"):  # not(pred(a))
            s = s[1:-1].strip()
        positive = not positive
    return s, positive


#: what YAML 1.1 (PyYAML) reads as booleans: a name such as 'on' must be quoted
YAML11_TRUE = ("true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON")
YAML11_FALSE = ("false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF")
_EXPONENT_ONLY = re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$")


def spellings(value: Any) -> set[str]:
    """The names ``value`` may have been written as (YAML 1.1 turns 'on', 'yes', 'no' ... into booleans)."""
    if isinstance(value, bool):
        return set(YAML11_TRUE if value else YAML11_FALSE)
    return {str(value)}


def yaml11_trap(value: Any) -> str:
    """An explanation and fix when ``value`` is what YAML 1.1 made of a word or a number, else ''."""
    if isinstance(value, bool):
        words = "on, yes, true" if value else "off, no, false"
        return (f" (YAML 1.1 reads the unquoted words {words} as the boolean {str(value).lower()}; "
                f"quote a name that is one of them: \"on\")")
    fix = number_fix(value)
    if fix:
        return f" (YAML 1.1 reads '{value}' as text: a number with an exponent needs a '.', {fix})"
    return ""


def number_fix(value: Any) -> str:
    """For text YAML 1.1 did not read as a number (``1e+06``): how to write it; else ''."""
    if not isinstance(value, str) or not _EXPONENT_ONLY.match(value.strip()):
        return ""
    mantissa, exponent = re.split("[eE]", value.strip())
    number = float(value)
    plain = f"{int(number)}" if number.is_integer() and abs(number) < 1e16 else f"{number!r}"
    return f"write {plain} or {mantissa}.0e{exponent}"


def _describe(value: Any) -> str:
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}{yaml11_trap(value)}"
    if isinstance(value, (int, float)):
        return f"the number {value}"
    if value is None:
        return "nothing (an empty value)"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return f"'{value}'{yaml11_trap(value)}"


def join_split_atoms(items: YList, c: Collector, what: str) -> list[tuple[Any, Pos | None]]:
    """Items of a list with their positions; report atoms that a YAML flow list split at commas.

    ``[fitted(shoe, right_foot)]`` reads as two strings ``fitted(shoe`` and ``right_foot)``:
    the pieces are reported once, with the block-list fix, and left out.
    """
    out: list[tuple[Any, Pos | None]] = []
    i = 0
    while i < len(items):
        item, pos = items[i], items.where(i)
        if isinstance(item, str) and item.count("(") > item.count(")") and getattr(items, "flow_style", False):
            j, pieces = i, [str(item).strip()]
            while j + 1 < len(items) and isinstance(items[j + 1], str) and \
                    sum(p.count("(") - p.count(")") for p in pieces) > 0:
                j += 1
                pieces.append(str(items[j]).strip())
            if sum(p.count("(") - p.count(")") for p in pieces) == 0:
                joined = ", ".join(pieces)
                c.error(pos, f"the YAML flow list [...] in {what} split the atom '{joined}' at its comma(s) into "
                             f"{', '.join(repr(p) for p in pieces)}",
                        f"write {what} as a block list, one atom per line:\n        - {joined}\n"
                        f"      or quote the atom inside the brackets: [\"{joined}\"]")
                i = j + 1
                continue
        out.append((item, pos))
        i += 1
    return out


def parse_atom_list(node: Any, scope: Scope, c: Collector, what: str, pos: Pos | None = None,
                    allow_negative: bool = False) -> list[Atom | tuple[Atom, bool]]:
    """A list of atoms (effects, init); with ``allow_negative`` items may be ``not p(..)`` (then pairs)."""
    if node is None:
        return []
    if isinstance(node, str):
        node_list = YList([node])
        node_list.item_pos = [position_of(node) or pos]
        node_list.pos = node_list.item_pos[0]
        node = node_list
    if not isinstance(node, list):
        c.error(position_of(node) or pos, f"{what} must be a list of atoms, found {_describe(node)}",
                f"write {what} as a block list:\n        - pred(a, b)")
        return []
    if not isinstance(node, YList):
        node = YList(node)
    result: list = []
    for item, ipos in join_split_atoms(node, c, what):
        if isinstance(item, str):
            s, positive = _strip_not(str(item).strip())
            if not positive and not allow_negative:
                if what.startswith("init"):
                    c.error(ipos, f"'{item}' in init: is negative, but init: lists the atoms that are true at the start",
                            "leave it out: every atom not listed in init: is false")
                else:
                    c.error(ipos, f"'{item}' in {what} is negative, but add: lists atoms that become true",
                            "put the atom (without 'not') under del: to make it false")
                continue
            atom = _parse_atom(s, scope, c, ipos)
            if atom is not None:
                result.append((atom, positive) if allow_negative else atom)
        else:
            c.error(ipos, f"expected an atom in {what}, found {_describe(item)}", "write each atom as a string: pred(a, b)")
    return result


# ----------------------------------------------------------------------------- conditions

_EQ = re.compile(r"^(.+?)\s*(==|!=)\s*(.+)$")
_COND_KEYS = ("and", "or", "not")


def parse_condition(node: Any, scope: Scope, collector: Collector | None = None, *, what: str = "condition",
                    pos: Pos | None = None, source: str | Path = "<text>") -> Condition | None:
    """Read a condition: a list (conjunction) of strings and ``{and|or|not: ...}`` mappings.

    The result of a top-level read is always an :class:`And` so that equal inputs give equal models.
    """
    c = collector if collector is not None else Collector(source)
    cond = _parse(node, scope, c, what, pos or position_of(node))
    if cond is not None and not isinstance(cond, And):
        cond = And((cond,))
    if collector is None:
        c.raise_if_errors()
    return cond


def _parse(node: Any, scope: Scope, c: Collector, what: str, pos: Pos | None) -> Condition | None:
    if isinstance(node, list):
        lst = node if isinstance(node, YList) else YList(node)
        parts, ok = [], True
        for item, ipos in join_split_atoms(lst, c, what):
            part = _parse(item, scope, c, what, ipos or pos)
            ok = ok and part is not None
            if part is not None:
                parts.append(part)
        if len(parts) != len(lst):
            ok = False
        return And(tuple(parts)) if ok else None
    if isinstance(node, dict):
        return _parse_mapping(node, scope, c, what, pos)
    if isinstance(node, str):
        return _parse_string(node, scope, c, what, pos)
    c.error(pos, f"expected a condition in {what} (such as 'pred(a)', 'not pred(a)', 'a != b'), found {_describe(node)}",
            "write each condition as a string, or use {or: [...]}, {and: [...]}, {not: ...}")
    return None


_QUANTIFIERS = {"forall": Forall, "exists": Exists}
_FORMS = "and:, or:, not:, {forall: {x: type}, holds: [...]}, {exists: {x: type}, holds: [...]} or {if: [...], then: [...]}"


def _parse_mapping(node: dict, scope: Scope, c: Collector, what: str, pos: Pos | None) -> Condition | None:
    keys = set(node)
    if keys & set(_QUANTIFIERS) or "holds" in keys:
        return _parse_quantifier(node, scope, c, what, pos)
    if keys & {"if", "then"}:
        return _parse_imply(node, scope, c, what, pos)
    if len(node) != 1:
        c.error(pos, f"a condition mapping in {what} must have exactly one key (and, or, not), found {len(node)}: "
                     f"{', '.join(map(str, node))}", "split it into several list items, e.g. - {or: [a(x), b(x)]}")
        return None
    key, value = next(iter(node.items()))
    vpos = node.where(key) if isinstance(node, YMap) else pos
    if key not in _COND_KEYS:
        c.error(node.where_key(key) if isinstance(node, YMap) else pos,
                f"unknown condition operator '{key}' in {what}{did_you_mean(key, _COND_KEYS + tuple(_QUANTIFIERS) + ('if',))}",
                f"use {_FORMS}")
        return None
    if key == "not":
        inner = _parse(value, scope, c, what, vpos)
        return negate(inner) if inner is not None else None
    if not isinstance(value, list):
        c.error(vpos, f"'{key}:' in {what} needs a list of conditions, found {_describe(value)}",
                f"write {{{key}: [cond1, cond2]}} or a block list under {key}:")
        return None
    inner = _parse(value, scope, c, what, vpos)
    if inner is None:
        return None
    assert isinstance(inner, And)
    return inner if key == "and" else Or(inner.parts)


def negate(cond: Condition) -> Condition:
    """``not cond``, written as simply as possible (a negated literal stays a literal)."""
    if isinstance(cond, And) and len(cond.parts) == 1:
        cond = cond.parts[0]
    if isinstance(cond, Lit):
        return Lit(cond.atom, not cond.positive)
    if isinstance(cond, Eq):
        return Eq(cond.left, cond.right, not cond.positive)
    return Not(cond)


def _as_and(cond: Condition) -> And:
    return cond if isinstance(cond, And) else And((cond,))


def _key_pos(node: dict, key: str, pos: Pos | None) -> Pos | None:
    return node.where_key(key) if isinstance(node, YMap) else pos


def _parse_imply(node: dict, scope: Scope, c: Collector, what: str, pos: Pos | None) -> Condition | None:
    """``{if: A, then: B}`` (A implies B) reads as ``{or: [not A, B]}``."""
    extra = [k for k in node if k not in ("if", "then")]
    missing = [k for k in ("if", "then") if k not in node]
    if extra or missing:
        c.error(_key_pos(node, str(extra[0]), pos) if extra else pos,
                f"an implication in {what} has the keys if: and then: only"
                + (f", found {', '.join(map(str, extra))}" if extra else f"; {missing[0]}: is missing"),
                "write {if: [a(x)], then: [b(x)]} (if a(x) holds, b(x) must hold)")
        return None
    vpos = node.where("if") if isinstance(node, YMap) else pos
    premise = _parse(node["if"], scope, c, what, vpos)
    conclusion = _parse(node["then"], scope, c, what, node.where("then") if isinstance(node, YMap) else pos)
    if premise is None or conclusion is None:
        return None
    return Or((negate(premise), conclusion))


def _parse_quantifier(node: dict, scope: Scope, c: Collector, what: str, pos: Pos | None) -> Condition | None:
    """``{forall: {x: type, ...}, holds: cond}`` and ``{exists: ...}``: the body sees the variables."""
    quantifiers = [k for k in node if k in _QUANTIFIERS]
    extra = [k for k in node if k not in _QUANTIFIERS and k != "holds"]
    if len(quantifiers) != 1 or extra or "holds" not in node:
        problem = ("holds: is missing" if "holds" not in node and len(quantifiers) == 1 and not extra else
                   f"it has the keys {', '.join(map(str, node))}")
        c.error(pos, f"a quantified condition in {what} needs exactly one of forall:/exists: and holds:; {problem}",
                "write {forall: {p: person}, holds: [not boarding(p)]} (or exists: instead of forall:)")
        return None
    key = quantifiers[0]
    variables = read_variables(node[key], node.where(key) if isinstance(node, YMap) else pos, scope, c, f"{key}: in {what}")
    if variables is None:
        return None
    inner_scope = replace(scope, params={**scope.params, **dict(variables)})
    body = _parse(node["holds"], inner_scope, c, what, node.where("holds") if isinstance(node, YMap) else pos)
    if body is None:
        return None
    return _QUANTIFIERS[key](variables, _as_and(body))


def read_variables(raw: Any, pos: Pos | None, scope: Scope, c: Collector, what: str) -> tuple[tuple[str, str], ...] | None:
    """Quantified variables ``{x: type}``: new names (not objects or parameters) of declared types."""
    if not isinstance(raw, dict) or not raw:
        c.error(position_of(raw) or pos, f"{what} must map variable names to types, found {_describe(raw)}",
                "write e.g. forall: {p: person, a: aircraft}")
        return None
    out, ok = [], True
    for name, typ in raw.items():
        kpos = _key_pos(raw, name, pos)
        if not isinstance(name, str) or not NAME.match(name) or not isinstance(typ, str) or not NAME.match(typ):
            c.error(kpos, f"'{name}: {typ}' in {what} is not a variable name with a type{yaml11_trap(name) or yaml11_trap(typ)}",
                    "write variable: type with names made of letters, digits and '_'")
            ok = False
            continue
        if name in scope.objects or name in scope.params:
            c.error(kpos, f"the variable '{name}' in {what} is already {'an object' if name in scope.objects else 'a parameter'}",
                    f"give the variable a new name (e.g. '{name}2')")
            ok = False
            continue
        if scope.types is not None and typ not in scope.types:
            c.error(raw.where(name) if isinstance(raw, YMap) else pos,
                    f"the variable '{name}' in {what} has the unknown type '{typ}'{did_you_mean(typ, scope.types)}",
                    f"use one of the declared types: {', '.join(sorted(scope.types)) or '(none)'}")
            ok = False
            continue
        out.append((str(name), str(typ)))
    return tuple(out) if ok else None


def _parse_string(node: str, scope: Scope, c: Collector, what: str, pos: Pos | None) -> Condition | None:
    s = str(node).strip()
    for word in (" and ", " or "):
        if word in f" {s} " and "(" in s:
            c.error(pos, f"'{s}' in {what} combines conditions with '{word.strip()}' inside one string",
                    "list the parts (a list means 'and'), or use {or: [a(x), b(x)]}")
            return None
    s, positive = _strip_not(s)
    m = _EQ.match(s) if "(" not in s else None
    if m:
        left, op, right = m.group(1).strip(), m.group(2), m.group(3).strip()
        ok = _check_term(left, None, scope, pos, c, s) & _check_term(right, None, scope, pos, c, s)
        if not ok:
            return None
        lt, rt = scope.type_of(left), scope.type_of(right)
        if lt and rt and lt != rt:
            c.warning(pos, f"'{s}' compares a {lt} with a {rt}: it is always {'false' if op == '==' else 'true'}",
                      "compare names of the same type")
        return Eq(left, right, (op == "==") == positive)
    atom = _parse_atom(s, scope, c, pos)
    return Lit(atom, positive) if atom is not None else None


# ----------------------------------------------------------------------------- writing back


def format_condition(cond: Condition) -> Any:
    """Plain data that :func:`parse_condition` reads back into an equal condition."""
    if isinstance(cond, Lit):
        return str(cond.atom) if cond.positive else f"not {cond.atom}"
    if isinstance(cond, Eq):
        return f"{cond.left} {'==' if cond.positive else '!='} {cond.right}"
    if isinstance(cond, Or):
        return {"or": [format_condition(p) for p in cond.parts]}
    if isinstance(cond, Not):
        return {"not": format_condition(cond.part)}
    if isinstance(cond, (Forall, Exists)):
        key = "forall" if isinstance(cond, Forall) else "exists"
        return {key: dict(cond.params), "holds": format_top(cond.part)}
    return {"and": [format_condition(p) for p in cond.parts]}


def format_top(cond: Condition) -> list:
    """A top-level condition as the list form (conjunction) used for ``pre:`` and ``goal:``."""
    if isinstance(cond, And):
        return [format_condition(p) for p in cond.parts]
    return [format_condition(cond)]


def format_effect(effect: CondEffect) -> dict:
    """A conditional / universal effect as the ``when:`` item :mod:`effects_parse` reads back."""
    data: dict[str, Any] = {}
    if effect.params:
        data["forall"] = dict(effect.params)
    if effect.cond != And(()):
        data["if"] = format_top(effect.cond)
    if effect.add:
        data["add"] = [str(a) for a in effect.add]
    if effect.delete:
        data["del"] = [str(a) for a in effect.delete]
    return data


def condition_text(cond: Condition) -> str:
    """A condition as one line for messages: ``not held(a) or not free(a)``."""
    if isinstance(cond, (Lit, Eq)):
        return format_condition(cond)
    if isinstance(cond, (And, Or)):
        if not cond.parts:
            return "true" if isinstance(cond, And) else "false"
        word = " and " if isinstance(cond, And) else " or "
        parts = [condition_text(p) for p in cond.parts]
        return word.join(f"({t})" if isinstance(p, (And, Or)) and len(p.parts) > 1 else t for p, t in zip(cond.parts, parts))
    if isinstance(cond, Not):
        return f"not ({condition_text(cond.part)})"
    key = "forall" if isinstance(cond, Forall) else "exists"
    return f"{key} {', '.join(f'{v}: {t}' for v, t in cond.params)}: ({condition_text(cond.part)})"
