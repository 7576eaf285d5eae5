"""ILAO* (Hansen & Zilberstein 2001) on an array-backed graph, with an admissible heuristic.

The graph interns states to integer node ids and stores every expansion flat: one row per
undominated applicable choice (its reward and :class:`Choice`) and the row's merged transitions
in CSR form (``row_ptr`` into successor node ids and probabilities). The per-node lists serve the
depth-first passes (one Python index per access); numpy views of the same rows serve the
vectorised backups.

Each pass walks the greedy partial solution graph depth-first from the start (post-order), expands
all the unexpanded tips it met as one batch (successors reduced and their heuristic values computed
together), then backs up every visited node in post-order. When a pass expands nothing, the
solution graph is converged with vectorised backups (:meth:`SearchGraph._converge`: exact sparse
evaluation of the greedy policy, then Jacobi sweeps over all its rows at once); the search stops
only when a further pass finds no tip, no changed choice and a residual below ``tol``. Values start
at an upper bound (``HMax``), so the converged solution graph is optimal. The graph persists across
solves, so a replan from a nearby state reuses everything already computed.

Nodes are relevance-reduced states (:mod:`tamp.symbolic.relevance`): states that differ only in
atoms no reachable action reads share one node and one value. Callers may ask about full states:
:meth:`SearchGraph.greedy` and :meth:`SearchGraph.value` reduce them.
"""

from __future__ import annotations

import logging
from typing import Callable

import numpy as np

from .bellman import choose, choose_rows, solve_transient
from .clock import Deadline
from .mdp import Choice, GroundMDP
from .vi import StateLimit

log = logging.getLogger(__name__)

EXPAND_CHUNK = 64  # tips expanded per batch between deadline checks
SAFE_SWEEPS = 2_000  # sweeps for the best policy within the explored graph once a budget ran out


