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
              gridpoints: int | None = None) -> TimedPath:
    """Time-optimal timing of ``path`` (N, dof) under symmetric limits, sampled every ``dt``."""
    import time

    import toppra as ta
    import toppra.algorithm as algo
    logging.getLogger("toppra").setLevel(logging.WARNING)
    path = np.asarray(path, dtype=float)
    # resample uniformly by joint-space arc length: a primitive's samples cluster where it is slow
    # (start, end) and their noise on a non-uniform spline makes large second derivatives that
    # toppra's piecewise-constant acceleration cannot follow between grid points
    path = resample(path, 0.02)
    if len(path) < 2:  # nothing to move
        z = np.zeros_like(path[:1])
        return TimedPath(np.zeros(1), path[:1], z, z, 0.0, 0)
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    s /= s[-1]
    spline = ta.SplineInterpolator(s, path, bc_type="clamped")
    pc_v, pc_a = _constraints(tuple(map(float, vmax)), tuple(map(float, amax)))
    n_grid = gridpoints or max(50, min(400, 4 * len(path)))
    grid = np.linspace(0.0, 1.0, n_grid + 1)
    instance = algo.TOPPRA([pc_v, pc_a], spline, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    t0 = time.perf_counter()
    traj = instance.compute_trajectory(0.0, 0.0)
    solve = time.perf_counter() - t0
    if traj is None:
        raise RuntimeError("toppra found no parameterisation within the limits")
    duration = float(traj.duration)
    n = max(2, int(np.ceil(duration / dt)) + 1)
    t = np.linspace(0.0, duration, n)
    return TimedPath(t, traj(t), traj(t, 1), traj(t, 2), solve, n_grid)
