"""Actions that tie everywhere for a user: the same parameters, precondition, effects and
probabilities, and the same reward at every speed and verbosity, so the tie-break rule (the first
in the file) always picks the same one and reordering them changes the plan."""

from __future__ import annotations

from ..errors import Problem
from .mdp import motion_styles
from .model import Action, SymbolicDomain, UserModel
from .rewards import step_reward


def _shape(action: Action) -> tuple:
    return (tuple(t for _, t in action.params), action.pre, action.is_motion,
            tuple((o.prob, o.add, o.delete) for o in action.outcomes))


def _rewards(domain: SymbolicDomain, user: UserModel, action: Action) -> tuple[float, ...]:
    styles = motion_styles(domain) if action.is_motion else [(None, None)]
    return tuple(round(step_reward(domain, user, action, s, v), 9) for s, v in styles)


def tie_groups(domain: SymbolicDomain, user: UserModel) -> list[tuple[str, ...]]:
    """Groups (in file order) of two or more actions that tie everywhere for ``user`` and that no
    action of the same shape beats at every speed and verbosity (those are never chosen anyway)."""
    groups: dict[tuple, list[str]] = {}
    for action in domain.actions:
        groups.setdefault((_shape(action), _rewards(domain, user, action)), []).append(action.name)

    def beaten(shape: tuple, rewards: tuple[float, ...]) -> bool:
        return any(other != rewards and all(o >= r for o, r in zip(other, rewards)) for sh, other in groups if sh == shape)

    return [tuple(names) for (shape, rewards), names in groups.items() if len(names) > 1 and not beaten(shape, rewards)]


def tie_warnings(domain: SymbolicDomain, user: UserModel) -> tuple[Problem, ...]:
    where = str(user.source) if user.source else str(domain.source)
    return tuple(Problem(where, None, None,
                         f"for user '{user.name}' the actions {', '.join(names)} tie everywhere (same precondition, "
                         f"effects and rewards), so the first in the file, {names[0]}, is always chosen",
                         "make the preferred one better for this user (a reward rule), or remove the others", "warning")
                 for names in tie_groups(domain, user))
