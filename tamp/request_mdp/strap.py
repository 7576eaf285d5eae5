"""The strap motion through the shared robot layer: the backpack scene, the posed person, the IK path.

The strap path runs along the person's right arm, from just beyond the hand over the elbow up to the
shoulder, with the tool held ``OFFSET`` off the arm, its approach axis toward the arm. The motion is
feasible when every waypoint has an IK solution (:mod:`robots.kinematics`; position within 2 cm,
approach axis within 30 degrees), successive configurations stay close (one smooth motion, no
flips), and the densified joint path is valid for :class:`robots.collision.CollisionChecker` (no
self-collision, the stand's margin, the scene's ``person_margin`` to torso, head and legs; the right
arm is a declared contact: the tool may touch it, the robot's arm links may not).

The tool's roll about the approach axis is free for the task (the strap loop hangs around the arm
either way) but IK needs a full orientation, so the path holds one roll, ``ROLL``, throughout
(teacher and primitive alike, so the demonstrations form one motion family; a quarter turn from the
strap direction reached 82% of raised-arm poses, roll 0 only 65%).

With the demonstrations' robot (``DEMO_ROBOT``), IK at each waypoint is seeded by and pulled toward
the cooperative ProMP's joint path conditioned on the pose; another robot in the scene has no
demonstrations in its joint space, so IK then follows the waypoints from the robot's home (the
teacher's search), which is logged.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

DEMO_ROBOT = "panda"  # the robot whose joint paths demos.npz holds
# the teacher's IK starts for the first waypoint (Panda: ready pose, turned right, low, high reach)
PANDA_SEEDS = ((0.0, -0.3, 0.0, -2.0, 0.0, 1.9, 0.785), (-0.8, 0.2, 0.0, -1.8, 0.0, 2.0, 0.785),
               (-0.8, 0.5, 0.0, -1.2, 0.0, 1.0, 0.785), (0.0, 0.6, 0.0, -1.0, 0.0, 1.6, 0.785),
               (-1.5, 0.3, 0.0, -1.6, 1.5, 1.5, 0.0), (-0.5, 0.0, 0.0, -2.4, -1.5, 1.5, 0.0))
OFFSET = 0.11  # tool to arm axis (the strap loop hangs from the fingers around the arm)
POS_TOL = 0.02
ANGLE_TOL = math.radians(30)
MAX_JUMP = 0.8  # radians between successive waypoints
ROLL = math.pi / 2  # tool roll about the approach axis, from the strap direction
# the declared contacts of the strap motion: the strap runs along the arm and is laid over the shoulder
# (with exact IK the tool at the shoulder waypoint grazes the torso's top; the robot's arm links may not)
ARM = ("right_upper_arm", "right_forearm", "torso")
# where the robot waits while the person walks up (arm raised back, out of the space in front of it):
# the robots' home poses reach into the start area (11% of the cooperative person's start poses
# overlap the Panda at home, 0 of 150 this pose); a robot not listed waits at its home
WAIT = {"panda": (0.0, -1.5, 0.0, -1.8, 0.0, 1.5, 0.785), "iiwa": (0.0, -1.5, 0.0, -1.0, 0.0, 1.5, 0.0)}
LIMIT_MARGIN = 0.005  # rad kept from the joint limits (the timing spline overshoots a path that touches them)


def strap_waypoints(pose: np.ndarray, per_segment: int = 4) -> tuple[np.ndarray, np.ndarray]:
    """Tool positions (n, 3) and approach axes (n, 3) along the arm, hand first, shoulder last."""
    s, e, h = pose[0:3], pose[3:6], pose[6:9]
    fore = (h - e) / np.linalg.norm(h - e)
    points = [h + 0.10 * fore]
    for a, b in ((h + 0.10 * fore, h), (h, e), (e, s)):
        for k in range(1, per_segment + 1):
            points.append(a + (b - a) * k / per_segment)
    points = np.array(points)
    dirs = []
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


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """``v`` rotated by ``angle`` about the unit vector ``axis`` (Rodrigues)."""
    return v * math.cos(angle) + np.cross(axis, v) * math.sin(angle) + axis * (axis @ v) * (1 - math.cos(angle))


def _frame(position: np.ndarray, approach: np.ndarray, along: np.ndarray) -> np.ndarray:
    z = approach / np.linalg.norm(approach)
    y = along - z * (along @ z)
    y /= np.linalg.norm(y) + 1e-9
    g = np.eye(4)
    g[:3, 0], g[:3, 1], g[:3, 2], g[:3, 3] = np.cross(y, z), y, z, position
    return g


def strap_poses(pose: np.ndarray) -> list[np.ndarray]:
    """The 4x4 tool poses of the strap path at ``pose`` (approach axis = tool z, roll ``ROLL``)."""
    targets, approaches = strap_waypoints(np.asarray(pose, dtype=float))
    out = []
    for i, (pos, app) in enumerate(zip(targets, approaches)):
        along = targets[min(i + 1, len(targets) - 1)] - targets[max(i - 1, 0)]
        out.append(_frame(pos, app, _rotate(along, app / np.linalg.norm(app), ROLL)))
    return out


@dataclass(frozen=True)
class Verdict:
    feasible: bool
    reason: str
    joints: tuple[tuple[float, ...], ...] = ()  # the IK path through the waypoints, when one was found
    min_distance: float = float("nan")  # robot to the person outside the declared contacts, metres
    source: str = "primitive"  # what found the path: the ProMP-seeded IK, or the teacher's search


class StrapRig:
    """The backpack scene in a :class:`robots.sim.SimSession` with its :class:`robots.robot.Robot`
    and the standing person (:class:`robots.arm_pose.PointPosedPerson`) posed from the 9-D state."""

    def __init__(self, scene_path: Path, rng: np.random.Generator, gui: bool = False, robot: str | None = None):
        from robots.arm_pose import PointPosedPerson
        from robots.kinematics import Kinematics
        from robots.robot import Robot
        from robots.scene import load_scene
        from robots.sim import SimSession

        self.scene = load_scene(scene_path, robot)
        self.session = SimSession(self.scene, gui=gui)
        self.person = PointPosedPerson(self.session.client, "right")
        self.session.person = self.person  # what the checker and the safety monitor see of the person
        self.robot = Robot(self.session, rng)
        # IK inside the limits by LIMIT_MARGIN (robots.kinematics clips to its own lower/upper)
        self.kin = Kinematics(self.session.robot)
        self.kin.lower, self.kin.upper = self.kin.lower + LIMIT_MARGIN, self.kin.upper - LIMIT_MARGIN
        self.robot.checker.contacts = set(ARM)
        self.robot.checker.held_contacts = set(ARM)
        self.rng = rng
        self.name = self.scene.robot.name
        self.home = np.array(self.scene.robot.home, dtype=float)
        self.wait = np.array(WAIT.get(self.name, self.scene.robot.home), dtype=float)
        self.session.robot.set_q(self.wait)
        self.session.sync()
        self.placed: np.ndarray | None = None

    @property
    def uses_demonstrations(self) -> bool:
        return self.name == DEMO_ROBOT

    def close(self) -> None:
        self.session.close()

    def place_person(self, pose: np.ndarray) -> None:
        pose = np.asarray(pose, dtype=float)
        self.person.set_points(pose[0:3], pose[3:6], pose[6:9])
        self.placed = pose

    def _starts(self) -> list[np.ndarray]:
        if self.uses_demonstrations:
            return [np.array(s) for s in PANDA_SEEDS]
        lo, hi = self.robot.lower, self.robot.upper
        rng = np.random.default_rng(7)  # fixed: the teacher's search is the same at every pose
        return [self.home] + [rng.uniform(lo, hi) for _ in range(5)]

    def check(self, pose: np.ndarray, seeds: np.ndarray | None = None) -> Verdict:
        """Feasibility of the strap motion at ``pose``; ``seeds`` (n, dof) pull IK toward a primitive's path."""
        pose = np.asarray(pose, dtype=float)
        q0 = self.session.robot.q()
        self.place_person(pose)
        try:
            if seeds is not None:
                return self._follow(pose, np.asarray(seeds, dtype=float)[0], seeds)
            verdict = Verdict(False, "no start")
            for start in self._starts():
                verdict = self._follow(pose, start, None)
                if verdict.feasible:
                    return verdict
            return verdict
        finally:
            self.session.robot.set_q(q0)
            self.session.sync()

    def primitive_check(self, promp, pose: np.ndarray, fallback: bool = True) -> Verdict:
        """The strap motion as executed: the ProMP conditioned on the pose seeds IK at every waypoint
        (with the demonstrations' robot; else the teacher's search). Where the ProMP-seeded path fails,
        ``fallback`` tries the teacher's search from its fixed starts: far from the demonstrations IK
        seeded by the primitive sticks in local minima (13-22 cm off at the first waypoint) or flips
        the elbow where another start finds a path; on 200 fresh poses this made 0.74 instead of 0.67
        of the raised-arm poses feasible and 0.35 instead of 0.20 of the hanging-arm ones."""
        if not self.uses_demonstrations:
            return self.check(pose)
        verdict = self.check(pose, seeds=promp.condition(pose))
        if verdict.feasible or not fallback:
            return verdict
        searched = self.check(pose)
        return replace(searched, source="teacher search") if searched.feasible else verdict

    def _follow(self, pose: np.ndarray, start: np.ndarray, seeds: np.ndarray | None) -> Verdict:
        from robots.timing import densify

        checker = self.robot.checker
        q = np.asarray(start, dtype=float)
        goals = strap_poses(pose)
        path: list[np.ndarray] = []
        for i, goal in enumerate(goals):
            rest = q if seeds is None else seeds[min(i, len(seeds) - 1)]
            why = ""
            for qi in self._candidates(goal, q, rest, first=i == 0, primitive=seeds is not None):
                err, ang = self._off(qi, goal)
                if err > POS_TOL or ang > ANGLE_TOL:
                    what = "the shoulder" if i == len(goals) - 1 else f"waypoint {i}"
                    why = why or f"no IK solution for {what} ({err * 100:.1f} cm, {math.degrees(ang):.0f} deg off)"
                elif path and np.max(np.abs(qi - path[-1])) > MAX_JUMP:
                    why = why or f"the arm would have to flip between waypoints {i - 1} and {i}"
                elif not checker.valid(qi):
                    why = why or f"collision with {checker.blocking()} at waypoint {i}"
                else:
                    break
            else:
                return Verdict(False, why)
            path.append(qi)
            q = qi
        for k, qk in enumerate(densify(np.array(path), 0.1)):
            if not checker.valid(qk):
                return Verdict(False, f"collision with {checker.blocking()} between waypoints")
        dmin = min(self._person_distance(qk) for qk in path)
        return Verdict(True, "feasible", tuple(tuple(float(v) for v in x) for x in path), dmin)

    def _candidates(self, goal: np.ndarray, q: np.ndarray, rest: np.ndarray, first: bool, primitive: bool):
        """IK solutions to try at one waypoint, best first: from the previous solution (pulled toward the
        primitive's configuration), from the primitive's configuration, and the position alone (the exact
        pose out of reach; the approach axis is then judged within ANGLE_TOL). The first waypoint may be
        far from the start: restarts there (seeded, deterministic)."""
        kin = self.kin
        for k, seed in enumerate((q, rest) if primitive else (q,)):
            res = kin.ik(goal, rest=rest, seed=seed, restarts=3 if first and not k else 0, rng=np.random.default_rng(0),
                         solver_iterations=100)
            yield np.clip(res.q, kin.lower, kin.upper)
        res = kin.ik(goal, rest=rest, seed=q, orientation=False, restarts=0, solver_iterations=100)
        yield np.clip(res.q, kin.lower, kin.upper)
        if first and primitive:  # the teacher's starts
            for seed in self._starts():
                yield np.clip(kin.ik(goal, rest=seed, seed=seed, restarts=0).q, kin.lower, kin.upper)

    def _off(self, q: np.ndarray, goal: np.ndarray) -> tuple[float, float]:
        """Position error (m) and approach-axis error (rad) of the tool at ``q`` from ``goal``."""
        at = self.kin.fk(q)
        return (float(np.linalg.norm(at[:3, 3] - goal[:3, 3])),
                math.acos(float(np.clip(at[:3, 2] @ goal[:3, 2], -1.0, 1.0))))

    def _person_distance(self, q: np.ndarray) -> float:
        self.session.robot.set_q(q)
        self.session.sync()
        return float(self.robot.checker.person_distance(horizon=0.2))


def rig_for(spec, gui: bool = False, robot: str | None = None) -> StrapRig:
    """The strap rig of a request-MDP domain's scene (its ``scene:`` file)."""
    if spec.scene is None:
        raise ValueError(f"{spec.source}: the domain has no scene: file for the strap check")
    return StrapRig(spec.scene, np.random.default_rng(0), gui=gui, robot=robot)
