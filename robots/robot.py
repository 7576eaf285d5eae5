"""The robot as the executive sees it: transit, follow a Cartesian path, grasp, release, under the monitor.

Each motion is planned (IK, OMPL when the direct way is blocked), timed by toppra
within the speed-scaled limits and executed tick by tick in the session with the
safety monitor. A ``retarget`` callback may hand in a new goal configuration while
the motion runs (a frame moved); execution then switches to ruckig tracking from
the current position, velocity and acceleration.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .collision import CollisionChecker
from .kinematics import Kinematics
from .safety import MotionStats, SafetyMonitor
from .sim import SimSession
from .timing import TimedPath, densify, scaled_limits, time_path
from .tracking import OnlineTracker
from .transit import plan_transit

log = logging.getLogger(__name__)

Tick = Callable[[float], None]  # called after each control tick with the motion's elapsed time
Retarget = Callable[[float], "np.ndarray | None"]  # a new goal configuration, or None to keep going


@dataclass
class MotionResult:
    status: str  # done | stopped | failed
    stats: MotionStats = field(default_factory=MotionStats)
    reason: str = ""
    retargets: int = 0
    planner: str = ""
    timing: dict = field(default_factory=dict)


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
        qs, q = [], np.asarray(q0, float)
        for k, pose in enumerate(poses):
            res = self.kin.ik(pose, rest=q, seed=q, restarts=0 if k else 3, rng=self.rng, solver_iterations=20 if k else 100)
            if not res.success:
                return None, f"no IK solution for waypoint {k} (position error {res.position_error:.3f} m)"
            if k and np.max(np.abs(res.q - q)) > 0.5:
                return None, f"IK jumps between waypoints {k - 1} and {k} (the path passes near a singularity or limit)"
            qs.append(res.q)
            q = res.q
        self.session.robot.set_q(q0)
        self.session.sync()
        return np.array(qs), ""

    def transit_path(self, q_goal: np.ndarray) -> tuple[np.ndarray | None, str, str]:
        q0 = self.session.robot.q()
        res = plan_transit(self.checker.valid, q0, q_goal, self.lower, self.upper, self.rng, self.planner, self.plan_time)
        self.session.robot.set_q(q0)
        self.session.sync()
        return (res.path if res.success else None), res.reason, res.planner

    # ------------------------------------------------------------------ execution
    def transit(self, q_goal: np.ndarray, duration_factor: float = 1.0, on_tick: Tick | None = None) -> MotionResult:
        path, reason, planner = self.transit_path(q_goal)
        if path is None:
            return MotionResult("failed", reason=reason, planner=planner)
        result = self.execute_path(densify(path), duration_factor, on_tick)
        result.planner = planner
        return result

    def execute_path(self, path: np.ndarray, duration_factor: float, on_tick: Tick | None = None,
                     retarget: Retarget | None = None, on_plan: Callable[[float], None] | None = None) -> MotionResult:
        """Time ``path`` with toppra and execute it; ``on_plan`` hears the planned duration first."""
        vmax, amax = scaled_limits(self.session.scene.robot.limits, duration_factor)
        timed = time_path(path, vmax, amax, self.session.dt)
        if on_plan is not None:
            on_plan(timed.duration)
        res = self.execute(timed, duration_factor, on_tick, retarget)
        res.timing["toppra_s"] = timed.solve_time
        return res

    def execute(self, timed: TimedPath, duration_factor: float, on_tick: Tick | None = None,
                retarget: Retarget | None = None) -> MotionResult:
        s = self.session
        robot = s.robot
        self.monitor.reset(timed.q[0], robot.tool_pose()[:3, 3])
        vmax, amax = scaled_limits(s.scene.robot.limits, duration_factor)
        jmax = np.asarray(s.scene.robot.limits.jerk) * 0.5
        tracker: OnlineTracker | None = None
        result = MotionResult("done")
        k, t = 1, 0.0
        prev = (timed.q[0], timed.dq[0], timed.ddq[0])
        while True:
            if tracker is None and k >= len(timed.t):
                break
            if tracker is not None and tracker.finished:
                break
            t += s.dt
            if tracker is None:
                q, dq, ddq = timed.q[k], timed.dq[k], timed.ddq[k]
                k += 1
            else:
                st = tracker.step()
                q, dq, ddq = st.q, st.dq, st.ddq
            robot.set_q(q)
            s.sync()
            s.advance()
            if on_tick is not None:
                on_tick(t)
            # every tick: anything within 0.2 m exactly; every 10th tick: the true clearance up to 1 m
            horizon = 1.0 if k % 10 == 0 else 0.2
            dist = self.checker.person_distance(horizon=horizon)
            if dist >= horizon:  # nothing within the horizon: unknown beyond it, not "at" it
                dist = float("inf") if horizon < 1.0 else horizon
            bad = self.monitor.check(t, q, robot.tool_pose()[:3, 3], dist)
            if bad and self.stop_on_violation:
                result.status, result.reason = "stopped", bad[0].describe()
                break
            if retarget is not None:
                new_goal = retarget(t)
                if new_goal is not None:
                    if tracker is None:
                        tracker = OnlineTracker(len(q), s.dt, vmax, amax, jmax)
                        tracker.start(q, dq, ddq)
                    tracker.retarget(new_goal)
                    result.retargets += 1
            prev = (q, dq, ddq)
        del prev
        result.stats = self.monitor.stats
        if tracker is not None:
            result.timing["ruckig_update_s"] = float(np.median(tracker.update_times)) if tracker.update_times else 0.0
        return result

    # ------------------------------------------------------------------ gripper
    def grasp(self, name: str) -> None:
        self.session.attach(name)

    def release(self, name: str, onto_person_frame: str | None = None) -> None:
        self.session.detach(name, onto_person_frame)
