"""The domain language for people: reward rules, per-action penalties, goal_reward, horizon:,
further preference axes, users with priors, Bayesian adaptation and the tie warning."""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from pathlib import Path

import pytest

from tamp.errors import InputError
from tamp.kinds import load_domain
from tamp.sdk import Expected, Step, StepResult, StepStatus
from tamp.symbolic.belief import BayesAdapter, posterior
from tamp.symbolic.effects import outcome_distribution
from tamp.symbolic.horizon import HorizonPlanner
from tamp.symbolic.loader import load_symbolic
from tamp.symbolic.model import Atom
from tamp.symbolic.rewards import type_reward
from tamp.symbolic.ties import tie_groups
from tamp.symbolic.users import read_user
from tamp.yamlsource import load_text

ROOT = Path(__file__).parents[2]
SHOE = ROOT / "domains" / "shoe_fitting" / "domain.yaml"
CANAL = ROOT / "domains" / "canal_shoe" / "domain.yaml"

MINI = """domain: mini
types: [shoe]
objects: {shoe: [shoe]}
predicates: {grasped: [shoe]}
preferences:
  speed: {levels: [slow, quick], penalty: 3}
  force: {levels: [soft, firm]}
actions:
  grasp:
    params: {s: shoe}
    primitive: grasp
    pre: [not grasped(s)]
    outcomes:
      - {name: ok, p: {slow: 0.9, quick: 0.6}, add: [grasped(s)]}
      - {name: missed, p: rest}
REWARD
goal: [grasped(shoe)]
"""


def _mini(reward: str, extra: str = ""):
    text = MINI.replace("REWARD", reward) + extra
    path = Path("/virtual/mini.yaml")
    return load_symbolic(load_text(text, path), path)[0]


def _user(domain, text: str):
    path = Path("/virtual/users/u.yaml")
    return read_user(load_text(text, path), path, domain)


def _error(reward: str, extra: str = "") -> str:
    with pytest.raises(InputError) as info:
        _mini(reward, extra)
    return str(info.value)


def test_the_first_reward_rule_that_holds_gives_the_reward_and_penalties_are_per_action():
    d = _mini("""    reward:
      - {if: {speed: slow, user.force: soft}, r: -1}
      - {if: {speed: mismatch}, r: -5}
      - r: -2
    penalty: {speed: 0.5}""")
    act = d.action("grasp")
    soft_slow = _user(d, "speed: slow\nverbosity: quiet\nforce: soft\n")
    firm_slow = _user(d, "speed: slow\nverbosity: quiet\nforce: firm\n")
    assert type_reward(d, soft_slow, act, "slow", "quiet") == -1
    assert type_reward(d, firm_slow, act, "slow", "quiet") == -2
    assert type_reward(d, firm_slow, act, "quick", "quiet") == -5 - 0.5  # the rule, then this action's speed weight
    assert type_reward(d, firm_slow, act, "slow", "informative") == -2 - 2  # the domain's verbosity penalty


@pytest.mark.parametrize("reward, expected", [
    ("    reward: 5", "must be negative"),
    ("    reward:\n      - {if: {speed: match}, r: 3}\n      - r: -1", "positive rewards need a finite horizon"),
    ("    reward:\n      - {if: {sped: match}, r: -3}\n      - r: -1", "names no preference axis (did you mean 'speed'?)"),
    ("    reward:\n      - {if: {user.force: sof}, r: -3}\n      - r: -1", "is not a force level (did you mean 'soft'?)"),
    ("    reward:\n      - {if: {force: soft}, r: -3}\n      - r: -1", "the robot does not choose a force level"),
    ("    reward:\n      - {if: {speed: match}, r: -3}", "has an if:, so some steps would have no reward"),
    ("    reward:\n      - {if: {speed: match}}\n      - r: -1", "has no r:"),
    ("    penalty: {sped: 1}", "a penalty weighs the chosen speed or verbosity"),
])
def test_bad_rewards_are_reported_with_the_fix(reward: str, expected: str):
    assert expected in _error(reward)


def test_positive_rewards_and_goal_reward_are_fine_with_a_horizon():
    d = _mini("    reward:\n      - {if: {speed: match}, r: 3}\n      - r: -1", "horizon: 3\ngoal_reward: 10\n")
    assert d.horizon == 3 and d.goal_reward == 10


def test_a_prior_is_a_belief_the_mdp_mixes():
    d = _mini("    reward: -1")
    user = _user(d, "speed: {prior: {slow: 0.25, quick: 0.75}}\nverbosity: quiet\nforce: unknown\n")
    assert user.speed == "quick" and user.belief_axes == ("speed", "force")
    assert dict(user.belief)[("slow", "soft")] == pytest.approx(0.125)
    assert user.marginal("speed") == pytest.approx({"slow": 0.25, "quick": 0.75})
    known = user.stated(speed="slow")
    assert known.speed == "slow" and known.belief_axes == ("force",)
    bad = "speed: {prior: {slow: 0.5, quick: 0.6}}\nverbosity: quiet\n"
    with pytest.raises(InputError, match="sums to 1.1, not 1"):
        _user(d, bad)


