"""The ground MDP of a symbolic domain for one user model.

Objective (the same for every solver in this package): maximise the expected total
reward until the goal, where rewards follow eq. (1) of the paper,

    R = R_d - P_speed * [speed != user.speed] - P_verbosity * [verbosity != user.verbosity]

(the penalties apply to motion actions only), and failing to reach the goal costs
``domain.dead_end_penalty``. This is a finite-penalty SSP with unavoidable dead ends
(fSSPUDE, Kolobov et al. 2012): at every state the robot may also give up at reward
``-penalty``, so V(s) = max(-penalty, max_c Q(s, c)) and V(goal) = 0. With a penalty that
dominates any plan's cost, goal probability comes first and reward second. States with no
applicable choice, or from which the goal is unreachable, get V = -penalty (dead ends).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from .grounding import GroundAction, Grounding
from .model import SymbolicDomain, UserModel
from .rewards import step_reward

log = logging.getLogger(__name__)

NO_EFFECT = -1  # outcome index of the implicit "nothing happens" mass of an outcome list summing below 1
PROB_EPS = 1e-9


@dataclass(frozen=True)
class Choice:
    """A decision: a ground action with a speed and verbosity level (None for non-motion actions)."""

    action: GroundAction
    speed: str | None
    verbosity: str | None
    reward: float
    probs: tuple[tuple[int, float], ...]  # (outcome index or NO_EFFECT, probability > 0)
    order: int  # global tie-break rank: file order of actions, then speed, then verbosity


def motion_styles(domain: SymbolicDomain) -> list[tuple[str, str | None]]:
    """The (speed, verbosity) choices of a motion; no verbosity choice when motions never speak first."""
    verbosities = domain.verbosity.levels if domain.verbosity.informs is not None else (None,)
    return [(s, v) for s in domain.speed.levels for v in verbosities]


class GroundMDP:
    """Choices, transitions and rewards over bitmask states of a :class:`Grounding`."""

    def __init__(self, grounding: Grounding, user: UserModel):
        self.grounding = grounding
        self.domain = grounding.domain
        self.user = user
        # a goal reward G is the same objective as a dead-end penalty raised by G (every episode ends at the
        # goal or by giving up), so values stay relative to the goal: V(goal) = 0
        self.penalty = float(self.domain.dead_end_penalty + self.domain.goal_reward)
        self._all: list[tuple[Choice, ...]] = []
        self._kept: list[tuple[Choice, ...]] = []
        rank = 0
        for ga in grounding.actions:
            choices = []
            for speed, verbosity in self._styles(ga):
                probs = self._resolve(ga, speed, verbosity)
                outcome_reward = sum(p * ga.outcomes[k].reward for k, p in probs if k != NO_EFFECT)
                choices.append(Choice(ga, speed, verbosity, self._reward(ga, speed, verbosity) + outcome_reward,
                                      probs, rank))
                rank += 1
            self._all.append(tuple(choices))
            self._kept.append(self._undominated(choices))

    # -- construction helpers
    def _styles(self, ga: GroundAction) -> list[tuple[str | None, str | None]]:
        return motion_styles(self.domain) if ga.is_motion else [(None, None)]

    def _reward(self, ga: GroundAction, speed: str | None, verbosity: str | None) -> float:
        return step_reward(self.domain, self.user, ga.action, speed, verbosity)

    def _resolve(self, ga: GroundAction, speed: str | None, verbosity: str | None) -> tuple[tuple[int, float], ...]:
        levels = self.domain.speed.levels
        fixed, rest = {}, []
        types = self.user.types()  # a belief over user types mixes their probabilities
        for k, o in enumerate(ga.outcomes):
            if o.prob.mode == "rest":
                rest.append(k)
            else:
                fixed[k] = sum(w * float(o.prob.resolve(speed, verbosity, t, levels)) for t, w in types)
        total = sum(fixed.values())
        if total > 1.0 + PROB_EPS or any(p < -PROB_EPS for p in fixed.values()):
            raise ValueError(f"{ga.label()} at speed={speed}, verbosity={verbosity}: outcome probabilities "
                             f"sum to {total:.6g} (must be at most 1)")
        left = max(0.0, 1.0 - total)
        probs = dict(fixed)
        for k in rest:  # several 'rest' outcomes share what is left equally
            probs[k] = left / len(rest)
        if not rest and left > PROB_EPS:
            probs[NO_EFFECT] = left  # the unmodelled mass leaves the state unchanged
        return tuple((k, p) for k, p in sorted(probs.items()) if p > PROB_EPS)

    @staticmethod
    def _undominated(choices: list[Choice]) -> tuple[Choice, ...]:
        """Drop choices with the same outcome distribution as an earlier-or-better one and a lower
        or equal reward: they can never be the (tie-broken) optimum."""
        best: dict[tuple, Choice] = {}
        for c in choices:
            key = c.probs
            if key not in best or c.reward > best[key].reward:
                best[key] = c
        return tuple(sorted(best.values(), key=lambda c: c.order))

    # -- queries
    def choices(self, ga: GroundAction) -> tuple[Choice, ...]:
        """The undominated choices of ``ga`` (the ones a solver needs to consider)."""
        return self._kept[ga.index]

    def all_choices(self, ga: GroundAction) -> tuple[Choice, ...]:
        return self._all[ga.index]

    def choice(self, ga: GroundAction, speed: str | None, verbosity: str | None) -> Choice | None:
        for c in self._all[ga.index]:
            if c.speed == speed and c.verbosity == verbosity:
                return c
        return None

    def is_goal(self, state: int) -> bool:
        return self.grounding.is_goal(state)

    def successors(self, state: int, choice: Choice) -> list[tuple[float, int, tuple[int, ...]]]:
        """(probability, next state, outcome indices) with identical successors merged, in outcome order."""
        outs = choice.action.outcomes
        merged: dict[int, list] = {}
        for k, p in choice.probs:
            nxt = state if k == NO_EFFECT else outs[k].apply(state)
            if nxt in merged:
                merged[nxt][0] += p
                merged[nxt][2].append(k)
            else:
                merged[nxt] = [p, nxt, [k]]
        return [(p, s, tuple(ks)) for p, s, ks in merged.values()]

    def expand(self, state: int) -> list[tuple[Choice, list[tuple[float, int]]]]:
        """Every undominated applicable choice with its merged transitions, in tie-break order."""
        out = []
        for ga in self.grounding.applicable(state):
            nexts = [o.apply(state) for o in ga.outcomes]
            for c in self._kept[ga.index]:
                merged: dict[int, float] = {}
                for k, p in c.probs:
                    s = state if k == NO_EFFECT else nexts[k]
                    merged[s] = merged.get(s, 0.0) + p
                out.append((c, list(zip(merged.values(), merged.keys()))))
        return out

    def outcome_label(self, choice: Choice, ks: tuple[int, ...]) -> str:
        """The 'why' (or outcome name) of merged outcomes, for traces."""
        parts = []
        for k in ks:
            if k == NO_EFFECT:
                parts.append("no effect")
            else:
                o = choice.action.outcomes[k]
                parts.append(o.why or o.name)
        return " | ".join(parts)

    def outcome_names(self, choice: Choice, ks: tuple[int, ...]) -> str:
        return " | ".join("no effect" if k == NO_EFFECT else choice.action.outcomes[k].name for k in ks)

    def min_cost(self, ga: GroundAction) -> float:
        """The determinisation's cost of ``ga``: min over its choices of -reward / (1 - p_noop).

        Outcomes with no effect leave the state unchanged, and a stationary policy then takes the
        same choice again, so a choice is equivalent to "repeat until something happens" at that
        expected cost. The bound stays admissible and is much tighter for slip/miss outcomes.
        math.inf when every outcome of every choice is a no-op.
        """
        best = math.inf
        for c in self._all[ga.index]:
            noop = sum(p for k, p in c.probs
                       if k == NO_EFFECT or ga.outcomes[k].changes_nothing)
            if noop < 1.0 - PROB_EPS:
                best = min(best, -c.reward / (1.0 - noop))
        return best
