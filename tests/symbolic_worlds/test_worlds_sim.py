"""The sim world on the shoe-fitting domain: observation, physical steps, the three experiments of
the paper (seed 002, section VI), speed modulation, portability to the iiwa, determinism."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tamp.sdk import Step, StepStatus, WorldConfig
from tamp.executive import run_episode, run_seeded
from tamp.symbolic.model import Atom, Prob, UserModel
from tamp.yamlsource import load_text

pytestmark = pytest.mark.sim

SHOE, FOOT = "shoe", "right_foot"


def world(domain, user, seed=0, events=(), **kw):
    from tamp.symbolic.worlds.sim import SimWorld

    return SimWorld(domain.model, WorldConfig("sim", user, np.random.default_rng(seed), events, **kw.pop("cfg", {})), **kw)


def episode(domain, user, seed=0, events=(), **kw):
    w = world(domain, user, seed, events, **kw)
    try:
        ep = run_episode(domain, user, w, max_steps=40, max_replans=20)
        return ep, w.real_time_factor()
    finally:
        w.close()


def calm(level="medium"):
    return UserModel("calm", level, "quiet", ())


def test_first_observation_is_the_domains_initial_state_with_frames(shoe_domain):
    w = world(shoe_domain, calm())
    try:
        obs = w.observe()
        assert obs.state == shoe_domain.model.init
        assert {"gripper", SHOE, FOOT, "right_hand", "right_shoulder"} <= set(obs.frames)
        assert obs.frames[FOOT].shape == (4, 4)
    finally:
        w.close()


def test_grasp_then_approach_changes_the_state_through_geometry(shoe_domain, tmp_path):
    w = world(shoe_domain, calm(), cfg={"snapshot_dir": tmp_path})
    try:
        r1 = w.execute(Step("grasp_shoe", (SHOE,), "medium"))
        assert r1.status is StepStatus.SUCCEEDED and Atom("grasped", (SHOE,)) in w.observe().state
        r2 = w.execute(Step("approach_foot", (SHOE, FOOT), "medium"))
        state = w.observe().state
        assert Atom("near", (FOOT,)) in state and Atom("fitted", (SHOE, FOOT)) not in state
        assert r2.motion["violations"] == [] and r2.motion["duration"] > 0.5
        assert r2.snapshot and Path(r2.snapshot).read_bytes()[:4] == b"\x89PNG"
    finally:
        w.close()


def test_speech_is_logged_with_its_text_and_moves_nothing(shoe_domain):
    w = world(shoe_domain, calm())
    try:
        before = w.observe()
        res = w.execute(Step("ask_keep_still", (FOOT,)))
        assert any(e.startswith("say: Please keep your foot still") for e in res.events)
        assert res.motion == {} and res.duration >= 1.0
        assert np.allclose(w.observe().frames["gripper"], before.frames["gripper"])
    finally:
        w.close()


def test_nominal_episode_reaches_the_goal_safely_at_the_preferred_speed(shoe_domain):
    ep, rtf = episode(shoe_domain, calm("medium"))
    assert ep.succeeded, ep.reason
    assert [l.step.action for l in ep.lines] == ["grasp_shoe", "approach_foot", "insert_shoe", "release_shoe"]
    assert all(l.result.motion["violations"] == [] for l in ep.lines)
    assert {l.step.speed for l in ep.lines} == {"medium"}


@pytest.mark.slow  # two whole sim episodes (~6 s); the sim world's other tests run by default
def test_same_seed_same_trace(shoe_domain):
    user = UserModel("fidgety", "medium", "quiet", (("insert_shoe", (("foot_moved", Prob("const", 0.5)),)),))
    a, _ = episode(shoe_domain, user, seed=4)
    b, _ = episode(shoe_domain, user, seed=4)
    assert [(l.step.label(), l.result.duration, l.result.events) for l in a.lines] == \
           [(l.step.label(), l.result.duration, l.result.events) for l in b.lines]


@pytest.mark.slow
def test_experiment_1_shoe_pulled_off_after_fitting_is_regrasped(shoe_domain):
    events = shoe_domain.load_events(load_text("- after: release_shoe\n  set:\n    - not fitted(shoe, right_foot)\n",
                                               "scenario.yaml"), Path("scenario.yaml"))
    ep, _ = episode(shoe_domain, calm(), seed=1, events=events)
    actions = [l.step.action for l in ep.lines]
    assert ep.succeeded, ep.reason
    # the pulled-off shoe is an outcome the policy covers (release_shoe: pulled_off), so the robot
    # recovers without a replan: it grasps the shoe again off the toes and fits it
    assert actions.count("grasp_shoe") == 2 and actions.index("grasp_shoe", 1) == actions.index("release_shoe") + 1
    assert "fitted(shoe, right_foot)" not in ep.lines[actions.index("release_shoe")].observed
    assert any("person pulls shoe off" in e for l in ep.lines for e in l.result.events)


@pytest.mark.slow
def test_experiment_2_robot_asks_when_the_foot_is_taken_away(shoe_domain):
    user = UserModel("scared", "medium", "quiet", (("insert_shoe", (("scared", Prob("const", 0.6)),)),))
    asked = []
    for seed in range(4):
        ep, _ = episode(shoe_domain, user, seed=seed)
        assert ep.succeeded, ep.reason
        assert all(l.result.motion.get("violations", []) == [] for l in ep.lines)
        if any(e == "person: retract_foot" for l in ep.lines for e in l.result.events):
            asked.append("ask_foot_back" in [l.step.action for l in ep.lines])
    assert asked and all(asked)


@pytest.mark.slow
def test_experiment_2_moving_foot_is_tracked_without_jumps(shoe_domain):
    user = UserModel("fidgety", "medium", "quiet", (("insert_shoe", (("foot_moved", Prob("const", 1.0)),)),))
    w = world(shoe_domain, user, seed=2)
    try:
        for step in (Step("grasp_shoe", (SHOE,), "medium"), Step("approach_foot", (SHOE, FOOT), "medium")):
            w.execute(step)
        res = w.execute(Step("insert_shoe", (SHOE, FOOT), "medium"))
        assert "person: shift_foot" in res.events
        # the rest of the insertion was regenerated for the moved foot; jerk/acc limits held
        assert res.motion["regenerations"] >= 1 and res.motion["violations"] == []
        assert res.motion["jerk_violations"] == 0
        assert Atom("fitted", (SHOE, FOOT)) in w.observe().state
    finally:
        w.close()


@pytest.mark.slow
def test_experiment_3_motion_durations_scale_with_the_speed_level(shoe_domain):
    durations, retimed = {}, {}
    for level in ("slow", "medium", "quick"):
        w = world(shoe_domain, calm(level))
        try:
            w.execute(Step("grasp_shoe", (SHOE,), level))
            w.execute(Step("approach_foot", (SHOE, FOOT), level))
            # the insertion is within the arm's limits at every level (quick approaches are not: see the bench)
            motion = w.execute(Step("insert_shoe", (SHOE, FOOT), level)).motion
            durations[level], retimed[level] = motion["duration"], motion["retimed_fraction"]
        finally:
            w.close()
    factors = dict(shoe_domain.model.speed.duration_factors)
    # the executed motion keeps the HSMM's scaled durations: nothing re-timed, ratios as declared
    assert retimed == {"slow": 0.0, "medium": 0.0, "quick": 0.0}
    assert durations["slow"] / durations["medium"] == pytest.approx(factors["slow"], rel=0.05)
    assert durations["quick"] / durations["medium"] == pytest.approx(factors["quick"], rel=0.05)


@pytest.mark.slow
def test_the_same_domain_runs_on_the_iiwa_by_changing_one_scene_line(domain_on_robot):
    from tamp.kinds import load_domain

    domain = load_domain(domain_on_robot("shoe_fitting", "iiwa"))
    ep = run_seeded(domain, calm(), "sim", 0)
    assert ep.succeeded, ep.reason
    assert all(l.result.motion.get("violations", []) == [] for l in ep.lines)  # 0 safety violations
    assert ep.count(StepStatus.STOPPED) == 0 and ep.count(StepStatus.FAILED) == 0
    assert any(l.result.motion.get("duration") for l in ep.lines)  # it moved: the steps ran on the iiwa


@pytest.mark.slow
def test_a_sim_episode_prints_no_nanobind_leak(shoe_domain):
    code = (
        "import numpy as np\n"
        "from tamp.kinds import load_domain\n"
        "from tamp.sdk import Step, WorldConfig\n"
        "from tamp.symbolic.model import UserModel\n"
        "from tamp.symbolic.worlds.sim import SimWorld\n"
        "from robots.transit import plan_transit\n"
        f"d = load_domain({str(shoe_domain.source)!r})\n"
        "w = SimWorld(d.model, WorldConfig('sim', UserModel('u', 'medium', 'quiet'), np.random.default_rng(0)))\n"
        "w.execute(Step('grasp_shoe', ('shoe',), 'medium'))\n"
        "r = w.robot\n"
        "res = plan_transit(r.checker.valid, r.session.robot.q(), np.array(r.session.scene.robot.home), r.lower, r.upper,"
        " np.random.default_rng(0), try_direct=False)\n"
        "assert res.success, res.reason\n"
        "w.close()\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "leaked" not in out.stdout + out.stderr
