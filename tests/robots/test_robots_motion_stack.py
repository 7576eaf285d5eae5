"""IK, collision, transit, timing, tracking, safety and the session, on the shoe-fitting scene."""

import subprocess
import sys

import numpy as np
import pytest

from robots.collision import CollisionChecker
from robots.description import Limits
from robots.kinematics import Kinematics
from robots.png import write_png
from robots.safety import SafetyMonitor
from robots.timing import densify, sample_overshoot, scaled_limits, time_path
from robots.tracking import OnlineTracker
from robots.transit import plan_transit


def test_ik_reaches_a_pose_inside_the_joint_limits(session, down):
    kin = Kinematics(session.robot)
    down[:3, 3] = [0.45, -0.2, 0.4]
    res = kin.ik(down)
    assert res.success and res.position_error < 2e-3
    lo, hi = np.array(session.robot.desc.limits.lower), np.array(session.robot.desc.limits.upper)
    assert np.all(res.q >= lo) and np.all(res.q <= hi)
    assert np.allclose(kin.fk(res.q)[:3, 3], down[:3, 3], atol=2e-3)


def test_ik_reports_failure_out_of_reach(session, down):
    down[:3, 3] = [2.0, 0.0, 0.4]
    assert not Kinematics(session.robot).ik(down, restarts=1).success


def test_collision_checker_rejects_the_table_and_self_collision_but_not_home(session, down):
    cc = CollisionChecker(session)
    r = session.robot
    assert cc.valid(np.array(r.desc.home))
    assert not cc.valid(np.array([0, 0, 0, -3.0, 0, 0.0, 0]))  # folded onto itself
    down[:3, 3] = [0.40, -0.45, 0.27]  # inside the table top
    q = Kinematics(r).ik(down, restarts=0).q
    assert not cc.valid(q)
    assert cc.person_distance() > 0.0
    r.set_q(r.desc.home)


def _two_reachable_configurations(session, down):
    """The collision checker, the joint limits and two IK solutions on either side of the person."""
    cc = CollisionChecker(session)
    kin = Kinematics(session.robot)
    lo, hi = np.array(session.robot.desc.limits.lower), np.array(session.robot.desc.limits.upper)
    down[:3, 3] = [0.40, -0.45, 0.45]
    qa = kin.ik(down).q
    down[:3, 3] = [0.55, 0.30, 0.55]
    return cc, lo, hi, qa, kin.ik(down).q


def test_ompl_path_is_collision_free_along_every_segment(session, down):
    cc, lo, hi, qa, qb = _two_reachable_configurations(session, down)
    res = plan_transit(cc.valid, qa, qb, lo, hi, np.random.default_rng(0), try_direct=False, time_budget=2.0)
    assert res.success and res.planner == "RRTConnect"
    assert np.allclose(res.path[0], qa) and np.allclose(res.path[-1], qb)
    assert all(cc.valid(q) for q in densify(res.path, 0.05))
    session.robot.set_q(session.robot.desc.home)


def test_a_transit_plan_depends_on_its_generator_alone_not_on_earlier_plans(session, down):
    """A sweep worker plans for many jobs: OMPL is reseeded from the caller's generator for every plan."""
    cc, lo, hi, qa, qb = _two_reachable_configurations(session, down)

    def plan(seed):
        return plan_transit(cc.valid, qa, qb, lo, hi, np.random.default_rng(seed), try_direct=False, time_budget=2.0).path

    first = plan(3)
    plan(4)  # an unrelated plan in between (another job's)
    assert np.array_equal(plan(3), first)
    assert not np.array_equal(plan(4), first)
    session.robot.set_q(session.robot.desc.home)


def test_transit_refuses_a_goal_in_collision(session):
    cc = CollisionChecker(session)
    lo, hi = np.array(session.robot.desc.limits.lower), np.array(session.robot.desc.limits.upper)
    res = plan_transit(cc.valid, np.array(session.robot.desc.home), np.array([0, 0, 0, -3.0, 0, 0.0, 0]), lo, hi,
                       np.random.default_rng(0))
    assert not res.success and "goal" in res.reason


def test_toppra_duration_scales_with_the_speed_factor_and_respects_limits(session):
    desc = session.robot.desc
    path = densify(np.array([desc.home, np.array(desc.home) + 0.6]))
    durations = []
    for f in (1.5, 1.0, 0.6):
        v, a = scaled_limits(desc.limits, f)
        tp = time_path(path, v, a, 0.01)
        assert np.all(np.abs(tp.dq) <= v * 1.001 + 1e-9)
        durations.append(tp.duration)
    assert durations[0] / durations[1] == pytest.approx(1.5, rel=0.03)
    assert durations[2] / durations[1] == pytest.approx(0.6, rel=0.03)


