"""Applying lifted actions to ground states: substitution, outcome distributions, invariants.

Used by the symbolic world (to sample what the person does) and by the user-model
adapter (to see which outcome happened). The planner has its own compiled form.
"""

from __future__ import annotations

from dataclasses import dataclass
from ..errors import InputError
from .conditions import extend, holds
from .conditions_parse import condition_text
from .model import Action, Atom, CondEffect, Condition, Outcome, Prob, SymbolicDomain, UserModel


@dataclass(frozen=True)
class GroundOutcome:
    outcome: Outcome
    probability: float
    add: frozenset[Atom]
    delete: frozenset[Atom]
    # conditional / universal effects with the step's binding, evaluated on the state before the step
    when: tuple[tuple[CondEffect, tuple[tuple[str, str], ...]], ...] = ()
    domain: SymbolicDomain | None = None

    def apply(self, state: frozenset[Atom]) -> frozenset[Atom]:
        """PDDL semantics: every condition is read in ``state``; all deletes, then all adds."""
        add, delete = set(self.add), set(self.delete)
        for effect, binding in self.when:
            for b in extend(dict(binding), effect.params, self.domain.objects_of):
                if holds(effect.cond, state, b, self.domain.objects_of):
                    add.update(a.ground(b) for a in effect.add)
                    delete.update(a.ground(b) for a in effect.delete)
        return (state - delete) | add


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
    frozen_binding = tuple(binding.items())
    result = []
    for outcome, p in zip(action.outcomes, probs):
        result.append(GroundOutcome(
            outcome,
            rest if p is None else p,
            frozenset(a.ground(binding) for a in outcome.add),
            frozenset(a.ground(binding) for a in outcome.delete),
            tuple((effect, frozen_binding) for effect in outcome.when),
            domain,
        ))
    return result


def matching_outcome(outcomes: list[GroundOutcome], before: frozenset[Atom], after: frozenset[Atom]) -> GroundOutcome | None:
    """The most probable outcome that explains the observed transition, if any does."""
    candidates = [o for o in outcomes if o.probability > 0 and o.apply(before) == after]
    return max(candidates, key=lambda o: o.probability) if candidates else None


def violated_invariants(domain: SymbolicDomain, state: frozenset[Atom]) -> list[Condition]:
    """The domain's invariants that ``state`` breaks (none for a consistent model)."""
    return [inv for inv in domain.invariants if not holds(inv, state, {}, domain.objects_of)]


def check_invariants(domain: SymbolicDomain, state: frozenset[Atom], after: str) -> None:
    """Raise a clear :class:`InputError` (a modelling mistake) when ``state`` breaks an invariant."""
    broken = violated_invariants(domain, state)
    if broken:
        shown = "; ".join(condition_text(inv) for inv in broken)
        raise InputError.at(domain.source, None, None,
                            f"after {after} the state breaks the invariant(s) {shown} of invariants: "
                            f"(state: {', '.join(str(a) for a in sorted(state)) or 'empty'})",
                            "fix the outcome's add:/del: effects (or the event) so that every state keeps the "
                            "invariants, or correct the invariant")
