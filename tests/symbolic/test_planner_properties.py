"""Property tests on random small domains: heuristic search equals value iteration, and the policy's
stated goal probability and expected steps match Monte-Carlo rollouts of the model."""

import numpy as np
import pytest

from tamp.sdk import Budget
from tamp.symbolic.model import Not, SymbolicDomain
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.synthetic import random_domain


def _conditions(cond):
    yield cond
    for part in getattr(cond, "parts", ()):
        yield from _conditions(part)
    if isinstance(cond, Not):
        yield from _conditions(cond.part)


def _walk(policy, start):
    """The full states ``policy`` reaches from ``start`` (its own tables may hold reduced states)."""
    seen, todo = {start}, [start]
    while todo:
        state = todo.pop()
        step = policy.decide(state)
        for e in policy.expected(state, step) if step else ():
            if e.state not in seen:
                seen.add(e.state)
                todo.append(e.state)
    return seen


def _compare(seeds):
    worst = 0.0
    for seed in seeds:
        d, user = random_domain(np.random.default_rng(seed))
        vi = SymbolicPlanner(d, user, "vi").compute(d.init)
        search = SymbolicPlanner(d, user, "search").compute(d.init, Budget(seconds=20.0))
        err = abs(vi.stats.value - search.stats.value)
        assert err < 1e-6, f"seed {seed}: vi {vi.stats} vs search {search.stats}"
        assert search.stats.goal_probability == pytest.approx(vi.stats.goal_probability, abs=1e-6)
        for state in _walk(search, d.init):  # exact on every state the search policy reaches, not only the start
            assert abs(search.value(state) - vi.value(state)) < 1e-6, f"seed {seed}"
        worst = max(worst, err)
    return worst


def test_search_value_equals_value_iteration_on_200_random_domains():
    assert _compare(range(200)) < 1e-6


@pytest.mark.slow
def test_search_value_equals_value_iteration_on_2000_random_domains():
    assert _compare(range(200, 2200)) < 1e-6


def test_random_domains_cover_the_language_features():
    kinds, modes, dead, partial, multi = set(), set(), 0, 0, 0
    for seed in range(200):
        d, user = random_domain(np.random.default_rng(seed))
        for act in d.actions:
            kinds |= {type(c).__name__ for c in _conditions(act.pre)}
            modes |= {o.prob.mode for o in act.outcomes}
            multi += len(act.outcomes) > 1
        gp = SymbolicPlanner(d, user).compute(d.init).stats.goal_probability
        dead += gp < 1e-9
        partial += 1e-6 < gp < 1 - 1e-6
    assert {"Or", "Not", "Eq", "Lit", "And"} <= kinds
    assert {"const", "speed", "relative", "verbosity", "rest"} <= modes
    assert dead > 0 and partial > 0 and multi > 0


def _rollouts(pol, d: SymbolicDomain, rng, n):
    reached, steps = 0, []
    for _ in range(n):
        state, k = d.init, 0
        while k < 500:
            if pol.grounding.is_goal(pol.grounding.mask(state)):
                reached += 1
                break
            step = pol.decide(state)
            if step is None:
                break
            outs = pol.expected(state, step)
            i = rng.choice(len(outs), p=np.array([e.probability for e in outs]) / sum(e.probability for e in outs))
            state, k = outs[i].state, k + 1
        steps.append(k)
    return reached / n, float(np.mean(steps))


def test_stated_goal_probability_and_steps_match_monte_carlo():
    rng = np.random.default_rng(7)
    checked = 0
    for seed in range(400):
        d, user = random_domain(np.random.default_rng(seed))
        pol = SymbolicPlanner(d, user).compute(d.init)
        if not 0.05 < pol.stats.goal_probability < 0.95:
            continue
        n = 3000
        p_hat, steps_hat = _rollouts(pol, d, rng, n)
        sigma = np.sqrt(pol.stats.goal_probability * (1 - pol.stats.goal_probability) / n)
        assert abs(p_hat - pol.stats.goal_probability) < 4.5 * sigma + 1e-3, f"seed {seed}"
        assert steps_hat == pytest.approx(pol.stats.expected_steps, rel=0.1, abs=0.1), f"seed {seed}"
        checked += 1
        if checked == 4:
            break
    assert checked == 4


def test_heuristic_is_an_upper_bound_on_the_optimal_value_in_every_reachable_state():
    from tamp.symbolic.grounding import ground
    from tamp.symbolic.heuristic import HMax
    from tamp.symbolic.mdp import GroundMDP
    from tamp.symbolic.vi import enumerate_space, value_iteration

    checked = 0
    for seed in range(100):
        d, user = random_domain(np.random.default_rng(seed))
        g = ground(d)
        mdp = GroundMDP(g, user)
        space = enumerate_space(mdp, g.mask(d.init))
        values, _ = value_iteration(space, mdp.penalty)
        h = HMax(mdp)
        for s, v in zip(space.states, values):
            assert h(s) >= v - 1e-9, f"seed {seed}: h {h(s)} below V* {v}"
            checked += 1
    assert checked > 1000
