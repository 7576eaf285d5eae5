"""The person in the tidying kind: preferences shape the steps, feedback during a run refits the profile."""

from dataclasses import replace
from pathlib import Path

import numpy as np

from tamp.executive import run_episode
from tamp.goal_selection.actions import apply
from tamp.goal_selection.features import feature_map
from tamp.goal_selection.model import HELD, TidyState
from tamp.kinds import load_domain
from tamp.sdk import RunStatus, WorldConfig
from tamp.worlds import open_world
from tamp.yamlsource import load_text

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "tidying" / "domain.yaml"


def _state(d, described: dict) -> TidyState:
    g, names = d.scene.grid, [o.name for o in d.scene.objects]
    cells = tuple(HELD if described["objects"][n] == "held" else g.parse(described["objects"][n]) for n in names)
    return TidyState(cells, g.parse(described["robot"]), tuple(names.index(n) for n in described["held"]))


def _run(d, user, events_yaml, tmp_path):
    node = load_text(events_yaml, tmp_path / "s.yaml")
    events = d.load_events(node["events"], tmp_path)
    world = open_world(d, WorldConfig("symbolic", user, np.random.default_rng(0), events))
    try:
        return run_episode(d, user, world)
    finally:
        world.close()


def test_speed_and_verbosity_shape_the_steps_and_their_durations(tmp_path):
    d = load_domain(DOMAIN)
    base = d.default_user()
    durations = {}
    for speed, verbosity in (("slow", "informative"), ("quick", "quiet")):
        user = replace(base, speed=speed, verbosity=verbosity)
        ep = _run(d, user, "events: []\n", tmp_path)
        assert ep.status is RunStatus.GOAL_REACHED
        steps = [line.step for line in ep.lines]
        assert all(s.speed == speed and s.verbosity == verbosity for s in steps)
        assert all((s.utterance is not None) == (verbosity == "informative") for s in steps)
        durations[speed] = sum(line.result.duration for line in ep.lines) / len(ep.lines)
        assert d.user_info(user).preferences == {"speed": speed, "verbosity": verbosity}
    assert durations["slow"] > 2 * durations["quick"]  # 1.5 + speech vs 0.6 s a step


def test_a_correction_and_a_spoken_label_refit_the_persons_profile(tmp_path):
    d = load_domain(DOMAIN)
    user = d.default_user()
    before = d.profile_for(user)
    ep = _run(d, user, "events:\n  - {after: place, move: {pink_block: [0, 0]}, say: this is not tidy}\n", tmp_path)
    assert ep.status is RunStatus.GOAL_REACHED and ep.replans >= 1
    corrected = [line for line in ep.lines if line.user_update]
    assert corrected and "profile refitted" in corrected[0].user_update
    after = ep.user.learned
    assert after is not None and after.beta.sum() == before.beta.sum() + 2  # the robot's placement, then the corrected state
    # the placement the person corrected is rated lower by the refitted profile
    produced, _ = apply(d.scene, _state(d, corrected[0].state), corrected[0].step)
    f = feature_map(d.scene)(np.array([produced.cells]))
    assert after.value(f)[0] < before.value(f)[0]
    stored = d.remember(ep.user, ep.policy)
    assert len(stored["points"]) == len(after.points) > len(before.points)
    recalled = d.recall(d.default_user(), stored).learned
    assert np.allclose(recalled.beta, after.beta)


def test_without_feedback_the_profile_is_not_touched(tmp_path):
    d = load_domain(DOMAIN)
    user = d.default_user()
    ep = _run(d, user, "events: []\n", tmp_path)
    assert ep.user.learned is None and not any(line.user_update for line in ep.lines)
