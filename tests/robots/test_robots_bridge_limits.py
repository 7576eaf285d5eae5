"""A bridge onto a regenerated reference in dynamics mode: ruckig's limits must admit the target state."""

from types import SimpleNamespace

import numpy as np
import pytest

from robots.dynamics import command_limits
from robots.follow import bridge_limits
from robots.tracking import OnlineTracker

ROBOT = SimpleNamespace(velocity=[2.0, 2.0], acceleration=[10.0, 10.0], jerk=[5000.0, 5000.0])


def test_the_command_share_is_raised_to_what_the_target_needs():
    share = command_limits(ROBOT.velocity, ROBOT.acceleration, ROBOT.jerk)  # 1.6 rad/s, 8 rad/s^2
    dq, ddq = np.array([-1.7, 0.1]), np.array([-4.0, 0.0])  # on a reference timed within the robot's limits
    v, a, j = bridge_limits(share, dq, ddq, ROBOT)
    assert v[0] >= 1.7 + 16.0 / (2 * j[0]) and v[1] == pytest.approx(share[0][1]) and np.all(v <= 2.0)
    tracker = OnlineTracker(2, 0.01, v, a, j)
    tracker.start(np.zeros(2), np.array([-1.5, 0.0]))
    tracker.retarget(np.array([-0.6, 0.05]), dq, ddq, min_duration=0.3)
    while not tracker.finished:  # ruckig accepts it (with the share alone it refuses the target)
        tracker.step()
    with pytest.raises(Exception):
        bad = OnlineTracker(2, 0.01, *share)
        bad.start(np.zeros(2), np.array([-1.5, 0.0]))
        bad.retarget(np.array([-0.6, 0.05]), dq, ddq, min_duration=0.3)
        bad.step()


def test_a_target_beyond_the_robot_is_declined():
    share = command_limits(ROBOT.velocity, ROBOT.acceleration, ROBOT.jerk)
    assert bridge_limits(share, np.array([1.99, 0.0]), np.array([9.0, 0.0]), ROBOT) == (None, None, None)
