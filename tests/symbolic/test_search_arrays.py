"""The array-backed search graph: its vectorised tie rule equals the scalar one, and ILAO* and LRTDP on
it give value iteration's values (to 1e-9) at every state both policies cover, on the shipped IPPC problems."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tamp.sdk import Budget
from tamp.symbolic.bellman import TIE, choose, choose_rows
from tamp.symbolic.grounding import ground
from tamp.symbolic.heuristic import HMax
from tamp.symbolic.mdp import GroundMDP
from tamp.symbolic.relevance import Relevance
from tamp.symbolic.synthetic import random_domain
from tamp.symbolic.vi import enumerate_space
from tamp.symbolic.loader import load_symbolic
from tamp.symbolic.model import UserModel
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.ppddl.command import import_files as import_ppddl
from tamp.yamlsource import load_file

IPPC = Path(__file__).parent / "ppddl" / "ippc"
PROBLEMS = sorted(IPPC.glob("*/p*.pddl"))
SLOW = {"exploding-blocksworld-p01", "triangle-tireworld-p03", "zenotravel-p01"}  # VI takes seconds
USER = UserModel("default", "medium", "informative")


def _id(problem: Path) -> str:
    return f"{problem.parent.name}-{problem.stem}"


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


@pytest.mark.parametrize("problem", [pytest.param(p, marks=pytest.mark.slow) if _id(p) in SLOW else p
                                     for p in PROBLEMS], ids=[_id(p) for p in PROBLEMS])
def test_search_values_equal_value_iteration_to_1e_9(problem: Path, tmp_path: Path):
    out = tmp_path / "domain.yaml"
    import_ppddl(problem.parent / "domain.pddl", problem, out)
    domain = load_symbolic(load_file(out, "domain file"), out)[0]
    budget = Budget(seconds=600, cpu_seconds=60)  # CPU, not the default wall budget: the machine may be loaded
    exact = SymbolicPlanner(domain, USER, method="vi").compute(domain.init, budget)
    for method in ("search", "lrtdp"):
        policy = SymbolicPlanner(domain, USER, method=method).compute(domain.init, budget)
        shared = [s for s in exact.states() if policy.covers(s)]
        assert domain.init in shared
        for s in shared:
            assert policy.value(s) == pytest.approx(exact.value(s), abs=1e-9), (method, sorted(map(str, s)))
        assert policy.stats.goal_probability == pytest.approx(exact.stats.goal_probability, abs=1e-9)
