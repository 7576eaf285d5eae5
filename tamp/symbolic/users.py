"""Load a user model (``users/*.yaml``): preferred speed and verbosity, and how the person really responds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import Collector, InputError
from ..errors import did_you_mean
from ..yamlsource import YMap, load_file
from .model import STYLE_MODES, Prob, SymbolicDomain, UserModel
from .probability_parse import check_distribution, parse_prob
from .sections import check_keys, want_bool, want_map, want_name, want_text

USER_KEYS = ("name", "description", "speed", "verbosity", "adapt", "responses")


def load_user(path: Path, domain: SymbolicDomain) -> UserModel:
    """Read and check a user file against ``domain`` (levels, action and outcome names, distributions)."""
    path = Path(path)
    node = load_file(path, "user file", finite=True)
    return read_user(node, path, domain)


def read_user(node: Any, source: Path, domain: SymbolicDomain) -> UserModel:
    """The user model in an already parsed ``node`` (e.g. a ``user:`` mapping inside a scenario)."""
    c = Collector(source)
    if not isinstance(node, YMap):
        raise InputError.at(source, 1, 1, "a user file must be a mapping (name:, speed:, verbosity:, ...)",
                            "write e.g.\n        name: default\n        speed: medium\n        verbosity: informative")
    check_keys(node, USER_KEYS, c, "the user file")
    name = want_name(node.get("name", Path(source).stem), node.where("name"), c, "name:")
    description = want_text(node.get("description", ""), node.where("description"), c, "description:") or ""
    speed = _level(node, "speed", domain.speed.levels, c)
    verbosity = _level(node, "verbosity", domain.verbosity.levels, c)
    adapt = want_bool(node.get("adapt", True), node.where("adapt"), c, "adapt:")
    responses = _responses(node, domain, speed, name or "this user", c)
    c.raise_if_errors()
    return UserModel(name, speed, verbosity, responses, bool(adapt), Path(source), description)


def _level(node: YMap, key: str, levels: tuple[str, ...], c: Collector) -> str | None:
    if key not in node:
        c.error(node.pos, f"the user file has no {key}:", f"add {key}: <one of {', '.join(levels)}>")
        return None
    value = want_name(node[key], node.where(key), c, f"{key}:")
    if value is not None and value not in levels:
        c.error(node.where(key), f"{key}: is '{value}', which is not a {key} level of the domain{did_you_mean(value, levels)}",
                f"use one of: {', '.join(levels)}")
        return None
    return value


def _responses(node: YMap, domain: SymbolicDomain, speed: str | None, who: str, c: Collector) -> tuple:
    if node.get("responses") is None:
        return ()
    raw = want_map(node["responses"], node.where("responses"), c, "responses:",
                   "{approach_foot: {pulled_back: {slow: 0.3, medium: 0.1, quick: 0.05}}}")
    actions = {a.name: a for a in domain.actions}
    result = []
    for act_name, table in (raw or {}).items():
        if act_name not in actions:
            c.error(raw.where_key(act_name), f"responses: names the action '{act_name}', which the domain does not have"
                                             f"{did_you_mean(act_name, actions)}",
                    f"use one of: {', '.join(actions)}")
            continue
        act = actions[act_name]
        what = f"action '{act_name}' in responses:"
        tm = want_map(table, raw.where(act_name), c, what, "{outcome_name: probability}")
        if tm is None:
            continue
        outs = {o.name: o for o in act.outcomes}
        overrides: dict[str, Prob] = {}
        for out_name, value in tm.items():
            if out_name not in outs:
                c.error(tm.where_key(out_name), f"action '{act_name}' has no outcome '{out_name}'{did_you_mean(out_name, outs)}",
                        f"use one of its outcomes: {', '.join(outs)}")
                continue
            if outs[out_name].prob.mode == "rest":
                c.error(tm.where_key(out_name), f"outcome '{out_name}' of '{act_name}' takes the rest (p: rest), so it cannot be set",
                        "set the other outcomes; the rest outcome absorbs the difference")
                continue
            prob = parse_prob(value, tm.where(out_name), domain.speed.levels, domain.verbosity.levels, c,
                              f"outcome '{out_name}' of '{act_name}' in responses:", allow_rest=False)
            if prob is not None and prob.mode in STYLE_MODES and act.primitive is None:
                c.error(tm.where(out_name), f"outcome '{out_name}' of '{act_name}' depends on the {prob.mode}, "
                        f"but '{act_name}' is not a motion and has no speed or verbosity", "give a number")
            elif prob is not None:
                overrides[str(out_name)] = prob
        if len(overrides) != len(tm):
            continue
        combined = [(o.name, overrides.get(o.name, o.prob), tm.where_key(o.name) if o.name in overrides else raw.where_key(act_name))
                    for o in act.outcomes]
        if speed is not None and check_distribution(combined, domain.speed.levels, domain.verbosity.levels, c,
                                                    raw.where_key(act_name), f"{what} (with the domain's other outcomes)",
                                                    user_speeds=(speed,), who=who):
            result.append((str(act_name), tuple(overrides.items())))
    return tuple(result)
