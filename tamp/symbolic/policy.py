"""The policy a :class:`~tamp.symbolic.planner.SymbolicPlanner` returns (implements ``tamp.sdk.Policy``)."""

from __future__ import annotations

import time
from typing import Any, Callable

from ..sdk import Expected, OutcomeRow, PlanStats, Policy, PolicyRow, Step, Tabulated
from .bellman import chain_stats
from .grounding import Grounding
from .mdp import Choice, GroundMDP
from .model import Atom

Greedy = Callable[[int], tuple[Choice | None, list]]


class _Keep(dict):
    def __missing__(self, key: str) -> str:
        return "{" + key + "}"


def _fill(template: str, binding: dict[str, str]) -> str:
    try:
        return template.format_map(_Keep(binding))
    except (ValueError, IndexError, AttributeError):
        return template  # braces that are not placeholders: say it as written


def step_for(mdp: GroundMDP, c: Choice) -> Step:
    """The step a choice stands for, with what the robot says (an ask's speech, or an inform before a motion)."""
    act = c.action.action
    binding = c.action.binding()
    utter = None
    if act.speech and not act.is_motion:
        utter = _fill(act.speech, binding)
    elif c.verbosity is not None and c.verbosity == mdp.domain.verbosity.informs:
        # an informative robot always says what comes next; `inform:` words it, else the action's name does
        utter = _fill(act.inform, binding) if act.inform else f"I am going to {act.name.replace('_', ' ')} now."
    return Step(act.name, c.action.args, c.speed, c.verbosity, utter, motion=act.is_motion)


