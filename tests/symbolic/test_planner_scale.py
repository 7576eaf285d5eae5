"""The planner at IPPC scale: relevance-reduced search on triangle-tireworld, budgets, plan output."""

import json
from pathlib import Path

import numpy as np
import pytest

from tamp.bench.planner_ippc import triangle_layout, triangle_tireworld
from tamp.cli import main
from tamp.sdk import Budget, PlanStatus
from tamp.symbolic.loader import load_symbolic
from tamp.symbolic.model import UserModel
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.relevance import Relevance
from tamp.symbolic.synthetic import random_domain
from tamp.yamlsource import load_text

IPPC = Path(__file__).parent / "ippc"
USER = UserModel("default", "medium", "informative")
# goal probability 1 everywhere; values from value iteration over the enumerated MDP (p04: 843,098 states)
VI_VALUES = {1: -6.25, 2: -11.859375, 3: -19.2177734375, 4: -27.05462646484375}


def _problem(k, tmp_path=None):
    path = IPPC / f"triangle_tireworld_p{k:02d}.yaml"
    if not path.exists():
        path = tmp_path / path.name
        path.write_text(triangle_tireworld(k))
    domain, problems = load_symbolic(load_text(path.read_text(), path), path)
    assert not problems
    return path, domain


def test_generator_writes_the_competition_layout_of_p04():
    n, roads, spares = triangle_layout(4)
    assert n == 9 and len(roads) == 80 and len(set(spares)) == 27
    assert ("l-1-8", "l-1-9") in roads and ("l-9-1", "l-8-2") in roads and "l-1-5" not in spares


@pytest.mark.parametrize("k", [1, 2, 3])
def test_shipped_problems_are_what_the_generator_writes(k):
    assert (IPPC / f"triangle_tireworld_p{k:02d}.yaml").read_text() == triangle_tireworld(k)


@pytest.mark.parametrize("k", [1, 2, 3])
def test_search_equals_value_iteration_on_triangle_tireworld(k):
    _, d = _problem(k)
    vi = SymbolicPlanner(d, USER, "vi").compute(d.init)
    search = SymbolicPlanner(d, USER, "search").compute(d.init)
    assert vi.stats.value == pytest.approx(VI_VALUES[k], abs=1e-9)
    assert search.stats.value == pytest.approx(vi.stats.value, abs=1e-9)
    assert search.stats.goal_probability == vi.stats.goal_probability == 1.0


def test_p04_is_solved_optimally_with_few_expansions(tmp_path):
    _, d = _problem(4, tmp_path)
    policy = SymbolicPlanner(d, USER, "search").compute(d.init, Budget(seconds=120))
    assert policy.stats.value == pytest.approx(VI_VALUES[4], abs=1e-9)
    assert policy.stats.states_expanded < 1000  # h_max over unreduced states: 66,257


def test_relevance_reduction_is_canonical_on_random_domains():
    for seed in range(40):
        d, user = random_domain(np.random.default_rng(seed))
        planner = SymbolicPlanner(d, user, "vi")
        ctx = planner._contexts[0]
        rel = Relevance(ctx.grounding)
        rng = np.random.default_rng(seed)
        for _ in range(50):
            s = int(rng.integers(0, 1 << len(ctx.grounding.atoms)))
            k = rel.reduce(s)
            assert k & ~s == 0 and rel.reduce(k) == k
            assert rel.relevant(k) == rel.relevant(s)


def test_exhausted_budgets_return_the_best_policy_with_bounds(tmp_path):
    _, d = _problem(4, tmp_path)
    for budget, status in ((Budget(60, max_states=30), PlanStatus.STATE_LIMIT),
                           (Budget(60, cpu_seconds=0.001), PlanStatus.TIMEOUT)):
        result = SymbolicPlanner(d, USER, "search").solve(d.init, budget)
        assert result.status is status and result.policy is not None
        st = result.stats
        assert -1000 <= st.value_lower <= VI_VALUES[4] + 1e-9 <= st.value_upper + 2e-9
        assert "best policy so far: value in [" in result.reason
    solved = SymbolicPlanner(d, USER, "search").solve(d.init, Budget(120))
    assert solved.status is PlanStatus.SOLVED and solved.stats.value_lower is None


