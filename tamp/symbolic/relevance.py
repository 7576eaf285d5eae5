"""State relevance: atoms no action reachable from a state can ever read are dropped from it.

From a state s, the delete-free fixpoint (negative literals ignored, as in h_max) over-approximates
which precondition clauses can ever hold. Atoms that neither such a clause (with the conditions of
its action's conditional effects) nor the goal reads can
change later but are never looked at, so s and ``s & R(s)`` (R: the atoms read) have the same
value under every policy. The reduction is canonical: R(s & R(s)) = R(s), since every clause fired
from s still fires from the reduced state. Search keys its graph by reduced states, which merges
states that differ only in what can no longer matter (in triangle-tireworld, the spares the car has
driven past: the reachable space grows exponentially with the size, the reduced one polynomially).
"""

from __future__ import annotations

import numpy as np

from .grounding import Grounding, bits
from .relaxed import BATCH, MIN_BATCH, RelaxedClauses, gather, to_masks, to_matrix


class Relevance:
    """``reduce(s)``: s without the atoms no reachable clause reads (cached per state)."""

    def __init__(self, grounding: Grounding, cache_limit: int = 2_000_000):
        self.n_atoms = len(grounding.atoms)
        self.atoms: list[list[int]] = []  # positive atoms per clause
        self.need: list[int] = []  # number of positive atoms per clause
        self.read: list[int] = []  # atoms a clause reads (positive and negative)
        self.adds: list[int] = []  # atoms its action may add
        watch: dict[int, list[int]] = {}
        for ga in grounding.actions:
            adds = reads = 0
            for o in ga.outcomes:
                adds |= o.may_add
                for dnf, _, _ in o.when:  # a conditional effect reads its condition when the action runs
                    for pos, neg in dnf:
                        reads |= pos | neg
            for pos, neg in ga.pre:
                self._clause(pos, pos | neg | reads, adds, watch)
        self.always_read = 0
        for pos, neg in grounding.goal:
            self.always_read |= pos | neg
        self.watch = [watch.get(i, []) for i in range(len(grounding.atoms))]
        self.free = [k for k, n in enumerate(self.need) if n == 0]  # clauses with no positive atom
        self._cache: dict[int, int] = {}
        self._cache_limit = cache_limit
        self._batch: RelaxedClauses | None = None

    def _clause(self, pos: int, read: int, adds: int, watch: dict[int, list[int]]) -> None:
        k = len(self.need)
        atoms = bits(pos)
        self.atoms.append(atoms)
        self.need.append(len(atoms))
        self.read.append(read)
        self.adds.append(adds)
        for i in atoms:
            watch.setdefault(i, []).append(k)

    def relevant(self, state: int) -> int:
        """The atoms some clause reachable from ``state`` (or the goal) reads."""
        need = self.need.copy()
        read_of, adds_of, watch = self.read, self.adds, self.watch
        read = self.always_read
        reached = state
        queue = bits(state)
        for k in self.free:
            read |= read_of[k]
            new = adds_of[k] & ~reached
            reached |= new
            queue += bits(new)
        while queue:
            for k in watch[queue.pop()]:
                need[k] -= 1
                if need[k] == 0:
                    read |= read_of[k]
                    new = adds_of[k] & ~reached
                    if new:
                        reached |= new
                        queue += bits(new)
        return read

    def reduce(self, state: int) -> int:
        key = self._cache.get(state)
        if key is None:
            key = state & self.relevant(state)
            if len(self._cache) < self._cache_limit:
                self._cache[state] = key
        return key

    def reduce_many(self, states: list[int]) -> list[int]:
        """``reduce`` of several states; the uncached ones by one array fixpoint per batch (the same masks)."""
        todo = list(dict.fromkeys(s for s in states if s not in self._cache))
        if len(todo) < MIN_BATCH:
            return [self.reduce(s) for s in states]
        if self._batch is None:
            self._batch = RelaxedClauses(self.n_atoms, self.atoms, [bits(a) for a in self.adds], [0.0] * len(self.atoms))
            self._read_ptr = np.cumsum([0] + [r.bit_count() for r in self.read])
            self._read = np.fromiter((i for r in self.read for i in bits(r)), dtype=np.int64, count=int(self._read_ptr[-1]))
            self._always = to_matrix([self.always_read], self.n_atoms)[0]
        found: dict[int, int] = {}
        for k in range(0, len(todo), BATCH):
            chunk = todo[k:k + BATCH]
            held = to_matrix(chunk, self.n_atoms)
            _, val = self._batch.run(held)
            fb, fk = np.nonzero(np.isfinite(val))  # the clauses that fire from each state
            owner, atoms = gather(self._read_ptr, self._read, fk)
            read = np.tile(self._always, (len(chunk), 1))
            read[fb[owner], atoms] = True
            found.update(zip(chunk, to_masks(held & read)))
        for s, key in found.items():
            if len(self._cache) >= self._cache_limit:
                break
            self._cache[s] = key
        return [found[s] if s in found else self._cache[s] for s in states]
