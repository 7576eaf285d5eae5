"""Informs in the shoe domain, both ways: a flag on each motion (domain.yaml) and steps of their own
(inform_steps.yaml: inform_next, at most once between motions, costs a step)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.executive import run_seeded
from tamp.kinds import load_domain

SHOE = Path(__file__).parents[2] / "domains" / "shoe_fitting"
USERS = SHOE / "users"


@pytest.fixture(scope="module")
def forms():
    return load_domain(SHOE / "domain.yaml"), load_domain(SHOE / "inform_steps.yaml")


def _value(domain, user):
    return domain.planner(user).solve(domain.model.init).policy.stats.value


def test_a_quiet_person_is_never_informed_and_both_forms_agree(forms):
    flag, steps = forms
    user = steps.load_user(USERS / "impatient.yaml")
    assert _value(steps, user) == pytest.approx(_value(flag, flag.load_user(USERS / "impatient.yaml")), abs=1e-9)
    for seed in range(10):
        episode = run_seeded(steps, user, "symbolic", seed)
        assert episode.succeeded and "inform_next" not in [line.step.action for line in episode.lines]


@pytest.mark.parametrize("name", ["cautious", "default"])
def test_an_informative_person_hears_one_inform_before_every_motion(forms, name: str):
    flag, steps = forms
    user = steps.load_user(USERS / f"{name}.yaml")
    assert _value(steps, user) < _value(flag, flag.load_user(USERS / f"{name}.yaml"))  # an inform costs a step
    for seed in range(10):
        episode = run_seeded(steps, user, "symbolic", seed)
        actions = [line.step.action for line in episode.lines]
        assert episode.succeeded and not any(a.endswith("_unannounced") for a in actions)
        for i, line in enumerate(episode.lines):
            if line.step.motion:
                assert i > 0 and actions[i - 1] == "inform_next", actions
            if line.step.action == "inform_next":
                assert i + 1 == len(actions) or actions[i + 1] != "inform_next", actions


def test_the_flag_form_informs_through_the_motion_itself(forms):
    flag, _ = forms
    episode = run_seeded(flag, flag.load_user(USERS / "cautious.yaml"), "symbolic", 12)
    assert all(line.step.utterance for line in episode.lines if line.step.motion)
