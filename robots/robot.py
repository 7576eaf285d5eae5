"""The robot as the executive sees it: follow a trajectory, transit, grasp, release, under the monitor.

:meth:`Robot.follow` is the one path from a Cartesian or joint trajectory to
executed motion (see :mod:`robots.follow`): it plans (IK, OMPL bridges where the
direct way is blocked), keeps a learned primitive's own timing where the robot's
limits allow it (toppra re-times only what breaks them; other paths are timed by
toppra within the speed-scaled limits) and returns a :class:`~robots.follow.Motion`
that the caller advances one control tick per ``update()`` in the session, under the
safety monitor, regenerating or retargeting online (ruckig) when a tracked frame
moves. :meth:`Robot.run` is the blocking loop.
"""

from __future__ import annotations

import logging
from typing import Callable

import numpy as np

from .cartesian import collision_free, nearest_heading, tool_pose  # noqa: F401  (re-exported helpers)
from .collision import CollisionChecker
from .follow import (IK_STRIDE, CartesianTrajectory, JointTrajectory, Motion, MotionResult, MotionStatus, OnTick,
                     SpeedLimits, Tracked)
from .kinematics import Kinematics
from .safety import SafetyMonitor
from .sim import SimSession
from .timing import densify, time_path
from .transit import plan_transit

log = logging.getLogger(__name__)

Tick = OnTick  # called inside each control tick with the motion's elapsed time

__all__ = ["Robot", "Motion", "MotionResult", "MotionStatus", "CartesianTrajectory", "JointTrajectory",
           "SpeedLimits", "Tracked"]


