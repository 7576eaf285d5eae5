"""Is the strap motion feasible at a pose? A small pybullet check (Panda from pybullet_data).

The strap path runs along the person's right arm, from just beyond the hand over the elbow up to the
shoulder, with the gripper held a few centimetres off the arm, fingers toward it. The motion is
feasible when every waypoint has an IK solution (position within 2 cm, approach axis within 30
degrees), successive joint configurations stay close (one smooth motion, no flips), no robot link
touches the person or the robot's stand, and the last waypoint reaches the shoulder.

The check does not constrain the gripper's roll about its approach axis (the strap loop hangs around
the arm either way), but IK needs a full orientation, so the motion holds one roll, ``ROLL``, along
the whole path (teacher and primitive alike, so the demonstrations form one motion family). With the
fingers' y axis along the arm (roll 0) IK failed at about a third of the raised-arm poses in front of
the robot (65% feasible on 100 such poses); a quarter turn reaches 82% of them (measured over rolls
0, +-45, +-90 and 180 degrees).

This lives here because the shared robot layer (robots/) had no IK or collision API yet; it is
meant to be folded into robots/ later.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .person import FOREARM, SHOULDER_HEIGHT, SHOULDER_OFFSET, UPPER_ARM

EE_LINK = 11  # panda_grasptarget
ARM_JOINTS = 7
HOME = (0.0, -0.3, 0.0, -2.0, 0.0, 1.9, 0.785)
# IK is local: the first waypoint is tried from these starts (ready pose, turned right, low, high reach)
FIRST_SEEDS = (HOME, (-0.8, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785), (-0.8, 0.5, 0.0, -1.2, 0.0, 1.0, 0.785),
               (0.0, 0.6, 0.0, -1.0, 0.0, 1.6, 0.785), (-1.5, 0.3, 0.0, -1.6, 1.5, 1.5, 0.0),
               (-0.5, 0.0, 0.0, -2.4, -1.5, 1.5, 0.0))
OFFSET = 0.11  # gripper to arm axis (the strap loop hangs from the fingers around the arm)
POS_TOL = 0.02
ANGLE_TOL = math.radians(30)
MAX_JUMP = 0.8  # radians between successive waypoints
ROLL = math.pi / 2  # gripper roll about the approach axis, from the strap direction
STAND_TOP = -0.02


def strap_waypoints(pose: np.ndarray, per_segment: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Gripper positions (n, 3) and approach axes (n, 3) along the arm, hand first, shoulder last."""
    s, e, h = pose[0:3], pose[3:6], pose[6:9]
    fore = (h - e) / np.linalg.norm(h - e)
    points = [h + 0.10 * fore]
    dirs = []
    for a, b in ((h + 0.10 * fore, h), (h, e), (e, s)):
        for k in range(1, per_segment + 1):
            points.append(a + (b - a) * k / per_segment)
    points = np.array(points)
    for i in range(len(points)):
        j = min(i + 1, len(points) - 1)
        d = points[j] - points[max(j - 1, 0)]
        dirs.append(d / (np.linalg.norm(d) + 1e-9))
    up = np.array([-1.0, 0.0, 1.0]) / math.sqrt(2)  # off the arm: upward and back toward the robot
    offsets = []
    for d in dirs:
        o = up - d * (up @ d)
        offsets.append(o / (np.linalg.norm(o) + 1e-9))
    offsets = np.array(offsets)
    return points + OFFSET * offsets, -offsets