def test_toppra_timing_of_a_cornered_path_keeps_the_limits_between_its_grid_points():
    # an OMPL-like polyline: its spline bends sharply at the corners, narrower than toppra's grid
    path = densify(np.array([[0, 0, 0], [1, 0.5, -0.5], [0.2, 1.2, 0.3], [1.1, 0.4, 1.0]], float))
    v, a, j = np.full(3, 1.0), np.full(3, 3.0), np.full(3, 500.0)
    raw = time_path(path, v, a, 0.01, check=False)
    assert sample_overshoot(raw.q, 0.01, v, a).max() > 1.2  # toppra alone runs past the limit between grid points
    tp = time_path(path, v, a, 0.01, jmax=j)
    assert sample_overshoot(tp.q, 0.01, v, a, j).max() <= 1.0  # finite differences, as the safety monitor sees them
    assert np.allclose(tp.q[[0, -1]], path[[0, -1]], atol=1e-6)
    # not slowed more than the limits need: about the duration a much finer uniform grid gives within the full
    # limits (toppra's own grid gave 19 s here: a grid point in a corner's bend stalls it)
    assert tp.duration == pytest.approx(time_path(path, v, a, 0.01, gridpoints=6000, check=False).duration, rel=0.1)


def test_ruckig_retarget_mid_motion_has_no_jump_in_position_velocity_or_acceleration():
    dof, dt = 3, 0.01
    v, a, j = np.full(dof, 1.0), np.full(dof, 4.0), np.full(dof, 40.0)
    tr = OnlineTracker(dof, dt, v, a, j)
    tr.start(np.zeros(dof))
    tr.retarget(np.full(dof, 1.0))
    states = [tr.step() for _ in range(40)]
    tr.retarget(np.array([0.5, -0.5, 1.5]))  # the frame moved
    while not tr.finished:
        states.append(tr.step())
    q = np.array([s.q for s in states])
    dq = np.array([s.dq for s in states])
    ddq = np.array([s.ddq for s in states])
    assert np.allclose(q[-1], [0.5, -0.5, 1.5], atol=1e-6)
    assert np.max(np.abs(np.diff(q, axis=0))) <= v[0] * dt + 1e-9
    assert np.max(np.abs(np.diff(dq, axis=0))) <= a[0] * dt + 1e-9
    assert np.max(np.abs(np.diff(ddq, axis=0))) <= j[0] * dt + 1e-6


def test_safety_monitor_flags_a_velocity_jump_and_closeness_to_the_person():
    lim = Limits((-3,) * 2, (3,) * 2, (1.0,) * 2, (10.0,) * 2, (1000.0,) * 2)
    mon = SafetyMonitor(lim, 0.01, min_person_distance=0.05)
    mon.reset(np.zeros(2), np.zeros(3))
    assert mon.check(0.01, np.array([0.001, 0]), np.zeros(3), 0.3) == []
    kinds = {v.kind for v in mon.check(0.02, np.array([0.2, 0]), np.zeros(3), 0.02)}
    assert {"velocity", "acceleration", "jerk", "person_distance"} <= kinds
    assert mon.stats.min_person_distance == pytest.approx(0.02)


def test_grasped_object_follows_the_tool_and_stays_after_release(session):
    r = session.robot
    before = session.object_pose("shoe")
    session.attach("shoe")
    q = np.array(r.desc.home)
    q[0] += 0.3
    r.set_q(q)
    session.sync()
    moved = session.object_pose("shoe")
    assert np.linalg.norm(moved[:3, 3] - before[:3, 3]) > 0.05
    session.detach("shoe")
    r.set_q(r.desc.home)
    session.sync()
    assert np.allclose(session.object_pose("shoe")[:3, 3], moved[:3, 3])
    session.set_object_pose("shoe", before)


def test_snapshot_writes_a_png_of_the_scene(session, tmp_path):
    path = session.snapshot(tmp_path / "scene.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000


def test_png_writer_rejects_a_flat_array(tmp_path):
    with pytest.raises(ValueError):
        write_png(tmp_path / "x.png", np.zeros((4, 4)))


def test_ompl_planning_leaves_no_nanobind_leak_message():
    code = ("import numpy as np\nfrom robots.transit import plan_transit\n"
            "ok = lambda q: not (abs(q[0]) < 0.2 and abs(q[1]) < 0.6)\n"
            "r = plan_transit(ok, np.array([-0.8, 0.0]), np.array([0.8, 0.0]), np.array([-1.0, -1.0]), np.array([1.0, 1.0]),"
            " np.random.default_rng(0), try_direct=False)\nassert r.success\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "leaked" not in out.stderr + out.stdout
