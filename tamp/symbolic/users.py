"""Load a user model (``users/*.yaml``): preferred speed and verbosity, and how the person really responds."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..errors import Collector, InputError
from ..errors import did_you_mean
from ..yamlsource import YMap, load_file
from .model import STYLE_MODES, Prob, SymbolicDomain, UserModel
from .probability_parse import check_distribution, parse_prob
from .sections import check_keys, want_map, want_name, want_number, want_text

USER_KEYS = ("name", "description", "speed", "verbosity", "adapt", "responses", "actual")
ADAPTATIONS = ("bayes", "heuristic")
UNKNOWN = "unknown"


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
    axes = {"speed": domain.speed.levels, "verbosity": domain.verbosity.levels, **{a.name: a.levels for a in domain.axes}}
    check_keys(node, USER_KEYS + tuple(a.name for a in domain.axes), c, "the user file")
    name = want_name(node.get("name", Path(source).stem), node.where("name"), c, "name:")
    description = want_text(node.get("description", ""), node.where("description"), c, "description:") or ""
    # per axis: the stated level, or a prior over the levels (unknown: uniform)
    stated: dict[str, str] = {}
    priors: dict[str, dict[str, float]] = {}
    for axis, levels in axes.items():
        got = _level(node, axis, levels, axis in ("speed", "verbosity"), c)
        if isinstance(got, dict):
            priors[axis] = got
        elif got is not None:
            stated[axis] = got
    adapt, adaptation = _adapt(node, c)
    actual = _actual(node, axes, priors, c)
    belief_axes = tuple(priors)
    belief = _joint(priors)
    guess = {axis: max(prior, key=prior.get) for axis, prior in priors.items()}  # the most probable level
    speed = stated.get("speed", guess.get("speed"))
    verbosity = stated.get("verbosity", guess.get("verbosity"))
    speeds = tuple(priors["speed"]) if "speed" in priors else (speed,) if speed is not None else None
    responses = _responses(node, domain, speeds, name or "this user", c)
    c.raise_if_errors()
    levels = tuple(sorted((k, v) for k, v in {**guess, **stated}.items() if k not in ("speed", "verbosity")))
    return UserModel(name, speed, verbosity, responses, adapt, Path(source), description, levels, belief_axes, belief,
                     adaptation, actual)


def _level(node: YMap, key: str, levels: tuple[str, ...], required: bool, c: Collector) -> str | dict[str, float] | None:
    """The stated level, a prior {level: probability}, or None (a problem, reported)."""
    if key not in node:
        if len(levels) == 1:
            return levels[0]
        if not required:
            return {lv: 1.0 / len(levels) for lv in levels}
        c.error(node.pos, f"the user file has no {key}:", f"add {key}: <one of {', '.join(levels)}> (or {key}: {UNKNOWN})")
        return None
    raw = node[key]
    if isinstance(raw, YMap):
        return _prior(raw, key, levels, c)
    value = want_name(raw, node.where(key), c, f"{key}:")
    if value == UNKNOWN and UNKNOWN not in levels:
        return {lv: 1.0 / len(levels) for lv in levels}
    if value is not None and value not in levels:
        c.error(node.where(key), f"{key}: is '{value}', which is not a {key} level of the domain{did_you_mean(value, levels)}",
                f"use one of: {', '.join(levels)}, {UNKNOWN} (a uniform prior), or {{prior: {{{levels[0]}: 0.5, ...}}}}")
        return None
    return value


def _prior(raw: YMap, key: str, levels: tuple[str, ...], c: Collector) -> dict[str, float] | None:
    check_keys(raw, ("prior",), c, f"{key}:")
    table = want_map(raw.get("prior"), raw.where("prior") or raw.pos, c, f"prior: of {key}:",
                     "{" + ", ".join(f"{lv}: {1 / len(levels):.2g}" for lv in levels) + "}")
    if table is None:
        return None
    prior: dict[str, float] = {}
    for lv, p in table.items():
        if lv not in levels:
            c.error(table.where_key(lv), f"prior: of {key}: names '{lv}', which is not a {key} level{did_you_mean(lv, levels)}",
                    f"use the levels {', '.join(levels)}")
            return None
        v = want_number(p, table.where(lv), c, f"the prior of {key} {lv}")
        if v is None or not 0.0 <= v <= 1.0:
            if v is not None:
                c.error(table.where(lv), f"the prior of {key} {lv} is {p}, outside [0, 1]", "give a probability such as 0.3")
            return None
        prior[str(lv)] = v
    total = sum(prior.values())
    if abs(total - 1.0) > 1e-9:
        c.error(table.pos, f"the prior of {key}: sums to {total:.6g}, not 1", "make the probabilities sum to 1 (levels left out get 0)")
        return None
    return {lv: prior.get(lv, 0.0) for lv in levels if prior.get(lv, 0.0) > 0.0}


def _actual(node: YMap, axes: dict[str, tuple[str, ...]], priors: dict[str, dict[str, float]],
            c: Collector) -> tuple[tuple[str, str], ...]:
    """``actual: {speed: slow}``: how the simulated person really is on axes the robot is unsure of."""
    if node.get("actual") is None:
        return ()
    raw = want_map(node["actual"], node.where("actual"), c, "actual:", "{speed: slow}")
    out = []
    for axis, level in (raw or {}).items():
        if axis not in priors:
            c.error(raw.where_key(axis), f"actual: gives '{axis}', which this user does not leave unknown"
                                         f"{did_you_mean(str(axis), list(priors))}",
                    "give actual levels only for axes written as unknown or {prior: ...}" if priors else
                    "remove actual: (every preference is stated)")
            continue
        name = want_name(level, raw.where(axis), c, f"actual: {axis}:")
        if name is not None and name not in axes[axis]:
            c.error(raw.where(axis), f"actual: {axis}: is '{name}', which is not a {axis} level{did_you_mean(name, axes[axis])}",
                    f"use one of: {', '.join(axes[axis])}")
        elif name is not None:
            out.append((str(axis), name))
    return tuple(out)


def _joint(priors: dict[str, dict[str, float]]) -> tuple[tuple[tuple[str, ...], float], ...]:
    """The product of independent priors as a joint belief over user types."""
    if not priors:
        return ()
    joint = [((), 1.0)]
    for prior in priors.values():
        joint = [(values + (lv,), w * p) for values, w in joint for lv, p in prior.items()]
    return tuple(joint)


def _adapt(node: YMap, c: Collector) -> tuple[bool, str]:
    """adapt: true (Bayes), false, bayes or heuristic (the two-evidence rule)."""
    raw = node.get("adapt", True)
    if isinstance(raw, bool):
        return raw, ADAPTATIONS[0]
    if isinstance(raw, str) and raw in ADAPTATIONS:
        return True, str(raw)
    c.error(node.where("adapt"), f"adapt: must be true or false (or the rule: {' or '.join(ADAPTATIONS)}), found {raw!r}",
            "write adapt: bayes (the default), adapt: heuristic (two adverse reactions in a row), or adapt: false")
    return True, ADAPTATIONS[0]


def _responses(node: YMap, domain: SymbolicDomain, speeds: tuple[str, ...] | None, who: str, c: Collector) -> tuple:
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
        if speeds is not None and check_distribution(combined, domain.speed.levels, domain.verbosity.levels, c,
                                                     raw.where_key(act_name), f"{what} (with the domain's other outcomes)",
                                                     user_speeds=speeds, who=who):
            result.append((str(act_name), tuple(overrides.items())))
    return tuple(result)