def _expectimax(domain, user):
    """Independent finite-horizon optimum from the model (outcome distributions and eq. (1) rewards)."""
    model = domain.model

    def ground(state):
        from tamp.symbolic.conditions import holds
        from itertools import product
        for act in model.actions:
            pools = [model.objects_of(t) for _, t in act.params]
            for args in product(*pools):
                binding = {p: a for (p, _), a in zip(act.params, args)}
                if holds(act.pre, state, binding, model.objects_of):
                    yield act, args

    @lru_cache(maxsize=None)
    def value(left: int, state: frozenset) -> float:
        if left == 0 or domain.is_goal(state):
            return 0.0
        best = None
        for act, args in ground(state):
            styles = [(s, v) for s in model.speed.levels for v in model.verbosity.levels] if act.is_motion else [(None, None)]
            for s, v in styles:
                q = 0.0
                for person, w in user.types():
                    r = type_reward(model, person, act, s, v)
                    for o in outcome_distribution(model, act, args, s, v, person, use_responses=False):
                        nxt = o.apply(state)
                        q += w * o.probability * (r + value(left - 1, nxt) + (model.goal_reward if domain.is_goal(nxt) else 0))
                best = q if best is None else max(best, q)
        return 0.0 if best is None else best

    return value


@pytest.mark.parametrize("user_text", ["speed: slow\nverbosity: informative\n",
                                       "speed: {prior: {slow: 0.3, medium: 0.5, quick: 0.2}}\nverbosity: quiet\n"])
@pytest.mark.parametrize("horizon", [3, 6])
def test_horizon_planning_equals_an_independent_expectimax(tmp_path, user_text: str, horizon: int):
    text = SHOE.read_text().replace("limits: {", f"horizon: {horizon}\ngoal_reward: 5\nlimits: {{")
    path = tmp_path / "domain.yaml"
    path.write_text(text.replace("scene: scene.yaml", ""))
    domain = load_domain(path)
    user = _user(domain.model, user_text)
    policy = HorizonPlanner(domain.model, user).compute(domain.model.init)
    assert policy.stats.value == pytest.approx(_expectimax(domain, user)(horizon, domain.model.init), abs=1e-9)


def test_bayes_moves_the_belief_toward_the_speed_a_scare_points_to():
    domain = load_domain(SHOE)
    user = _user(domain.model, "speed: {prior: {slow: 0.2, medium: 0.6, quick: 0.2}}\nverbosity: informative\n")
    state = frozenset({Atom("reachable", ("right_foot",)), Atom("still", ("right_foot",)), Atom("grasped", ("shoe",))})
    after = state - {Atom("reachable", ("right_foot",))}
    step = Step("approach_foot", ("shoe", "right_foot"), "medium", "informative", motion=True)
    expected = [Expected(0.064, "pulled back", after, "pulled_back")]
    adapter = BayesAdapter(domain.model, user)
    new, reason = adapter.update(state, step, expected, after, StepResult(StepStatus.SUCCEEDED, events=("person: retract_foot",)))
    # pulled_back at medium: 0.20 for a slow person (medium is quicker), 0.03 for the others
    z = 0.2 * 0.2 + 0.6 * 0.03 + 0.2 * 0.03
    assert new.marginal("speed") == pytest.approx({"slow": 0.04 / z, "medium": 0.018 / z, "quick": 0.006 / z})
    assert new.speed == "slow" and "medium -> slow" in reason
    assert posterior(user, [0.0, 0.0, 0.0]) is None


def test_a_stated_preference_collapses_the_belief():
    domain = load_domain(SHOE)
    user = _user(domain.model, "speed: unknown\nverbosity: informative\n")
    adapter = BayesAdapter(domain.model, user)
    step = Step("ask_foot_back", ("right_foot",))
    new, reason = adapter.update(domain.model.init, step, [], domain.model.init,
                                 StepResult(StepStatus.SUCCEEDED, events=("person says: speed=quick",)))
    assert new.speed == "quick" and not new.belief and "asked for speed quick" in reason


def test_the_default_adaptation_is_bayes_for_priors_and_the_heuristic_for_stated_levels():
    domain = load_domain(SHOE)
    stated = domain.load_user(SHOE.parent / "users" / "default.yaml")
    unsure = replace(_user(domain.model, "speed: unknown\nverbosity: informative\n"), name="unsure")
    assert type(domain.adapter(unsure)).__name__ == "BayesAdapter"
    assert type(domain.adapter(stated)).__name__ == "PreferenceAdapter"
    assert type(domain.adapter(replace(unsure, adaptation="heuristic"))).__name__ == "PreferenceAdapter"


def test_actions_that_tie_everywhere_are_named_and_reordering_them_keeps_the_value():
    from tamp.symbolic.kind import Symbolic

    canal = load_domain(CANAL)
    low = canal.load_user(CANAL.parent / "users" / "slow_quiet.yaml")
    med = canal.load_user(CANAL.parent / "users" / "default.yaml")
    assert ("approach_top", "approach_left", "approach_right", "approach_center", "approach_bottom") in tie_groups(canal.model, med)
    assert not any("approach_top" in g for g in tie_groups(canal.model, low))  # approach_top is better for a slow person
    reordered = Symbolic(replace(canal.model, actions=tuple(reversed(canal.model.actions))))

    def approaches(domain, user) -> tuple[float, set[str]]:
        policy = domain.planner(user).solve(domain.model.init).policy
        state, used = domain.model.init, set()
        while (step := policy.decide(state)) is not None:
            if step.action.startswith("approach"):
                used.add(step.action)
            (outcome,) = policy.expected(state, step)
            policy.observe(step, None, outcome.state)
            state = outcome.state
        return policy.stats.value, used

    assert approaches(canal, low) == approaches(reordered, low) == (76.0, {"approach_top"})
    (v1, first), (v2, last) = approaches(canal, med), approaches(reordered, med)
    assert v1 == pytest.approx(v2) and first == {"approach_top"} and last == {"approach_bottom"}  # the tie goes to file order
