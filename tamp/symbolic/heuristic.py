"""Admissible heuristic for heuristic search: h_max on the all-outcomes determinisation.

Every outcome of every ground action becomes a deterministic, delete-free action whose cost
is the cheapest choice of that action (under eq. 1), divided by the probability that the choice
does something (see ``GroundMDP.min_cost``); negative preconditions are ignored. h_max is a lower bound on the cost of any plan, so

    h(s) = max(-penalty, -h_max(s))

is an upper bound on the optimal value (rewards are negative, see ``mdp``). When the goal is
unreachable even in the relaxation, h(s) = -penalty, which is exact.
"""

from __future__ import annotations

import heapq
import math

from .grounding import bits
from .mdp import GroundMDP


class HMax:
    """Generalised Dijkstra over atoms; preconditions and the goal are DNFs of (pos, neg) masks."""

    def __init__(self, mdp: GroundMDP):
        self.penalty = mdp.penalty
        g = mdp.grounding
        self.n_atoms = len(g.atoms)
        # Each DNF clause of each ground action is a relaxed STRIPS action (negatives dropped).
        self.clause_need: list[int] = []  # number of positive atoms per clause
        self.clause_cost: list[float] = []
        self.clause_adds: list[list[int]] = []  # atoms added by any outcome
        self.clause_goal: list[bool] = []
        self.watch: list[list[int]] = [[] for _ in range(self.n_atoms)]
        for ga in g.actions:
            cost = max(0.0, mdp.min_cost(ga))  # Dijkstra needs non-negative costs
            if cost == math.inf:
                continue  # nothing ever happens: useless in the relaxation too
            adds = sorted({i for o in ga.outcomes for i in bits(o.may_add)})
            for pos, _ in ga.pre:
                self._clause(pos, cost, adds, False)
        for pos, _ in g.goal:
            self._clause(pos, 0.0, [], True)

    def _clause(self, pos: int, cost: float, adds: list[int], is_goal: bool) -> None:
        k = len(self.clause_need)
        atoms = bits(pos)
        self.clause_need.append(len(atoms))
        self.clause_cost.append(cost)
        self.clause_adds.append(adds)
        self.clause_goal.append(is_goal)
        for i in atoms:
            self.watch[i].append(k)

    def cost(self, state: int) -> float:
        """h_max(state): math.inf when the goal is relaxedly unreachable."""
        need = list(self.clause_need)
        dist = [math.inf] * self.n_atoms
        heap: list[tuple[float, int]] = []
        for i in bits(state):
            dist[i] = 0.0
            heap.append((0.0, i))
        ready = [k for k, n in enumerate(need) if n == 0]
        for k in ready:  # clauses with no positive atoms hold at cost 0
            if self.clause_goal[k]:
                return 0.0
            self._fire(k, 0.0, dist, heap)
        heapq.heapify(heap)
        watch, goal, adds_of = self.watch, self.clause_goal, self.clause_adds
        done = [False] * self.n_atoms
        while heap:
            d, i = heapq.heappop(heap)
            if done[i]:
                continue
            done[i] = True
            for k in watch[i]:
                need[k] -= 1
                if need[k] == 0:  # all atoms of the clause are in: its cost is d (the max)
                    if goal[k]:
                        return d
                    c = d + self.clause_cost[k]
                    for j in adds_of[k]:
                        if c < dist[j]:
                            dist[j] = c
                            heapq.heappush(heap, (c, j))
        return math.inf

    def _fire(self, k: int, d: float, dist: list[float], heap: list) -> None:
        c = d + self.clause_cost[k]
        for j in self.clause_adds[k]:
            if c < dist[j]:
                dist[j] = c
                heap.append((c, j))

    def __call__(self, state: int) -> float:
        h = self.cost(state)
        return -self.penalty if h == math.inf else max(-self.penalty, -h)
