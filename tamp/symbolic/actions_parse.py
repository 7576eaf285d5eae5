"""Read one action of a symbolic domain: parameters, precondition, outcomes, primitive, speech, reward."""

from __future__ import annotations

import string
from dataclasses import dataclass
from typing import Any, Mapping

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import Pos, YList, YMap, position_of
from .conditions_parse import Scope, parse_atom_list, parse_condition, spellings
from .model import STYLE_MODES, TRUE, Action, Outcome, PrimitiveBinding, Prob
from .probability_parse import check_distribution, parse_prob
from .effects_parse import flatten_nested, read_reward, read_when
from .rewards_parse import read_action_reward, read_penalties
from .sections import check_keys, describe, flow_split, misspelled, want_bool, want_map, want_name, want_text

ACTION_KEYS = ("params", "pre", "outcomes", "reward", "penalty", "primitive", "speech", "inform", "plain", "description")
OUTCOME_KEYS = ("name", "p", "add", "del", "why", "person", "reward", "when", "outcomes")
PRIMITIVE_KEYS = ("name", "frames")


@dataclass(frozen=True)
class Context:
    """What an action may refer to (from the domain's other sections)."""

    types: tuple[str, ...] | None  # None: the types: section is broken (already reported), not checked
    predicates: Mapping[str, tuple[str, ...]]
    objects: Mapping[str, str]
    speed_levels: tuple[str, ...]
    verbosity_levels: tuple[str, ...]
    primitives: tuple[str, ...] | None  # None: no primitives: section, names are not checked
    broken_predicates: frozenset[str] = frozenset()
    broken_terms: frozenset[str] = frozenset()
    any_predicate: bool = False
    any_term: bool = False
    reactions: tuple[str, ...] | None = None  # person reactions outcomes may name; None: not checked
    type_parents: tuple[tuple[str, str], ...] = ()  # (subtype, parent)
    axes: Mapping[str, tuple[str, ...]] | None = None  # every preference axis -> levels (reward rules test them)
    horizon: int | None = None  # a finite horizon allows positive rewards

    def scope(self, params: Mapping[str, str], broken_params: set[str], what: str) -> Scope:
        return Scope(self.predicates, self.objects, dict(params), what, False, self.broken_predicates,
                     self.broken_terms | frozenset(broken_params), self.any_predicate,
                     self.any_term or "*" in broken_params, dict(self.type_parents),
                     frozenset(self.types) if self.types is not None else None)


def read_action(name: str, node: Any, pos: Pos | None, ctx: Context, c: Collector) -> Action | None:
    """One action, or None when it has problems (all reported)."""
    what = f"action '{name}'"
    node = want_map(node, pos, c, what, "a mapping with params:, pre:, outcomes: and primitive: or speech:")
    if node is None:
        return None
    before = len(c.errors)
    if flow_split(node, c, what):
        return None
    check_keys(node, ACTION_KEYS, c, what)
    params, broken = _params(node, ctx, c, what)
    scope = ctx.scope(params, broken, what)
    pre = TRUE
    if node.get("pre") is not None:
        pre = parse_condition(node["pre"], scope, c, what=f"pre: of {what}", pos=node.where("pre"))
    outcomes = _outcomes(node, scope, ctx, c, what)
    if "primitive" not in node:
        for outcome in outcomes or ():
            if outcome.prob.mode in STYLE_MODES:
                c.error(node.where("outcomes"), f"outcome '{outcome.name}' of {what} depends on the {outcome.prob.mode}, "
                        f"but {what} is not a motion, so the planner chooses no speed or verbosity for it",
                        "give its p: as a number (or rest)")
    axes = ctx.axes if ctx.axes is not None else {"speed": ctx.speed_levels, "verbosity": ctx.verbosity_levels}
    reward, rules = read_action_reward(node, what, "primitive" in node, axes, ctx.horizon, c)
    penalties = read_penalties(node, what, "primitive" in node, c)
    primitive = _primitive(node, params, scope, ctx, c, what) if "primitive" in node else None
    speech = _template(node, "speech", params, scope, c, what)
    inform = _template(node, "inform", params, scope, c, what)
    if "primitive" in node and "speech" in node:
        c.error(node.where_key("speech"), f"{what} has both primitive: and speech:; a motion speaks through inform:",
                "rename speech: to inform: (said before the motion when the user likes to be informed), or split the action")
    plain = bool(want_bool(node["plain"], node.where("plain"), c, f"plain: of {what}")) if "plain" in node else False
    if plain and ("primitive" in node or "speech" in node):
        c.error(node.where_key("plain"), f"{what} is plain: true but also has {'primitive:' if 'primitive' in node else 'speech:'}",
                "drop plain: (a motion or an ask action is not plain), or drop the primitive:/speech:")
    if "primitive" not in node and "speech" not in node and not plain:
        c.error(node.pos, f"{what} has neither primitive: (a motion) nor speech: (an ask action)",
                "add primitive: {name: <primitive>, frames: {target: <param>}} or speech: \"<what the robot says>\"; "
                "for an action that is neither (e.g. from PPDDL) write plain: true")
    if "inform" in node and "primitive" not in node:
        c.error(node.where_key("inform"), f"inform: of {what} is only used before motions, but it has no primitive:",
                "use speech: for what an ask action says, or add a primitive:")
    want_text(node.get("description", ""), node.where("description"), c, f"description: of {what}")  # checked, not kept
    _unused_params(node, params, pre, outcomes, primitive, speech, inform, c, what)
    if len(c.errors) > before or outcomes is None:
        return None
    return Action(name, tuple(params.items()), pre, tuple(outcomes), reward if reward is not None else -1.0,
                  primitive, speech, inform, plain, rules, penalties)