class SearchGraph:
    """The explicit graph of heuristic search over a :class:`GroundMDP`, nodes as integer ids."""

    def __init__(self, mdp: GroundMDP, heuristic: Callable[[int], float],
                 reduce: Callable[[int], int] | None = None, bound: Callable[[int], float] | None = None,
                 reduce_many: Callable[[list[int]], list[int]] | None = None):
        self.mdp = mdp
        self.h = heuristic
        # an admissible heuristic for the anytime upper bound: the search's own unless it is not one (h_FF)
        self.bound = bound or heuristic
        self.reduce = reduce or (lambda s: s)
        self.reduce_many = reduce_many or (lambda states: [self.reduce(s) for s in states])
        # values stay upper bounds on the optimum (with an admissible heuristic) until an exact policy
        # evaluation (in _converge) sets them
        self.upper_bounds = bound is None
        # per node (index = node id)
        self.ids: dict[int, int] = {}  # reduced bitmask -> node id
        self.masks: list[int] = []
        self.v: list[float] = []
        self.terminal: list[bool] = []  # goals and relaxed dead ends: exact without expansion
        self.first: list[int] = []  # first row of an expanded node (-1: not expanded)
        self.stop: list[int] = []  # one past its last row
        self.pol: list[int] = []  # greedy row (-1: give up, or not backed up yet)
        # per row (state-choice pair), transitions in CSR form
        self.row_choice: list[Choice] = []
        self.row_reward: list[float] = []
        self.row_ptr: list[int] = [0]
        self.tr_node: list[int] = []
        self.tr_p: list[float] = []
        self.expanded = 0
        self._limit: int | None = None  # expansions allowed in total during the current solve
        self._max_states: int | None = None
        self._last_system: tuple[bytes, bytes, bytes] | None = None  # what _evaluate solved last

    # -- nodes
    def node(self, s: int) -> int:
        """The id of the node of the reduced state ``s`` (interned, valued by h, on first sight)."""
        i = self.ids.get(s)
        return self._intern([s])[0] if i is None else i

    def _intern(self, states: list[int]) -> list[int]:
        """Node ids of reduced states; new ones get V = 0 (goal) or h, computed as one batch."""
        ids, new = [], []
        for s in states:
            i = self.ids.get(s)
            if i is None:
                i = self.ids[s] = len(self.masks)
                self.masks.append(s)
                new.append(i)
            ids.append(i)
        if new:
            open_ = [i for i in new if not self.mdp.is_goal(self.masks[i])]
            h = dict(zip(open_, self.h.many([self.masks[i] for i in open_]))) if open_ else {}
            penalty = self.mdp.penalty
            for i in new:
                v = h.get(i, 0.0)
                self.v.append(v)
                self.terminal.append(i not in h or v <= -penalty)
                self.first.append(-1)
                self.stop.append(-1)
                self.pol.append(-1)
        return ids

    def value(self, s: int) -> float:
        """The current value (an upper bound until converged) of any state."""
        return self.v[self.node(self.reduce(s))]

    # -- expansion
    def _expand(self, tips: list[int], deadline: Deadline | None = None) -> None:
        """Expand unexpanded, non-terminal nodes (no backup): rows for their undominated applicable
        choices, with successors reduced (merged when they reduce alike) and interned in one batch per chunk."""
        for k in range(0, len(tips), EXPAND_CHUNK):
            chunk = tips[k:k + EXPAND_CHUNK]
            if self._limit is not None and self.expanded + len(chunk) > self._limit:
                chunk = chunk[:self._limit - self.expanded + 1]  # the state that crosses the limit is expanded
            exps = [self.mdp.expand(self.masks[i]) for i in chunk]
            succ = [n for exp in exps for _, trans in exp for _, n in trans]
            nodes = iter(self._intern(self.reduce_many(succ)))
            for i, exp in zip(chunk, exps):
                self.first[i] = len(self.row_reward)
                for c, trans in exp:
                    merged: dict[int, float] = {}
                    for p, _ in trans:
                        n = next(nodes)
                        merged[n] = merged.get(n, 0.0) + p
                    self.row_choice.append(c)
                    self.row_reward.append(c.reward)
                    self.tr_node.extend(merged)
                    self.tr_p.extend(merged.values())
                    self.row_ptr.append(len(self.tr_node))
                self.stop[i] = len(self.row_reward)
                self.expanded += 1
            if self._limit is not None and self.expanded > self._limit:
                raise StateLimit(f"heuristic search expanded more than {self._max_states} states")
            if deadline is not None:
                deadline.check("heuristic search")

    # -- backups
    def _backup(self, i: int, watch: bool = False, keep: bool = False) -> float:
        """Bellman backup of node i; the residual, or inf when ``watch`` and the greedy choice changed.
        ``keep``: the current choice stays while it is within the tie tolerance of the best."""
        v, ptr, node, prob, reward = self.v, self.row_ptr, self.tr_node, self.tr_p, self.row_reward
        qs = []
        for r in range(self.first[i], self.stop[i]):
            acc = 0.0
            for k in range(ptr[r], ptr[r + 1]):
                acc += prob[k] * v[node[k]]
            qs.append(reward[r] + acc)
        current = self.pol[i] - self.first[i] if keep and self.pol[i] >= 0 else None
        new, k = choose(qs, self.mdp.penalty, current)
        row = -1 if k is None else self.first[i] + k
        res = abs(new - v[i])
        if watch and row != self.pol[i]:
            res = float("inf")
        v[i], self.pol[i] = new, row
        return res

    def _children(self, i: int) -> list[int]:
        r = self.pol[i]
        return [] if r < 0 else self.tr_node[self.row_ptr[r]:self.row_ptr[r + 1]]

    # -- ILAO*
    def _pass(self, start: int, deadline: Deadline | None, keep: bool = True) -> tuple[list[int], int, float]:
        """One ILAO* pass: (post-order of the visited greedy graph, tips expanded, max residual).
        ``keep=False``: back up by the plain tie rule (choices move to the first within the tolerance)."""
        post: list[int] = []
        tips: list[int] = []
        seen = {start}
        stack: list[tuple[int, object]] = [(start, None)]
        terminal, first = self.terminal, self.first
        while stack:
            i, it = stack[-1]
            if it is None:
                if terminal[i]:
                    stack.pop()
                    continue
                if first[i] < 0:
                    tips.append(i)
                    stack.pop()
                    post.append(i)
                    continue
                it = iter(self._children(i))
                stack[-1] = (i, it)
            for n in it:
                if n not in seen:
                    seen.add(n)
                    stack.append((n, None))
                    break
            else:
                stack.pop()
                post.append(i)
        if tips:
            try:
                self._expand(tips, deadline)
            except (StateLimit, TimeoutError):
                for i in tips:  # the best policy so far decides where the search expanded
                    if self.first[i] >= 0:
                        self._backup(i)
                raise
        res = 0.0
        for i in post:
            res = max(res, self._backup(i, watch=True, keep=keep))
        return post, len(tips), res

    def solve(self, start: int, tol: float = 1e-10, deadline: Deadline | None = None,
              max_sweeps: int = 1_000_000, max_states: int | None = None) -> list[int]:
        """Run ILAO* from ``start``; the node ids of the converged greedy solution graph.

        Raises ``TimeoutError`` past ``deadline`` and :class:`StateLimit` once this solve has
        expanded more than ``max_states`` states (a replan on the same graph gets a budget of its own)."""
        root = self.node(self.reduce(start))
        self._limit, self._max_states = self.expanded + (max_states or 0), max_states
        if max_states is None:
            self._limit = None
        passes = idle = 0
        plain = False  # the last pass backed up by the plain tie rule
        try:
            while True:
                passes += 1
                if deadline is not None:
                    deadline.check("heuristic search")
                post, expanded, res = self._pass(root, deadline, keep=not plain)
                log.debug("ILAO* pass %d: %d tips, residual %.3g", passes, expanded, res)
                if expanded:
                    idle, plain = 0, False
                    continue
                if res < tol:  # no tip, no change of the greedy choices, residual below tol: converged
                    if plain:
                        log.debug("ILAO* converged after %d passes, %d expanded", passes, self.expanded)
                        return post
                    # converged with kept choices; one pass by the plain rule gives the policy the tie rule
                    # names (a choice that moves there within the tolerance may open new tips: go on)
                    plain = True
                    continue
                plain = False
                idle += 1
                if idle == 1:
                    continue  # a plain ILAO* pass often settles a changed choice more cheaply than converging
                nodes = post
                if idle > 4:
                    # the greedy choice keeps moving between subgraphs (optimistic loops): converge every
                    # expanded node at once instead of letting values fall one step per pass
                    nodes = [i for i in range(len(self.masks)) if self.first[i] >= 0]
                self._converge(nodes, tol, deadline, max_sweeps)
        finally:
            self._limit = None

    # -- vectorised convergence
    def _rows_of(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The rows of ``nodes`` (each expanded, in node order) as arrays: (rows, per-node start into rows,
        transition's local row, successor node, probability)."""
        first = np.asarray(self.first, dtype=np.int64)[nodes]
        counts = np.asarray(self.stop, dtype=np.int64)[nodes] - first
        starts = np.r_[0, np.cumsum(counts)[:-1]]
        rows = np.repeat(first - starts, counts) + np.arange(counts.sum())
        ptr = np.asarray(self.row_ptr, dtype=np.int64)
        lo, n_tr = ptr[rows], ptr[rows + 1] - ptr[rows]
        local = np.repeat(np.arange(len(rows)), n_tr)
        at = np.repeat(lo - np.r_[0, np.cumsum(n_tr)[:-1]], n_tr) + np.arange(n_tr.sum())
        return rows, starts, local, np.asarray(self.tr_node, dtype=np.int64)[at], np.asarray(self.tr_p)[at]

    def _converge(self, nodes: list[int], tol: float, deadline: Deadline | None, max_sweeps: int) -> None:
        """Drive the residual over ``nodes`` below ``tol``: policy iteration (exact sparse evaluation of
        the greedy policy, then one vectorised improvement) while it makes progress, Jacobi sweeps of
        vectorised backups otherwise. Slow self-loops (p(stay) near 1) make sweeps alone take thousands
        of rounds."""
        ids = np.asarray([i for i in nodes if self.first[i] >= 0], dtype=np.int64)
        if not len(ids):
            return
        penalty = self.mdp.penalty
        counts = np.asarray(self.stop, dtype=np.int64)[ids] - np.asarray(self.first, dtype=np.int64)[ids]
        with_rows = counts > 0
        rows, starts, local, succ, prob = self._rows_of(ids[with_rows])
        reward = np.asarray(self.row_reward)[rows]
        v = np.asarray(self.v)
        pol = np.asarray(self.pol, dtype=np.int64)
        v[ids[~with_rows]], pol[ids[~with_rows]] = -penalty, -1  # expanded with no applicable choice: dead end
        active = ids[with_rows]
        if not len(active):
            self.v[:], self.pol[:] = v.tolist(), pol.tolist()
            return

        first = np.asarray(self.first, dtype=np.int64)[active]

        def sweep() -> tuple[float, bool]:
            """One vectorised backup of every active node: (residual, whether a choice changed)."""
            q = reward + np.bincount(local, weights=prob * v[succ], minlength=len(rows))
            chosen = pol[active]  # a node's rows are contiguous: its current row's index into q
            current = np.where(chosen >= 0, starts + chosen - first, -1)
            new, k = choose_rows(q, starts, penalty, current)
            new_row = np.where(k < 0, -1, rows[np.maximum(k, 0)])
            res = float(np.max(np.abs(new - v[active]), initial=0.0))
            changed = bool(np.any(new_row != pol[active]))
            v[active], pol[active] = new, new_row
            return (float("inf") if changed else res), changed

        try:
            for _ in range(50):
                if not self._evaluate(ids, v, pol):
                    break
                res, changed = sweep()
                if res < tol:
                    return
                if not changed:
                    break  # a stable policy whose kept near-ties leave a residual: sweeps settle the values
            for it in range(max_sweeps):
                if sweep()[0] < tol:
                    return
                if deadline is not None and not it % 64:
                    deadline.check("heuristic search")
        finally:
            self.v[:] = v.tolist()
            self.pol[:] = pol.tolist()

    def _evaluate(self, ids: np.ndarray, v: np.ndarray, pol: np.ndarray) -> bool:
        """Set ``v`` on ``ids`` to the exact value of the greedy policy there (other nodes held fixed),
        by one sparse solve; False (``v`` unchanged) when the system is singular or improper, or is the
        one solved last time: a sparse solve is exact only to rounding amplified along long chains
        (1.8e-10 at triangle p70's -555), which backups since then may have removed and a second solve
        would put back, so the search never met its 1e-10 residual."""
        import scipy.sparse as sp

        n = len(ids)
        where = np.full(len(v), -1, dtype=np.int64)
        where[ids] = np.arange(n)
        chosen = pol[ids]
        acts = chosen >= 0
        ptr = np.asarray(self.row_ptr, dtype=np.int64)
        rows = chosen[acts]
        n_tr = ptr[rows + 1] - ptr[rows]
        at = np.repeat(ptr[rows] - np.r_[0, np.cumsum(n_tr)[:-1]], n_tr) + np.arange(n_tr.sum())
        src = np.repeat(np.flatnonzero(acts), n_tr)
        succ = np.asarray(self.tr_node, dtype=np.int64)[at]
        prob = np.asarray(self.tr_p)[at]
        b = np.full(n, -self.mdp.penalty)
        b[acts] = np.asarray(self.row_reward)[rows]
        inside = where[succ] >= 0
        b += np.bincount(src[~inside], weights=prob[~inside] * v[succ[~inside]], minlength=n)
        system = (ids.tobytes(), chosen.tobytes(), b.tobytes())
        if system == self._last_system:
            return False
        self._last_system = system
        q = sp.csr_matrix((prob[inside], (src[inside], where[succ[inside]])), shape=(n, n))
        solved = solve_transient(q, [b])  # None: an improper greedy policy (a loop that never ends)
        if solved is None:
            return False
        x = solved[0]
        # an ill-conditioned system (a loop that almost never ends) gives no usable solution either
        if not np.all(np.isfinite(x)) or np.any(x > 1e-9) or np.any(x < -1e3 * self.mdp.penalty - 1e6) \
                or not np.allclose(x - q @ x, b, rtol=0.0, atol=1e-8):
            return False
        v[ids] = np.maximum(x, -self.mdp.penalty)
        self.upper_bounds = False
        return True

    def safe_rows(self, sweeps: int = SAFE_SWEEPS) -> np.ndarray:
        """Per node the row (-1: give up) of the best policy that gives up wherever the search has not
        expanded, as far as ``sweeps`` vectorised value-iteration sweeps find it. Values start at giving
        up (-penalty; goals 0), a lower bound that the sweeps only raise; unexpanded nodes stay there.
        An unfinished search steers by optimistic values; this is the policy its explored graph surely
        supports (:func:`tamp.symbolic.planner._best_so_far` takes the better of the two)."""
        penalty = self.mdp.penalty
        n = len(self.masks)
        v = np.full(n, -penalty)
        v[[i for i in range(n) if self.terminal[i] and self.mdp.is_goal(self.masks[i])]] = 0.0
        chosen = np.full(n, -1, dtype=np.int64)
        first, stop = np.asarray(self.first, dtype=np.int64), np.asarray(self.stop, dtype=np.int64)
        ids = np.flatnonzero((first >= 0) & (stop > first))
        if not len(ids):
            return chosen
        rows, starts, local, succ, prob = self._rows_of(ids)
        reward = np.asarray(self.row_reward)[rows]
        for _ in range(sweeps):
            q = reward + np.bincount(local, weights=prob * v[succ], minlength=len(rows))
            new, k = choose_rows(q, starts, penalty)
            res = float(np.max(np.abs(new - v[ids])))
            v[ids], chosen[ids] = new, np.where(k < 0, -1, rows[np.maximum(k, 0)])
            if res < 1e-10:
                break
        return chosen

    # -- queries on full states
    def settled(self, s: int) -> bool:
        """Whether the node of ``s`` has been expanded or needs no expansion (goal, relaxed dead end)."""
        i = self.ids.get(self.reduce(s))
        return i is not None and (self.first[i] >= 0 or self.terminal[i])

    def upper_bound(self, s: int) -> float:
        """An upper bound on the optimal value of ``s``: its value while values are bounds, else h."""
        s = self.reduce(s)
        if self.upper_bounds:
            return self.v[self.node(s)]
        return 0.0 if self.mdp.is_goal(s) else self.bound(s)

    def greedy(self, s: int, rows: np.ndarray | None = None) -> tuple[Choice | None, list]:
        """The greedy choice at (the node of) any state and its transitions to successor nodes' states;
        ``rows``: per node the row of another policy (:meth:`safe_rows`) instead of the greedy one."""
        i = self.ids.get(self.reduce(s))
        if i is None:
            return None, []
        c, trans = self._greedy_node(i, None if rows is None else int(rows[i]))
        return c, [(p, self.masks[n]) for p, n in trans]

    def _greedy_node(self, i: int, r: int | None = None) -> tuple[Choice | None, list[tuple[float, int]]]:
        r = self.pol[i] if r is None else r
        if r < 0:
            return None, []
        lo, hi = self.row_ptr[r], self.row_ptr[r + 1]
        return self.row_choice[r], list(zip(self.tr_p[lo:hi], self.tr_node[lo:hi]))
