"""The array-backed search graph: its vectorised tie rule equals the scalar one, and the batched relaxed
fixpoints equal the per-state ones (ILAO* and LRTDP against value iteration to 1e-9 on the shipped IPPC
problems: tests/symbolic/ppddl/test_ppddl.py)."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.symbolic.bellman import TIE, choose, choose_rows
from tamp.symbolic.grounding import ground
from tamp.symbolic.heuristic import HMax
from tamp.symbolic.mdp import GroundMDP
from tamp.symbolic.relevance import Relevance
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
    for k, (lo, n) in enumerate(zip(starts, counts)):
        v, i = choose(list(q[lo:lo + n]), penalty)
        assert values[k] == v
        assert rows[k] == (-1 if i is None else lo + i)


@pytest.mark.parametrize("seed", range(40))
def test_batched_h_max_and_relevance_equal_the_per_state_fixpoints(seed):
    domain, user = random_domain(np.random.default_rng(seed))
    mdp = GroundMDP(ground(domain), user)
    states = enumerate_space(mdp, mdp.grounding.mask(domain.init), 2000).states * 3  # repeats hit the cache
    h = HMax(mdp)
    assert h.many(states) == [h(s) for s in states]
    batched, single = Relevance(mdp.grounding), Relevance(mdp.grounding)
    assert batched.reduce_many(states) == [single.reduce(s) for s in states]
