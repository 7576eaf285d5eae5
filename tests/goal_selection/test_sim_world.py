"""The tidying sim world through robots/: the scene's robot, Robot.follow motions tick by tick, preemption."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from tamp.executive import run_seeded
from tamp.kinds import load_domain
from tamp.sdk import AlertKind, StepStatus, WorldConfig
from tamp.worlds import open_world
from tamp.yamlsource import load_text

ROOT = Path(__file__).resolve().parents[2] / "domains" / "tidying"

pytestmark = pytest.mark.sim


def _events(domain, text: str):
    return domain.load_events(load_text(text, Path("events.yaml")), Path("events.yaml"))


def test_the_scene_gives_the_robot_and_the_world_ticks_per_control_tick():
    d = load_domain(ROOT)
    assert d.parts.scene_path == (ROOT / "scene.yaml").resolve()
    user = d.load_user(ROOT / "users" / "top_right.yaml")
    world = open_world(d, WorldConfig("sim", user, np.random.default_rng(0), ()))
    try:
        assert world.session.scene.robot.name == "panda"
        policy = d.planner(user).solve(world.observe().state).policy
        world.start(policy.steps[0])
        ticks = 0
        while not (tick := world.update()).status.ended:
            ticks += 1
            assert tick.status is StepStatus.RUNNING and 0.0 <= tick.progress <= 1.0
        assert world.result().status is StepStatus.SUCCEEDED and ticks > 20
    finally:
        world.close()


def test_the_person_moving_the_target_mid_pick_raises_target_lost_and_stop_preempts():
    d = load_domain(ROOT)
    user = d.load_user(ROOT / "users" / "top_right.yaml")
    events = _events(d, "[{during: pick, at: 0.2, move: {pink_block: [5, 1]}}]")
    world = open_world(d, WorldConfig("sim", user, np.random.default_rng(0), events))
    try:
        policy = d.planner(user).solve(world.observe().state).policy
        move, pick = policy.steps[:2]
        assert (pick.action, pick.args) == ("pick", ("pink_block",))
        assert world.execute(move).status is StepStatus.SUCCEEDED
        world.start(pick)
        while not (tick := world.update()).alerts:
            assert not tick.status.ended
        assert tick.alerts[0].kind is AlertKind.TARGET_LOST and "pink_block" in tick.alerts[0].text
        world.stop(tick.alerts[0].text)
        result = world.result()
        state = world.observe().state
    finally:
        world.close()
    assert result.status is StepStatus.PREEMPTED and result.events
    assert state.cells[d.scene.index("pink_block")] == d.scene.grid.cell(5, 1) and not state.held


def test_a_missing_scene_file_is_an_error_with_its_line(tmp_path):
    from tamp.errors import InputError

    text = (ROOT / "domain.yaml").read_text()
    (tmp_path / "domain.yaml").write_text(text.replace("scene: scene.yaml", "scene: nowhere.yaml"))
    shutil.copytree(ROOT / "data", tmp_path / "data")
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("scene:"))
    with pytest.raises(InputError) as err:
        load_domain(tmp_path / "domain.yaml")
    assert f"domain.yaml:{line}:" in str(err.value) and "nowhere.yaml" in str(err.value)


def test_during_events_are_checked():
    from tamp.errors import InputError

    d = load_domain(ROOT)
    with pytest.raises(InputError):
        _events(d, "[{during: pik, at: 0.2, move: {pink_block: [5, 1]}}]")
    with pytest.raises(InputError):
        _events(d, "[{during: pick, at: 2, move: {pink_block: [5, 1]}}]")


def test_iiwa_by_editing_only_the_scene_tidies_without_violations(domain_on_robot):
    d = domain_on_robot("tidying", "iiwa")
    dom = load_domain(d)
    user = dom.load_user(d / "users" / "top_right.yaml")
    ep = run_seeded(dom, user, "sim", 0)
    assert ep.succeeded, ep.reason
    results = [line.result for line in ep.lines]
    assert all(r.status is StepStatus.SUCCEEDED for r in results), [r.reason for r in results]
    violations = [v for r in results for m in ([r.motion] + [r.motion.get(k, {}) for k in ("down", "up")])
                  for v in m.get("violations", [])]
    assert violations == []