class Robot:
    """Motion services for the robot of one :class:`SimSession`."""

    def __init__(self, session: SimSession, rng: np.random.Generator, planner: str = "RRTConnect",
                 plan_time: float = 1.0, stop_on_violation: bool = True):
        self.session = session
        self.rng = rng
        self.kin = Kinematics(session.robot)
        self.checker = CollisionChecker(session, session.scene.scene_margin, session.scene.person_margin)
        self.monitor = SafetyMonitor(session.scene.robot.limits, session.dt, session.scene.person_margin * 0.5)
        self.planner, self.plan_time = planner, plan_time
        self.stop_on_violation = stop_on_violation
        d = session.scene.robot
        self.lower, self.upper = np.array(d.limits.lower), np.array(d.limits.upper)

    # ------------------------------------------------------------------ planning
    def ik_path(self, poses: list[np.ndarray], q0: np.ndarray) -> tuple[np.ndarray | None, str]:
        """Joint path through the tool poses, each IK seeded by and pulled toward the previous solution.

        Using the previous solution as the rest pose keeps the redundant degree of freedom where
        it is (no drift toward home, no branch flips), so the joint path is as smooth as the poses.
        """
        qs, q, why = [], np.asarray(q0, float), ""
        for k, pose in enumerate(poses):
            res = self.kin.ik(pose, rest=q, seed=q, restarts=0 if k else 3, rng=self.rng, solver_iterations=20 if k else 100)
            if not res.success:
                why = f"no IK solution for waypoint {k} (position error {res.position_error:.3f} m)"
                break
            if k and np.max(np.abs(res.q - q)) > 0.5:
                why = f"IK jumps between waypoints {k - 1} and {k} (the path passes near a singularity or limit)"
                break
            qs.append(res.q)
            q = res.q
        self.session.robot.set_q(q0)  # IK moved the model: the robot stays where it is
        self.session.sync()
        return (None, why) if why else (np.array(qs), "")

    def transit_path(self, q_goal: np.ndarray) -> tuple[np.ndarray | None, str, str]:
        q0 = self.session.robot.q()
        res = plan_transit(self.checker.valid, q0, q_goal, self.lower, self.upper, self.rng, self.planner, self.plan_time)
        self.session.robot.set_q(q0)
        self.session.sync()
        return (res.path if res.success else None), res.reason, res.planner

    # ------------------------------------------------------------------ execution
    def follow(self, trajectory: CartesianTrajectory | JointTrajectory, limits: SpeedLimits | float = SpeedLimits(),
               track: Tracked | None = None, on_tick: OnTick | None = None, ik_stride: int = IK_STRIDE) -> Motion:
        """Plan ``trajectory`` and return its :class:`Motion`, not yet executed (FAILED if it cannot be planned).

        A :class:`CartesianTrajectory` with ``own_timing`` is executed on its own time stamps
        (:func:`robots.cartesian.learned_motion`). Any other starts at the robot's current configuration: IK every
        ``ik_stride`` samples (each seeded by and pulled toward the previous solution), colliding
        stretches bridged by OMPL, the joint path densified; a :class:`JointTrajectory` is taken
        as given. Both are timed by toppra within ``limits`` (a :class:`SpeedLimits` or a bare
        duration factor). ``track`` attaches the goal (the last pose) to a moving frame;
        ``on_tick(elapsed)`` runs inside every tick after the simulator advanced and before the
        safety check (a simulated person moves there). Nothing moves until ``Motion.update()``.
        """
        if not isinstance(limits, SpeedLimits):
            limits = SpeedLimits(float(limits))
        if isinstance(trajectory, CartesianTrajectory) and trajectory.own_timing:
            return self._follow_learned(trajectory, limits, track, on_tick, ik_stride)
        goal, planner = None, ""
        if isinstance(trajectory, JointTrajectory):
            path = np.asarray(trajectory.q, float)
            if track is not None:
                raise ValueError("a joint trajectory cannot track a frame: give a CartesianTrajectory")
        else:
            s = self.session
            q0 = s.robot.q()
            n = len(trajectory)
            idx = list(range(0, n, ik_stride)) + ([n - 1] if (n - 1) % ik_stride else [])
            qs, why = self.ik_path([trajectory.pose(i) for i in idx], q0)
            if qs is None:
                return Motion(self, None, limits, reason=why)
            path, planner, why = collision_free(self, np.vstack([q0, qs]))
            s.robot.set_q(q0)
            s.sync()
            if path is None:
                return Motion(self, None, limits, reason=why)
            path = densify(path)
            goal = trajectory.pose(n - 1)
        vmax, amax = limits.scaled(self.session.scene.robot.limits)
        try:
            timed = time_path(path, vmax, amax, self.session.dt, jmax=self.session.scene.robot.limits.jerk)
        except RuntimeError as exc:
            return Motion(self, None, limits, planner=planner, reason=str(exc))
        reference = trajectory.positions if isinstance(trajectory, CartesianTrajectory) else None
        return Motion(self, timed, limits, track=track, goal=goal, on_tick=on_tick, planner=planner,
                      timing={"toppra_s": timed.solve_time}, reference=reference)

    def _follow_learned(self, trajectory: CartesianTrajectory, limits: SpeedLimits, track: Tracked | None,
                        on_tick: OnTick | None, ik_stride: int) -> Motion:
        """A trajectory with its own timing: executed on it, toppra only slows down what breaks the limits."""
        from .cartesian import learned_motion

        s = self.session
        checked, planner, why = learned_motion(self, trajectory, s.robot.q(), ik_stride)
        s.sync()
        if checked is None:
            return Motion(self, None, limits, reason=why)
        return Motion(self, checked.timed, limits, track=track, goal=trajectory.pose(len(trajectory) - 1),
                      on_tick=on_tick, planner=planner, timing={"toppra_s": checked.timed.solve_time},
                      reference=trajectory.positions, retimed_seconds=checked.retimed_seconds, ik_stride=ik_stride)

    def run(self, motion: Motion, on_tick: Callable[[Motion], None] | None = None) -> MotionResult:
        """Execute ``motion`` to its end; ``on_tick(motion)`` after every control tick (it may call ``motion.stop``)."""
        while not motion.update().ended:
            if on_tick is not None:
                on_tick(motion)
        return motion.result

    def transit_motion(self, q_goal: np.ndarray, limits: SpeedLimits | float = SpeedLimits(),
                       on_tick: OnTick | None = None) -> Motion:
        """A collision-free joint-space motion to ``q_goal`` (OMPL when the direct way is blocked)."""
        path, reason, planner = self.transit_path(q_goal)
        if path is None:
            return Motion(self, None, SpeedLimits(), planner=planner, reason=reason)
        motion = self.follow(JointTrajectory(densify(path)), limits, on_tick=on_tick)
        motion.result.planner = planner
        return motion

    def transit(self, q_goal: np.ndarray, duration_factor: float = 1.0, on_tick: OnTick | None = None) -> MotionResult:
        """:meth:`transit_motion` run to its end."""
        return self.run(self.transit_motion(q_goal, duration_factor, on_tick))

    def execute_path(self, path: np.ndarray, duration_factor: float, on_tick: OnTick | None = None) -> MotionResult:
        """``run(follow(JointTrajectory(path), duration_factor))``: kept for callers of the blocking form."""
        return self.run(self.follow(JointTrajectory(path), duration_factor, on_tick=on_tick))

    # ------------------------------------------------------------------ gripper
    def grasp(self, name: str) -> None:
        self.session.attach(name)

    def release(self, name: str, onto_person_frame: str | None = None) -> None:
        self.session.detach(name, onto_person_frame)
