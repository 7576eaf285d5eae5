"""A kinematic seated person made of capsules, with named body points as frames.

:class:`Posture` holds joint angles (radians); :func:`person_geometry` turns a
posture and a base pose into capsule segments and 4x4 frames (numpy only);
:class:`PersonBody` places matching capsule bodies in a pybullet world. Person
frame: origin on the floor under the pelvis, x forward, y to the person's left, z up.
Every body point's frame has the person frame's axes, except the feet (x: the shoe's insertion
direction, toes to heel; z: out of the instep) and the head (x: the gaze direction). A scene may
name extra points at an offset from a body point (:class:`BodyPoint`); they move with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
import numpy as np

# Segment lengths (m) of an adult, roughly 50th percentile.
THIGH, SHANK, FOOT, HEEL = 0.44, 0.42, 0.22, 0.05
UPPER_ARM, FOREARM, HAND = 0.30, 0.27, 0.09
TORSO, HIP_HALF, SHOULDER_HALF = 0.50, 0.10, 0.19


@dataclass(frozen=True)
class Posture:
    """Joint angles of the person (radians). Defaults: seated, right leg raised toward the robot."""

    right_hip_pitch: float = 0.15  # thigh elevation above horizontal
    right_hip_yaw: float = 0.0  # leg swing about the vertical, positive toward the person's left
    right_knee: float = 0.55  # flexion, 0 = straight leg
    right_ankle: float = -1.0  # foot pitch, negative points the toes away from the shin
    left_hip_pitch: float = 0.0
    left_knee: float = 1.5708
    right_shoulder_pitch: float = 0.3  # forward elevation of the upper arm, 0 = hanging
    right_shoulder_abduction: float = 0.15
    right_elbow: float = 0.6  # flexion, 0 = straight arm
    torso_pitch: float = 0.0  # forward lean
    left_shoulder_pitch: float = 0.1
    left_shoulder_abduction: float = 0.1  # positive away from the body (to the person's left)
    left_elbow: float = 0.3
    head_yaw: float = 0.0  # the head turns toward the person's left
    head_pitch: float = 0.0  # the head tilts down (nods)

    def blend(self, other: "Posture", s: float) -> "Posture":
        """The posture a fraction ``s`` of the way to ``other`` (joint-wise linear)."""
        return Posture(**{f.name: (1 - s) * getattr(self, f.name) + s * getattr(other, f.name) for f in fields(self)})

    def with_(self, **angles: float) -> "Posture":
        return replace(self, **angles)

    def distance(self, other: "Posture") -> float:
        return max(abs(getattr(self, f.name) - getattr(other, f.name)) for f in fields(self))


POSTURE_JOINTS = tuple(f.name for f in fields(Posture))


@dataclass(frozen=True)
class BodyPoint:
    """A named target point at ``offset`` (m, in the axes of body frame ``frame``), e.g. where a cup is taken."""

    name: str
    frame: str
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


def add_points(frames: dict[str, np.ndarray], points: "tuple[BodyPoint, ...]") -> dict[str, np.ndarray]:
    """``frames`` with the named points added (same axes as their body frame, origin offset)."""
    for pt in points:
        m = frames[pt.frame].copy()
        m[:3, 3] = m[:3, 3] + m[:3, :3] @ np.asarray(pt.offset, dtype=float)
        frames[pt.name] = m
    return frames


@dataclass(frozen=True)
class Segment:
    name: str
    a: np.ndarray
    b: np.ndarray  # equal to a for a sphere
    radius: float


def _rz(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _dir(elev: float, yaw: float = 0.0, side: float = 0.0) -> np.ndarray:
    """Unit vector at elevation ``elev`` above the forward axis, swung by ``yaw`` about z."""
    v = np.array([math.cos(elev), side, math.sin(elev)])
    return _rz(yaw) @ (v / np.linalg.norm(v))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b of two 3-vectors (np.cross costs ~20x more on one pair; the sim re-poses the person every tick)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _frame(origin: np.ndarray, x_axis: np.ndarray, z_hint: np.ndarray) -> np.ndarray:
    x = x_axis / math.sqrt(float(x_axis @ x_axis))
    z = z_hint - float(z_hint @ x) * x
    z /= math.sqrt(float(z @ z))
    y = _cross(z, x)
    out = np.eye(4)
    out[:3, 0], out[:3, 1], out[:3, 2], out[:3, 3] = x, y, z, origin
    return out


def person_geometry(posture: Posture, base_xyz: tuple[float, float, float], base_yaw: float,
                    seat_height: float = 0.45) -> tuple[list[Segment], dict[str, np.ndarray]]:
    """Capsule segments and named frames (world 4x4) of the person in ``posture``."""
    P = posture
    pelvis = np.array([0.0, 0.0, seat_height + 0.08])
    up = np.array([math.sin(P.torso_pitch), 0.0, math.cos(P.torso_pitch)])
    neck = pelvis + TORSO * up
    head = neck + 0.13 * up
    pts: dict[str, np.ndarray] = {"pelvis": pelvis, "neck": neck, "head": head}
    segs: list[tuple[str, np.ndarray, np.ndarray, float]] = [
        ("torso", pelvis, neck, 0.13), ("head", head, head, 0.10)]
    for side, sgn in (("right", -1.0), ("left", 1.0)):
        hip = pelvis + np.array([0.0, sgn * HIP_HALF, 0.0])
        hp = P.right_hip_pitch if side == "right" else P.left_hip_pitch
        knee_flex = P.right_knee if side == "right" else P.left_knee
        yaw = P.right_hip_yaw if side == "right" else 0.0
        ankle_pitch = P.right_ankle if side == "right" else 0.0
        knee = hip + THIGH * _dir(hp, yaw)
        shank_elev = hp - knee_flex
        ankle = knee + SHANK * _dir(shank_elev, yaw)
        foot_dir = _dir(shank_elev + math.pi / 2 + ankle_pitch, yaw)
        heel = ankle - HEEL * foot_dir
        toe = heel + FOOT * foot_dir
        sole_up = -_dir(shank_elev, yaw)  # the shin direction, seen from the foot
        pts.update({f"{side}_hip": hip, f"{side}_knee": knee, f"{side}_ankle": ankle, f"{side}_toe": toe})
        pts[f"{side}_foot_x"] = foot_dir
        pts[f"{side}_foot_z"] = sole_up
        pts[f"{side}_foot"] = heel + 0.5 * FOOT * foot_dir
        segs += [(f"{side}_thigh", hip, knee, 0.075), (f"{side}_shank", knee, ankle, 0.055),
                 (f"{side}_foot", heel, toe, 0.045)]
        shoulder = neck + np.array([0.0, sgn * SHOULDER_HALF, -0.04])
        if side == "right":
            sp, sa, el = P.right_shoulder_pitch, P.right_shoulder_abduction, P.right_elbow
        else:
            sp, sa, el = P.left_shoulder_pitch, P.left_shoulder_abduction, P.left_elbow
        d_up = np.array([math.sin(sp) * math.cos(sa), sgn * math.sin(sa), -math.cos(sp) * math.cos(sa)])
        d_fo = np.array([math.sin(sp + el) * math.cos(sa), sgn * math.sin(sa), -math.cos(sp + el) * math.cos(sa)])
        elbow = shoulder + UPPER_ARM * d_up
        wrist = elbow + FOREARM * d_fo
        hand = wrist + HAND * d_fo
        pts.update({f"{side}_shoulder": shoulder, f"{side}_elbow": elbow, f"{side}_wrist": wrist, f"{side}_hand": hand})
        segs += [(f"{side}_upper_arm", shoulder, elbow, 0.045), (f"{side}_forearm", elbow, wrist, 0.04),
                 (f"{side}_hand", wrist, hand, 0.035)]
    R = _rz(base_yaw)
    t = np.asarray(base_xyz, dtype=float)
    world = lambda p: R @ p + t  # noqa: E731 - tiny local transform
    segments = [Segment(n, world(a), world(b), r) for n, a, b, r in segs]
    frames: dict[str, np.ndarray] = {}
    for name, p in pts.items():
        if name.endswith(("_foot_x", "_foot_z")):
            continue
        if name == "head":  # x: the gaze direction
            gaze = _rz(P.head_yaw) @ np.array([math.cos(P.head_pitch), 0.0, -math.sin(P.head_pitch)])
            frames[name] = _frame(world(p), R @ gaze, R[:, 2])
        elif name.endswith("_foot"):
            # x: the shoe's insertion direction (toes toward heel), z: up out of the instep
            frames[name] = _frame(world(p), -(R @ pts[name + "_x"]), R @ pts[name + "_z"])
        else:
            frames[name] = _frame(world(p), R[:, 0], R[:, 2])
    frames["person"] = _frame(t, R[:, 0], R[:, 2])
    return segments, frames


class PersonBody:
    """Capsule bodies in a pybullet world that follow a posture (kinematically, no dynamics)."""

    def __init__(self, client: int, base_xyz: tuple[float, float, float], base_yaw: float,
                 posture: Posture, seat_height: float = 0.45, points: tuple[BodyPoint, ...] = ()):
        from .bullet import p

        self.client = client
        self.base_xyz, self.base_yaw, self.seat_height = base_xyz, base_yaw, seat_height
        self.posture = posture
        self.points = tuple(points)
        segments, frames = person_geometry(posture, base_xyz, base_yaw, seat_height)
        self.frames = add_points(frames, self.points)
        self.bodies: dict[str, int] = {}
        for seg in segments:
            length = float(np.linalg.norm(seg.b - seg.a))
            if length < 1e-6:
                col = p.createCollisionShape(p.GEOM_SPHERE, radius=seg.radius, physicsClientId=client)
                vis = p.createVisualShape(p.GEOM_SPHERE, radius=seg.radius, rgbaColor=(0.9, 0.75, 0.6, 1), physicsClientId=client)
            else:
                col = p.createCollisionShape(p.GEOM_CAPSULE, radius=seg.radius, height=length, physicsClientId=client)
                vis = p.createVisualShape(p.GEOM_CAPSULE, radius=seg.radius, length=length,
                                          rgbaColor=(0.25, 0.35, 0.7, 1) if "thigh" in seg.name or "shank" in seg.name or seg.name == "torso"
                                          else (0.9, 0.75, 0.6, 1), physicsClientId=client)
            self.bodies[seg.name] = p.createMultiBody(0, col, vis, physicsClientId=client)
        self._placed: dict[str, tuple[float, ...]] = {}  # each segment's endpoints where it was last placed
        self._place(segments)

    def _place(self, segments: list[Segment]) -> None:
        from .bullet import p

        placed = getattr(self, "_placed", {})
        for seg in segments:
            key = (*seg.a.tolist(), *seg.b.tolist())
            if placed.get(seg.name) == key:  # unchanged (a reaching arm moves 3 of the 14 segments)
                continue
            placed[seg.name] = key
            pos, quat = capsule_pose(seg)
            p.resetBasePositionAndOrientation(self.bodies[seg.name], pos, quat, physicsClientId=self.client)

    def set_posture(self, posture: Posture) -> None:
        self.posture = posture
        segments, frames = person_geometry(posture, self.base_xyz, self.base_yaw, self.seat_height)
        self.frames = add_points(frames, self.points)
        self._place(segments)

    def body_frame(self, point: str) -> str:
        """The body frame a point belongs to: a scene point's frame (``cup_spot`` -> ``right_hand``), else itself."""
        declared = next((pt for pt in self.points if pt.name == point), None)
        return declared.frame if declared is not None else point

    def parent_segment(self, point: str) -> str:
        """The segment a body point hangs from (foot -> shank, hand -> forearm), for declared contacts."""
        point = self.body_frame(point)
        side, _, part = point.partition("_")
        return {"foot": f"{side}_shank", "hand": f"{side}_forearm", "elbow": f"{side}_upper_arm",
                "ankle": f"{side}_shank", "knee": f"{side}_thigh"}.get(part, point)

    def contact_segments(self, point: str) -> set[str]:
        """Segments a tool working at ``point`` may touch: the point's own and the one it hangs from
        (a scene point such as ``cup_grip`` counts as its body frame, ``right_hand``)."""
        base = self.body_frame(point)
        return {seg for seg in (base, self.parent_segment(base)) if seg in self.bodies}

    def body_of(self, point: str) -> int | None:
        """The capsule body that carries a named point (``right_foot`` -> the right foot segment)."""
        return self.bodies.get(point)


def capsule_pose(seg: Segment) -> tuple[list[float], list[float]]:
    """Centre and quaternion (x, y, z, w) that align a z-axis capsule with the segment."""
    mid = (seg.a + seg.b) / 2
    d = seg.b - seg.a
    n = float(np.linalg.norm(d))
    if n < 1e-9:
        return mid.tolist(), [0.0, 0.0, 0.0, 1.0]
    d /= n
    z = np.array([0.0, 0.0, 1.0])
    axis = _cross(z, d)
    s = float(np.linalg.norm(axis))
    if s < 1e-9:
        return mid.tolist(), ([0.0, 0.0, 0.0, 1.0] if d[2] > 0 else [1.0, 0.0, 0.0, 0.0])
    angle = math.atan2(s, float(np.dot(z, d)))
    axis /= s
    h = math.sin(angle / 2)
    return mid.tolist(), [axis[0] * h, axis[1] * h, axis[2] * h, math.cos(angle / 2)]
