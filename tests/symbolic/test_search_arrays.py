"""The array-backed search graph: its vectorised tie rule equals the scalar one, near ties do not keep
its convergence busy, and the batched relaxed fixpoints equal the per-state ones (ILAO* and LRTDP against value iteration to 1e-9 on the shipped IPPC
problems: tests/symbolic/ppddl/test_ppddl.py)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from tamp.symbolic.bellman import TIE, choose, choose_rows
from tamp.symbolic.grounding import ground
from tamp.symbolic.heuristic import HMax
from tamp.symbolic.mdp import GroundMDP
from tamp.symbolic.relevance import Relevance
from tamp.symbolic.search import SearchGraph
from tamp.symbolic.synthetic import random_domain
from tamp.symbolic.vi import enumerate_space


@pytest.mark.parametrize("seed", range(20))
def test_vectorised_tie_rule_equals_the_scalar_rule(seed):
    rng = np.random.default_rng(seed)
    penalty = 100.0
    counts = rng.integers(1, 6, size=40)
    q = rng.choice([-100.0, -50.0, -3.0, 0.0], size=counts.sum()) + rng.normal(0, 1, counts.sum())
    near = rng.random(len(q)) < 0.4  # near ties on both sides of the TIE cut, and give-ups at -penalty
    q[near] = np.round(q[near]) + rng.choice([0.0, 0.3, 0.9, 1.1, 3.0], near.sum()) * TIE * np.maximum(1, np.abs(q[near]))
    starts = np.r_[0, np.cumsum(counts)[:-1]]
    values, rows = choose_rows(q, starts, penalty)
    keep = rng.integers(-1, counts)  # a current choice per state (-1: none), kept while within the tie
    kept_values, kept_rows = choose_rows(q, starts, penalty, np.where(keep < 0, -1, starts + keep))
    for k, (lo, n) in enumerate(zip(starts, counts)):
        v, i = choose(list(q[lo:lo + n]), penalty)
        assert values[k] == v
        assert rows[k] == (-1 if i is None else lo + i)
        v, i = choose(list(q[lo:lo + n]), penalty, None if keep[k] < 0 else int(keep[k]))
        assert kept_values[k] == v
        assert kept_rows[k] == (-1 if i is None else lo + i)
    assert np.array_equal(kept_values, values)  # keeping a choice never changes a value


class _Zero:
    """h = 0: an upper bound when every reward is negative."""

    def __call__(self, s):
        return 0.0

    def many(self, states):
        return [0.0] * len(states)


class _NearTieLoops:
    """A chain of n states to the goal n. At each, two choices at -1 that stay put or advance at 1/2; the
    first also falls into a dead end (state -1, -penalty) with probability 2^-40, so its Q is some 1e-9
    below the second's: inside the tie tolerance (the plain rule names it) but far above the residual
    tolerance 1e-10, so an exact evaluation of its policy never satisfies the Bellman equation."""

    penalty = 1000.0
    eps = 2.0 ** -40

    def __init__(self, n):
        self.n = n

    def is_goal(self, s):
        return s == self.n

    def expand(self, s):
        if s < 0:
            return []
        return [(SimpleNamespace(reward=-1.0), [(0.5, s), (0.5 - self.eps, s + 1), (self.eps, -1)]),
                (SimpleNamespace(reward=-1.0), [(0.5, s), (0.5, s + 1)])]


@pytest.mark.parametrize("n", [1, 5, 20])
def test_near_ties_do_not_keep_policy_iteration_busy(n, monkeypatch):
    """The old check re-evaluated the near-tied policy 50 times per convergence round (triangle p60 spent
    its 10 minutes so); now a stable policy goes straight to sweeps, and the value is still V* = -2n."""
    solves = []
    evaluate = SearchGraph._evaluate
    monkeypatch.setattr(SearchGraph, "_evaluate", lambda self, *a: solves.append(1) or evaluate(self, *a))
    g = SearchGraph(_NearTieLoops(n), _Zero())
    g.solve(0)
    start = g.node(0)
    assert g.v[start] == pytest.approx(-2.0 * n, abs=1e-9)
    assert g.pol[start] == g.first[start]  # the plain rule's choice: the first within the tie tolerance
    assert len(solves) <= 3


def test_the_same_evaluation_system_is_not_solved_again():
    """A sparse solve is exact only to rounding amplified along long chains; solving the same system
    again would undo what backups since then settled (triangle p70 looped so for 10 minutes)."""
    g = SearchGraph(_NearTieLoops(8), _Zero())
    g.solve(0)
    ids = np.asarray([i for i in range(len(g.masks)) if g.first[i] >= 0], dtype=np.int64)
    v, pol = np.asarray(g.v), np.asarray(g.pol, dtype=np.int64)
    g._last_system = None
    assert g._evaluate(ids, v, pol)
    solved = v.copy()
    v[ids] += 1e-12  # what later backups would have moved
    assert not g._evaluate(ids, v, pol)  # the same policy, the same fixed values: nothing to solve
    assert np.array_equal(v[ids], solved[ids] + 1e-12)
    pol[ids[0]] = g.first[ids[0]] + 1  # another policy is a new system
    assert g._evaluate(ids, v, pol)


@pytest.mark.parametrize("seed", range(40))
def test_batched_h_max_and_relevance_equal_the_per_state_fixpoints(seed):
    domain, user = random_domain(np.random.default_rng(seed))
    mdp = GroundMDP(ground(domain), user)
    states = enumerate_space(mdp, mdp.grounding.mask(domain.init), 2000).states * 3  # repeats hit the cache
    h = HMax(mdp)
    assert h.many(states) == [h(s) for s in states]
    batched, single = Relevance(mdp.grounding), Relevance(mdp.grounding)
    assert batched.reduce_many(states) == [single.reduce(s) for s in states]


class _DetourOrSure:
    """From 0: a cheap step into a long chain 1..n (h = 0 makes it look free) or a sure -5 to the goal -2."""

    penalty = 100.0

    def __init__(self, n):
        self.n = n

    def is_goal(self, s):
        return s == -2

    def expand(self, s):
        if s == 0:
            return [(SimpleNamespace(reward=-1.0), [(1.0, 1)]), (SimpleNamespace(reward=-5.0), [(1.0, -2)])]
        return [(SimpleNamespace(reward=-1.0), [(1.0, -2 if s == self.n else s + 1)])]


def test_an_unfinished_search_also_offers_the_best_policy_of_its_explored_graph():
    from tamp.symbolic.bellman import policy_values
    from tamp.symbolic.vi import StateLimit

    mdp = _DetourOrSure(30)
    g = SearchGraph(mdp, _Zero())
    with pytest.raises(StateLimit):
        g.solve(0, max_states=5)

    def value_of(rows):
        def step(s):
            if not g.settled(s):
                return None
            c, trans = g.greedy(s, rows)
            return None if c is None else (c.reward, trans)
        return policy_values(0, step, mdp.is_goal, mdp.penalty)[0]

    assert g.greedy(0)[0].reward == -1.0  # the search steers into the chain, which it has not finished
    assert value_of(None) < -mdp.penalty  # ... so that policy surely gets a few steps, then -penalty
    safe = g.safe_rows()
    assert g.greedy(0, safe)[0].reward == -5.0 and value_of(safe) == -5.0
