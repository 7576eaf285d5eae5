"""The two-evidence heuristic (``adapt: heuristic``): revise stated speed and verbosity preferences
from the person's reactions. Bayesian adaptation over unstated ones is :mod:`tamp.symbolic.belief`.

The paper (seed 002, section III) leaves this out of scope. Rule used here: each
reaction of the scene's vocabulary declares the class it is evidence for
(``evidence:`` in ``robots/people/default_reactions.yaml`` or the scene's ``person:
reactions:``). An outcome whose ``person:`` reaction is ``too_quick`` evidence (a
scare) after a motion at speed s counts as evidence that s is too quick; ``too_slow``
evidence (tiredness) that s is too slow; ``too_quick``, ``too_slow`` and
``uninformed`` reactions after an uninformed motion count against the quiet
verbosity; ``complying`` reactions (or none) are calm. ``threshold`` pieces of
evidence in a row (no contrary evidence in between) move the model one level; a
person who *says* a preference (a scripted ``user:`` event) is believed at once.
"""

from __future__ import annotations

from collections import Counter
from typing import Sequence

from ..sdk import Expected, Step, StepResult
from .effects import outcome_distribution
from .events import PERSON_SAYS
from .model import SymbolicDomain, UserModel

TOO_QUICK, TOO_SLOW, UNINFORMED = "too_quick", "too_slow", "uninformed"


def reaction_classes(domain: SymbolicDomain) -> dict[str, str | None]:
    """Reaction name -> evidence class, from the domain's vocabulary (the default one if it has none)."""
    if domain.reactions:
        return dict(domain.reactions)
    from robots.reactions import default_vocabulary

    return default_vocabulary().evidence()


class PreferenceAdapter:
    def __init__(self, domain: SymbolicDomain, user: UserModel, threshold: int = 2):
        self.domain = domain
        self.user = user
        self.threshold = threshold
        self.evidence: Counter[str] = Counter()
        classes = reaction_classes(domain)
        self.scared = frozenset(n for n, e in classes.items() if e == TOO_QUICK)
        self.tired = frozenset(n for n, e in classes.items() if e == TOO_SLOW)
        self.adverse = self.scared | self.tired | frozenset(n for n, e in classes.items() if e == UNINFORMED)

    def update(self, state, step: Step, expected: Sequence[Expected], observed, result: StepResult):
        said = stated_preferences(result)
        if said:
            self.user = self.user.stated(**said)
            self.evidence.clear()
            return self.user, "the person asked for " + ", ".join(f"{k} {v}" for k, v in said.items())
        if step.speed is None or not self._can_react(step.action):
            return None  # only motions during which the person may react are evidence either way
        reaction = self._reaction(step, expected, observed)
        possible = {o.person for o in self.domain.action(step.action).outcomes}
        if reaction in self.scared:
            self.evidence["slower"] += 1
            self.evidence["quicker"] = 0
        elif reaction in self.tired:
            self.evidence["quicker"] += 1
            self.evidence["slower"] = 0
        elif reaction not in self.adverse:  # a calm motion speaks against the kinds of reaction this action could have caused
            if possible & self.scared:
                self.evidence["slower"] = 0
            if possible & self.tired:
                self.evidence["quicker"] = 0
        if reaction in self.adverse and step.verbosity != self.domain.verbosity.informs:
            self.evidence["inform"] += 1
        return self._revise(step)

    def _revise(self, step: Step):
        levels = self.domain.speed.levels
        used = levels.index(step.speed)
        changes: dict[str, str] = {}
        reasons = []
        if self.evidence["slower"] >= self.threshold and used > 0:
            changes["speed"] = levels[used - 1]
            reasons.append(f"{self.evidence['slower']} scared reactions at {step.speed} speed")
        elif self.evidence["quicker"] >= self.threshold and used < len(levels) - 1:
            changes["speed"] = levels[used + 1]
            reasons.append(f"{self.evidence['quicker']} tired reactions at {step.speed} speed")
        if self.evidence["inform"] >= self.threshold and self.user.verbosity != self.domain.verbosity.informs:
            changes["verbosity"] = self.domain.verbosity.informs
            reasons.append(f"{self.evidence['inform']} adverse reactions to uninformed motions")
        changes = {k: v for k, v in changes.items() if getattr(self.user, k) != v}
        if not changes:
            return None
        for key in ("slower", "quicker", "inform"):
            self.evidence[key] = 0
        old = {k: getattr(self.user, k) for k in changes}
        self.user = self.user.stated(**changes)
        moves = ", ".join(f"{k} {old[k]} -> {v}" for k, v in changes.items())
        return self.user, f"user model adapted ({moves}) after {' and '.join(reasons)}"

    def _can_react(self, action_name: str) -> bool:
        return any(o.person in self.adverse for o in self.domain.action(action_name).outcomes)

    def _reaction(self, step: Step, expected: Sequence[Expected], observed) -> str | None:
        """The person's reaction named by the modelled outcome that happened, if any.

        Outcomes with the same effects are indistinguishable in the symbolic state
        (a scared and a tired person both take the foot away); the one the model
        finds most probable at the chosen speed is taken.
        """
        names = {name for e in expected if e.state == observed for name in e.outcome.split(" | ")}
        action = self.domain.action(step.action)
        outcomes = outcome_distribution(self.domain, action, step.args, step.speed, step.verbosity, self.user,
                                        use_responses=False)
        candidates = [o for o in outcomes if o.outcome.name in names and o.outcome.person]
        if not candidates:
            return None
        return max(candidates, key=lambda o: o.probability).outcome.person


def stated_preferences(result: StepResult) -> dict[str, str]:
    """The preferences the person said during a step (scripted ``user:`` events): axis -> level."""
    said = {}
    for note in result.events:
        if note.startswith(PERSON_SAYS):
            key, _, value = note[len(PERSON_SAYS):].partition("=")
            if value:  # "person says: stop" is not a preference
                said[key] = value
    return said
