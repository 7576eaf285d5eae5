"""Labelled RTDP (Bonet & Geffner 2003) over the same graph as ILAO*.

Trials walk from the start along greedy choices, sampling outcomes with an explicit numpy
Generator (same seed, same trials), backing up each state on the way. After a trial its
states are checked in reverse: ``check_solved`` labels a state solved when every state of its
greedy graph that is not yet solved has a residual below ``tol`` (and then labels them all), or
else backs them up. The search ends when the start is solved. With values initialised at an
upper bound on the optimum (an admissible heuristic, as here) the labelled greedy graph is
``tol``-consistent and its value is optimal up to that tolerance (Bonet & Geffner, theorem 3);
states the graph treats as terminal (goals, relaxed dead ends, giving up) are solved at once.

Expansions, values, the relevance reduction and the tie-broken greedy choice are those of
:class:`~tamp.symbolic.search.SearchGraph`, so the policy, its statistics and the anytime
bounds are built the same way for both methods.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .clock import Deadline
from .mdp import GroundMDP
from .search import SearchGraph

TRIAL_DEPTH = 100_000  # a trial stops here (a greedy loop that never reaches a solved state)


class LRTDPGraph(SearchGraph):
    """LRTDP's solved labels on top of the heuristic-search graph (nodes are the graph's ids)."""

    def __init__(self, mdp: GroundMDP, heuristic: Callable[[int], float],
                 reduce: Callable[[int], int] | None = None, bound: Callable[[int], float] | None = None,
                 reduce_many: Callable[[list[int]], list[int]] | None = None, seed: int = 0):
        super().__init__(mdp, heuristic, reduce, bound, reduce_many)
        self.solved: set[int] = set()
        self.rng = np.random.default_rng(seed)
        self.trials = 0

    def _update(self, i: int) -> float:
        """Expand node i when needed, then back it up; its residual (inf when the greedy choice changed)."""
        if self.terminal[i]:
            return 0.0
        if self.first[i] < 0:
            self._expand([i])
        return self._backup(i, watch=True)

    def _is_solved(self, i: int) -> bool:
        return i in self.solved or self.terminal[i]

    def _sample(self, trans: list[tuple[float, int]]) -> int:
        u = self.rng.random()
        acc = 0.0
        for p, n in trans:
            acc += p
            if u < acc:
                return n
        return trans[-1][1]

    def _trial(self, start: int, tol: float, deadline: Deadline | None) -> None:
        visited = []
        i = start
        while not self._is_solved(i) and len(visited) < TRIAL_DEPTH:
            visited.append(i)
            self._update(i)
            c, trans = self._greedy_node(i)
            if c is None:  # giving up is the best choice: nothing further to sample
                break
            i = self._sample(trans)
            if deadline is not None:
                deadline.check("LRTDP")
        while visited:
            if not self._check_solved(visited.pop(), tol, deadline):
                break

    def _check_solved(self, i: int, tol: float, deadline: Deadline | None) -> bool:
        """Bonet & Geffner's CHECKSOLVED: label the greedy graph of i when it is tol-consistent."""
        ok = True
        open_, closed, seen = [], [], {i}
        if not self._is_solved(i):
            open_.append(i)
        while open_:
            x = open_.pop()
            closed.append(x)
            if self._update(x) > tol:
                ok = False
                continue
            for n in self._children(x):
                if n not in seen and not self._is_solved(n):
                    seen.add(n)
                    open_.append(n)
        if ok:
            self.solved.update(closed)
        else:
            while closed:
                self._update(closed.pop())
                if deadline is not None and not len(closed) % 256:
                    deadline.check("LRTDP")
        return ok

    def solve(self, start: int, tol: float = 1e-9, deadline: Deadline | None = None,
              max_sweeps: int = 1_000_000, max_states: int | None = None) -> list[int]:
        """Trials from ``start`` until it is labelled solved; the node ids of its greedy graph.

        Raises ``TimeoutError`` past ``deadline`` and :class:`StateLimit` once this solve has
        expanded more than ``max_states`` states."""
        root = self.node(self.reduce(start))
        self._limit = None if max_states is None else self.expanded + max_states
        self._max_states = max_states
        try:
            while not self._is_solved(root):
                self.trials += 1
                self._trial(root, tol, deadline)
                if deadline is not None:
                    deadline.check("LRTDP")
        finally:
            self._limit = None
        return self._greedy_graph(root)

    def _greedy_graph(self, root: int) -> list[int]:
        order, seen = [root], {root}
        k = 0
        while k < len(order):
            for n in self._children(order[k]):
                if n not in seen:
                    seen.add(n)
                    order.append(n)
            k += 1
        return order