@dataclass(frozen=True)
class Verdict:
    feasible: bool
    reason: str
    joints: tuple[tuple[float, ...], ...] = ()  # the IK path, when one was found
    min_distance: float = float("nan")  # robot to person, metres


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """``v`` rotated by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    return v * math.cos(angle) + np.cross(axis, v) * math.sin(angle) + axis * (axis @ v) * (1 - math.cos(angle))


def _quat_from_axes(approach: np.ndarray, along: np.ndarray) -> tuple[float, ...]:
    z = approach / np.linalg.norm(approach)
    y = along - z * (along @ z)
    y /= np.linalg.norm(y) + 1e-9
    x = np.cross(y, z)
    m = np.stack([x, y, z], axis=1)
    w = math.sqrt(max(1e-12, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    return ((m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w), w)


class StrapScene:
    """A headless pybullet scene: the Panda on its stand and the person's body as capsules and boxes."""

    def __init__(self, gui: bool = False):
        import pybullet as p
        import pybullet_data

        self._p = p
        self.cid = p.connect(p.GUI if gui else p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.cid)
        self.robot = p.loadURDF("franka_panda/panda.urdf", useFixedBase=True, physicsClientId=self.cid)
        info = [p.getJointInfo(self.robot, i, physicsClientId=self.cid) for i in range(ARM_JOINTS)]
        self.lower = [i[8] for i in info]
        self.upper = [i[9] for i in info]
        self.stand = self._box((0.0, 0.0, -0.92 / 2 + STAND_TOP), (0.15, 0.15, 0.92 / 2))
        self.torso = self._box((1.0, 0.0, 0.0), (0.11, 0.17, 0.32))
        self.legs = self._box((1.0, 0.0, 0.0), (0.10, 0.15, 0.37))
        self.head = self._shape(p.GEOM_SPHERE, radius=0.11)
        self.upper_arm = self._shape(p.GEOM_CAPSULE, radius=0.045, height=UPPER_ARM)
        self.forearm = self._shape(p.GEOM_CAPSULE, radius=0.04, height=FOREARM)
        self.person = (self.torso, self.legs, self.head, self.upper_arm, self.forearm)

    def _shape(self, geom: int, **kw) -> int:
        p = self._p
        col = p.createCollisionShape(geom, physicsClientId=self.cid, **kw)
        return p.createMultiBody(0, col, basePosition=(3, 3, 3), physicsClientId=self.cid)

    def _box(self, pos, half) -> int:
        p = self._p
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=self.cid)
        return p.createMultiBody(0, col, basePosition=pos, physicsClientId=self.cid)

    def close(self) -> None:
        if self.cid is not None:
            self._p.disconnect(self.cid)
            self.cid = None

    def place_person(self, pose: np.ndarray) -> None:
        """Put the body shapes where the 9-D pose says (the torso is behind the right shoulder)."""
        p = self._p
        s, e, h = pose[0:3], pose[3:6], pose[6:9]
        cx, cy = s[0], s[1] + SHOULDER_OFFSET
        ident = (0, 0, 0, 1)
        p.resetBasePositionAndOrientation(self.torso, (cx, cy, SHOULDER_HEIGHT - 0.30), ident, physicsClientId=self.cid)
        p.resetBasePositionAndOrientation(self.legs, (cx, cy, SHOULDER_HEIGHT - 0.62 - 0.37), ident, physicsClientId=self.cid)
        p.resetBasePositionAndOrientation(self.head, (cx, cy, SHOULDER_HEIGHT + 0.22), ident, physicsClientId=self.cid)
        for body, a, b in ((self.upper_arm, s, e), (self.forearm, e, h)):
            d = (b - a) / np.linalg.norm(b - a)
            side = np.cross(d, [1.0, 0.0, 0.0])
            if np.linalg.norm(side) < 1e-6:
                side = np.cross(d, [0.0, 1.0, 0.0])
            p.resetBasePositionAndOrientation(body, tuple((a + b) / 2), _quat_from_axes(d, side),
                                              physicsClientId=self.cid)

    def set_joints(self, q) -> None:
        for i in range(ARM_JOINTS):
            self._p.resetJointState(self.robot, i, float(q[i]), physicsClientId=self.cid)

    def ee(self) -> tuple[np.ndarray, np.ndarray]:
        """Grasp-target position and approach axis (its z axis)."""
        pos, m = self.ee_frame()
        return pos, m[:, 2]

    def ee_frame(self) -> tuple[np.ndarray, np.ndarray]:
        st = self._p.getLinkState(self.robot, EE_LINK, computeForwardKinematics=True, physicsClientId=self.cid)
        return np.array(st[4]), np.array(self._p.getMatrixFromQuaternion(st[5])).reshape(3, 3)

    def min_distance(self, bodies, horizon: float = 0.05) -> float:
        best = horizon
        for b in bodies:
            for c in self._p.getClosestPoints(self.robot, b, horizon, physicsClientId=self.cid):
                if b == self.stand and c[3] < 2:  # the base links stand on it by construction
                    continue
                best = min(best, c[8])
        return best

    def check(self, pose, seeds: np.ndarray | None = None) -> Verdict:
        """Feasibility of the strap motion at ``pose``; ``seeds`` (n, 7) are IK starts, e.g. from the ProMP."""
        pose = np.asarray(pose, dtype=float)
        self.place_person(pose)
        if seeds is not None:
            return self._follow(pose, seeds)
        verdict = Verdict(False, "no start")
        for seed in FIRST_SEEDS:
            verdict = self._follow(pose, None, seed)
            if verdict.feasible:
                return verdict
        return verdict

    def _ik(self, pos, orn, start, rest) -> np.ndarray:
        p = self._p
        ranges = [u - l for l, u in zip(self.lower, self.upper)]
        self.set_joints(start)
        for _ in range(4):  # pybullet's IK stops early from a far seed; restart it from its own answer
            sol = p.calculateInverseKinematics(self.robot, EE_LINK, tuple(pos), orn, lowerLimits=self.lower,
                                               upperLimits=self.upper, jointRanges=ranges, restPoses=list(rest),
                                               maxNumIterations=100, residualThreshold=1e-5,
                                               physicsClientId=self.cid)
            qn = np.clip(np.array(sol[:ARM_JOINTS]), self.lower, self.upper)
            self.set_joints(qn)
            if np.linalg.norm(self.ee()[0] - pos) < POS_TOL / 4:
                break
        return qn

    def _follow(self, pose: np.ndarray, seeds: np.ndarray | None, start=HOME) -> Verdict:
        targets, approaches = strap_waypoints(pose)
        q = np.array(start if seeds is None else seeds[0], dtype=float)
        path, dmin = [], 0.05
        for i, (pos, app) in enumerate(zip(targets, approaches)):
            along = targets[min(i + 1, len(targets) - 1)] - targets[max(i - 1, 0)]
            orn = _quat_from_axes(app, _rotate(along, app / np.linalg.norm(app), ROLL))
            # with a primitive, IK starts from the last solution and is pulled toward the primitive's joints
            qn = self._ik(pos, orn, q, q if seeds is None else seeds[i])
            at, axis = self.ee()
            err = float(np.linalg.norm(at - pos))
            ang = math.acos(float(np.clip(axis @ app, -1.0, 1.0)))
            if err > POS_TOL or ang > ANGLE_TOL:
                what = "the shoulder" if i == len(targets) - 1 else f"waypoint {i}"
                return Verdict(False, f"no IK solution for {what} ({err * 100:.1f} cm, {math.degrees(ang):.0f} deg off)")
            if path and np.max(np.abs(qn - path[-1])) > MAX_JUMP:
                return Verdict(False, f"the arm would have to flip between waypoints {i - 1} and {i}")
            d = self.min_distance(self.person + (self.stand,))
            if d < 0.0:
                return Verdict(False, f"collision with the person at waypoint {i} ({d * 100:.1f} cm)", min_distance=d)
            dmin = min(dmin, d)
            path.append(qn)
            q = qn
        return Verdict(True, "feasible", tuple(tuple(float(v) for v in x) for x in path), dmin)
