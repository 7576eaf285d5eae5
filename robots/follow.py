"""``Robot.follow``: the one path from a Cartesian or joint trajectory to executed motion.

:meth:`robots.robot.Robot.follow` plans the motion at once (IK along a
:class:`CartesianTrajectory`, OMPL bridges over colliding stretches) and returns
a :class:`Motion` that nothing has executed yet. A trajectory with its own timing
(``own_timing``: a learned primitive's time-indexed reference) is executed on that
timing; toppra only checks it against the robot's limits and slows down the stretches
that break them (``MotionResult.retimed_fraction``). Any other path is timed by toppra
within :class:`SpeedLimits`. The caller advances it one control tick per
:meth:`Motion.update` (the simulator advances, the safety monitor checks the
sample) until its :class:`MotionStatus` is no longer RUNNING, and may call
:meth:`Motion.stop` between ticks: the robot then brakes to rest with ruckig
(velocity control to zero, a few ticks) and the motion ends PREEMPTED.
:meth:`robots.robot.Robot.run` is the blocking loop for tools.

With ``track`` (a :class:`Tracked` task frame) the frame is polled every tick. When
it moves by more than ``Tracked.min_move`` (or turns by ``min_turn``) and the caller
gave ``Tracked.regenerate``, the rest of the motion is regenerated from the current
tool state for the moved frame, planned like the original, and ruckig bridges from
the current position, velocity and acceleration onto the new reference (jerk-limited,
over at least ``BRIDGE_SECONDS``); without ``regenerate`` the goal is re-solved and
ruckig drives to it. When the frame leaves reach (``Tracked.in_reach()`` is false) the
robot brakes to rest where it is and the motion ends TARGET_LOST.
"""

from __future__ import annotations

import enum
import logging
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Callable

import numpy as np

from .dynamics import command_limits
from .safety import MotionStats
from .timing import NOMINAL_ACCELERATION, NOMINAL_VELOCITY, TimedPath, scaled_limits
from .tracking import OnlineTracker

if TYPE_CHECKING:  # pragma: no cover
    from .description import Limits
    from .robot import Robot

log = logging.getLogger(__name__)

RETARGET_MOVE = 0.01  # m the tracked frame must move before the goal is re-solved
IK_STRIDE = 5  # solve IK every few Cartesian samples; toppra re-times the densified joint path anyway
BRAKE_ACCELERATION = 0.8  # fraction of the robot's acceleration limits used to brake on stop()
TRACK_JERK = 0.5  # fraction of the robot's jerk limits used by ruckig (retargeting and braking)
RETARGET_TURN = np.radians(2.0)  # rad the tracked frame must turn before the motion is regenerated
SETTLED_MOVE, SETTLED_TURN = 1e-3, np.radians(0.2)  # the last bit of a move is reacted to once the frame is still
BRIDGE_SECONDS = 0.3  # s the ruckig bridge onto a regenerated reference takes at least

Regenerate = Callable[[np.ndarray, float, np.ndarray, np.ndarray], "CartesianTrajectory | None"]

OnTick = Callable[[float], None]  # called inside every tick, after the simulator advanced, with the elapsed time


def bridge_limits(limits: tuple, dq: np.ndarray, ddq: np.ndarray, robot: "Limits") -> tuple:
    """Ruckig's limits for a bridge onto a reference state (``dq``, ``ddq``): ``limits`` (velocity,
    acceleration, jerk: dynamics mode's command share), raised joint by joint to what that state needs,
    never above the robot's own limits (None, None, None when even those cannot hold it). The reference
    was timed within the robot's limits, not the command share, and ruckig refuses a target whose
    velocity must run past its limit while the acceleration comes down (|dq| + ddq^2 / 2 jerk)."""
    vmax, amax, jmax = (np.asarray(x, float) for x in limits)
    dq, ddq = np.abs(np.asarray(dq, float)), np.abs(np.asarray(ddq, float))
    v_need = (dq + ddq * ddq / (2.0 * jmax)) * 1.01
    a_need = ddq * 1.01
    v_top, a_top = np.asarray(robot.velocity, float), np.asarray(robot.acceleration, float)
    if np.any(v_need > v_top) or np.any(a_need > a_top):
        return None, None, None
    return np.maximum(vmax, v_need), np.maximum(amax, a_need), jmax


