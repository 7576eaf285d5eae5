"""Robot.follow: the Motion life cycle (update, stop, result), tracking a frame, and the figures of the
blocking execute_path of before (commit 28af963) on the same joint path (as toppra's checked timing gives them)."""

import numpy as np
import pytest

from robots.cartesian import heading_of
from robots.follow import CartesianTrajectory, JointTrajectory, MotionStatus, SpeedLimits, Tracked
from robots.robot import Robot
from robots.timing import densify


@pytest.fixture()
def robot(session):
    session.robot.set_q(session.robot.desc.home)
    session.sync()
    return Robot(session, np.random.default_rng(3))


def _away_path(q0):
    """A joint path that swings the arm away from the person (no contact, no limit)."""
    return densify(np.vstack([q0, q0 + np.array([-0.4, 0.1, 0.1, 0.3, 0.2, -0.3, 0.1]),
                              q0 + np.array([-0.7, -0.1, -0.2, 0.2, 0.0, 0.1, 0.3])]))


def _line(robot, offset, samples=200):
    """A straight tool line from where the tool is now, keeping its heading."""
    tool = robot.session.robot.tool_pose()
    start = tool[:3, 3]
    pos = start + np.linspace(0.0, 1.0, samples)[:, None] * np.asarray(offset)
    return CartesianTrajectory(np.linspace(0.0, 2.0, samples), pos, np.full(samples, heading_of(tool)))


def _speed(session, q_prev):
    return float(np.max(np.abs(session.robot.q() - q_prev))) / session.dt


def test_motion_status_values():
    assert [s.name for s in MotionStatus] == ["RUNNING", "SUCCEEDED", "FAILED", "STOPPED", "PREEMPTED", "TARGET_LOST"]
    assert not MotionStatus.RUNNING.ended and all(s.ended for s in MotionStatus if s is not MotionStatus.RUNNING)


# the stats the blocking Robot.execute_path reported for _away_path before Robot.follow existed; since
# toppra's samples are checked between its grid points (toppra given 97 % of the limits, its grid refined
# at the path's corner) durations are 1.70 / 1.02 s instead of 1.67 / 1.01 s, peak tool speeds 0.5963 / 0.9933
# instead of 0.6148 / 1.0161 m/s
BEFORE = {1.0: {"duration": 1.7, "path_length": 0.3579, "joint_path_length": 1.3202, "peak_speed": 0.5963,
                "min_person_distance": 0.1518, "violations": []},
          0.6: {"duration": 1.02, "path_length": 0.3579, "joint_path_length": 1.3201, "peak_speed": 0.9933,
                "min_person_distance": 0.1518, "violations": []}}


@pytest.mark.parametrize("factor", [1.0, 0.6])
def test_following_a_joint_path_gives_the_figures_execute_path_gave(robot, factor):
    motion = robot.follow(JointTrajectory(_away_path(robot.session.robot.q())), SpeedLimits(factor))
    assert motion.status is MotionStatus.RUNNING and motion.elapsed == 0.0 and motion.duration > 0.5
    res = robot.run(motion)
    assert res.status is MotionStatus.SUCCEEDED
    assert res.stats.to_json() == BEFORE[factor]
    assert motion.progress == pytest.approx(1.0, abs=0.02) and "toppra_s" in res.timing


def test_update_advances_exactly_one_control_tick(robot):
    s = robot.session
    motion = robot.follow(JointTrajectory(_away_path(s.robot.q())), 1.0)
    t0 = s.time
    for k in range(1, 6):
        assert motion.update() is MotionStatus.RUNNING
        assert motion.elapsed == pytest.approx(k * s.dt) and s.time == pytest.approx(t0 + k * s.dt)


def test_stop_brakes_to_rest_within_a_few_ticks_and_ends_preempted(robot):
    s = robot.session
    motion = robot.follow(JointTrajectory(_away_path(s.robot.q())), SpeedLimits(0.6))
    for _ in range(int(0.4 * motion.duration / s.dt)):  # mid-motion: near its top speed
        q_prev = s.robot.q()
        motion.update()
    assert _speed(s, q_prev) > 0.5
    motion.stop("the person said stop")
    ticks = 0
    while not motion.update().ended:
        q_prev = s.robot.q()
        ticks += 1
    assert motion.status is MotionStatus.PREEMPTED and motion.result.reason == "the person said stop"
    assert ticks <= 20, ticks
    assert _speed(s, q_prev) < 0.05
    assert motion.result.stats.violations == []
    assert motion.progress < 0.7
    assert motion.update() is MotionStatus.PREEMPTED  # an ended motion stays ended


def test_a_tracked_frame_leaving_reach_brakes_and_ends_target_lost(robot):
    s = robot.session
    traj = _line(robot, [0.0, 0.15, -0.05])
    frame = traj.pose(len(traj) - 1)
    reach = {"ok": True}
    motion = robot.follow(traj, 1.0, Tracked(lambda: frame, lambda: reach["ok"]))
    for _ in range(int(0.5 * motion.duration / s.dt)):
        motion.update()
    frame = frame.copy()
    frame[:3, 3] += [0.0, 0.2, 0.0]
    reach["ok"] = False
    assert motion.update() is MotionStatus.RUNNING and motion.target_lost
    while not motion.update().ended:
        q_prev = s.robot.q()
    assert motion.status is MotionStatus.TARGET_LOST
    assert _speed(s, q_prev) < 0.05 and motion.result.stats.violations == []


def test_a_tracked_frame_that_moves_in_reach_is_followed(robot):
    s = robot.session
    traj = _line(robot, [0.0, 0.12, -0.05])
    goal = traj.pose(len(traj) - 1)
    frame = {"pose": goal.copy()}
    motion = robot.follow(traj, 1.0, Tracked(lambda: frame["pose"]))
    for _ in range(int(0.5 * motion.duration / s.dt)):
        motion.update()
    frame["pose"] = goal.copy()
    frame["pose"][:3, 3] += [0.03, 0.0, 0.0]
    res = robot.run(motion)
    assert res.status is MotionStatus.SUCCEEDED and res.retargets >= 1
    assert np.linalg.norm(s.robot.tool_pose()[:3, 3] - frame["pose"][:3, 3]) < 0.01


def test_an_unreachable_trajectory_fails_without_moving(robot):
    s = robot.session
    q0 = s.robot.q()
    motion = robot.follow(_line(robot, [2.0, 0.0, 0.0], samples=20), 1.0)
    assert motion.status is MotionStatus.FAILED and "IK" in motion.result.reason
    assert motion.update() is MotionStatus.FAILED and np.allclose(s.robot.q(), q0)
