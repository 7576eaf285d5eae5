"""Cartesian helpers of :meth:`robots.robot.Robot.follow`: tool poses, headings, IK paths, OMPL bridges.

A tool pose here is the tool pointing straight down (its z axis along -z of the
world) with its x axis at a *heading* about the vertical; a parallel gripper is
symmetric, so a heading and the same heading + pi grasp alike.
"""

from __future__ import annotations

import logging
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from .robot import Robot

log = logging.getLogger(__name__)


def heading_of(frame: np.ndarray) -> float:
    """The heading (rad about the world z axis) of a frame's x axis."""
    return math.atan2(frame[1, 0], frame[0, 0])


def tool_pose(position: np.ndarray, heading: float) -> np.ndarray:
    """The tool pointing down with its x axis at ``heading`` (fingers close across it)."""
    c, s = math.cos(heading), math.sin(heading)
    g = np.eye(4)
    g[:3, :3] = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
    g[:3, 3] = position
    return g


def nearest_heading(current: float, wanted: float) -> float:
    """``wanted`` or ``wanted + pi`` (a parallel gripper is symmetric), whichever is nearer to ``current``."""
    best = wanted
    for cand in (wanted, wanted + math.pi, wanted - math.pi):
        if abs(math.remainder(cand - current, 2 * math.pi)) < abs(math.remainder(best - current, 2 * math.pi)):
            best = cand
    return current + math.remainder(best - current, 2 * math.pi)


def collision_free(robot: "Robot", path: np.ndarray) -> tuple[np.ndarray | None, str, str]:
    """(path, planner used, why not): ``path`` with every colliding stretch replaced by an OMPL transit.

    A stretch of invalid waypoints is bridged from the last valid waypoint before it to the
    first valid one after it; the path's shape is kept everywhere else. The planner is
    ``"primitive"`` when nothing collides, ``"primitive+<OMPL planner>"`` when a stretch was bridged.
    """
    from .transit import plan_transit

    valid = [robot.checker.valid(q) for q in path]
    if not valid[0]:
        return None, "", "the robot starts in collision with " + robot.checker.blocking()
    if all(valid):
        return path, "primitive", ""
    out, k, planner = [path[0]], 1, "primitive"
    while k < len(path):
        if valid[k]:
            out.append(path[k])
            k += 1
            continue
        j = k
        while j < len(path) and not valid[j]:
            j += 1
        if j == len(path):
            robot.checker.valid(path[-1])
            return None, "", f"the path ends in collision with {robot.checker.blocking()}"
        res = plan_transit(robot.checker.valid, out[-1], path[j], robot.lower, robot.upper, robot.rng,
                           robot.planner, robot.plan_time)
        if not res.success:
            return None, "", f"the path collides and {res.reason}"
        out.extend(res.path[1:])
        planner = f"primitive+{res.planner}"
        k = j + 1
    return np.array(out), planner, ""


def learned_motion(robot: "Robot", trajectory, q0: np.ndarray, ik_stride: int):
    """(checked timing, planner, why not): a trajectory with its own timing as joint motion from ``q0``.

    IK every ``ik_stride`` samples, a cubic spline through the solutions at the samples' own
    times, then the robot's velocity and acceleration limits checked (toppra re-times only the
    stretches that break them, :func:`robots.timing.check_timing`). A path that collides is
    bridged by OMPL and, no longer the learned one, timed by toppra as a whole within the robot's limits.
    """
    from .timing import CheckedTiming, check_timing, densify, time_path, timed_in_time

    n = len(trajectory)
    idx = list(range(0, n, ik_stride)) + ([n - 1] if (n - 1) % ik_stride else [])
    poses = [trajectory.pose(i) for i in idx]
    qs = tracking_ik(robot.kin, poses, q0)
    if qs is None:  # the small steps got stuck (a limit, a singularity): solve each pose afresh
        qs, why = robot.ik_path(poses, q0)
        if qs is None:
            return None, "", why
    qs[0] = q0  # the primitive starts where the tool is: start exactly where the arm is
    from .dynamics import COMMAND_FRACTION

    lim = robot.session.scene.robot.limits
    share = COMMAND_FRACTION if robot.session.dynamics else 1.0  # motors overshoot their command a little
    vmax, amax = np.asarray(lim.velocity, float) * share, np.asarray(lim.acceleration, float) * share
    path, planner, why = collision_free(robot, qs)
    robot.session.robot.set_q(q0)
    if path is None:
        return None, "", why
    if planner != "primitive":
        timed = time_path(densify(path), vmax, amax, robot.session.dt, jmax=np.asarray(lim.jerk, float))
        return CheckedTiming(timed, timed.duration), planner, ""
    times = np.asarray(trajectory.times, float)[idx]
    return check_timing(timed_in_time(times, qs, robot.session.dt), vmax, amax), planner, ""


TRACK_IK_POSITION = 2e-5  # m: the joint reference is differentiated twice, so its IK must be tight
TRACK_IK_ROTATION = 1e-4  # rad


def tracking_ik(kin, poses: list[np.ndarray], q0: np.ndarray, iterations: int = 30) -> np.ndarray | None:
    """Joint solutions along closely spaced ``poses``, each by damped least squares from the previous one.

    Minimum-norm steps from the previous solution keep the redundant degree of freedom where
    it is, and the tight tolerance keeps the solutions smooth enough to take velocities and
    accelerations from (a loose IK's residual, differentiated twice, is noise of several
    rad/s^2). None when a pose is not reached within ``kin``'s tolerance.
    """
    from .kinematics import _rot_error

    q, out = np.asarray(q0, float), []
    for goal in poses:
        for _ in range(iterations):
            pose = kin.fk(q)
            err = np.concatenate([goal[:3, 3] - pose[:3, 3], _rot_error(goal[:3, :3], pose[:3, :3])])
            if np.linalg.norm(err[:3]) < TRACK_IK_POSITION and np.linalg.norm(err[3:]) < TRACK_IK_ROTATION:
                break
            jac = kin._jacobian(q)
            q = np.clip(q + jac.T @ np.linalg.solve(jac @ jac.T + 1e-4 * np.eye(6), err), kin.lower, kin.upper)
        pose = kin.fk(q)
        if (np.linalg.norm(goal[:3, 3] - pose[:3, 3]) > kin.pos_tol
                or np.linalg.norm(_rot_error(goal[:3, :3], pose[:3, :3])) > kin.rot_tol):
            return None
        out.append(q.copy())
    return np.array(out)
