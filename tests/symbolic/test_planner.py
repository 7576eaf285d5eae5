"""SymbolicPlanner / SymbolicPolicy: preferences (eq. 1), tie-breaking, dead ends, method choice, replanning."""

import json
from pathlib import Path

import pytest

from tamp.sdk import Budget, Planner, PlanStatus, Policy, Step, Tabulated
from tamp.symbolic.model import (Action, Atom, Lit, Not, Outcome, PrimitiveBinding, Prob, SpeedPreference,
                                 SymbolicDomain, UserModel, VerbosityPreference)
from tamp.symbolic.planner import AUTO_VI_MAX_STATES, PlanningBudgetExceeded, SymbolicPlanner, auto_method
from tamp.symbolic.synthetic import fetch_grid

DONE, BROKEN, READY = Atom("done"), Atom("broken"), Atom("ready")


def one_step_domain(outcomes, speed_penalty=3.0, verbosity_penalty=2.0, extra=(), motion=True, penalty=1000.0):
    """'work' makes done true (with the given outcomes); optional extra actions."""
    work = Action("work", (), Not(Lit(BROKEN)), tuple(outcomes), reward=-1.0,
                  primitive=PrimitiveBinding("work") if motion else None, inform="I will work now.")
    return SymbolicDomain(
        name="one", source=Path("<test>"), types=(), objects=(),
        predicates=(("done", ()), ("broken", ()), ("ready", ())),
        actions=(work, *extra), init=frozenset(), goal=Lit(DONE),
        speed=SpeedPreference(("slow", "medium", "quick"), speed_penalty),
        verbosity=VerbosityPreference(("informative", "quiet"), verbosity_penalty),
        dead_end_penalty=penalty)


SUCCESS = Outcome("ok", Prob("const", 1.0), add=(DONE,))


@pytest.mark.parametrize("method", ["vi", "search"])
@pytest.mark.parametrize("speed,verbosity", [("quick", "quiet"), ("slow", "informative"), ("medium", "quiet")])
def test_user_gets_their_preferred_speed_and_verbosity_when_probabilities_are_equal(method, speed, verbosity):
    d = one_step_domain([SUCCESS])
    pol = SymbolicPlanner(d, UserModel("u", speed, verbosity), method).compute(d.init)
    step = pol.decide(d.init)
    assert (step.speed, step.verbosity) == (speed, verbosity)
    assert pol.stats.value == pytest.approx(-1.0)


def test_an_informative_step_says_the_inform_text_and_a_quiet_one_says_nothing():
    d = one_step_domain([SUCCESS])
    loud = SymbolicPlanner(d, UserModel("u", "medium", "informative")).compute(d.init).decide(d.init)
    quiet = SymbolicPlanner(d, UserModel("u", "medium", "quiet")).compute(d.init).decide(d.init)
    assert loud.utterance == "I will work now." and quiet.utterance is None


def test_interaction_action_utterance_is_its_speech_template_filled_with_arguments():
    ask = Action("ask", (("who", "person"),), Not(Lit(READY)),
                 (Outcome("yes", Prob("const", 1.0), add=(READY,)),), reward=-1.0,
                 speech="Could you help me, {who}?")
    work = Action("work", (), Lit(READY), (SUCCESS,), reward=-1.0)
    d = SymbolicDomain(name="ask", source=Path("<test>"), types=("person",), objects=(("ann", "person"),),
                       predicates=(("done", ()), ("ready", ())), actions=(ask, work), init=frozenset(),
                       goal=Lit(DONE))
    step = SymbolicPlanner(d, UserModel("u", "medium", "quiet")).compute(d.init).decide(d.init)
    assert step == Step("ask", ("ann",), None, None, "Could you help me, ann?")


def speed_risky_domain(speed_penalty):
    # quick is much riskier than the user likes: a relative probability of breaking things
    return one_step_domain([
        Outcome("ok", Prob("rest"), add=(DONE,)),
        Outcome("broke", Prob("relative", table=(("slower", 0.0), ("match", 0.0), ("quicker", 0.0))),
                add=(BROKEN,)),
        Outcome("slow_fail", Prob("speed", table=(("slow", 0.5), ("medium", 0.2), ("quick", 0.0))),
                why="too slow, the person gave up waiting")], speed_penalty=speed_penalty)


def test_speed_penalty_changes_the_chosen_speed():
    user = UserModel("u", "slow", "quiet")
    # slow fails half the time (no effect, retry): expected cost 2 * 1 = 2 at slow, 1 + P at quick
    cheap = SymbolicPlanner(speed_risky_domain(0.5), user).compute(frozenset())
    dear = SymbolicPlanner(speed_risky_domain(3.0), user).compute(frozenset())
    assert cheap.decide(frozenset()).speed == "quick" and cheap.stats.value == pytest.approx(-1.5)
    assert dear.decide(frozenset()).speed == "slow" and dear.stats.value == pytest.approx(-2.0)


