"""Online jerk-limited tracking with ruckig: move from the current (q, dq, ddq) to a target that may change.

When a task frame moves during a motion, the executive retargets: ruckig plans a
time-optimal jerk-limited motion from the robot's current position, velocity and
acceleration, so there is no jump in any of them at the switch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class TrackerState:
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray


class OnlineTracker:
    """A ruckig instance with one control cycle ``dt``; call :meth:`retarget` any time, :meth:`step` each cycle."""

    def __init__(self, dof: int, dt: float, vmax: np.ndarray, amax: np.ndarray, jmax: np.ndarray):
        from ruckig import InputParameter, OutputParameter, Ruckig

        self.dof, self.dt = dof, dt
        self._otg = Ruckig(dof, dt)
        self._inp = InputParameter(dof)
        self._out = OutputParameter(dof)
        self._inp.max_velocity = list(map(float, vmax))
        self._inp.max_acceleration = list(map(float, amax))
        self._inp.max_jerk = list(map(float, jmax))
        self.finished = True
        self.update_times: list[float] = []  # every cycle (mostly sampling a computed trajectory)
        self.retarget_times: list[float] = []  # the first cycle after a retarget: a full recomputation
        self._fresh = False

    def start(self, q: np.ndarray, dq: np.ndarray | None = None, ddq: np.ndarray | None = None) -> None:
        z = [0.0] * self.dof
        self._inp.current_position = list(map(float, q))
        self._inp.current_velocity = z if dq is None else list(map(float, dq))
        self._inp.current_acceleration = z if ddq is None else list(map(float, ddq))

    def retarget(self, q_target: np.ndarray, dq_target: np.ndarray | None = None, ddq_target: np.ndarray | None = None,
                 min_duration: float | None = None) -> None:
        """Move to ``q_target`` arriving with ``dq_target`` / ``ddq_target`` (rest by default), taking at least
        ``min_duration`` seconds when given (a bridge onto a moving reference spreads its jerk over that time)."""
        z = [0.0] * self.dof
        if min_duration is not None:
            self._inp.minimum_duration = float(min_duration)
        self._inp.target_position = list(map(float, q_target))
        self._inp.target_velocity = z if dq_target is None else list(map(float, dq_target))
        self._inp.target_acceleration = z if ddq_target is None else list(map(float, ddq_target))
        self.finished = False
        self._fresh = True

    def brake(self) -> None:
        """Come to rest as fast as the limits allow: velocity control to zero, each joint on its own."""
        from ruckig import ControlInterface, Synchronization

        z = [0.0] * self.dof
        self._inp.control_interface = ControlInterface.Velocity
        self._inp.synchronization = Synchronization.No
        self._inp.target_velocity = z
        self._inp.target_acceleration = z
        self.finished = False
        self._fresh = True

    def step(self) -> TrackerState:
        """Advance one cycle; ``finished`` turns true when the target state is reached."""
        import time

        from ruckig import Result

        t0 = time.perf_counter()
        res = self._otg.update(self._inp, self._out)
        self.update_times.append(time.perf_counter() - t0)
        if self._fresh:
            self.retarget_times.append(self.update_times[-1])
            self._fresh = False
        if res not in (Result.Working, Result.Finished):
            raise RuntimeError(f"ruckig failed: {res}")
        state = TrackerState(np.array(self._out.new_position), np.array(self._out.new_velocity), np.array(self._out.new_acceleration))
        self._out.pass_to_input(self._inp)
        self.finished = res == Result.Finished
        return state

    @property
    def state(self) -> TrackerState:
        return TrackerState(np.array(self._inp.current_position), np.array(self._inp.current_velocity),
                            np.array(self._inp.current_acceleration))