def _params(node: YMap, ctx: Context, c: Collector, what: str) -> tuple[dict[str, str], set[str]]:
    """The parameters (name -> type) and the names whose declaration is broken (reported)."""
    params: dict[str, str] = {}
    broken: set[str] = set()
    if "params" not in node or node["params"] is None:
        return params, broken
    raw = want_map(node["params"], node.where("params"), c, f"params: of {what}", "{s: shoe, f: foot} (parameter: type)")
    for key, typ in (raw or {}).items():
        pname = want_name(key, raw.where_key(key), c, f"a parameter of {what}")
        tname = want_name(typ, raw.where(key), c, f"the type of parameter '{key}' of {what}")
        if pname is None or tname is None:
            broken.update(spellings(key))
            continue
        if ctx.types is not None and tname not in ctx.types:
            broken.add(pname)
            c.error(raw.where(key), f"parameter '{pname}' of {what} has unknown type '{tname}'{did_you_mean(tname, ctx.types)}",
                    f"use one of the declared types: {', '.join(ctx.types) or '(none)'}")
            continue
        if pname in ctx.objects:
            broken.add(pname)
            c.error(raw.where_key(key), f"parameter '{pname}' of {what} has the same name as an object, so its atoms would be ambiguous",
                    f"rename the parameter (e.g. '{pname[0]}' or '{pname}_')")
            continue
        params[pname] = tname
    if raw is None:
        broken.add("*")
    return params, broken


def _outcome_items(node: YMap, c: Collector, what: str) -> list[tuple[str | None, Any, Pos | None]] | None:
    """Outcomes as (name from a mapping key or None, spec, position); list or mapping form."""
    raw = node["outcomes"]
    if isinstance(raw, YList):
        return [(None, item, raw.where(i)) for i, item in enumerate(raw)]
    if isinstance(raw, YMap):
        return [(k, v, raw.where_key(k)) for k, v in raw.items()]
    c.error(position_of(raw) or node.where("outcomes"), f"outcomes: of {what} must be a list, found {describe(raw)}",
            "write outcomes as a block list:\n        - {name: done, p: 0.9, add: [pred(x)]}\n        - {name: failed, p: rest}")
    return None