def test_relative_probabilities_depend_on_the_users_preferred_speed():
    d = one_step_domain([
        Outcome("ok", Prob("rest"), add=(DONE,)),
        Outcome("broke", Prob("relative", table=(("slower", 0.0), ("match", 0.0), ("quicker", 0.5))),
                add=(BROKEN,), why="scared by a quicker motion")], speed_penalty=0.0)
    user = UserModel("u", "medium", "quiet")
    pol = SymbolicPlanner(d, user).compute(d.init)
    step = pol.decide(d.init)
    assert step.speed in ("slow", "medium")
    quick = pol.expected(d.init, Step("work", (), "quick", "quiet"))
    assert {e.why: e.probability for e in quick} == {"scared by a quicker motion": 0.5, "ok": 0.5}


def test_ties_are_broken_by_file_order_then_speed_then_verbosity():
    twin = Action("twin", (), Not(Lit(BROKEN)), (SUCCESS,), reward=-1.0, primitive=PrimitiveBinding("twin"))
    d = one_step_domain([SUCCESS], speed_penalty=0.0, verbosity_penalty=0.0, extra=(twin,))
    for method in ("vi", "search"):
        step = SymbolicPlanner(d, UserModel("u", "quick", "quiet"), method).compute(d.init).decide(d.init)
        assert (step.action, step.speed, step.verbosity) == ("work", "slow", "informative")


def test_the_same_problem_gives_the_same_policy_table_every_time():
    d, user = fetch_grid(3, 2)
    tables = [json.dumps([r.to_json() for r in SymbolicPlanner(d, user, m).compute(d.init).table()], sort_keys=True)
              for m in ("vi", "vi", "search", "search")]
    assert tables[0] == tables[1] and tables[2] == tables[3]
    # both methods find the same decisions on the states the policy reaches
    vi = {json.dumps(r["state"]): r["step"] for r in json.loads(tables[0])}
    search = {json.dumps(r["state"]): r["step"] for r in json.loads(tables[2])}
    assert vi == search


def test_dead_end_risk_is_reported_as_goal_probability_below_one():
    d = one_step_domain([Outcome("ok", Prob("const", 0.8), add=(DONE,)),
                         Outcome("broke", Prob("rest"), add=(BROKEN,), why="it broke")], motion=False)
    for method in ("vi", "search"):
        pol = SymbolicPlanner(d, UserModel("u", "medium", "quiet"), method).compute(d.init)
        assert pol.stats.goal_probability == pytest.approx(0.8)
        assert pol.stats.value == pytest.approx(-1.0 - 0.2 * 1000.0)
        assert pol.stats.expected_steps == pytest.approx(1.0)
        assert pol.decide(frozenset({BROKEN})) is None


@pytest.mark.parametrize("method", ["vi", "search", "auto"])
def test_dead_end_only_domain_gives_a_policy_that_never_acts(method):
    d = one_step_domain([SUCCESS])
    d = SymbolicDomain(**{**d.__dict__, "init": frozenset({BROKEN})})
    pol = SymbolicPlanner(d, UserModel("u", "medium", "quiet"), method).compute(d.init)
    assert pol.decide(d.init) is None
    assert pol.stats.goal_probability == 0.0 and pol.stats.value == -1000.0
    assert pol.covers(d.init)


def test_giving_up_beats_a_plan_that_costs_more_than_the_penalty():
    d = one_step_domain([Outcome("ok", Prob("const", 0.01), add=(DONE,))], penalty=50.0, motion=False)
    pol = SymbolicPlanner(d, UserModel("u", "medium", "quiet")).compute(d.init)
    assert pol.decide(d.init) is None and pol.stats.value == -50.0  # expected cost 100 > 50


def test_goal_state_needs_no_step():
    d = one_step_domain([SUCCESS])
    pol = SymbolicPlanner(d, UserModel("u", "medium", "quiet")).compute(frozenset({DONE}))
    assert pol.decide(frozenset({DONE})) is None and pol.stats.goal_probability == 1.0 and pol.stats.value == 0.0


def test_auto_rule_uses_vi_for_small_and_search_for_large_spaces():
    assert auto_method(10) == "vi" and auto_method(AUTO_VI_MAX_STATES) == "vi"
    assert auto_method(AUTO_VI_MAX_STATES + 1) == "search" and auto_method(None) == "search"
    small, user = fetch_grid(3, 2)  # a few hundred states
    large, _ = fetch_grid(4, 3)  # 13,568 states
    assert SymbolicPlanner(small, user).compute(small.init).stats.method == "vi"
    planner = SymbolicPlanner(large, user)
    big = planner.compute(large.init)
    assert big.stats.method == "search"
    nxt = big.expected(large.init, big.decide(large.init))[0].state
    replan = planner.compute(nxt)  # no second enumeration attempt, and the search graph is reused
    assert replan.stats.method == "search" and replan.stats.states_expanded == 0
    assert big.stats.value == pytest.approx(SymbolicPlanner(large, user, "vi").compute(large.init).stats.value, abs=1e-6)


def test_unknown_method_is_rejected():
    d = one_step_domain([SUCCESS])
    with pytest.raises(ValueError, match="unknown method"):
        SymbolicPlanner(d, UserModel("u", "medium", "quiet"), method="astar")


