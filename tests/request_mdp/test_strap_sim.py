"""The backpack's sim world through robots/: the scene's robot, the posed person, ticked and preemptible strap motions."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from tamp.executive import run_seeded
from tamp.kinds import load_domain
from tamp.sdk import AlertKind, Step, StepStatus, WorldConfig
from tamp.yamlsource import load_text

ROOT = Path(__file__).resolve().parents[2] / "domains" / "backpack"
GOOD = "{after: start, set: {x: 0.6, y: 0.45, elevation: 85, swing: 15, flexion: 15}}"

pytestmark = pytest.mark.sim


@pytest.fixture(scope="module")
def domain():
    return load_domain(ROOT)


def _events(domain, text: str):
    return domain.load_events(load_text(text, Path("events.yaml")), Path("events.yaml"))


def _sim(domain, events: str = f"[{GOOD}]", robot: str | None = None):
    from tamp.request_mdp.worlds import SimWorld

    return SimWorld(domain, WorldConfig("sim", domain.default_user(), np.random.default_rng(0), _events(domain, events),
                                        robot=robot))


def test_the_scene_is_declared_and_the_private_stack_is_gone(domain):
    assert domain.spec.scene == (ROOT / "scene.yaml").resolve()
    assert not (ROOT.parents[1] / "tamp" / "request_mdp" / "feasibility.py").exists()


def test_strap_motion_runs_tick_by_tick_and_puts_the_strap_on(domain):
    world = _sim(domain)
    try:
        world.start(Step("execute", motion=True))
        ticks = []
        while not (tick := world.update()).status.ended:
            ticks.append(tick)
        result = world.result()
        state = world.observe().state
    finally:
        world.close()
    assert result.status is StepStatus.SUCCEEDED and state.executed and state.succeeded
    assert len(ticks) > 100 and ticks[-1].progress > 0.95 and not any(t.alerts for t in ticks)
    assert result.ticks == len(ticks) and result.motion["violations"] == []


def test_person_moving_mid_strap_raises_target_lost_and_stop_preempts(domain):
    world = _sim(domain, f"[{GOOD}, {{during: execute, at: 0.4, set: {{x: 0.85}}}}]")
    try:
        world.start(Step("execute", motion=True))
        while not (tick := world.update()).alerts:
            assert tick.status is StepStatus.RUNNING and tick.progress < 0.45
        assert tick.alerts[0].kind is AlertKind.TARGET_LOST and 0.4 <= tick.progress < 0.45
        world.stop(tick.alerts[0].text)
        result = world.result()
        state = world.observe().state
        q = world.rig.session.robot.q()
    finally:
        world.close()
    assert result.status is StepStatus.PREEMPTED and "moved" in result.reason
    assert not state.executed  # nothing happened that the model knows: the executive replans
    assert np.all(np.isfinite(q))


def test_a_strap_motion_the_robot_cannot_carry_out_fails_with_its_reason(domain):
    world = _sim(domain, "[{after: start, set: {x: 1.6, y: 0.0, elevation: 80, swing: 10, flexion: 10}}]")
    try:
        result = world.execute(Step("execute", motion=True))
        state = world.observe().state
    finally:
        world.close()
    assert result.status is StepStatus.FAILED and ("IK" in result.reason or "collision" in result.reason)
    assert not state.succeeded


def test_where_the_primitive_seeded_path_fails_the_teachers_search_is_tried(domain):
    from tamp.request_mdp.person import Body
    from tamp.request_mdp.simrefine import StrapCheck
    from tamp.request_mdp.strap import strap_poses

    pose = np.array(Body(0.51, 0.18, 0.33, 0.39, 0.32).pose())  # arm hanging, in front of the robot
    check = StrapCheck(domain.spec)
    try:
        alone = check.rig.primitive_check(check.promp, pose, fallback=False)
        both = check.rig.primitive_check(check.promp, pose)
    finally:
        check.close()
    assert not alone.feasible and "flip" in alone.reason
    assert both.feasible and both.source == "teacher search" and len(both.joints) == len(strap_poses(pose))


def test_during_events_are_checked_with_their_line(domain):
    from tamp.errors import InputError

    with pytest.raises(InputError) as err:
        _events(domain, "[{during: execute, at: 1.5, set: {x: 0.5}}]")
    assert "at:" in str(err.value) and ":1:" in str(err.value)
    with pytest.raises(InputError):
        _events(domain, "[{during: exekute, at: 0.5, set: {x: 0.5}}]")


@pytest.mark.slow  # runs the trained policy: training it takes minutes on a clean clone
def test_iiwa_by_editing_only_the_scene_reaches_the_goal_without_violations(domain_on_robot):
    d = domain_on_robot("backpack", "iiwa")
    dom = load_domain(d)
    dom.learn(None)  # a clean clone trains here (minutes, more under xdist); the bound is for the run
    t0 = time.process_time()
    ep = run_seeded(dom, dom.default_user(), "sim", 2, events=_events(dom, f"[{GOOD}]"))
    assert ep.succeeded, ep.reason
    results = [line.result for line in ep.lines]
    assert all(r.status is StepStatus.SUCCEEDED for r in results)
    assert all(not r.motion.get("violations") for r in results)
    assert time.process_time() - t0 < 120