def _outcomes(node: YMap, scope: Scope, ctx: Context, c: Collector, what: str) -> list[Outcome] | None:
    if "outcomes" not in node:
        if misspelled(node, "outcomes", ACTION_KEYS):
            return None  # the misspelt key is reported already
        c.error(node.pos, f"{what} has no outcomes:", "add outcomes:, e.g.\n        - {name: done, p: 1, add: [pred(x)]}")
        return None
    items = _outcome_items(node, c, what)
    if items is None:
        return None
    if not items:
        c.error(node.where("outcomes"), f"outcomes: of {what} is empty", "give at least one outcome with p: 1")
        return None
    outcomes, seen, ok = [], {}, True
    probs: list[tuple[str, Prob, Pos | None]] = []
    for i, (key_name, spec, opos) in enumerate(items, start=1):
        flat = _outcome(i, key_name, spec, opos, scope, ctx, c, what)
        if flat is None:
            ok = False
            continue
        for out in flat:
            if out.name in seen:
                c.error(opos, f"{what} has two outcomes named '{out.name}' (the first at line {seen[out.name][0] if seen[out.name] else '?'})",
                        "give each outcome of an action its own name:")
                ok = False
                continue
            seen[out.name] = opos
            outcomes.append(out)
            probs.append((out.name, out.prob, opos))
    if not ok:
        return None
    if not check_distribution(probs, ctx.speed_levels, ctx.verbosity_levels, c, node.where("outcomes"), what):
        return None
    return outcomes


def _outcome(index: int, key_name: str | None, spec: Any, pos: Pos | None, scope: Scope, ctx: Context,
             c: Collector, what: str) -> list[Outcome] | None:
    """One outcome, or the outcomes its nested ``outcomes:`` flatten into; None when it has problems."""
    spec = want_map(spec, pos, c, f"outcome {index} of {what}", "{name: done, p: 0.9, add: [pred(x)], del: [other(x)]}")
    if spec is None:
        return None
    before = len(c.errors)
    if flow_split(spec, c, f"outcome {index} of {what}"):
        return None
    check_keys(spec, OUTCOME_KEYS, c, f"outcome {index} of {what}")
    if key_name is not None and "name" in spec:
        c.error(spec.where_key("name"), f"outcome '{key_name}' of {what} is named by its key, so name: is not used here",
                "remove name: (or write outcomes as a list of {name: ..., p: ...})")
    name = key_name if key_name is not None else spec.get("name", f"outcome{index}")
    name = want_name(name, spec.where("name") if key_name is None else pos, c, f"the name of outcome {index} of {what}")
    label = f"outcome '{name or index}' of {what}"
    prob = None
    if "p" not in spec:
        c.error(spec.pos, f"{label} has no probability p:", "add p: <number between 0 and 1>, a speed table, or p: rest")
    else:
        prob = parse_prob(spec["p"], spec.where("p"), ctx.speed_levels, ctx.verbosity_levels, c, label)
    add = parse_atom_list(spec.get("add"), scope, c, f"add: of {label}", spec.where("add"))
    delete = parse_atom_list(spec.get("del"), scope, c, f"del: of {label}", spec.where("del"))
    both = set(add) & set(delete)
    for atom in sorted(both):
        c.warning(spec.where("del"), f"{label} both adds and deletes {atom}; the add wins", "keep it in only one of add: and del:")
    why = want_text(spec.get("why", ""), spec.where("why"), c, f"why: of {label}") or ""
    person = None
    if "person" in spec and spec["person"] is not None:
        person = want_name(spec["person"], spec.where("person"), c, f"person: of {label}")
        known = ctx.reactions
        if person is not None and known is not None and person not in known:
            c.error(spec.where("person"), f"unknown person reaction '{person}' in {label}{did_you_mean(person, known)}",
                    f"use one of: {', '.join(known)} (the scene's reaction vocabulary; declare a new one under "
                    "person: reactions: in scene.yaml)")
            person = None
    reward = read_reward(spec, c, label)
    when = read_when(spec, scope, c, label)
    if len(c.errors) > before or prob is None or name is None:
        return None
    outcome = Outcome(name, prob, tuple(add), tuple(a for a in delete if a not in both), why, person, reward, when)
    if "outcomes" not in spec:
        return [outcome]
    return flatten_nested(outcome, spec, lambda i, item, ipos: _outcome(i, None, item, ipos, scope, ctx, c, label),
                          c, label, ctx.speed_levels, ctx.verbosity_levels)


