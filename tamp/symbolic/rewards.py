"""The reward of a step: the action's reward rules (or constant) minus the preference penalties of eq. (1),
in expectation over what the robot believes about the person (a user-type mixture)."""

from __future__ import annotations

from .model import MATCH, MISMATCH, Action, RewardRule, SymbolicDomain, UserModel


def step_reward(domain: SymbolicDomain, user: UserModel, action: Action, speed: str | None,
                verbosity: str | None) -> float:
    """The expected reward of ``action`` at this speed and verbosity over the user's types."""
    return sum(w * type_reward(domain, t, action, speed, verbosity) for t, w in user.types())


def type_reward(domain: SymbolicDomain, user: UserModel, action: Action, speed: str | None,
                verbosity: str | None) -> float:
    """Eq. (1) for one user type: R_d (the first rule that holds) minus the per-action weighted penalties."""
    r = rule_reward(action, user, speed, verbosity)
    if action.is_motion:
        if speed != user.speed:
            r -= action.penalty("speed", domain.speed.penalty)
        if verbosity is not None and verbosity != user.verbosity:  # None: motions never speak first
            r -= action.penalty("verbosity", domain.verbosity.penalty)
    return r


def rule_reward(action: Action, user: UserModel, speed: str | None, verbosity: str | None) -> float:
    for rule in action.reward_rules:
        if _holds(rule, user, speed, verbosity):
            return rule.value
    return float(action.reward)


def _holds(rule: RewardRule, user: UserModel, speed: str | None, verbosity: str | None) -> bool:
    chosen = {"speed": speed, "verbosity": verbosity}
    for key, values in rule.tests:
        if key.startswith("user."):
            if user.level(key[len("user."):]) not in values:
                return False
            continue
        level, wanted = chosen[key], user.level(key)
        if values == (MATCH,):
            ok = level == wanted
        elif values == (MISMATCH,):
            ok = level != wanted
        else:
            ok = level in values
        if not ok:
            return False
    return True