@pytest.mark.parametrize("method", ["vi", "search"])
def test_replanning_from_a_new_state_reuses_the_grounding_and_matches_a_fresh_solve(method):
    d, user = fetch_grid(3, 2)
    planner = SymbolicPlanner(d, user, method)
    pol = planner.compute(d.init)
    row = pol.table()[3]
    state = frozenset(a for a in pol.expected(d.init, pol.decide(d.init))[0].state)
    again = planner.compute(state)
    assert len(planner._contexts) == 1
    fresh = SymbolicPlanner(d, user, method).compute(state)
    assert again.stats.value == pytest.approx(fresh.stats.value, abs=1e-6)
    assert again.decide(state) == fresh.decide(state)
    assert again.stats.states_expanded <= fresh.stats.states_expanded  # earlier work is reused
    assert row.step is not None


def test_a_state_with_other_static_atoms_is_grounded_again():
    d, user = fetch_grid(3, 1)
    planner = SymbolicPlanner(d, user)
    blocked = frozenset(a for a in d.init if a != Atom("adj", ("c0_0", "c1_0")))
    pol = planner.compute(blocked)
    assert len(planner._contexts) == 2
    assert pol.decide(blocked).args == ("c0_0", "c0_1")  # the only door left out of the corner


def test_expected_outcomes_merge_identical_successors_and_sum_to_one():
    d = one_step_domain([Outcome("ok", Prob("const", 0.5), add=(DONE,)),
                         Outcome("nothing", Prob("const", 0.2), why="nothing happened"),
                         Outcome("also_nothing", Prob("rest"), why="still nothing")], motion=False)
    pol = SymbolicPlanner(d, UserModel("u", "medium", "quiet")).compute(d.init)
    exp = pol.expected(d.init, pol.decide(d.init))
    assert sorted(e.probability for e in exp) == pytest.approx([0.5, 0.5])
    assert any(e.why == "nothing happened | still nothing" for e in exp)
    assert pol.expected(d.init, Step("fly")) == []


def test_policy_satisfies_the_contracts_and_its_table_is_json():
    d, user = fetch_grid(3, 1)
    planner = SymbolicPlanner(d, user)
    assert isinstance(planner, Planner) and planner.solve(d.init).status is PlanStatus.SOLVED
    pol = planner.compute(d.init)
    assert isinstance(pol, Policy) and isinstance(pol, Tabulated)
    table = pol.table()
    for r, state in zip(table, pol.states()):  # rows and states line up and feed back into decide
        assert r.state == tuple(sorted(map(str, state)))
        assert pol.decide(state) == r.step
    rows = json.loads(json.dumps([r.to_json() for r in table]))
    assert rows[0]["state"] == sorted(map(str, d.init)) and rows[0]["step"]["action"] == "move"
    assert any(r["goal"] for r in rows)
    assert all(abs(sum(o["p"] for o in r["outcomes"]) - 1) < 1e-9 for r in rows if r["step"])


def test_search_policy_covers_only_states_where_its_values_are_exact():
    d, user = fetch_grid(4, 2)
    pol = SymbolicPlanner(d, user, "search").compute(d.init)
    far = frozenset(a for a in d.init if a.predicate != "robot_at") | {Atom("robot_at", ("c3_0",))}
    assert pol.covers(d.init) and not pol.covers(far) and pol.decide(far) is None
    assert SymbolicPlanner(d, user, "vi").compute(d.init).covers(far)


def test_running_out_of_budget_raises():
    d, user = fetch_grid(4, 3)
    with pytest.raises(PlanningBudgetExceeded):
        SymbolicPlanner(d, user, "vi").compute(d.init, Budget(seconds=10.0, max_states=1000))


@pytest.mark.parametrize("method", ["vi", "search", "auto"])
def test_a_budget_overrun_is_a_plan_status_for_every_method(method):
    d, user = fetch_grid(6, 3)
    states = SymbolicPlanner(d, user, method).solve(d.init, Budget(seconds=10.0, max_states=50))
    assert states.status is PlanStatus.STATE_LIMIT and "50 states" in states.reason
    # heuristic search (auto's choice here) returns its best policy so far with bounds; VI has none
    if method == "vi":
        assert states.policy is None
    else:
        assert states.policy is not None and states.stats.value_lower <= states.stats.value_upper
    timeout = SymbolicPlanner(d, user, method).solve(d.init, Budget(seconds=0.0, max_states=10**9))
    assert timeout.status is PlanStatus.TIMEOUT and "time budget" in timeout.reason


def test_heuristic_search_honours_max_states():
    d, user = fetch_grid(6, 3)
    full = SymbolicPlanner(d, user, "search").compute(d.init)
    with pytest.raises(PlanningBudgetExceeded) as exc:
        SymbolicPlanner(d, user, "search").compute(d.init, Budget(seconds=60.0, max_states=full.stats.states_expanded // 2))
    assert exc.value.status is PlanStatus.STATE_LIMIT
