"""Finite-horizon planning (``horizon: H``): exact backward induction over the time-expanded MDP.

The objective is RDDL's undiscounted finite horizon: the total reward of at most H steps, plus
``goal_reward`` on the step that reaches the goal; goal states absorb, a state with no applicable
action ends the episode, and there is no dead-end penalty. Decisions depend on the steps left, so
the policy keeps its own clock (``Budget.steps_taken`` at the solve, then one tick per observed
step). Ties follow :func:`tamp.symbolic.bellman.choose`: the first choice in the file's order (action,
then speed, then verbosity) within ``TIE`` of the best Q, valued at the best Q.
"""

from __future__ import annotations

import time
from typing import Any

from ..sdk import Budget, Expected, OutcomeRow, PlanResult, PlanStats, PlanStatus, Planner, Policy, PolicyRow, Step, Tabulated
from .bellman import choose
from .grounding import ground
from .mdp import Choice, GroundMDP
from .model import Atom, SymbolicDomain, UserModel
from .policy import step_for

# value, choice (None: stop), its transitions, goal probability within the horizon, expected steps
_Decision = tuple[float, Choice | None, list[tuple[float, int]], float, float]


class HorizonPlanner(Planner):
    """Plans ``domain.horizon`` steps ahead for one user model (or belief)."""

    method = "horizon"

    def __init__(self, domain: SymbolicDomain, user: UserModel):
        assert domain.horizon is not None
        self.domain, self.user = domain, user
        self._mdp = self._build(domain.init)

    def _build(self, state: frozenset[Atom]) -> GroundMDP:
        return GroundMDP(ground(self.domain, frozenset(state) | self.domain.init), self.user)

    def solve(self, state: frozenset[Atom], budget: Budget | None = None) -> PlanResult:
        policy = self.compute(state, budget)
        if policy.stats.goal_probability <= 0.0:
            return PlanResult(PlanStatus.UNSOLVABLE, policy.stats, policy,
                              f"the goal cannot be reached in the {policy.steps_left} steps left of the horizon")
        return PlanResult(PlanStatus.SOLVED, policy.stats, policy)

    def compute(self, state: frozenset[Atom], budget: Budget | None = None) -> "HorizonPolicy":
        t0 = time.perf_counter()
        budget = budget or Budget()
        if self._mdp.grounding.try_mask(state) is None:
            self._mdp = self._build(state)
        mdp = self._mdp
        steps_left = max(0, self.domain.horizon - budget.steps_taken)
        layers = backward_induction(mdp, mdp.grounding.mask(state), steps_left)
        policy = HorizonPolicy(mdp, layers)
        return policy.finish(t0)


def backward_induction(mdp: GroundMDP, start: int, steps: int) -> list[dict[int, _Decision]]:
    """``layers[t][s]``: the optimal decision at state s after t of ``steps`` steps, for every state
    reachable in exactly t steps (under any choices); goal states and the last layer get no choice."""
    reach: list[dict[int, list]] = []
    frontier = {start}
    for t in range(steps + 1):
        layer = {}
        nxt: set[int] = set()
        for s in frontier:
            exp = [] if t == steps or mdp.is_goal(s) else mdp.expand(s)
            layer[s] = exp
            nxt.update(n for _, trans in exp for _, n in trans)
        reach.append(layer)
        frontier = nxt
    goal_reward = mdp.domain.goal_reward
    layers: list[dict[int, _Decision]] = [{} for _ in reach]
    later: dict[int, _Decision] = {}
    for t in range(len(reach) - 1, -1, -1):
        here: dict[int, _Decision] = {}
        for s, exp in reach[t].items():
            qs = [c.reward + sum(p * (later[n][0] + (goal_reward if mdp.is_goal(n) else 0.0)) for p, n in trans)
                  for c, trans in exp]
            value, k = choose(qs, None)  # the planners' one tie rule; no giving up within a horizon
            if k is None:
                here[s] = (0.0, None, [], float(mdp.is_goal(s)), 0.0)
                continue
            c, trans = exp[k]
            here[s] = (value, c, trans, sum(p * later[n][3] for p, n in trans),
                       1.0 + sum(p * later[n][4] for p, n in trans))
        layers[t] = later = here
    return layers


class HorizonPolicy(Policy, Tabulated):
    """Time-dependent decisions from a solve: ``layers[clock]``, one tick per observed step."""

    def __init__(self, mdp: GroundMDP, layers: list[dict[int, _Decision]]):
        self.mdp, self.grounding, self.layers = mdp, mdp.grounding, layers
        self.start = next(iter(layers[0]))
        self.clock = 0
        self.steps_left = len(layers) - 1

    def finish(self, t0: float) -> "HorizonPolicy":
        value, _, _, goal, steps = self.layers[0][self.start]
        self.stats = PlanStats(time.perf_counter() - t0, sum(len(layer) for layer in self.layers), value,
                               min(1.0, goal), steps, "horizon")
        return self

    def _decision(self, state: Any) -> _Decision | None:
        m = state if isinstance(state, int) else self.grounding.try_mask(state)
        if m is None or self.clock >= len(self.layers):
            return None
        return self.layers[self.clock].get(m)

    # -- tamp.sdk.Policy
    def covers(self, state: frozenset[Atom]) -> bool:
        return self._decision(state) is not None

    def decide(self, state: frozenset[Atom]) -> Step | None:
        d = self._decision(state)
        return None if d is None or d[1] is None else step_for(self.mdp, d[1])

    def observe(self, step: Step, result, state: Any) -> None:
        self.clock += 1

    def expected(self, state: frozenset[Atom], step: Step) -> list[Expected]:
        m = self.grounding.try_mask(state)
        ga = None if m is None else self.grounding.find(step.action, tuple(step.args))
        c = None if ga is None or not ga.applicable(m) else self.mdp.choice(ga, step.speed, step.verbosity)
        if c is None:
            return []
        return [Expected(p, self.mdp.outcome_label(c, ks), self.grounding.atoms_of(n), self.mdp.outcome_names(c, ks))
                for p, n, ks in self.mdp.successors(m, c)]

    def value(self, state: frozenset[Atom]) -> float:
        d = self._decision(state)
        if d is None:
            raise KeyError("state not covered by this policy at this step")
        return d[0]

    def table(self) -> list[PolicyRow]:
        """The states the policy reaches from the solve state, step by step (a state may recur at later steps)."""
        rows, frontier = [], {self.start}
        for t, layer in enumerate(self.layers):
            nxt: set[int] = set()
            for s in sorted(frontier):
                value, c, trans, goal, steps = layer[s]
                step = None if c is None else step_for(self.mdp, c)
                outs = ()
                if c is not None:
                    outs = tuple(OutcomeRow(self.mdp.outcome_names(c, ks), p, self.mdp.outcome_label(c, ks),
                                            tuple(sorted(map(str, self.grounding.atoms_of(n)))))
                                 for p, n, ks in self.mdp.successors(s, c))
                    nxt.update(n for _, n in trans)
                rows.append(PolicyRow(tuple(sorted(map(str, self.grounding.atoms_of(s)))), step, value,
                                      min(1.0, goal), self.mdp.is_goal(s), steps, outs))
            frontier = nxt
        return rows
