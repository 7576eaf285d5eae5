"""Time-optimal parameterisation of a joint path with toppra, within speed-scaled limits.

A speed level enters as a duration factor f (slow 1.5, medium 1, quick 0.6 by
default): velocity limits are divided by f and acceleration limits by f^2, which
makes the time-optimal duration scale by exactly f while both limits are active.
"""

from __future__ import annotations

import functools
import logging
from dataclasses import dataclass

import numpy as np

from .description import Limits

log = logging.getLogger(__name__)

NOMINAL_VELOCITY = 0.35  # fraction of the robot's velocity limits at duration factor 1
NOMINAL_ACCELERATION = 0.2  # fraction of its acceleration limits at duration factor 1


@dataclass(frozen=True)
class TimedPath:
    t: np.ndarray  # (N,)
    q: np.ndarray  # (N, dof)
    dq: np.ndarray
    ddq: np.ndarray
    solve_time: float  # seconds in toppra
    gridpoints: int

    @property
    def duration(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0


def scaled_limits(limits: Limits, duration_factor: float, velocity_fraction: float = NOMINAL_VELOCITY,
                  acceleration_fraction: float = NOMINAL_ACCELERATION) -> tuple[np.ndarray, np.ndarray]:
    """Velocity and acceleration limits for a duration factor, never above the robot's own."""
    v = np.minimum(np.asarray(limits.velocity) * velocity_fraction / duration_factor, limits.velocity)
    a = np.minimum(np.asarray(limits.acceleration) * acceleration_fraction / duration_factor**2, limits.acceleration)
    return v, a


def densify(path: np.ndarray, step: float = 0.05) -> np.ndarray:
    """Insert waypoints so consecutive ones differ by at most ``step`` rad (keeps the spline on the segments)."""
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        n = max(1, int(np.ceil(np.max(np.abs(b - a)) / step)))
        out += [a + (b - a) * s for s in np.linspace(0, 1, n + 1)[1:]]
    return np.array(out)


@functools.lru_cache(maxsize=32)
def _constraints(vmax: tuple[float, ...], amax: tuple[float, ...]):
    """toppra's limit constraints, built once per limit set (their constructors format arrays for logging)."""
    import toppra.constraint as constraint

    v, a = np.array(vmax), np.array(amax)
    return (constraint.JointVelocityConstraint(np.column_stack([-v, v])),
            constraint.JointAccelerationConstraint(np.column_stack([-a, a])))


def resample(path: np.ndarray, step: float) -> np.ndarray:
    """Points evenly spaced by joint-space arc length along the polyline (start and end kept)."""
    path = np.asarray(path, dtype=float)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    total = float(seg.sum())
    if total < 1e-9:
        return path[:1]
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    n = max(10, int(np.ceil(total / step)) + 1)
    targets = np.linspace(0.0, total, n)
    return np.column_stack([np.interp(targets, cum, path[:, j]) for j in range(path.shape[1])])


def time_path(path: np.ndarray, vmax: np.ndarray, amax: np.ndarray, dt: float = 0.01,
              gridpoints: int | None = None, jmax: np.ndarray | None = None, check: bool = True) -> TimedPath:
    """Time-optimal timing of ``path`` (N, dof) under symmetric limits, sampled every ``dt``.

    toppra enforces the limits only at its grid points; between them, where the path bends
    sharply (the corners of an OMPL path), the joint accelerations can run several times past
    them. So the samples are checked as the safety monitor sees them (finite differences at
    ``dt``, from rest, against ``vmax``, ``amax`` and ``jmax`` when given), the grid is refined
    where they break a limit and the path re-timed, and only if that does not suffice are
    toppra's limits tightened by the remaining overshoot (:func:`_checked_toppra`). toppra is
    given HEADROOM of the limits, so that a smooth path passes at the first solve. ``check``
    False returns toppra's timing within the full limits, unchecked (to measure one solve).
    """
    logging.getLogger("toppra").setLevel(logging.WARNING)
    path = np.asarray(path, dtype=float)
    # resample uniformly by joint-space arc length: a primitive's samples cluster where it is slow
    # (start, end) and their noise on a non-uniform spline makes large second derivatives that
    # toppra's piecewise-constant acceleration cannot follow between grid points
    path = resample(path, 0.02)
    if len(path) < 2:  # nothing to move
        z = np.zeros_like(path[:1])
        return TimedPath(np.zeros(1), path[:1], z, z, 0.0, 0)
    import toppra as ta

    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s /= s[-1]
    spline = ta.SplineInterpolator(s, path, bc_type="clamped")
    n_grid = gridpoints or max(50, min(400, 4 * len(path)))
    return _checked_toppra(spline, np.linspace(0.0, 1.0, n_grid + 1), np.asarray(vmax, float),
                           np.asarray(amax, float), dt, jmax, check)


HEADROOM = 0.97  # of the limits toppra is given: on a smooth path the overshoot between grid points stays inside
REFINE_SPLIT = 4  # a grid interval near a sample beyond a limit is split into this many
REFINE_ROUNDS = 4  # grid refinements before toppra's limits are tightened instead
MAX_GRIDPOINTS = 6000  # toppra's cost grows linearly with the grid: a refinement stops here


def sample_overshoot(q: np.ndarray, dt: float, vmax: np.ndarray, amax: np.ndarray,
                     jmax: np.ndarray | None = None) -> np.ndarray:
    """Per sample of ``q`` (N, dof): the largest ratio of a joint's velocity, acceleration or jerk to its limit.

    The derivatives are finite differences at ``dt`` from rest at ``q[0]``, as the safety monitor
    (:class:`robots.safety.SafetyMonitor`) computes them from the commanded samples.
    """
    h = np.vstack([np.repeat(q[:1], 3, axis=0), q])
    ratios = [np.abs(np.diff(h, 1, axis=0)[2:]) / dt / vmax, np.abs(np.diff(h, 2, axis=0)[1:]) / dt**2 / amax]
    if jmax is not None:
        ratios.append(np.abs(np.diff(h, 3, axis=0)) / dt**3 / jmax)
    return np.max(np.hstack(ratios), axis=1)


def _refined(grid: np.ndarray, sd: np.ndarray, bad_times: np.ndarray) -> np.ndarray:
    """``grid`` with the intervals around ``bad_times`` (and their neighbours) split into REFINE_SPLIT."""
    # the time at each grid point under toppra's constant path acceleration between them
    dts = 2.0 * np.diff(grid) / np.maximum(sd[1:] + sd[:-1], 1e-12)
    t_grid = np.concatenate([[0.0], np.cumsum(dts)])
    hit = np.clip(np.searchsorted(t_grid, bad_times) - 1, 0, len(grid) - 2)
    marked = np.unique(np.clip(np.concatenate([hit - 1, hit, hit + 1]), 0, len(grid) - 2))
    extra = [grid[i] + (grid[i + 1] - grid[i]) * np.arange(1, REFINE_SPLIT) / REFINE_SPLIT for i in marked]
    return np.unique(np.concatenate([grid, *extra]))


def _checked_toppra(spline, grid: np.ndarray, vmax: np.ndarray, amax: np.ndarray, dt: float,
                    jmax: np.ndarray | None, check: bool = True) -> TimedPath:
    """toppra on ``grid``, its samples checked (:func:`sample_overshoot`) and the grid refined until they pass."""
    import time

    import toppra.algorithm as algo

    room = HEADROOM if check else 1.0
    v_use, a_use, solve, rounds = vmax * room, amax * room, 0.0, 0
    for _ in range(REFINE_ROUNDS + 8):
        pc_v, pc_a = _constraints(tuple(map(float, v_use)), tuple(map(float, a_use)))
        instance = algo.TOPPRA([pc_v, pc_a], spline, gridpoints=grid, parametrizer="ParametrizeConstAccel")
        t0 = time.perf_counter()
        traj = instance.compute_trajectory(0.0, 0.0)
        solve += time.perf_counter() - t0
        if traj is None:
            raise RuntimeError("toppra found no parameterisation within the limits")
        duration = float(traj.duration)
        n = max(2, int(np.ceil(duration / dt)) + 1)
        t = np.linspace(0.0, duration, n)
        timed = TimedPath(t, traj(t), traj(t, 1), traj(t, 2), solve, len(grid) - 1)
        if not check:
            return timed
        over = sample_overshoot(timed.q, float(t[1] - t[0]), vmax, amax, jmax)
        if over.max() <= 1.0:
            return timed
        if rounds < REFINE_ROUNDS and len(grid) < MAX_GRIDPOINTS:  # toppra missed a bend between grid points
            grid = _refined(grid, instance.problem_data.sd_vec, t[over > 1.0])
            rounds += 1
        else:  # what the grid cannot catch: slower everywhere, by a duration factor that cancels the overshoot
            f = np.sqrt(over.max() * 1.01)
            v_use, a_use = v_use / f, a_use / f**2
        log.debug("toppra's timing breaks the limits by %.2fx between grid points: re-timed", over.max())
    raise RuntimeError("toppra's timing keeps breaking the limits between its grid points")


def timed_in_time(times: np.ndarray, q: np.ndarray, dt: float) -> TimedPath:
    """A joint path with its own time stamps, sampled every ``dt`` by a cubic spline, at rest at both ends.

    The spline interpolates the given joint positions at the given times (a learned primitive's
    IK solutions at its own samples), so the motion keeps the primitive's timing.
    """
    from scipy.interpolate import CubicSpline

    times, q = np.asarray(times, float), np.asarray(q, float)
    if len(times) < 2 or times[-1] <= times[0]:
        z = np.zeros_like(q[:1])
        return TimedPath(np.zeros(1), q[:1], z, z, 0.0, 0)
    spline = CubicSpline(times - times[0], q, bc_type="clamped")
    n = max(2, int(round((times[-1] - times[0]) / dt)) + 1)
    t = np.arange(n) * dt
    return TimedPath(t, spline(t), spline(t, 1), spline(t, 2), 0.0, 0)


def offending(timed: TimedPath, vmax: np.ndarray, amax: np.ndarray) -> np.ndarray:
    """Per sample: does any joint's velocity or acceleration exceed the limits?"""
    return np.any(np.abs(timed.dq) > vmax, axis=1) | np.any(np.abs(timed.ddq) > amax, axis=1)


def stretches(bad: np.ndarray, margin: int) -> list[tuple[int, int]]:
    """Index ranges [a, b] around the runs of ``bad`` samples, grown by ``margin`` and merged."""
    out: list[tuple[int, int]] = []
    n = len(bad)
    for k in np.flatnonzero(bad):
        a, b = max(0, k - margin), min(n - 1, k + margin)
        if out and a <= out[-1][1] + 1:
            out[-1] = (out[-1][0], max(out[-1][1], b))
        else:
            out.append((a, b))
    return out


RETIME_MARGIN = 0.95  # of the robot's limits for re-timed stretches: toppra's output overshoots its grid slightly
STILL_SPEED = 0.05  # rad/s: the learned clock's weight in the path parameter, so it grows where the arm is still


def _retime_stretch(timed: TimedPath, a: int, b: int, vmax: np.ndarray, amax: np.ndarray, dt: float) -> TimedPath:
    """toppra over samples a..b of ``timed``, entering and leaving at the learned speed, never faster than it.

    The learned time is carried along the path as one more coordinate whose velocity is
    limited to 1 (the learned clock's rate): toppra then keeps the learned timing wherever the
    robot's limits allow it and slows down only where they do not.
    """
    import time

    import toppra as ta
    import toppra.algorithm as algo
    logging.getLogger("toppra").setLevel(logging.WARNING)
    q, dq, t = timed.q[a:b + 1], timed.dq[a:b + 1], timed.t[a:b + 1]
    step = max(1, (b - a) // 200)  # at most ~200 spline knots
    idx = np.unique(np.r_[np.arange(0, b - a + 1, step), b - a])
    path = np.column_stack([q[idx], t[idx] - t[0]])
    rate = np.sqrt(np.sum(dq[idx] ** 2, axis=1) + STILL_SPEED ** 2)  # d(path length)/d(learned time)
    seg = np.diff(t[idx]) * 0.5 * (rate[1:] + rate[:-1])
    s = np.concatenate([[0.0], np.cumsum(seg)])
    total = s[-1]
    spline = ta.SplineInterpolator(s / total, path)
    # a fine grid: the learned path bends quickly where it is fast, and between coarse grid
    # points toppra's constant path acceleration overshoots the joint limits there
    n_grid = int(np.clip(8 * (b - a), 200, 1500))
    # enter and leave at the learned speed (ds/dt), at rest where the stretch is the motion's start or end
    sd0 = 0.0 if a == 0 else rate[0] / total * 0.999
    sd1 = 0.0 if b == len(timed.t) - 1 else rate[-1] / total * 0.999
    dof, margin, solve = q.shape[1], RETIME_MARGIN, 0.0
    for _ in range(4):  # the sampled result is checked; an overshoot tightens the limits by as much
        v, acc = np.r_[vmax * margin, 1.0], np.r_[amax * margin, 1e6]
        pc_v, pc_a = _constraints(tuple(map(float, v)), tuple(map(float, acc)))
        instance = algo.TOPPRA([pc_v, pc_a], spline, gridpoints=np.linspace(0.0, 1.0, n_grid + 1),
                               parametrizer="ParametrizeConstAccel")
        t0 = time.perf_counter()
        traj = instance.compute_trajectory(sd0, sd1)
        solve += time.perf_counter() - t0
        if traj is None:
            raise RuntimeError("toppra found no timing within the robot's limits for the learned stretch")
        n = max(2, int(round(traj.duration / dt)) + 1)
        tt = np.linspace(0.0, traj.duration, n)
        out = TimedPath(tt, traj(tt)[:, :dof], traj(tt, 1)[:, :dof], traj(tt, 2)[:, :dof], solve, len(idx))
        fd = np.abs(np.diff(out.q, 2, axis=0)) / dt**2
        over = max(float(np.max(fd / amax, initial=0.0)), float(np.max(np.abs(out.dq) / vmax)))
        if over <= 1.0:
            return out
        margin /= over * 1.02
    raise RuntimeError("toppra's timing of the learned stretch keeps overshooting the robot's limits")


@dataclass(frozen=True)
class CheckedTiming:
    """A learned timing after the limit check: the path to execute and how much of it toppra re-timed."""

    timed: TimedPath
    retimed_seconds: float  # executed seconds in stretches handed to toppra

    @property
    def retimed_fraction(self) -> float:
        return self.retimed_seconds / self.timed.duration if self.timed.duration > 0 else 0.0


def check_timing(timed: TimedPath, vmax: np.ndarray, amax: np.ndarray, margin: float = 0.1) -> CheckedTiming:
    """Keep the learned timing where it is within ``vmax`` / ``amax``; slow down only the offending stretches.

    Each run of samples beyond a limit, grown by ``margin`` seconds on either side, is re-timed by
    toppra (entering and leaving at the learned speed); everything else is executed as learned.
    """
    import time

    bad = offending(timed, vmax, amax)
    if not bad.any():
        return CheckedTiming(timed, 0.0)
    dt = float(timed.t[1] - timed.t[0])
    t0 = time.perf_counter()
    # a stretch whose ends are too fast to enter or leave within the limits grows; at worst it is the whole motion
    for grow in (1, 3, len(bad)):
        try:
            parts, k, retimed, solve = [], 0, 0.0, 0.0
            for a, b in stretches(bad, max(1, int(round(grow * margin / dt)))):
                parts.append((timed.q[k:a], timed.dq[k:a], timed.ddq[k:a]))
                fixed = _retime_stretch(timed, a, b, vmax, amax, dt)
                parts.append((fixed.q, fixed.dq, fixed.ddq))
                retimed += fixed.duration
                solve += fixed.solve_time
                k = b + 1
            break
        except RuntimeError:
            if grow == len(bad):
                raise
    parts.append((timed.q[k:], timed.dq[k:], timed.ddq[k:]))
    q, dq, ddq = (np.concatenate([p[i] for p in parts]) for i in range(3))
    log.debug("learned timing re-timed over %.2f s (%.1f ms)", retimed, (time.perf_counter() - t0) * 1e3)
    return CheckedTiming(TimedPath(np.arange(len(q)) * dt, q, dq, ddq, solve, 0), retimed)