def _primitive(node: YMap, params: dict[str, str], scope: Scope, ctx: Context, c: Collector,
               what: str) -> PrimitiveBinding | None:
    raw, pos = node["primitive"], node.where("primitive")
    if isinstance(raw, str):  # shorthand: primitive: approach_foot
        raw_map = YMap(name=raw)
        raw_map.pos, raw_map.value_pos = pos, {"name": pos}
        raw = raw_map
    raw = want_map(raw, pos, c, f"primitive: of {what}", "{name: approach_foot, frames: {target: f}}")
    if raw is None:
        return None
    check_keys(raw, PRIMITIVE_KEYS, c, f"primitive: of {what}")
    if "name" not in raw:
        c.error(raw.pos, f"primitive: of {what} has no name:", "add name: <primitive name>")
        return None
    pname = want_name(raw["name"], raw.where("name"), c, f"the primitive name of {what}")
    if pname is not None and ctx.primitives is not None and pname not in ctx.primitives:
        c.error(raw.where("name"), f"{what} uses primitive '{pname}', which the primitives: section does not declare"
                                   f"{did_you_mean(pname, ctx.primitives)}",
                f"declare it under primitives: ({pname}: {{demos: demos/{pname}, model: tp-hsmm, states: 6}}) or use one of: "
                f"{', '.join(ctx.primitives) or '(none)'}")
        pname = None
    frames: list[tuple[str, str]] = []
    if "frames" in raw and raw["frames"] is not None:
        fr = want_map(raw["frames"], raw.where("frames"), c, f"frames: of {what}", "{target: f} (frame role: parameter or object)")
        for role, ref in (fr or {}).items():
            rname = want_name(role, fr.where_key(role), c, f"a frame role of {what}")
            ref_name = want_name(ref, fr.where(role), c, f"frame '{role}' of {what}")
            if rname is None or ref_name is None or ref_name in scope.broken_terms or scope.any_term:
                continue
            if ref_name not in params and ref_name not in ctx.objects:
                c.error(fr.where(role), f"frame '{rname}' of {what} names '{ref_name}', which is neither a parameter nor an object"
                                        f"{did_you_mean(ref_name, list(params) + list(ctx.objects))}",
                        f"use a parameter ({', '.join(params) or 'none'}) or an object ({', '.join(ctx.objects) or 'none'})")
                continue
            frames.append((rname, ref_name))
    return PrimitiveBinding(pname, tuple(frames)) if pname is not None else None


def _template(node: YMap, key: str, params: dict[str, str], scope: Scope, c: Collector, what: str) -> str | None:
    if key not in node:
        return None
    text = want_text(node[key], node.where(key), c, f"{key}: of {what}")
    if text is None:
        return None
    if not text.strip():
        c.error(node.where(key), f"{key}: of {what} is empty", "write what the robot says")
        return None
    try:
        fields = [f for _, f, _, _ in string.Formatter().parse(text) if f is not None]
    except ValueError as exc:
        c.error(node.where(key), f"{key}: of {what} has a malformed placeholder ({exc})",
                "write placeholders as {param}; write {{ and }} for literal braces")
        return None
    for f in fields:
        if f not in params and f not in scope.broken_terms:
            hint = did_you_mean(f, params)
            c.error(node.where(key), f"{key}: of {what} uses the placeholder {{{f}}}, which is not a parameter{hint}",
                    f"use one of the parameters: {', '.join('{' + p + '}' for p in params) or '(the action has none)'}")
    return text


def _unused_params(node: YMap, params: dict[str, str], pre, outcomes, primitive, speech, inform, c: Collector, what: str) -> None:
    used: set[str] = set()
    text = repr(pre) + repr(outcomes) + repr(primitive) + (speech or "") + (inform or "")
    for p in params:
        if f"'{p}'" in text or "{" + p + "}" in text:
            used.add(p)
    for p in params:
        if p not in used and outcomes is not None:
            c.warning(node.where("params"), f"parameter '{p}' of {what} is not used", "remove it, or use it in pre:, the effects or the frames")
