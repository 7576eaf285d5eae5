"""Exact reference solver: enumerate the reachable MDP, then value iteration to a residual < 1e-10.

The enumerated MDP is stored as flat arrays (one row per state-choice pair, one entry per
transition) so a Bellman sweep is a handful of numpy operations (no scipy needed).
The iteration starts from the give-up value ``-penalty`` and rises monotonically, which is
also correct when some rewards are zero (cycles that never reach the goal stay at -penalty).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .bellman import backup
from .clock import Deadline
from .mdp import Choice, GroundMDP

log = logging.getLogger(__name__)


class StateLimit(RuntimeError):
    """The reachable state space is larger than allowed."""


@dataclass
class Space:
    """The reachable MDP from a start state."""

    states: list[int]
    index: dict[int, int]
    goal: np.ndarray  # bool per state
    row_state: np.ndarray  # state of each row (rows grouped by state, states in order)
    row_reward: np.ndarray
    row_choice: list[Choice]
    nz_row: np.ndarray  # transition entries
    nz_col: np.ndarray
    nz_p: np.ndarray
    row_start: np.ndarray  # first row of each state with rows
    has_rows: np.ndarray  # indices of states with rows, aligned with row_start


def enumerate_space(mdp: GroundMDP, start: int, max_states: int = 5_000_000,
                    deadline: Deadline | None = None) -> Space:
    """Breadth-first enumeration of every state reachable from ``start`` (goal states absorb)."""
    states, index = [start], {start: 0}
    goal, row_state, row_reward, row_choice = [], [], [], []
    nz_row, nz_col, nz_p = [], [], []
    k = 0
    while k < len(states):
        s = states[k]
        if mdp.is_goal(s):
            goal.append(True)
            k += 1
            continue
        goal.append(False)
        for c, trans in mdp.expand(s):
            r = len(row_state)
            row_state.append(k)
            row_reward.append(c.reward)
            row_choice.append(c)
            for p, n in trans:
                j = index.get(n)
                if j is None:
                    j = index[n] = len(states)
                    states.append(n)
                    if len(states) > max_states:
                        raise StateLimit(f"more than {max_states} reachable states")
                nz_row.append(r)
                nz_col.append(j)
                nz_p.append(p)
        k += 1
        if deadline is not None and not k % 1024:
            deadline.check("state enumeration")
    rs = np.array(row_state, dtype=np.int64)
    starts = np.flatnonzero(np.r_[True, rs[1:] != rs[:-1]]) if len(rs) else np.zeros(0, dtype=np.int64)
    return Space(states, index, np.array(goal, dtype=bool), rs, np.array(row_reward, dtype=float), row_choice,
                 np.array(nz_row, dtype=np.int64), np.array(nz_col, dtype=np.int64), np.array(nz_p, dtype=float),
                 starts, rs[starts] if len(rs) else np.zeros(0, dtype=np.int64))


def value_iteration(space: Space, penalty: float, tol: float = 1e-10, max_iter: int = 1_000_000,
                    deadline: Deadline | None = None) -> tuple[np.ndarray, int]:
    """Jacobi value iteration until the Bellman residual is below ``tol``; (values, sweeps)."""
    n = len(space.states)
    v = np.full(n, -penalty)
    v[space.goal] = 0.0
    nrows = len(space.row_state)
    for it in range(1, max_iter + 1):
        q = space.row_reward + np.bincount(space.nz_row, weights=space.nz_p * v[space.nz_col], minlength=nrows)
        new = np.full(n, -penalty)
        new[space.goal] = 0.0
        if nrows:
            new[space.has_rows] = np.maximum(np.maximum.reduceat(q, space.row_start), -penalty)
        res = float(np.max(np.abs(new - v), initial=0.0))
        v = new
        if res < tol:
            return v, it
        if deadline is not None and not it % 64:
            deadline.check("value iteration")
    log.warning("value iteration stopped after %d sweeps with residual %.3g", max_iter, res)
    return v, max_iter


class ValueTable:
    """State values from VI over an enumerated space, with lazily extracted greedy choices."""

    def __init__(self, mdp: GroundMDP, space: Space, values: np.ndarray):
        self.mdp, self.space, self.values = mdp, space, values
        self._policy: dict[int, tuple[Choice | None, list]] = {}

    def covers(self, s: int) -> bool:
        return s in self.space.index

    def value(self, s: int) -> float:
        return float(self.values[self.space.index[s]])

    def greedy(self, s: int) -> tuple[Choice | None, list]:
        """The tie-broken optimal choice at ``s`` (None at goals and dead ends) and its transitions."""
        hit = self._policy.get(s)
        if hit is None:
            if self.mdp.is_goal(s):
                hit = (None, [])
            else:
                exp = self.mdp.expand(s)
                _, c = backup(exp, self.value, self.mdp.penalty)
                hit = (c, next((t for cc, t in exp if cc is c), []))
            self._policy[s] = hit
        return hit
