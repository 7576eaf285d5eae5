"""Safety monitor: joint, velocity, acceleration and jerk limits and the distance to the person.

The monitor sees every commanded sample (finite differences at the control
period give the derivatives a real controller would see) and stops on the first
violation. It also gathers the per-step figures the trace reports.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .description import Limits


@dataclass(frozen=True)
class Violation:
    kind: str  # position | velocity | acceleration | jerk | person_distance | collision
    time: float
    joint: int | None
    value: float
    limit: float

    def describe(self) -> str:
        where = f" joint {self.joint + 1}" if self.joint is not None else ""
        return f"{self.kind}{where}: {self.value:.4g} exceeds {self.limit:.4g} at t={self.time:.2f}s"


@dataclass
class MotionStats:
    duration: float = 0.0
    path_length: float = 0.0  # tool-point path length (m)
    joint_path_length: float = 0.0  # rad
    peak_speed: float = 0.0  # tool-point speed (m/s)
    min_person_distance: float = float("inf")
    violations: list[Violation] = field(default_factory=list)

    def to_json(self) -> dict:
        return {"duration": round(self.duration, 4), "path_length": round(self.path_length, 4),
                "joint_path_length": round(self.joint_path_length, 4), "peak_speed": round(self.peak_speed, 4),
                "min_person_distance": None if self.min_person_distance == float("inf") else round(self.min_person_distance, 4),
                "violations": [v.describe() for v in self.violations]}


class SafetyMonitor:
    """Feed it samples with :meth:`check`; it returns the violations of that sample (empty when safe)."""

    def __init__(self, limits: Limits, dt: float, min_person_distance: float, tolerance: float = 1.02):
        self.limits = limits
        self.dt = dt
        self.min_person_distance = min_person_distance
        self.tol = tolerance  # numeric slack on the derivative limits (finite differences of splines)
        self.stats = MotionStats()
        self._hist: list[np.ndarray] = []
        self._last_tool: np.ndarray | None = None

    def reset(self, q: np.ndarray, tool: np.ndarray) -> None:
        """Start a motion at rest at ``q`` (the history is the robot standing still)."""
        self.stats = MotionStats()
        self._hist = [np.asarray(q, float)] * 4
        self._last_tool = np.asarray(tool, float)

    def check(self, t: float, q: np.ndarray, tool: np.ndarray, person_distance: float) -> list[Violation]:
        q = np.asarray(q, float)
        lim, dt, out = self.limits, self.dt, []
        self._hist = (self._hist + [q])[-4:]
        h = self._hist
        d1 = (h[3] - h[2]) / dt
        d2 = (h[3] - 2 * h[2] + h[1]) / dt**2
        d3 = (h[3] - 3 * h[2] + 3 * h[1] - h[0]) / dt**3
        lo, hi = np.asarray(lim.lower), np.asarray(lim.upper)
        for j in range(len(q)):
            if q[j] < lo[j] - 1e-6 or q[j] > hi[j] + 1e-6:
                out.append(Violation("position", t, j, float(q[j]), float(hi[j] if q[j] > hi[j] else lo[j])))
        for kind, d, limit in (("velocity", d1, lim.velocity), ("acceleration", d2, lim.acceleration), ("jerk", d3, lim.jerk)):
            over = np.abs(d) > np.asarray(limit) * self.tol
            for j in np.flatnonzero(over):
                out.append(Violation(kind, t, int(j), float(abs(d[j])), float(limit[j])))
        if person_distance < self.min_person_distance:
            out.append(Violation("person_distance", t, None, float(person_distance), self.min_person_distance))
        s = self.stats
        tool = np.asarray(tool, float)
        if self._last_tool is not None:
            step = float(np.linalg.norm(tool - self._last_tool))
            s.path_length += step
            s.peak_speed = max(s.peak_speed, step / dt)
        s.joint_path_length += float(np.linalg.norm(h[3] - h[2]))
        self._last_tool = tool
        s.duration = t
        if np.isfinite(person_distance):
            s.min_person_distance = min(s.min_person_distance, person_distance)
        s.violations += out
        return out
