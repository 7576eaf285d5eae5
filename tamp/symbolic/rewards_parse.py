"""Read an action's ``reward:`` (a number or rules) and ``penalty:`` (per-action preference weights)."""

from __future__ import annotations

from typing import Any, Mapping

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import Pos, YList, YMap, position_of
from .model import MATCH, MISMATCH, RewardRule
from .sections import check_keys, describe, want_map, want_name, want_number

RULE_KEYS = ("if", "r")
RULE_EXAMPLE = ("a number such as -1, or rules (the first whose if: holds gives the reward):\n"
                "        reward:\n          - {if: {speed: match}, r: 10}\n          - {if: {user.information: always}, r: 15}\n"
                "          - r: -1")


def read_action_reward(node: YMap, what: str, motion: bool, axes: Mapping[str, tuple[str, ...]], horizon: int | None,
                c: Collector) -> tuple[float | None, tuple[RewardRule, ...]]:
    """(the constant reward or the rules' fallback, the rules); None when broken (reported)."""
    if "reward" not in node:
        return -1.0, ()
    raw, pos = node["reward"], node.where("reward")
    if not isinstance(raw, YList):
        value = want_number(raw, pos, c, f"reward: of {what}", RULE_EXAMPLE)
        if value is not None and not _sign_ok(value, pos, horizon, c, f"reward: of {what}"):
            return None, ()
        return value, ()
    rules: list[RewardRule] = []
    for i, item in enumerate(raw):
        rule = _rule(item, raw.where(i), f"reward rule {i + 1} of {what}", motion, axes, horizon, c)
        if rule is not None:
            rules.append(rule)
    if not raw:
        c.error(pos, f"reward: of {what} is an empty list", f"write {RULE_EXAMPLE}")
        return None, ()
    if len(rules) != len(raw):
        return None, ()
    if rules[-1].tests:
        c.error(raw.where(len(raw) - 1), f"the last reward rule of {what} has an if:, so some steps would have no reward",
                "end the rules with one that always holds, e.g. - r: -1")
        return None, ()
    return rules[-1].value, tuple(rules[:-1])


def _sign_ok(value: float, pos: Pos | None, horizon: int | None, c: Collector, what: str) -> bool:
    if horizon is None and value >= 0:
        c.error(pos, f"{what} is {value:g}, but it must be negative (it is the action's cost)",
                f"write a negative number such as reward: -{value if value > 0 else 1:g}; the planner subtracts the "
                "preference penalties from it (positive rewards need a finite horizon: add horizon: <steps>)")
        return False
    return True


def _rule(item: Any, pos: Pos | None, what: str, motion: bool, axes: Mapping[str, tuple[str, ...]],
          horizon: int | None, c: Collector) -> RewardRule | None:
    spec = want_map(item, pos, c, what, "{if: {speed: match}, r: 10}")
    if spec is None:
        return None
    before = len(c.errors)
    check_keys(spec, RULE_KEYS, c, what)
    if "r" not in spec:
        c.error(spec.pos, f"{what} has no r: (the reward it gives)", "add r: <number>, e.g. {if: {speed: match}, r: 10}")
        return None
    value = want_number(spec["r"], spec.where("r"), c, f"r: of {what}")
    if value is not None:
        _sign_ok(value, spec.where("r"), horizon, c, f"r: of {what}")
    tests: list[tuple[str, tuple[str, ...]]] = []
    if spec.get("if") is not None:
        cond = want_map(spec["if"], spec.where("if"), c, f"if: of {what}", "{speed: match, user.information: always}")
        for key, val in (cond or {}).items():
            test = _test(str(key), val, cond.where_key(key), cond.where(key), what, motion, axes, c)
            if test is not None:
                tests.append(test)
    if len(c.errors) > before or value is None:
        return None
    return RewardRule(value, tuple(tests))


def _test(key: str, value: Any, kpos: Pos | None, vpos: Pos | None, what: str, motion: bool,
          axes: Mapping[str, tuple[str, ...]], c: Collector) -> tuple[str, tuple[str, ...]] | None:
    user = key.startswith("user.")
    axis = key[len("user."):] if user else key
    chosen = ("speed", "verbosity")
    if axis not in axes:
        c.error(kpos, f"if: of {what} tests '{key}', which names no preference axis{did_you_mean(axis, list(axes))}",
                f"test the chosen level ({', '.join(chosen)}) or the user's (user.<axis>: {', '.join(axes)})")
        return None
    if not user and (axis not in chosen or not motion):
        c.error(kpos, f"if: of {what} tests the chosen {axis}, but " +
                ("only motions have a chosen speed and verbosity" if axis in chosen else
                 f"the robot does not choose a {axis} level; it is the user's"),
                f"test the user's level instead: user.{axis}: <level>")
        return None
    values = value if isinstance(value, list) else [value]
    names = []
    for v in values:
        name = want_name(v, position_of(v) or vpos, c, f"a level tested by {key} in {what}")
        if name is None:
            return None
        allowed = axes[axis] + (() if user else (MATCH, MISMATCH))
        if name not in allowed:
            c.error(position_of(v) or vpos, f"{key}: '{name}' in {what} is not a {axis} level{did_you_mean(name, allowed)}",
                    f"use {', '.join(allowed)}" + ("" if user else " (match / mismatch: the chosen level against the user's)"))
            return None
        names.append(name)
    if len(names) > 1 and set(names) & {MATCH, MISMATCH}:
        c.error(vpos, f"{key} in {what} lists match or mismatch beside levels", f"write {key}: match, or a list of levels")
        return None
    return key, tuple(names)


def read_penalties(node: YMap, what: str, motion: bool, c: Collector) -> tuple[tuple[str, float], ...]:
    """``penalty: {speed: 5, verbosity: 0}``: this action's weight of a mismatch (default: the axis's penalty)."""
    if node.get("penalty") is None:
        return ()
    raw = want_map(node["penalty"], node.where("penalty"), c, f"penalty: of {what}", "{speed: 5, verbosity: 0}")
    if raw is None:
        return ()
    if not motion:
        c.error(node.where_key("penalty"), f"penalty: of {what} weighs a speed or verbosity mismatch, but {what} is not a motion",
                "remove it (only motions have a speed and verbosity), or give the action a primitive:")
        return ()
    out = []
    for key, val in raw.items():
        if key not in ("speed", "verbosity"):
            c.error(raw.where_key(key), f"penalty: of {what} names '{key}'{did_you_mean(str(key), ['speed', 'verbosity'])}; "
                    "a penalty weighs the chosen speed or verbosity against the user's", "use speed: or verbosity:")
            continue
        v = want_number(val, raw.where(key), c, f"the {key} penalty of {what}")
        if v is not None and v < 0:
            c.error(raw.where(key), f"the {key} penalty of {what} is {describe(val)}; it must be >= 0", "write e.g. 0 or 5")
        elif v is not None:
            out.append((str(key), v))
    return tuple(out)