def test_plan_json_writes_each_state_once_with_static_atoms_apart(capsys):
    assert main(["plan", str(IPPC / "triangle_tireworld_p03.yaml"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    states = [tuple(s) for s in out["states"]]
    assert len(states) == len(set(states)) >= len(out["policy"])
    assert "road(l-1-1, l-1-2)" in out["static"] and not any("road(" in a for s in states for a in s)
    assert any("not-flattire" in s for s in states) and not any("()" in a for s in states for a in s)
    ids = {row["state"] for row in out["policy"]} | {o["next"] for row in out["policy"] for o in row["outcomes"]}
    assert ids == set(range(len(states)))
    assert all(0.0 <= row["goal_probability"] <= 1.0 for row in out["policy"])


def test_plan_json_on_p04_and_validate_on_p10_stay_small_and_quick(tmp_path, capsys):
    """Issue 16's figures: `tamp plan --json` on triangle p04 under 10 MB (99 MB once; now some 60 KB)
    and `tamp validate` on p10 under 2 s (18 s once; in CPU seconds, which load does not inflate)."""
    import time

    for k in (4, 10):
        (tmp_path / f"p{k:02d}.yaml").write_text(triangle_tireworld(k))
    assert main(["plan", str(tmp_path / "p04.yaml"), "--json"]) == 0
    assert len(capsys.readouterr().out.encode()) < 10_000_000
    t0 = time.process_time()
    assert main(["validate", str(tmp_path / "p10.yaml")]) == 0
    assert time.process_time() - t0 < 2.0


def test_plan_summary_and_state_budget_on_the_command_line(tmp_path, capsys):
    path, _ = _problem(3)
    assert main(["plan", str(path), "--summary", "--method", "search"]) == 0
    out = capsys.readouterr().out
    assert "states in the policy" in out and "steps by action: move-car" in out
    assert main(["plan", str(path), "--max-states", "5", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "state limit" and "value in [" in out["reason"]
    assert out["stats"]["value_lower"] <= out["stats"]["value_upper"]
    assert main(["run", str(path), "--world", "symbolic", "--max-states", "5"]) == 1
    assert "best policy so far" in capsys.readouterr().out


@pytest.mark.parametrize("k", [1, 2, 3])
def test_lrtdp_equals_value_iteration_and_repeats_its_trials(k):
    _, d = _problem(k)
    runs = [SymbolicPlanner(d, USER, "lrtdp").compute(d.init) for _ in range(2)]
    assert runs[0].stats.value == pytest.approx(VI_VALUES[k], abs=1e-6)
    assert runs[0].stats.goal_probability == 1.0 and runs[0].stats.method == "lrtdp"
    assert runs[0].stats.states_expanded == runs[1].stats.states_expanded  # same seed, same trials


def test_lrtdp_on_the_other_ippc_problems_equals_ilao():
    from tamp.bench.planner_ippc import PPDDL, _imported

    for folder in ("exploding-blocksworld", "rectangle-tireworld"):
        d = _imported(PPDDL / folder / "domain.pddl", (PPDDL / folder / "p01.pddl").read_text(), "p01")
        user = UserModel("default", d.speed.levels[len(d.speed.levels) // 2], d.verbosity.levels[0])
        ilao = SymbolicPlanner(d, user, "search").compute(d.init)
        lrtdp = SymbolicPlanner(d, user, "lrtdp").compute(d.init)
        assert lrtdp.stats.value == pytest.approx(ilao.stats.value, abs=1e-6)
        assert lrtdp.stats.goal_probability == pytest.approx(ilao.stats.goal_probability, abs=1e-6)


def test_a_replan_on_the_same_graph_gets_a_state_budget_of_its_own(tmp_path):
    _, d = _problem(4, tmp_path)
    planner = SymbolicPlanner(d, USER, "search")
    first = planner.solve(d.init, Budget(60, max_states=30))
    second = planner.solve(d.init, Budget(60, max_states=30))
    assert first.status is second.status is PlanStatus.STATE_LIMIT
    assert second.stats.states_expanded > 0  # the graph grew again instead of stopping at once


def test_anytime_run_reaches_the_goal_with_a_small_state_budget(tmp_path, capsys):
    path = tmp_path / "p05.yaml"
    path.write_text(triangle_tireworld(5))
    for seed in range(3):
        code = main(["run", str(path), "--world", "symbolic", "--anytime", "--max-states", "20",
                     "--max-steps", "200", "--seed", str(seed)])
        out = capsys.readouterr().out
        assert code == 0 and "goal reached" in out, out[-400:]


def test_ff_heuristic_is_at_least_h_max_and_its_bounds_stay_admissible(tmp_path):
    from tamp.symbolic.heuristic import HFF, HMax

    _, d = _problem(4, tmp_path)
    planner = SymbolicPlanner(d, USER, "search")
    mdp = planner._contexts[0].mdp
    hmax, hff = HMax(mdp), HFF(mdp)
    start = planner._contexts[0].grounding.mask(d.init)
    assert hff.cost(start) >= hmax.cost(start) > 0
    for method in ("search", "lrtdp"):
        solved = SymbolicPlanner(d, USER, method).compute(d.init, Budget(120, heuristic="ff"))
        assert solved.stats.method == f"{method} (ff)" and solved.stats.goal_probability == 1.0
        assert solved.stats.value <= VI_VALUES[4] + 1e-9  # the value of the policy found, not above the optimum
        # an exhausted budget still reports an upper bound from the admissible h_max, not from h_FF
        result = SymbolicPlanner(d, USER, method).solve(d.init, Budget(60, max_states=20, heuristic="ff"))
        assert result.status is PlanStatus.STATE_LIMIT
        assert result.stats.value_lower <= VI_VALUES[4] + 1e-9 <= result.stats.value_upper + 2e-9


def test_heuristic_on_the_command_line(capsys):
    path = IPPC / "triangle_tireworld_p02.yaml"
    assert main(["plan", str(path), "--summary", "--method", "lrtdp", "--heuristic", "ff"]) == 0
    assert "method lrtdp (ff): solved" in capsys.readouterr().out
