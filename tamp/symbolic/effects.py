"""Applying lifted actions to ground states: substitution and outcome distributions.

Used by the symbolic world (to sample what the person does) and by the user-model
adapter (to see which outcome happened). The planner has its own compiled form.
"""

from __future__ import annotations

from dataclasses import dataclass

from .model import Action, Atom, Outcome, Prob, SymbolicDomain, UserModel


@dataclass(frozen=True)
class GroundOutcome:
    outcome: Outcome
    probability: float
    add: frozenset[Atom]
    delete: frozenset[Atom]

    def apply(self, state: frozenset[Atom]) -> frozenset[Atom]:
        return (state - self.delete) | self.add


def binding_of(action: Action, args: tuple[str, ...]) -> dict[str, str]:
    if len(args) != len(action.params):
        raise ValueError(f"{action.name} takes {len(action.params)} arguments, got {len(args)}")
    return {name: arg for (name, _), arg in zip(action.params, args)}


def outcome_distribution(
    domain: SymbolicDomain,
    action: Action,
    args: tuple[str, ...],
    speed: str | None,
    verbosity: str | None,
    user: UserModel,
    *,
    use_responses: bool,
) -> list[GroundOutcome]:
    """The outcomes of a ground step with their probabilities.

    With ``use_responses`` the simulated person's own probabilities (the user
    file's ``responses``) replace the domain's where given; ``rest`` takes the remainder.
    """
    binding = binding_of(action, args)
    probs: list[float | None] = []
    for outcome in action.outcomes:
        prob: Prob = outcome.prob
        if use_responses:
            prob = user.response(action.name, outcome.name) or prob
        probs.append(None if prob.mode == "rest" else prob.resolve(speed, verbosity, user, domain.speed.levels))
    known = sum(p for p in probs if p is not None)
    rest = max(0.0, 1.0 - known)
    result = []
    for outcome, p in zip(action.outcomes, probs):
        result.append(GroundOutcome(
            outcome,
            rest if p is None else p,
            frozenset(a.ground(binding) for a in outcome.add),
            frozenset(a.ground(binding) for a in outcome.delete),
        ))
    return result


def matching_outcome(outcomes: list[GroundOutcome], before: frozenset[Atom], after: frozenset[Atom]) -> GroundOutcome | None:
    """The most probable outcome that explains the observed transition, if any does."""
    candidates = [o for o in outcomes if o.probability > 0 and o.apply(before) == after]
    return max(candidates, key=lambda o: o.probability) if candidates else None
