"""Bellman backups, deterministic greedy choice and Markov-chain statistics of a policy.

Shared by value iteration, heuristic search and finite-horizon planning so all break ties the
same way: the first choice (file order of actions, then speed order, then verbosity order)
whose Q value is within ``TIE`` of the best; giving up (None) only when no choice
beats ``-penalty``. :func:`choose` applies the rule to one state, :func:`choose_rows` to many.

While heuristic search converges it passes ``keep``, the current choice, which is kept as long as
it stays within ``TIE`` of the best (standard policy-iteration practice): otherwise values that
settle onto exact or near ties move the first-within-``TIE`` choice back and forth and every move
counts as an unconverged policy. The search applies the plain rule once more before it returns.
"""

from __future__ import annotations

import warnings
from typing import Callable, Sequence

import numpy as np

from .mdp import Choice

TIE = 1e-8
LEAK = 1e-12  # a state whose moves sum to less than 1 - LEAK leaves the chain (to a goal, a give-up, ...)

Expansion = Sequence[tuple[Choice, Sequence[tuple[float, int]]]]


def backup(expansion: Expansion, value: Callable[[int], float], penalty: float) -> tuple[float, Choice | None]:
    """max(-penalty, max_c Q(c)) and the tie-broken greedy choice (None: give up)."""
    qs = []
    for c, trans in expansion:
        acc = 0.0
        for p, s in trans:
            acc += p * value(s)
        qs.append(c.reward + acc)
    v, k = choose(qs, penalty)
    return v, None if k is None else expansion[k][0]


def choose(qs: Sequence[float], penalty: float | None, keep: int | None = None) -> tuple[float, int | None]:
    """The tie rule on Q values in tie-break order: (max(-penalty, max Q), index of the first Q within
    ``TIE`` of the max), or (-penalty, None) when giving up is as good. :func:`choose_rows` is the same
    rule on arrays; both sum a Q as ``reward + (p1 v1 + p2 v2 + ...)`` so they agree to the last bit.
    ``penalty=None``: giving up is no option (finite horizon), (0.0, None) only when there is no choice.
    ``keep``: the index of the current choice, returned instead while its Q is within ``TIE`` of the max."""
    if not qs:
        return (0.0 if penalty is None else -penalty), None
    best = max(qs)
    if penalty is not None and best <= -penalty + TIE * max(1.0, penalty):
        return -penalty, None
    cut = best - TIE * max(1.0, abs(best))
    if keep is not None and qs[keep] >= cut:
        return best, keep
    return best, next(k for k, q in enumerate(qs) if q >= cut)


