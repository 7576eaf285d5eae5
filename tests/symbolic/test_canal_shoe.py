"""domains/canal_shoe against an independent transcription of Canal's RDDL model (canal_rddl.py):
tamp's policy is optimal under Canal's reward for every speed x information preference, the unknown
ones included, with informs as steps under the 16-step horizon; and for a prior over speeds."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.kinds import load_domain
from tamp.sdk import Budget
from tamp.symbolic.users import read_user
from tamp.yamlsource import load_text

import canal_rddl as rddl

DOMAIN = Path(__file__).parents[2] / "domains" / "canal_shoe" / "domain.yaml"
INFO = ("ip_unknown", "ip_wneeded", "ip_randomly", "ip_always", "ip_never")
# tamp action -> Canal's action name (tamp's approaches take the grasped shoe as a parameter)
NAMES = {"grasp_shoe": "graspShoe", "approach_top": "approachTop", "approach_left": "approachLeft",
         "approach_right": "approachRight", "approach_center": "approachCenter", "approach_bottom": "approachBottom",
         "insert_straight": "insertStraight", "insert_curved": "insertCurved", "insert_right": "insertRight",
         "insert_left": "insertLeft", "release_simple": "releaseSimple", "release_push": "releasePush",
         "inform": "inform", "finish": "goal"}


@pytest.fixture(scope="module")
def canal():
    return load_domain(DOMAIN)


def _user(canal, text: str):
    path = DOMAIN.parent / "users" / "test.yaml"
    return read_user(load_text(text, path), path, canal.model)


def _canal_state(state) -> frozenset:
    return frozenset((a.predicate, *a.terms) for a in state if a.predicate != "correct_shoe")


def _canal_action(step, force: str = "tl_unknown"):
    name = NAMES[step.action]
    args = tuple(step.args[:1]) if step.action.startswith("approach") else tuple(step.args)
    return (name, args, step.speed, force) if step.motion else (name, args, None, None)


def _check_optimal(canal, user, optimum: rddl.Optimum) -> list[str]:
    """Walk tamp's policy from the initial state; every step must be optimal in Canal's model."""
    policy = canal.planner(user).solve(canal.model.init, Budget()).policy
    best = optimum.value(0, rddl.INIT)
    assert policy.stats.value == pytest.approx(best, abs=1e-9)
    state, t, taken, total = canal.model.init, 0, [], 0.0
    while (step := policy.decide(state)) is not None:
        s = _canal_state(state)
        a = _canal_action(step)
        assert rddl.applicable(s, a), (t, step)
        assert optimum.q(t, s, a) == pytest.approx(optimum.value(t, s), abs=1e-9), (t, step.label())
        total += optimum.expected_reward(s, a)
        (exp,) = policy.expected(state, step)  # Canal's model is deterministic
        policy.observe(step, None, exp.state)
        state, t = exp.state, t + 1
        taken.append(step.action)
    assert t <= rddl.HORIZON and total == pytest.approx(best, abs=1e-9)
    assert canal.is_goal(state)
    return taken


@pytest.mark.parametrize("speed", rddl.THREE)
@pytest.mark.parametrize("info", INFO)
def test_policy_is_optimal_under_canals_reward(canal, speed: str, info: str):
    user = _user(canal, f"speed: {speed}\ninformation: {info}\n")
    taken = _check_optimal(canal, user, rddl.Optimum([({"p_speed": speed, "p_information_providing": info}, 1.0)]))
    if info == "ip_always":  # +15 each: one before every motion but the one that leaves room for the goal step
        assert taken.count("inform") == 7
    elif info != "ip_randomly":  # 0 for ip_randomly: informing or not ties
        assert taken.count("inform") == 0


def test_canals_shipped_instance_gets_64(canal):
    user = canal.load_user(DOMAIN.parent / "users" / "canal_instance.yaml")
    assert canal.planner(user).solve(canal.model.init).policy.stats.value == pytest.approx(64.0)


def test_prior_over_speeds_is_optimal_for_the_mixture(canal):
    user = _user(canal, "speed: {prior: {low: 0.5, med: 0.3, high: 0.2}}\ninformation: ip_always\n")
    mixture = [({"p_speed": lv, "p_information_providing": "ip_always"}, w) for lv, w in (("low", .5), ("med", .3), ("high", .2))]
    _check_optimal(canal, user, rddl.Optimum(mixture))


def test_force_and_motor_rules_never_fire_when_unknown():
    """Leaving force out of the YAML loses nothing: with p_force unknown every force gives the same reward."""
    prefs = {**rddl.DEFAULT_PREFS, "p_speed": "low"}
    s = rddl.INIT
    for name, args, sp, _ in rddl.actions():
        if sp is not None:
            rewards = {rddl.reward(s, (name, args, sp, fo), prefs) for fo in rddl.THREE}
            assert len(rewards) == 1, name


def test_a_replan_plans_only_the_steps_left(canal):
    """What the executive does after a surprise: solve again with Budget.steps_taken."""
    user = canal.load_user(DOMAIN.parent / "users" / "default.yaml")
    optimum = rddl.Optimum([({"p_speed": "med", "p_information_providing": "ip_always"}, 1.0)])
    policy = canal.planner(user).solve(canal.model.init).policy
    state = canal.model.init
    for _ in range(5):
        step = policy.decide(state)
        (exp,) = policy.expected(state, step)
        policy.observe(step, None, exp.state)
        state = exp.state
    again = canal.planner(user).solve(state, Budget(steps_taken=5)).policy
    assert again.stats.value == pytest.approx(optimum.value(5, _canal_state(state)), abs=1e-9)
    assert again.decide(state) == policy.decide(state)
