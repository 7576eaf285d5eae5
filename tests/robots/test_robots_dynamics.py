"""Dynamics mode: the arm follows its commands through pybullet's motors and physics, a grasped object
hangs on a constraint, and the motion reports how far the measured tool was from the commanded one."""

from pathlib import Path

import numpy as np
import pytest

from robots.cartesian import heading_of
from robots.follow import CartesianTrajectory, MotionStatus
from robots.robot import Robot


SHOE_SCENE = Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting" / "scene.yaml"


@pytest.fixture(scope="module")
def dyn():
    from robots.scene import load_scene
    from robots.sim import SimSession

    s = SimSession(load_scene(SHOE_SCENE), dynamics=True)
    yield s
    s.close()


def _line(s, offset, duration=1.5):
    tool = s.robot.tool_pose()
    t = np.arange(int(round(duration / s.dt)) + 1) * s.dt
    u = t / duration
    pos = tool[:3, 3] + (u ** 3 * (10 - 15 * u + 6 * u * u))[:, None] * np.asarray(offset)
    return CartesianTrajectory(t, pos, np.full(len(t), heading_of(tool)), own_timing=True)


def test_a_command_moves_the_arm_only_as_the_physics_steps(dyn):
    q0 = dyn.robot.q()
    target = q0 + np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    dyn.command(target)
    assert np.allclose(dyn.robot.q(), q0)  # nothing set: the motors have not acted yet
    for _ in range(100):
        dyn.advance()
    assert abs(dyn.robot.q()[0] - target[0]) < 0.005
    dyn.command(q0)
    for _ in range(100):
        dyn.advance()


def test_the_arm_tracks_a_learned_motion_within_a_few_millimetres(dyn):
    robot = Robot(dyn, np.random.default_rng(0))
    res = robot.run(robot.follow(_line(dyn, [0.0, 0.12, -0.05])))
    assert res.status is MotionStatus.SUCCEEDED and res.stats.violations == []
    assert 0.0 < res.tracking_rmse < 0.005 and res.path_rmse < 0.005


def test_planning_mid_motion_leaves_the_arm_moving_as_it_was(dyn):
    robot = Robot(dyn, np.random.default_rng(0))
    motion = robot.follow(_line(dyn, [0.0, -0.12, 0.05]))
    for _ in range(60):
        motion.update()
    q, dq = dyn.motors.joint_state()
    assert np.linalg.norm(dq) > 0.05
    with dyn.kept_state():
        robot.kin.ik(dyn.robot.tool_pose(), restarts=0)  # IK moves the model
    q2, dq2 = dyn.motors.joint_state()
    assert np.allclose(q, q2) and np.allclose(dq, dq2)
    robot.run(motion)


def test_a_grasped_object_hangs_on_its_constraint_and_moves_with_the_tool(dyn):
    robot = Robot(dyn, np.random.default_rng(0))
    shoe = dyn.object_pose("shoe")
    tool = dyn.robot.tool_pose()
    dyn.attach("shoe")
    assert dyn.motors.holds("shoe")
    rel = np.linalg.inv(tool) @ shoe
    res = robot.run(robot.follow(_line(dyn, [0.0, 0.1, 0.05])))
    assert res.status is MotionStatus.SUCCEEDED
    now = np.linalg.inv(dyn.robot.tool_pose()) @ dyn.object_pose("shoe")
    assert np.linalg.norm(now[:3, 3] - rel[:3, 3]) < 0.005  # it came along, not left behind or dropped
    dyn.detach("shoe")
    assert not dyn.motors.holds("shoe")
    assert dyn.motors.person_contact_force() == 0.0