def choose_rows(q: np.ndarray, starts: np.ndarray, penalty: float,
                keep: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """:func:`choose` for many states at once: ``q`` holds their rows, state k's from ``starts[k]`` to the
    next start (every state has a row); per state the value and the chosen row (-1: give up).
    ``keep``: per state the current row (an index into ``q``; -1: none)."""
    best = np.maximum.reduceat(q, starts)
    cut = best - TIE * np.maximum(1.0, np.abs(best))
    counts = np.diff(np.r_[starts, len(q)])
    rows = np.arange(len(q))
    first = np.minimum.reduceat(np.where(q >= np.repeat(cut, counts), rows, len(q)), starts)
    if keep is not None:
        first = np.where((keep >= 0) & (q[np.maximum(keep, 0)] >= cut), keep, first)
    give_up = best <= -penalty + TIE * max(1.0, penalty)
    return np.where(give_up, -penalty, best), np.where(give_up, -1, first)


def chain_stats(start: int, step: Callable[[int], Sequence[tuple[float, int]] | None],
                is_goal: Callable[[int], bool]) -> tuple[list[int], np.ndarray, np.ndarray]:
    """States reachable from ``start`` under a policy and, per state, the absorption probability
    into the goal and the expected number of steps until absorption (goal or giving up).

    ``step(s)`` gives the policy's transitions at s, or None where it gives up.
    """
    order, index, trans = [start], {start: 0}, []
    k = 0
    while k < len(order):
        s = order[k]
        t = None if is_goal(s) else step(s)
        trans.append(t)
        for _, n in t or ():
            if n not in index:
                index[n] = len(order)
                order.append(n)
        k += 1
    n = len(order)
    goal = np.array([is_goal(s) for s in order], dtype=bool)
    rows, cols, vals = [], [], []
    for i, t in enumerate(trans):
        for p, s in t or ():
            rows.append(i)
            cols.append(index[s])
            vals.append(p)
    g, steps = _absorption(n, rows, cols, vals, goal, [t is None for t in trans])
    return order, np.clip(g, 0.0, 1.0), steps  # a solve's rounding must not report P = 1.0000000000000004


def solve_transient(q, rhs: Sequence[np.ndarray]) -> list[np.ndarray] | None:
    """x with (I - q) x = b for each b in ``rhs``, where ``q`` (n x n, sparse) holds the probabilities of
    moving between the n states; None when some state can never leave them (a closed loop, so I - q is
    singular) or the solve fails. The loop check comes first because SuperLU (scipy 1.17) reads
    uninitialised memory on some singular systems and can segfault instead of reporting them."""
    import scipy.sparse as sp
    import scipy.sparse.csgraph as csgraph
    import scipy.sparse.linalg as spl

    q = sp.coo_matrix(q)
    n = q.shape[0]
    leaving = np.flatnonzero(np.asarray(q.sum(axis=1)).ravel() < 1.0 - LEAK)
    edge = q.data > 0
    # the states that can reach a leaving one: breadth-first from a virtual exit, along reversed moves
    reverse = sp.csr_matrix((np.ones(edge.sum() + len(leaving)),
                             (np.r_[q.col[edge], np.full(len(leaving), n)], np.r_[q.row[edge], leaving])),
                            shape=(n + 1, n + 1))
    if len(csgraph.breadth_first_order(reverse, n, directed=True, return_predecessors=False)) < n + 1:
        return None
    a = (sp.identity(n, format="csc") - q.tocsc()).tocsc()
    with warnings.catch_warnings():  # ill-conditioned chains are judged by the callers' own checks
        warnings.simplefilter("ignore")
        try:
            return [np.atleast_1d(spl.spsolve(a, np.asarray(b, dtype=float))) for b in rhs]
        except RuntimeError:
            return None


def _absorption(n: int, rows: list[int], cols: list[int], vals: list[float], goal: np.ndarray,
             absorbing: list[bool]) -> tuple[np.ndarray, np.ndarray]:
    """Sparse solve (a dense one cost 0.27 CPU-s at 1,500 states, this 0.003), falling back to
    fixed-point iteration for improper chains."""
    import scipy.sparse as sp

    t = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
    transient = ~goal & ~np.array(absorbing)
    tt = t[transient][:, transient]
    to_goal = np.asarray(t[transient][:, goal].sum(axis=1)).ravel()
    g = np.zeros(n)
    steps = np.zeros(n)
    g[goal] = 1.0
    solved = solve_transient(tt, [to_goal, np.ones(tt.shape[0])])
    if solved is not None and all(np.all(np.isfinite(x)) for x in solved):
        g[transient], steps[transient] = solved
        return g, steps
    gt, st = np.zeros(tt.shape[0]), np.zeros(tt.shape[0])
    for _ in range(100_000):  # improper parts keep growing expected steps; cap them
        ng, ns = tt @ gt + to_goal, tt @ st + 1.0
        done = np.max(np.abs(ng - gt), initial=0.0) < 1e-12 and np.max(np.abs(ns - st), initial=0.0) < 1e-9
        gt, st = ng, ns
        if done:
            break
    g[transient], steps[transient] = gt, st
    return g, steps


def policy_values(start: int, step: Callable[[int], tuple[float, Sequence[tuple[float, int]]] | None],
                  is_goal: Callable[[int], bool], penalty: float) -> dict[int, float]:
    """The expected total reward, from each state a policy reaches from ``start``, of that policy giving
    up (-penalty) where ``step`` is None: ``step(s)`` is (reward, transitions). With -penalty (giving up
    at once), lower bounds on the optimal values."""
    import scipy.sparse as sp

    order, index, rows, cols, vals, b = [start], {start: 0}, [], [], [], []
    k = 0
    while k < len(order):
        s = order[k]
        t = None if is_goal(s) else step(s)
        b.append(0.0 if is_goal(s) else -penalty if t is None else t[0])
        for p, n in () if t is None else t[1]:
            if n not in index:
                index[n] = len(order)
                order.append(n)
            rows.append(k)
            cols.append(index[n])
            vals.append(p)
        k += 1
    n = len(order)
    solved = solve_transient(sp.csr_matrix((vals, (rows, cols)), shape=(n, n)), [np.array(b)])
    x = np.full(n, -np.inf) if solved is None else solved[0]
    # a policy that may loop forever has no finite value: counted as giving up, which is always possible
    return dict(zip(order, np.where(np.isfinite(x), x, -penalty).tolist()))