class MotionStatus(enum.Enum):
    """Where a :class:`Motion` is in its life: RUNNING until it ends one of the other ways."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"  # the trajectory was executed to its end
    FAILED = "failed"  # it could not be planned (no IK, no collision-free path, no timing)
    STOPPED = "stopped"  # the safety monitor stopped it (see MotionResult.reason)
    PREEMPTED = "preempted"  # Motion.stop() was called: braked to rest
    TARGET_LOST = "target lost"  # the tracked frame left reach: braked to rest

    @property
    def ended(self) -> bool:
        return self is not MotionStatus.RUNNING


@dataclass
class MotionResult:
    """How a motion went: its status, why, the monitor's figures and the planners' timings."""

    status: MotionStatus
    stats: MotionStats = field(default_factory=MotionStats)
    reason: str = ""
    retargets: int = 0  # goal re-solutions handed to ruckig because the tracked frame moved
    planner: str = ""  # "direct", "primitive", "primitive+RRTConnect", an OMPL planner, ...
    timing: dict = field(default_factory=dict)  # toppra_s, ruckig_update_s (seconds)
    regenerations: int = 0  # times the rest of the motion was regenerated for a moved frame
    regenerated_at: list = field(default_factory=list)  # s: the elapsed time of each regeneration
    retimed_fraction: float | None = None  # share of a learned timing toppra had to slow down (None: toppra timed it all)
    path_rmse: float | None = None  # m: executed tool positions to the nearest point of the Cartesian reference(s)
    tracking_rmse: float | None = None  # m: executed against commanded tool positions (dynamics mode)
    jerk_violations: int = 0  # ticks where a joint's executed jerk exceeded the robot's limit
    executed: np.ndarray | None = None  # (N, 3) tool positions, one per tick

    @property
    def duration(self) -> float:
        return self.stats.duration


@dataclass(frozen=True, eq=False)
class CartesianTrajectory:
    """Tool poses over time: ``positions`` (T, 3) with ``headings`` (T,) or ``orientations`` (T, 3, 3).

    A heading is the tool pointing down with its x axis at that angle about the vertical
    (:func:`robots.cartesian.tool_pose`). With ``own_timing`` the ``times`` are the motion's
    timing (a learned primitive's): it is executed on them, toppra only slows down what
    breaks the robot's limits. Otherwise they are nominal and toppra times the path
    within the speed limits.
    """

    times: np.ndarray
    positions: np.ndarray
    headings: np.ndarray | None = None
    orientations: np.ndarray | None = None
    own_timing: bool = False

    def __post_init__(self) -> None:
        if (self.headings is None) == (self.orientations is None):
            raise ValueError("a CartesianTrajectory needs exactly one of headings or orientations")
        if len(self.positions) < 1 or np.shape(self.positions)[1:] != (3,):
            raise ValueError("positions must be a (T, 3) array with T >= 1")

    def __len__(self) -> int:
        return len(self.positions)

    def pose(self, i: int) -> np.ndarray:
        """The 4x4 tool pose of sample ``i``."""
        from .cartesian import tool_pose

        if self.headings is not None:
            return tool_pose(self.positions[i], float(self.headings[i]))
        g = np.eye(4)
        g[:3, :3] = self.orientations[i]
        g[:3, 3] = self.positions[i]
        return g


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """A joint path ``q`` (T, dof), executed as given (the caller planned it collision-free)."""

    q: np.ndarray


@dataclass(frozen=True)
class SpeedLimits:
    """The speed preference: toppra's limits are the robot's, scaled by a duration factor f.

    Velocity limits are ``velocity_fraction / f`` and acceleration limits
    ``acceleration_fraction / f**2`` of the robot's own (never above them), so the
    time-optimal duration scales by f (slow 1.5, medium 1, quick 0.6 by default).
    """

    duration_factor: float = 1.0
    velocity_fraction: float = NOMINAL_VELOCITY
    acceleration_fraction: float = NOMINAL_ACCELERATION

    def scaled(self, limits: "Limits") -> tuple[np.ndarray, np.ndarray]:
        return scaled_limits(limits, self.duration_factor, self.velocity_fraction, self.acceleration_fraction)


@dataclass(frozen=True)
class Tracked:
    """A task frame the motion's goal is attached to.

    ``frame()`` is its current 4x4 pose, ``in_reach()`` whether the robot may still go
    there (False: brake, TARGET_LOST); with ``retarget`` the motion follows the frame,
    without it the motion only brakes when the frame leaves reach. ``regenerate(frame,
    elapsed, tool_position, tool_velocity)`` returns the rest of the motion for the moved
    frame, from the current tool state (e.g. ``TPHSMM.generate_online``), or None to keep
    the current one; without it the last pose is re-solved and driven to. The frame is
    polled every tick; nothing is done until it moved ``min_move`` metres or turned
    ``min_turn`` radians since the last reaction (and once more when it comes to rest).
    """

    frame: Callable[[], np.ndarray]
    in_reach: Callable[[], bool] = lambda: True
    retarget: bool = True
    min_move: float = RETARGET_MOVE
    regenerate: Regenerate | None = None
    min_turn: float = RETARGET_TURN


class Motion:
    """One planned motion, executed one control tick per :meth:`update`; see the module docstring."""

    def __init__(self, robot: "Robot", timed: TimedPath | None, limits: SpeedLimits, *, track: Tracked | None = None,
                 goal: np.ndarray | None = None, on_tick: OnTick | None = None, planner: str = "",
                 timing: dict | None = None, reason: str = "", reference: np.ndarray | None = None,
                 retimed_seconds: float | None = None, ik_stride: int = IK_STRIDE):
        """A motion along ``timed``; ``timed`` None makes a motion that already FAILED with ``reason``.

        ``reference`` (T, 3) is the Cartesian path the motion should lie on (for ``path_rmse``);
        ``retimed_seconds`` how much of a learned timing toppra slowed down (None: all toppra's).
        """
        self.robot = robot
        self.timed = timed
        self.limits = limits
        self.track = track
        self.on_tick = on_tick
        self._result = MotionResult(MotionStatus.RUNNING, reason=reason, planner=planner, timing=dict(timing or {}))
        self._references = [] if reference is None else [np.asarray(reference, float)]
        self._retimed = retimed_seconds
        self._ik_stride = ik_stride
        self._tool: list[np.ndarray] = []
        self._commanded: list[np.ndarray] = []
        self._next: tuple[TimedPath, int] | None = None  # the regenerated reference the bridge leads onto
        self._planned = timed.duration if timed is not None else 0.0
        self._status = MotionStatus.RUNNING
        self._t = 0.0
        self._k = 1
        self._tracker: OnlineTracker | None = None
        self._brake: OnlineTracker | None = None
        self._stopping: str | None = None
        self._lost = False
        if timed is None:
            self._end(MotionStatus.FAILED, reason)
            return
        s = robot.session
        self._state = (timed.q[0], timed.dq[0], timed.ddq[0])
        robot.monitor.reset(timed.q[0], s.robot.tool_pose()[:3, 3])
        self._vmax, self._amax = limits.scaled(s.scene.robot.limits)
        self._jmax = np.asarray(s.scene.robot.limits.jerk) * TRACK_JERK
        if s.dynamics:  # the motors must be able to follow what ruckig commands (robots.dynamics.command_limits)
            _, _, self._jmax = command_limits(self._vmax, self._amax, self._jmax)
        self._goal = goal  # the final tool pose, held relative to the tracked frame
        self._last_frame = self._goal_local = self._seen_frame = None
        if track is not None and goal is not None:
            frame = track.frame()
            self._last_frame = frame.copy()
            self._goal_local = np.linalg.inv(frame) @ goal
        if len(timed.t) <= 1:  # nothing to move
            self._end(MotionStatus.SUCCEEDED)

    # ------------------------------------------------------------------ properties
    @property
    def status(self) -> MotionStatus:
        return self._status

    @property
    def elapsed(self) -> float:
        """Simulated seconds executed so far."""
        return self._t

    @property
    def duration(self) -> float:
        """The planned duration, updated when the motion is regenerated (not by retargeting or braking)."""
        return self._planned

    @property
    def progress(self) -> float:
        """``elapsed / duration``, at most 1."""
        return min(1.0, self._t / self.duration) if self.duration > 0 else 1.0

    @property
    def target_lost(self) -> bool:
        """True once the tracked frame left reach (the robot is braking, or at rest)."""
        return self._lost

    @property
    def result(self) -> MotionResult:
        """The result so far (final once :attr:`status` has ended)."""
        self._result.status = self._status
        return self._result

    # ------------------------------------------------------------------ life cycle
    def update(self) -> MotionStatus:
        """Advance exactly one control tick (sample, simulator step, safety check, retarget)."""
        if self._status.ended:
            return self._status
        robot, s = self.robot, self.robot.session
        self._t += s.dt
        if self._brake is not None:
            st = self._brake.step()
            q, dq, ddq = st.q, st.dq, st.ddq
        elif self._tracker is None:
            k = self._k
            q, dq, ddq = self.timed.q[k], self.timed.dq[k], self.timed.ddq[k]
            self._k += 1
        else:
            st = self._tracker.step()
            q, dq, ddq = st.q, st.dq, st.ddq
            if self._tracker.finished and self._next is not None:  # bridged onto the regenerated reference
                self.timed, self._k = self._next
                self._tracker = self._next = None
        self._count_jerk(ddq)
        s.command(q, dq)
        s.advance()
        if self.on_tick is not None:
            self.on_tick(self._t)
        self._state = (q, dq, ddq)
        self._commanded.append(q)
        tool = s.robot.tool_pose()[:3, 3]
        self._tool.append(tool)
        dist = robot.checker.monitored_person_distance(len(self._tool) + 1)
        bad = robot.monitor.check(self._t, s.robot.q() if s.dynamics else q, tool, dist)
        if bad and robot.stop_on_violation:
            self._end(MotionStatus.STOPPED, bad[0].describe())
            return self._status
        if self._brake is None:
            self._follow_frame(q)
        if self._brake is not None:
            if self._brake.finished:
                self._end(MotionStatus.PREEMPTED, self._stopping or "")
        elif self._tracker is not None:
            if self._tracker.finished:
                self._end(MotionStatus.TARGET_LOST if self._lost else MotionStatus.SUCCEEDED,
                          "the target left reach: the robot stopped" if self._lost else "")
        elif self._k >= len(self.timed.t):
            self._end(MotionStatus.SUCCEEDED)
        return self._status

    def stop(self, reason: str) -> None:
        """Brake to rest (ruckig to zero velocity over the next few :meth:`update` calls), then PREEMPTED.

        A motion that has not moved yet ends PREEMPTED at once; an ended motion is left as it is.
        """
        if self._status.ended or self._brake is not None:
            return
        self._stopping = reason or "stopped"
        s = self.robot.session
        if self._t == 0.0:
            self._end(MotionStatus.PREEMPTED, self._stopping)
            return
        lim = s.scene.robot.limits
        vmax, amax, jmax = np.asarray(lim.velocity), np.asarray(lim.acceleration) * BRAKE_ACCELERATION, self._jmax
        if s.dynamics:
            vmax, amax, jmax = command_limits(lim.velocity, lim.acceleration, self._jmax)
        self._brake = OnlineTracker(len(self._state[0]), s.dt, vmax, amax, jmax)
        self._brake.start(*self._state)
        self._brake.brake()
        log.debug("motion stopped at %.2f s: %s", self._t, reason)

    # ------------------------------------------------------------------ internals
    def _count_jerk(self, ddq: np.ndarray) -> None:
        jerk = np.abs(np.asarray(ddq) - self._state[2]) / self.robot.session.dt
        self._result.jerk_violations += int(np.any(jerk > np.asarray(self.robot.session.scene.robot.limits.jerk)))

    def _follow_frame(self, q: np.ndarray) -> None:
        """React to the tracked frame: regenerate or retarget when it moved, brake when it left reach."""
        track = self.track
        if track is None or self._last_frame is None or self._lost:
            return
        now = track.frame()
        moved = float(np.linalg.norm(now[:3, 3] - self._last_frame[:3, 3]))
        turn = np.arccos(np.clip((np.trace(now[:3, :3].T @ self._last_frame[:3, :3]) - 1) / 2, -1.0, 1.0))
        # react every min_move / min_turn while the frame moves, and once more where it comes to rest
        settled = self._seen_frame is not None and np.allclose(now, self._seen_frame, atol=1e-9)
        self._seen_frame = now.copy()
        far = moved >= track.min_move or turn >= track.min_turn
        if not far and not (settled and (moved > SETTLED_MOVE or turn > SETTLED_TURN)):
            return
        if not track.in_reach():
            self._last_frame = now.copy()
            self._lost = True
            self._next = None
            self._retarget(q)  # brake to a stop where we are
            return
        self._last_frame = now.copy()
        if not track.retarget:
            return
        if track.regenerate is not None:
            self._regenerate(now, q)
            return
        if self._goal_local is None:
            return
        goal = self._goal.copy()
        goal[:3, 3] = (now @ self._goal_local)[:3, 3]  # the goal's position follows, its orientation is kept
        s = self.robot.session
        with s.kept_state():
            res = self.robot.kin.ik(goal, rest=q, seed=q, restarts=0)
        if res.success:
            self._retarget(res.q)
            self._result.retargets += 1

    def _regenerate(self, frame: np.ndarray, q: np.ndarray) -> None:
        """The rest of the motion for the moved frame, planned from here; ruckig bridges onto it (nothing
        changes when the caller's ``regenerate`` declines or its motion cannot be executed)."""
        from .cartesian import learned_motion
        from .tracking import OnlineTracker

        s = self.robot.session
        tool = self._tool[-1]
        velocity = (tool - self._tool[-2]) / s.dt if len(self._tool) > 1 else np.zeros(3)
        traj = self.track.regenerate(frame, self._t, tool, velocity)
        if traj is None:
            return
        with s.kept_state():
            checked, _, why = learned_motion(self.robot, traj, q, self._ik_stride)
        if checked is None:
            log.debug("regenerated motion not executable (%s)", why)
            return
        new = checked.timed
        m = min(len(new.t) - 1, int(round(BRIDGE_SECONDS / s.dt)))
        lim = s.scene.robot.limits
        vmax, amax, jmax = np.asarray(lim.velocity), np.asarray(lim.acceleration), self._jmax
        if s.dynamics:
            vmax, amax, jmax = bridge_limits(command_limits(lim.velocity, lim.acceleration, self._jmax),
                                             new.dq[m], new.ddq[m], lim)
            if vmax is None:
                log.debug("regenerated motion declined: its bridge target is beyond the robot's limits")
                return
        self._tracker = OnlineTracker(len(q), s.dt, vmax, amax, jmax)
        self._tracker.start(*self._state)
        self._tracker.retarget(new.q[m], new.dq[m], new.ddq[m], min_duration=BRIDGE_SECONDS)
        self._next = (new, m + 1)
        self._references.append(np.asarray(traj.positions, float))
        self._retimed = None if self._retimed is None else self._retimed + checked.retimed_seconds
        self._planned = self._t + BRIDGE_SECONDS + new.duration - new.t[m]
        self._result.regenerations += 1
        self._result.regenerated_at.append(self._t)

    def _retarget(self, q_goal: np.ndarray) -> None:
        if self._tracker is None:
            self._tracker = OnlineTracker(len(q_goal), self.robot.session.dt, self._vmax, self._amax, self._jmax)
            self._tracker.start(*self._state)
        self._tracker.retarget(q_goal)

    def _end(self, status: MotionStatus, reason: str = "") -> None:
        self._status = status
        r = self._result
        r.status, r.reason = status, reason or r.reason
        if self.timed is not None:
            r.stats = self.robot.monitor.stats
            self._measure_path(r)
        times = [t for tr in (self._tracker, self._brake) if tr is not None for t in tr.update_times]
        if times:
            r.timing["ruckig_update_s"] = float(np.median(times))

    def _measure_path(self, r: MotionResult) -> None:
        """Executed path against the reference(s) and, in dynamics mode, against the commanded motion."""
        if not self._tool:
            return
        executed = np.array(self._tool)
        r.executed = executed
        if self._references:
            ref = np.vstack(self._references)
            d2 = np.min(np.sum((executed[:, None, :] - ref[None, :, :]) ** 2, axis=2), axis=1)
            r.path_rmse = float(np.sqrt(np.mean(d2)))
        if self._retimed is not None and self._t > 0:
            r.retimed_fraction = float(min(1.0, self._retimed / self._t))
        s = self.robot.session
        if s.dynamics:
            with s.kept_state():
                commanded = np.array([self.robot.kin.fk(q)[:3, 3] for q in self._commanded])
            r.tracking_rmse = float(np.sqrt(np.mean(np.sum((executed - commanded) ** 2, axis=1))))
