"""Teaching from a demonstration spec: randomised scenes, waypoints relative to named frames.

A :class:`TeachSpec` (``tamp teach SPEC.yaml`` reads one from YAML, docs/teaching.md) describes a
motion the way a person would show it: the scene's objects with the spread of their poses, where
the tool starts (relative to an object or the world), and waypoints relative to named frames, each a
minimum-jerk sub-movement (Flash & Hogan) with an onset and a length as fractions of the motion
time; overlapping sub-movements blend. Every demonstration draws a new scene and a human-like
variability: jittered onsets and lengths, a total duration varying by ``duration_spread``, a smooth
path deviation (a sin^2 bump of ``path`` metres) and, with orientation, a smooth rotation deviation
of ``orientation`` radians.

The demonstrations have the two task frames the sim world passes to every primitive: ``start``
(the tool's start position, world-aligned axes) and ``target`` (the full pose of the object named
by ``target``). The state is position + velocity (+ the tool's orientation as a unit quaternion
w, x, y, z when ``orientation`` is on); the target frame rotates all of it (pose_frame).
Same spec and seed, same demonstrations.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from .demos import DemoSet, Demonstration, pose_frame
from .teacher import min_jerk

WORLD = "world"
START = "start"


@dataclass(frozen=True)
class Placement:
    """A pose relative to ``frame`` (an object, ``world`` or, for waypoints, ``start``): position and
    roll-pitch-yaw (radians, applied z-y-x), each drawn uniformly within +- its spread."""

    frame: str = WORLD
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] | None = None  # None: keep the previous orientation
    spread: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy_spread: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Waypoint:
    place: Placement
    onset: float  # start of the sub-movement, fraction of the motion time
    length: float  # its duration, fraction of the motion time


@dataclass(frozen=True)
class Variability:
    path: float = 0.004  # std of the path bump, m
    timing: float = 0.015  # std of onsets (fraction of the motion time); lengths get twice that
    orientation: float = 0.02  # std of the rotation bump, rad
    duration: float = 0.02  # relative std of the total duration


@dataclass(frozen=True)
class TeachSpec:
    primitive: str
    objects: Mapping[str, Placement]  # the scene: world poses of the named frames
    start: Placement  # the tool's start pose
    target: str  # the object the motion is relative to: the demonstrations' target frame
    waypoints: tuple[Waypoint, ...]
    n_demos: int = 10
    seed: int = 0
    dt: float = 0.01
    duration: float = 1.83  # s, the motion itself
    steps: int | None = None  # samples per demonstration (default: the duration plus 8 % rest)
    orientation: bool = True
    variability: Variability = Variability()

    @property
    def n_steps(self) -> int:
        return self.steps or int(round(self.duration / 0.92 / self.dt)) + 1

    @property
    def fields(self) -> tuple[tuple[str, int], ...]:
        return (("position", 3), ("velocity", 3)) + ((("orientation", 4),) if self.orientation else ())


def _rot(rpy) -> Rotation:
    return Rotation.from_euler("ZYX", [rpy[2], rpy[1], rpy[0]])


def _draw(place: Placement, frames: Mapping[str, tuple[np.ndarray, Rotation]], rng: np.random.Generator,
          previous: Rotation) -> tuple[np.ndarray, Rotation]:
    """World position and rotation of a placement in the already drawn ``frames``."""
    origin, R = frames[place.frame]
    local = np.asarray(place.position) + rng.uniform(-1.0, 1.0, 3) * np.asarray(place.spread)
    if place.rpy is None:
        rot = previous
    else:
        rot = R * _rot(np.asarray(place.rpy) + rng.uniform(-1.0, 1.0, 3) * np.asarray(place.rpy_spread))
    return origin + R.apply(local), rot


def _quaternions(rots: Rotation) -> np.ndarray:
    """(T, 4) w, x, y, z without sign jumps."""
    q = rots.as_quat()[:, [3, 0, 1, 2]]
    for t in range(1, q.shape[0]):
        if q[t] @ q[t - 1] < 0:
            q[t] *= -1.0
    return q


def demonstration(spec: TeachSpec, rng: np.random.Generator) -> Demonstration:
    """One demonstration of ``spec`` in a freshly drawn scene."""
    frames: dict[str, tuple[np.ndarray, Rotation]] = {WORLD: (np.zeros(3), Rotation.identity())}
    for name, place in spec.objects.items():
        frames[name] = _draw(place, frames, rng, Rotation.identity())
    p0, r0 = _draw(spec.start, frames, rng, Rotation.identity())
    frames[START] = (p0, Rotation.identity())
    var = spec.variability
    T = spec.n_steps
    t = np.arange(T) * spec.dt
    duration = spec.duration * (1.0 + rng.normal(0.0, var.duration))
    x = np.repeat(p0[None], T, axis=0)
    turn = np.zeros((T, 3))  # accumulated rotation vectors, composed in order below
    pos, rot, end = p0, r0, 0.0
    steps = []
    for wp in spec.waypoints:
        goal, goal_rot = _draw(wp.place, frames, rng, rot)
        onset = max(0.0, wp.onset + rng.normal(0.0, var.timing)) * duration
        length = max(0.05, wp.length * (1.0 + rng.normal(0.0, 2.0 * var.timing))) * duration
        s = min_jerk((t - onset) / length)
        x += (goal - pos)[None] * s[:, None]
        steps.append((s, (rot.inv() * goal_rot).as_rotvec()))
        pos, rot, end = goal, goal_rot, max(end, onset + length)
    bump = np.sin(np.pi * np.clip(t / max(end, spec.dt), 0.0, 1.0)) ** 2
    x += bump[:, None] * rng.normal(0.0, var.path, 3)[None]
    v = np.gradient(x, spec.dt, axis=0)
    parts = [x, v]
    if spec.orientation:
        rots = Rotation.from_quat(np.repeat(r0.as_quat()[None], T, axis=0))
        for s, rotvec in steps:  # each sub-movement turns by its share of the relative rotation
            rots = rots * Rotation.from_rotvec(s[:, None] * rotvec[None])
        rots = rots * Rotation.from_rotvec(bump[:, None] * rng.normal(0.0, var.orientation, 3)[None])
        parts.append(_quaternions(rots))
    origin, R = frames[spec.target]
    fields = spec.fields
    return Demonstration(t, np.hstack(parts), [pose_frame(np.eye(3), p0, fields), pose_frame(R.as_matrix(), origin, fields)])


def teach(spec: TeachSpec) -> DemoSet:
    """``spec.n_demos`` demonstrations, reproducible from ``spec.seed``."""
    rng = np.random.default_rng(spec.seed)
    demos = tuple(demonstration(spec, rng) for _ in range(spec.n_demos))
    units = "m, m/s" + ("; orientation: unit quaternion w, x, y, z" if spec.orientation else "")
    return DemoSet(demos, spec.fields, (START, "target"),
                   {"primitive": spec.primitive, "dt": spec.dt, "units": units + "; frames: start, target (full pose)",
                    "seed": spec.seed})
