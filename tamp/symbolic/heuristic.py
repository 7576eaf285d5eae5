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

import numpy as np

from .grounding import bits
from .mdp import GroundMDP
from .relaxed import BATCH, MIN_BATCH, RelaxedClauses, to_matrix


class HMax:
    """Generalised Dijkstra over atoms; preconditions and the goal are DNFs of (pos, neg) masks."""

    admissible = True

    def __init__(self, mdp: GroundMDP):
        self.penalty = mdp.penalty
        g = mdp.grounding
        self.n_atoms = len(g.atoms)
        # Each DNF clause of each ground action is a relaxed STRIPS action (negatives dropped).
        self.clause_need: list[int] = []  # number of positive atoms per clause
        self.clause_cost: list[float] = []
        self.clause_adds: list[list[int]] = []  # atoms added by any outcome
        self.clause_goal: list[bool] = []
        self.clause_atoms: list[list[int]] = []  # positive atoms per clause
        self.watch: list[list[int]] = [[] for _ in range(self.n_atoms)]
        self._batch: RelaxedClauses | None = None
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
        self.clause_atoms.append(atoms)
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

    def many(self, states: list[int]) -> list[float]:
        """h of several states (the search interns a batch of successors at a time): the same values as
        ``self(s)``, by one array fixpoint per :data:`~tamp.symbolic.relaxed.BATCH` states."""
        if len(states) < MIN_BATCH:
            return [self(s) for s in states]
        if self._batch is None:
            self._batch = RelaxedClauses(self.n_atoms, self.clause_atoms, self.clause_adds, self.clause_cost)
            self._goals = np.flatnonzero(self.clause_goal)
        out: list[float] = []
        for k in range(0, len(states), BATCH):
            chunk = states[k:k + BATCH]
            if not len(self._goals):
                out += [-self.penalty] * len(chunk)
                continue
            _, val = self._batch.run(to_matrix(chunk, self.n_atoms), self._goals)
            h = val[:, self._goals].min(axis=1)
            out += [-self.penalty if x == math.inf else max(-self.penalty, -float(x)) for x in h]
        return out


class HFF(HMax):
    """FF's relaxed-plan heuristic (Hoffmann & Nebel 2001) on the same all-outcomes determinisation.

    h_add (costs summed over a clause's atoms) picks a best supporter per atom; the relaxed plan
    is the set of supporters the goal needs, traced back from it, and h_FF its total cost. Usually
    far more informed than h_max, but **not admissible** (it may overestimate the cost of the
    optimal plan), so ILAO* and LRTDP guided by it lose their optimality guarantee: their value
    is then the value of the policy found, not the optimum. For anytime planning and size.
    """

    admissible = False

    def many(self, states: list[int]) -> list[float]:
        return [self(s) for s in states]  # a relaxed plan is traced per state: no batched form

    def cost(self, state: int) -> float:
        """h_FF(state): math.inf when the goal is relaxedly unreachable."""
        need = list(self.clause_need)
        total = [0.0] * len(need)  # h_add of each clause's atoms, summed as they arrive
        dist = [math.inf] * self.n_atoms
        support = [-1] * self.n_atoms  # the clause whose firing set an atom's h_add
        heap: list[tuple[float, int]] = []
        for i in bits(state):
            dist[i] = 0.0
            heap.append((0.0, i))
        goal_clause = -1
        for k, n in enumerate(need):
            if n == 0:
                if self.clause_goal[k]:
                    return 0.0
                self._fire_add(k, 0.0, dist, support, heap)
        heapq.heapify(heap)
        done = [False] * self.n_atoms
        while heap and goal_clause < 0:
            d, i = heapq.heappop(heap)
            if done[i]:
                continue
            done[i] = True
            for k in self.watch[i]:
                need[k] -= 1
                total[k] += d
                if need[k] == 0:
                    if self.clause_goal[k]:
                        goal_clause = k
                        break
                    self._fire_add(k, total[k], dist, support, heap)
        if goal_clause < 0:
            return math.inf
        plan: set[int] = set()
        stack = list(self.clause_atoms[goal_clause])
        seen = set(stack)
        while stack:
            k = support[stack.pop()]
            if k < 0 or k in plan:
                continue  # an atom of the state, or a supporter already in the plan
            plan.add(k)
            for j in self.clause_atoms[k]:
                if j not in seen:
                    seen.add(j)
                    stack.append(j)
        return sum(self.clause_cost[k] for k in plan)

    def _fire_add(self, k: int, d: float, dist: list[float], support: list[int], heap: list) -> None:
        c = d + self.clause_cost[k]
        for j in self.clause_adds[k]:
            if c < dist[j]:
                dist[j] = c
                support[j] = k
                heapq.heappush(heap, (c, j))


HEURISTICS = {"hmax": HMax, "ff": HFF}
