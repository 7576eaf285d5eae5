import numpy as np
import pytest

from tamp.goal_selection.acquisition import AcquisitionConfig, acquire, interact, random_scene, success_rate, held_out_scenes
from tamp.goal_selection.annealing import AnnealConfig
from tamp.goal_selection.model import Grid, Scene, corner_landmarks
from tamp.goal_selection.users import Rule, SimUser

FAST = AnnealConfig(restarts=16, iterations=300)


@pytest.fixture
def base() -> Scene:
    grid = Grid(9, 5, corner_landmarks(9, 5), frozenset({22}))
    return Scene(grid, (), ("pink", "yellow", "blue"), 1)


TOP_RIGHT = SimUser("top_right", "", (Rule("all", near="top_right"),))
PINK = SimUser("pink", "", (Rule("pink", near="bottom_left"), Rule("others", near="top_right")))
GROUPS = SimUser("groups", "", (Rule("all", clustered=True, within=1),))


def test_judge_applies_rules_in_order_with_others(base):
    rng = np.random.default_rng(0)
    scene, state = random_scene(base, 4, rng, ("block", "basket"), unique=True)
    g = scene.grid
    cells = [g.cell(8, 4), g.cell(7, 4), g.cell(8, 3), g.cell(7, 3)]
    pinks = [i for i, o in enumerate(scene.objects) if o.cls == "pink"]
    assert TOP_RIGHT.judge(scene, tuple(cells)) and not PINK.judge(scene, tuple(cells))
    for k, i in enumerate(pinks):
        cells[i] = g.cell(k, 0)
    assert PINK.judge(scene, tuple(cells)) and not TOP_RIGHT.judge(scene, tuple(cells))


@pytest.mark.parametrize("user", [TOP_RIGHT, PINK, GROUPS], ids=lambda u: u.name)
def test_spoken_instructions_tidy_the_scene_for_each_user(base, user):
    rng = np.random.default_rng(4)
    for _ in range(3):
        scene, state = random_scene(base, 4, rng, ("block", "basket"), unique=True)
        inter = interact(user, scene, state, None, rng, FAST)
        assert inter.instructions[-1] == "this is tidy"
        assert inter.records[-1][1] == 1 and user.judge(scene, inter.records[-1][0])
        assert all(label == 0 for _, label in inter.records[:-1])
        assert 2 <= len(inter.instructions) <= 12


def test_acquired_profile_self_selects_goals_the_user_accepts(base):
    tests = held_out_scenes(base, 5, np.random.default_rng(9))
    acq = acquire(TOP_RIGHT, base, np.random.default_rng(1), tests=tests, until_good=False, max_interactions=3)
    assert len(acq.curve) == 3 and acq.curve[-1] >= 0.8
    assert len(acq.profiles) == 3 and acq.dataset.labels.sum() >= 3
    # the profile generalises to scenes with other object counts
    wide = held_out_scenes(base, 5, np.random.default_rng(10), AcquisitionConfig(test_objects=(3, 6)))
    assert success_rate(TOP_RIGHT, acq.profile, wide, np.random.default_rng(0), AnnealConfig()) >= 0.6


def test_scoring_the_curve_does_not_change_what_is_taught(base):
    unscored = acquire(TOP_RIGHT, base, np.random.default_rng(4), until_good=False, max_interactions=2)
    tests = held_out_scenes(base, 3, np.random.default_rng(9))
    scored = acquire(TOP_RIGHT, base, np.random.default_rng(4), tests=tests, until_good=False, max_interactions=2)
    assert len(scored.curve) == 2
    assert scored.outcomes == unscored.outcomes
    assert np.array_equal(scored.dataset.features, unscored.dataset.features)


def test_without_teaching_the_prior_profile_does_not_tidy(base):
    from tamp.goal_selection.features import feature_map
    from tamp.goal_selection.profile import Dataset, fit_profile
    names = feature_map(base).names
    prior = fit_profile(Dataset.empty(len(names)), names)
    tests = held_out_scenes(base, 6, np.random.default_rng(9))
    assert success_rate(TOP_RIGHT, prior, tests, np.random.default_rng(0), FAST) <= 0.34


def test_render_writes_a_png(tmp_path, base):
    from tamp.goal_selection.render import render_scene
    scene, state = random_scene(base, 4, np.random.default_rng(0), ("block", "basket"), unique=True)
    path = render_scene(scene, state, tmp_path / "x.png", "t")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.slow
def test_quick_benchmark_returns_one_json_object():
    import json
    from tamp.bench.tidying import run
    r = run(quick=True)
    json.dumps(r)
    assert r["commands"]["development"]["parsed_right"] == r["commands"]["development"]["phrasings"] >= 50
    assert r["restricted"]["min_ratio_vs_unrestricted"] >= 0.9


