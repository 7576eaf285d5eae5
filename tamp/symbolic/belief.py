"""Bayesian adaptation of the user model: the robot's belief over the levels the person did not state,
updated from how the person reacts (the state the step led to, and the reaction the world saw).

After each step, the likelihood of what was observed under each user type is the probability the
domain's model gives the matching outcomes at the chosen speed and verbosity for that type
(``p: {slower: .., match: .., quicker: ..}`` tables make a scare likelier for a person who prefers
slower motions); the posterior is prior x likelihood, normalised. The planner plans against the
belief (a user-type mixture), so it is replanned when the most probable level of an axis changes or
the belief has moved by more than ``shift`` (total variation) since the last plan. A person who says
a preference (a scripted ``user:`` event) is believed at once.
"""

from __future__ import annotations

from typing import Sequence

from ..sdk import Expected, Step, StepResult
from .adapt import stated_preferences
from .effects import outcome_distribution
from .events import PERSON_REACTS
from .model import SymbolicDomain, UserModel

Belief = tuple[tuple[tuple[str, ...], float], ...]


def likelihoods(domain: SymbolicDomain, user: UserModel, step: Step, outcomes: set[str]) -> list[float]:
    """P(one of ``outcomes`` | step, type) for each type of the user's belief, in belief order."""
    action = domain.action(step.action)
    out = []
    for person, _ in user.types():
        dist = outcome_distribution(domain, action, step.args, step.speed, step.verbosity, person, use_responses=False)
        out.append(sum(o.probability for o in dist if o.outcome.name in outcomes))
    return out


def posterior(user: UserModel, likelihood: Sequence[float]) -> Belief | None:
    """Bayes' rule over the user's belief; None when the observation is impossible for every type."""
    joint = [(values, w * lk) for (values, w), lk in zip(user.belief, likelihood)]
    total = sum(w for _, w in joint)
    if total <= 0.0:
        return None
    return tuple((values, w / total) for values, w in joint)


def total_variation(a: Belief, b: Belief) -> float:
    pa, pb = dict(a), dict(b)
    return 0.5 * sum(abs(pa.get(k, 0.0) - pb.get(k, 0.0)) for k in set(pa) | set(pb))


def _explaining(domain: SymbolicDomain, step: Step, expected: Sequence[Expected], observed,
                result: StepResult) -> set[str]:
    """The modelled outcomes that explain the observation: those leading to the observed state and,
    when the world saw the person react, those naming that reaction (a scare and tiredness may leave
    the same state, but the person pulls the foot back in one and lowers it in the other)."""
    names = {n for e in expected if e.state == observed for n in e.outcome.split(" | ")}
    seen = {note[len(PERSON_REACTS):] for note in result.events if note.startswith(PERSON_REACTS)}
    reacted = {o.name for o in domain.action(step.action).outcomes if o.person in seen} & names
    return reacted or names


class BayesAdapter:
    """Keeps the belief over the person's unstated preferences (implements the executive's adapter hook)."""

    def __init__(self, domain: SymbolicDomain, user: UserModel, shift: float = 0.1):
        self.domain, self.user, self.shift = domain, user, shift
        self.planned = user  # the user model the current policy was planned for

    def update(self, state, step: Step, expected: Sequence[Expected], observed, result: StepResult):
        said = stated_preferences(result)
        if said:
            self.user = self.planned = self.user.stated(**said)
            return self.user, "the person asked for " + ", ".join(f"{k} {v}" for k, v in said.items())
        names = _explaining(self.domain, step, expected, observed, result)
        if not self.user.belief or not names:
            return None  # nothing unknown, or an outcome the model does not explain (the replan handles it)
        belief = posterior(self.user, likelihoods(self.domain, self.user, step, names))
        if belief is None:
            return None
        self.user = self.user.believing(belief)
        moved = [a for a in self.user.belief_axes if self.user.level(a) != self.planned.level(a)]
        if not moved and total_variation(self.user.belief, self.planned.belief) <= self.shift:
            return None
        old, self.planned = self.planned, self.user
        text = "; ".join(f"{a} " + ", ".join(f"{lv} {p:.2f}" for lv, p in sorted(self.user.marginal(a).items(),
                                                                                   key=lambda kv: -kv[1]))
                         for a in self.user.belief_axes)
        change = ", ".join(f"{a} {old.level(a)} -> {self.user.level(a)}" for a in moved)
        return self.user, f"belief updated by Bayes after {step.label()} ({text})" + (f": {change}" if change else "")

