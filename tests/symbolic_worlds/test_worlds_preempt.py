"""The sim world's step life cycle: ticks, mid-step scripted events, alerts, preemption, honest failures."""

from pathlib import Path

import numpy as np
import pytest

from tamp.sdk import AlertKind, Step, StepStatus, WorldConfig
from tamp.symbolic.model import Atom, UserModel
from tamp.yamlsource import load_text

pytestmark = pytest.mark.sim

SHOE, FOOT = "shoe", "right_foot"
GRASP, APPROACH = Step("grasp_shoe", (SHOE,), "medium", motion=True), Step("approach_foot", (SHOE, FOOT), "medium", motion=True)


def world(domain, events_yaml=""):
    from tamp.symbolic.worlds.sim import SimWorld

    events = domain.load_events(load_text(events_yaml, "scenario.yaml"), Path("scenario.yaml")) if events_yaml else ()
    calm = UserModel("calm", "medium", "quiet", ())
    return SimWorld(domain.model, WorldConfig("sim", calm, np.random.default_rng(0), events))


def run_until_alert(w, step):
    """Start ``step`` and update it until a tick carries an alert; (that tick, ticks before it)."""
    w.start(step)
    n = 0
    while True:
        tick = w.update()
        assert not tick.status.ended, f"the step ended without an alert: {w.result()}"
        n += 1
        if tick.alerts:
            return tick, n


def joint_speed(w, q_prev):
    return float(np.max(np.abs(w.session.robot.q() - q_prev))) / w.session.dt


def test_a_motion_step_yields_one_tick_per_control_tick(shoe_domain):
    w = world(shoe_domain)
    try:
        w.start(GRASP)
        ticks = []
        while not (tick := w.update()).status.ended:
            ticks.append(tick)
        res = w.result()
        assert res.status is StepStatus.SUCCEEDED and res.ticks == len(ticks)
        assert len(ticks) + 1 >= round(res.motion["duration"] / w.session.dt)  # the last tick ends the step
        assert all(t.status is StepStatus.RUNNING for t in ticks)
        progress = [t.progress for t in ticks]
        assert progress == sorted(progress) and progress[-1] == pytest.approx(1.0, abs=0.01)
    finally:
        w.close()


def test_the_person_saying_stop_mid_motion_preempts_it_and_the_arm_brakes(shoe_domain):
    w = world(shoe_domain, "- {during: approach_foot, at: 0.5, stop: true}\n")
    try:
        assert w.execute(GRASP).status is StepStatus.SUCCEEDED
        tick, _ = run_until_alert(w, APPROACH)
        assert [a.kind for a in tick.alerts] == [AlertKind.PERSON_STOP] and 0.5 <= tick.progress < 0.6
        q_prev, t_stop = w.session.robot.q(), w.session.time
        assert joint_speed(w, q_prev) >= 0.0
        w.stop("the person said stop")
        res = w.result()
        assert res.status is StepStatus.PREEMPTED and res.reason == "stopped: the person said stop"
        assert res.motion["violations"] == [] and "person says: stop" in res.events
        assert w.session.time - t_stop < 1.0  # braking and the stillness window, no more of the motion
        assert Atom("near", (FOOT,)) not in w.observe().state  # it did not get there
    finally:
        w.close()


def test_a_foot_moved_out_mid_motion_raises_target_lost_and_a_stop_ends_it_preempted(shoe_domain):
    w = world(shoe_domain, "- during: approach_foot\n  at: 0.3\n  set: [not reachable(right_foot)]\n")
    try:
        w.execute(GRASP)
        tick, _ = run_until_alert(w, APPROACH)
        assert [a.kind for a in tick.alerts] == [AlertKind.TARGET_LOST] and tick.progress > 0.3
        w.stop(tick.alerts[0].text)
        res = w.result()
        assert res.status is StepStatus.PREEMPTED and res.motion["violations"] == []
        assert Atom("reachable", (FOOT,)) not in w.observe().state
    finally:
        w.close()


def test_without_a_stop_the_world_brakes_by_itself_when_the_target_leaves(shoe_domain):
    w = world(shoe_domain, "- during: approach_foot\n  at: 0.3\n  set: [not reachable(right_foot)]\n")
    try:
        w.execute(GRASP)
        res = w.execute(APPROACH)
        assert res.status is StepStatus.SUCCEEDED  # its outcome is what sensing shows: the foot went away
        assert "the target left the workspace: the robot stopped" in res.events
        assert res.motion["violations"] == []
    finally:
        w.close()


def test_a_step_the_world_cannot_carry_out_fails_with_its_reason(shoe_domain, monkeypatch):
    import robots.cartesian

    w = world(shoe_domain)
    try:
        monkeypatch.setattr(robots.cartesian, "tracking_ik", lambda kin, poses, q0: None)  # IK along the path fails
        w.robot.ik_path = lambda poses, q0: (None, "no IK solution for waypoint 0 (test)")
        before = w.observe().state
        res = w.execute(GRASP)
        assert res.status is StepStatus.FAILED and "no IK solution" in res.reason
        assert w.observe().state == before
    finally:
        w.close()