class SymbolicPolicy(Policy, Tabulated):
    """A solved policy from one state: decisions, modelled outcomes, values and goal probabilities.

    Covered states: for value iteration every state of the enumerated reachable space; for
    heuristic search the states the policy reaches from the solve state (where values are exact).
    ``reduce`` maps a state to the node it is solved as (heuristic search drops the atoms that can
    no longer matter, see :mod:`tamp.symbolic.relevance`); statistics and tables are over nodes.
    """

    stats: PlanStats

    def __init__(self, grounding: Grounding, mdp: GroundMDP, start: int, greedy: Greedy,
                 value: Callable[[int], float], covers: Callable[[int], bool] | None,
                 reduce: Callable[[int], int] | None = None, settled: Callable[[int], bool] | None = None):
        self._reduce = reduce or (lambda s: s)
        self._settled = settled  # an anytime policy covers only the states it has a decision for
        self.grounding, self.mdp, self.start = grounding, mdp, self._reduce(start)
        self._greedy_fn, self._value_fn, self._covers_fn = greedy, value, covers
        self._snap: dict[int, tuple[Choice | None, list]] = {}
        self._chains: dict[int, dict[int, tuple[float, float]]] = {}
        self._steps: dict[int, Step | None] = {}
        self.reachable: frozenset[int] = frozenset()  # bitmask states the policy reaches from the solve state
        self._values: dict[int, float] = {}

    # -- construction
    def _greedy(self, s: int) -> tuple[Choice | None, list]:
        hit = self._snap.get(s)
        if hit is None:
            hit = self._snap[s] = self._greedy_fn(s)
        return hit

    def _chain(self, s: int) -> dict[int, tuple[float, float]]:
        hit = self._chains.get(s)
        if hit is None:
            order, goal, steps = chain_stats(s, lambda x: self._greedy(x)[1] or None, self.mdp.is_goal)
            hit = self._chains[s] = {x: (float(g), float(n)) for x, g, n in zip(order, goal, steps)}
        return hit

    def finish(self, t0: float, expanded: int, method: str,
               bounds: tuple[float, float] | None = None) -> "SymbolicPolicy":
        """Statistics of the solved policy; ``bounds`` (lower, upper) for a best policy so far, whose
        value is then its lower bound (giving up where it has no decision)."""
        root = self._chain(self.start)
        self.reachable = frozenset(root)
        self._values = {x: self._value_fn(x) for x in root}
        g, n = root[self.start]
        lower, upper = bounds or (None, None)
        self.stats = PlanStats(seconds=time.perf_counter() - t0, states_expanded=expanded,
                               value=self._values[self.start] if bounds is None else lower, goal_probability=g,
                               expected_steps=n, method=method, value_lower=lower, value_upper=upper)
        return self

    # -- contracts.Policy
    def _mask(self, state: Any) -> int | None:
        m = state if isinstance(state, int) else self.grounding.try_mask(state)
        if m is None:
            return None
        m = self._reduce(m)
        return m if isinstance(state, int) or self._covers(m) else None

    def _covers(self, m: int) -> bool:
        if self._settled is not None:
            return m in self.reachable and self._settled(m)
        return m in self.reachable or (self._covers_fn is not None and self._covers_fn(m))

    def covers(self, state: frozenset[Atom]) -> bool:
        return self._mask(state) is not None

    def decide(self, state: frozenset[Atom]) -> Step | None:
        """The step in ``state``; None when the goal holds, the state is not covered, or it is a dead end."""
        m = self._mask(state)
        if m is None:
            return None
        if m in self._steps:
            return self._steps[m]
        c, _ = (None, None) if self.mdp.is_goal(m) else self._greedy(m)
        step = None if c is None else step_for(self.mdp, c)
        self._steps[m] = step
        return step

    def expected(self, state: frozenset[Atom], step: Step) -> list[Expected]:
        """Modelled outcomes of ``step`` in ``state`` (any applicable step, not only the policy's)."""
        m = self.grounding.try_mask(state) if not isinstance(state, int) else state
        if m is None:
            return []
        ga = self.grounding.find(step.action, tuple(step.args))
        if ga is None or not ga.applicable(m):
            return []
        c = self.mdp.choice(ga, step.speed, step.verbosity)
        if c is None:
            return []
        return [Expected(p, self.mdp.outcome_label(c, ks), self.grounding.atoms_of(n), self.mdp.outcome_names(c, ks))
                for p, n, ks in self.mdp.successors(m, c)]

    def value(self, state: frozenset[Atom]) -> float:
        m = self._mask(state)
        if m is None:
            raise KeyError("state not covered by this policy")
        v = self._values.get(m)
        return self._value_fn(m) if v is None else v

    def goal_probability(self, state: frozenset[Atom]) -> float:
        m = self._mask(state)
        if m is None:
            raise KeyError("state not covered by this policy")
        return self._stats_of(m)[0]

    def expected_steps(self, state: frozenset[Atom]) -> float:
        m = self._mask(state)
        if m is None:
            raise KeyError("state not covered by this policy")
        return self._stats_of(m)[1]

    def _stats_of(self, m: int) -> tuple[float, float]:
        root = self._chains[self.start]  # states on the solve state's chain share its statistics
        return root[m] if m in root else self._chain(m)[m]

    def states(self) -> list[frozenset[Atom]]:
        """The states of the policy from the solve state, in breadth-first order (as in :meth:`table`)."""
        return [self.grounding.atoms_of(m) for m in self._chains[self.start]]

    def table(self) -> list[PolicyRow]:
        """The policy from the solve state for people and JSON, in breadth-first order: per state its
        step, value, goal probability, expected steps, and each modelled outcome with its successor."""
        root = self._chains[self.start]
        rows = []
        for m, (g, n) in root.items():
            step = self.decide(m)
            outs = []
            if step is not None:
                c = self.mdp.choice(self._greedy(m)[0].action, step.speed, step.verbosity)
                outs = [OutcomeRow(self.mdp.outcome_names(c, ks), p, self.mdp.outcome_label(c, ks),
                                   tuple(sorted(map(str, self.grounding.atoms_of(self._reduce(nxt))))))
                        for p, nxt, ks in self.mdp.successors(m, c)]
            rows.append(PolicyRow(tuple(sorted(map(str, self.grounding.atoms_of(m)))), step, self._values[m], g,
                                  self.mdp.is_goal(m), n, tuple(outs)))
        return rows