def test_after_one_demonstration_goals_on_training_like_scenes_reproduce_the_demonstrated_features(base):
    from tamp.goal_selection.acquisition import goal_report
    acq = acquire(TOP_RIGHT, base, np.random.default_rng(1), until_good=False, max_interactions=1)
    same = held_out_scenes(base, 4, np.random.default_rng(9))
    rep = goal_report(TOP_RIGHT, acq.profile, same, np.random.default_rng(0), FAST)
    assert rep["copies_of_demonstrated_tidy"] >= 0.5  # V's peak is the one tidy example
    assert rep["median_v_selected"] <= rep["best_v_at_demonstrated_tidy"] + 1e-9
    wide = held_out_scenes(base, 4, np.random.default_rng(10), AcquisitionConfig(test_objects=(5, 6)))
    assert goal_report(TOP_RIGHT, acq.profile, wide, np.random.default_rng(0), FAST)["copies_of_demonstrated_tidy"] == 0


BESIDE = SimUser("beside", "", (Rule("blue", clustered=True, within=1), Rule("yellow", beside="blue", within=1)))


def test_beside_rule_wants_each_yellow_next_to_the_nearest_blue(base):
    from tamp.goal_selection.model import ObjectSpec
    g = base.grid
    scene = base.with_objects((ObjectSpec("y", "yellow"), ObjectSpec("b", "blue"), ObjectSpec("p", "pink")))
    assert BESIDE.judge(scene, (g.cell(5, 1), g.cell(6, 2), g.cell(0, 0)))  # diagonal neighbours, pink anywhere
    assert not BESIDE.judge(scene, (g.cell(5, 1), g.cell(7, 3), g.cell(0, 0)))
    rel = BESIDE.relevant_features(("pink", "yellow", "blue"), ("top_left", "top_right"))
    assert "yellow-blue.distance_x" in rel["direct"] and "blue.dispersion_y" in rel["direct"]
    assert not any(f.startswith("pink.") for f in rel["direct"] + rel["implied"])


def test_a_teacher_mislabels_at_the_stated_rate(base):
    from dataclasses import replace
    from tamp.goal_selection.users import Noise
    noisy = replace(TOP_RIGHT, noise=Noise(mislabel=0.3))
    rng = np.random.default_rng(3)
    scenes = [random_scene(base, 4, rng, ("block",), unique=False) for _ in range(400)]
    flips = [noisy.label(s, st.cells, rng) != TOP_RIGHT.judge(s, st.cells) for s, st in scenes]
    assert 0.24 <= np.mean(flips) <= 0.36
    assert not any(TOP_RIGHT.label(s, st.cells, rng) != TOP_RIGHT.judge(s, st.cells) for s, st in scenes[:50])


def test_an_exact_teacher_is_always_understood_and_slips_cause_language_failures(base):
    from dataclasses import replace
    from tamp.goal_selection.users import Noise
    slippy = replace(PINK, noise=Noise(slips=1.0))
    exact_out, slip_out = [], []
    for k in range(4):
        scene, state = random_scene(base, 4, np.random.default_rng(k), ("block", "basket"), unique=True)
        exact_out += interact(PINK, scene, state, None, np.random.default_rng(k), FAST).outcomes
        slip_out += interact(slippy, scene, state, None, np.random.default_rng(k), FAST).outcomes
    assert exact_out and set(exact_out) == {"success"}
    assert "language failure" in slip_out


def test_imprecise_placements_land_next_to_the_named_cell(base):
    from tamp.goal_selection.acquisition import _misplace
    from tamp.goal_selection.model import TidyState
    from tamp.sdk import Step
    scene, _ = random_scene(base, 3, np.random.default_rng(0), ("block",), unique=True)
    g = scene.grid
    state = TidyState((g.cell(8, 4), g.cell(0, 0), g.cell(1, 0)), g.cell(8, 4))
    step = Step("place", (scene.objects[0].name, g.name(g.cell(8, 4))), motion=True)
    rng = np.random.default_rng(1)
    moved = [_misplace(scene, state, step, rng, 1.0).cells[0] for _ in range(20)]
    assert all(c != g.cell(8, 4) and g.chebyshev(c, g.cell(8, 4)) == 1 for c in moved)
    assert _misplace(scene, state, step, rng, 0.0) == state


def test_table_1_accounting_says_which_noise_struck_each_instruction(base):
    """Why the corner teachers' efficiency is near 1.0: every placement that lands one cell off is
    noted, and for a corner rule (within 2 of a corner, the robot placing on the free cell nearest
    to it) most of them stay where the person meant, so they are no robot failure; every language
    failure is an utterance heard otherwise than meant."""
    from dataclasses import replace
    from tamp.goal_selection.acquisition import NOISE_EVENTS
    from tamp.goal_selection.users import Noise
    clumsy = replace(TOP_RIGHT, noise=Noise(misplace=1.0, slips=1.0))
    events, outcomes = [], []
    for k in range(3):
        scene, state = random_scene(base, 4, np.random.default_rng(k), ("block", "basket"), unique=True)
        inter = interact(clumsy, scene, state, None, np.random.default_rng(k), FAST)
        assert len(inter.noise) == len(inter.outcomes) and all(set(e) <= set(NOISE_EVENTS) for e in inter.noise)
        events += inter.noise
        outcomes += inter.outcomes
    placed = [o for e, o in zip(events, outcomes) if "misplaced" in e]
    assert len(placed) >= 6 and placed.count("success") > len(placed) / 2
    assert all("slip" in e for e in events)  # every utterance has a word of four letters that slipped
    assert all("parsed otherwise" in e for e, o in zip(events, outcomes) if o == "language failure")
