"""The pybullet handover world: every rollout runs on the scene's robot through ``Robot.follow`` (IK, toppra,
the safety monitor), one Tick per control tick, beside the capsule person whose left arm reaches for the
object (robots.reaching; the drawn arm is posed by a two-link solution toward the model's hand).

The robot starts each rollout from the same tool pose (it is reset there between rollouts, outside the
rollout). With a mobile base the scene's robot is ``robot: mobile_robot`` of the domain (robots/panda_rail.yaml:
the base on a prismatic rail joint); the arm's joint path is planned in the base frame and the rail joint
follows the rollout's base trajectory at the motion's progress, set each tick beside the arm's joints.
"""

from __future__ import annotations

import logging
from dataclasses import replace

import numpy as np

from robots.person import FOREARM, HAND, UPPER_ARM
from robots.reaching import arm_angles, posture_for

from ..sdk import Alert, AlertKind, Preempted, Step, StepResult, StepRun, StepStatus, Tick, WorldConfig
from .domain import decode
from .model import HOLD_SECONDS, evaluate_rollout, plan_rollout, to_person, to_world
from .worlds import LOST, HandoverWorldBase

log = logging.getLogger(__name__)
CONTACTS = {"left_hand", "left_forearm"}  # the gripper and the object may touch the taking hand

LIMIT_MARGIN = 0.02  # rad: a joint path this close to a limit is not executed (the monitor would stop it)
REPOSE = 1e-3  # m the hand moves before the drawn arm is re-posed (the planning margins are 5 cm)
CLEARANCE_STRIDE = 5  # control ticks between the timed path's samples checked against the person before it runs
# allowed tool pitch ranges (rad, negative: tilted down), tried in turn. Never level: a level tool above the
# shoulder and near the base needs joint 6 beyond its 3.82 rad limit (the start [0.42, 0, 0.90] level: 3.61)
PITCHES = ((-0.8, -0.4), (-1.4, -0.4), (-0.6, -0.4), (-0.8, -0.2))


def offer_pose(position: np.ndarray, shoulder: np.ndarray) -> np.ndarray:
    g = np.eye(4)
    g[:3, :3], g[:3, 3] = radial_frames(np.asarray(position, float)[None], shoulder)[0], position
    return g


def radial_frames(points: np.ndarray, shoulder: np.ndarray, pitch: tuple[float, float] = PITCHES[0]) -> np.ndarray:
    """Tool orientations along a path: z from the arm's shoulder out toward the point (the object is held out
    along the arm), its pitch kept within ``pitch`` rad (tilted down, more toward a low hand), y
    horizontal to the right (the fingers side by side); (T, 3, 3)."""
    d = points - shoulder
    yaw = np.arctan2(d[:, 1], d[:, 0])
    p = np.clip(np.arctan2(d[:, 2], np.hypot(d[:, 0], d[:, 1])), *pitch)
    z = np.column_stack([np.cos(p) * np.cos(yaw), np.cos(p) * np.sin(yaw), np.sin(p)])
    y = np.cross(z, np.array([0.0, 0.0, 1.0]))  # horizontal: the fingers close side by side, neither below
    y /= np.maximum(np.linalg.norm(y, axis=1, keepdims=True), 1e-9)  # the object (toward a sitting person's thigh)
    x = np.cross(y, z)
    return np.stack([x, y, z], axis=2)


def ready_pose(home: np.ndarray) -> np.ndarray:
    """The arm's ready-to-offer pose: the robot's home (tool pointing down, arm in its vertical plane) with the
    wrist turned a quarter up (joint 6), so the tool points forward, fingers side by side; every joint
    mid-range except joint 6, at 3.14 of its 3.82 rad."""
    q = np.array(home, float)
    q[5] += np.pi / 2
    return q


def start_configuration(robot, start: np.ndarray, shoulder: np.ndarray, home: np.ndarray) -> np.ndarray:
    """The configuration every rollout starts from: the offer pose at ``start`` solved from, and pulled toward,
    the ready pose, so the arm stays in its vertical plane (joints 1, 3, 5 near 0). A search over random seeds
    for the largest limit margin found twisted solutions (joint 5 at -2.1 rad) from which the sitting and far
    paths drove joint 5 or 6 into its limit."""
    ready = ready_pose(home)
    res = robot.kin.ik(offer_pose(start, shoulder), rest=ready, seed=ready, restarts=0, solver_iterations=200)
    if not (res.success and robot.checker.valid(res.q)):
        raise RuntimeError(f"the handover start {start.tolist()} has no collision-free offer configuration near "
                           f"the ready pose {np.round(ready, 3).tolist()}")
    return res.q


class SimWorld(HandoverWorldBase):
    def __init__(self, domain, config: WorldConfig):
        super().__init__(domain, config)
        from robots.robot import Robot
        from robots.scene import load_scene
        from robots.sim import SimSession

        c = self.user.condition
        scene = load_scene(self.spec.scene, config.robot or (self.spec.robot.mobile_robot if c.mobile else None))
        posture, seat = posture_for(c.standing)
        person = replace(scene.person, pose=replace(scene.person.pose, xyz=(c.distance, 0.0, 0.0)), posture=posture,
                         seat_height=seat)
        self.session = SimSession(replace(scene, person=person), gui=config.gui)
        self.robot = Robot(self.session, np.random.default_rng(int(config.rng.integers(2 ** 31))))
        self.robot.checker.contacts = set(CONTACTS)
        self.cart = self.session.object_pose("pedestal") if c.mobile and "pedestal" in self.session.objects else None
        from robots.bullet import p

        r = self.session.robot  # where pybullet put the base (the URDF's base may sit above robot_base)
        self.base_xyz = np.array(p.getBasePositionAndOrientation(r.body, physicsClientId=r.client)[0], float)
        home = np.array(scene.robot.home, float)
        self.shoulder = np.array([0.0, 0.0, self.spec.robot.shoulder_height])
        held = "bottle" if "bottle" in self.session.objects else None
        if held:  # out of the way while the start configuration is found; then it is put in the gripper
            away = np.eye(4)
            away[:3, 3] = (0.0, 3.0, 0.1)
            self.session.set_object_pose(held, away)
        self.q_start = start_configuration(self.robot, np.array(self.spec.robot.start), self.shoulder, home)
        self.session.robot.set_q(self.q_start)
        if held:
            self.session.set_object_pose(held, self.session.robot.tool_pose())
            self.session.attach(held)
        self._posed: tuple[float, np.ndarray] | None = None  # the person's place and hand the arm was drawn for
        self._pose_arm(self.kin.person.rest)

    def _pose_arm(self, hand: np.ndarray) -> None:
        """Draw the left arm reaching to ``hand``; skipped while the hand has moved less than ``REPOSE`` m
        since the last drawing (the person is re-posed every tick otherwise: most of a rollout's CPU)."""
        key = (float(self.kin.distance), np.asarray(hand, float).copy())
        last = self._posed
        if last is not None and last[0] == key[0] and float(np.max(np.abs(last[1] - key[1]))) < REPOSE:
            return
        self._posed = key
        body = self.session.person
        pitch, abduction, elbow = arm_angles(self.kin.person.shoulder, hand, UPPER_ARM, FOREARM + HAND)
        body.base_xyz = (float(self.kin.distance), 0.0, 0.0)
        body.set_posture(body.posture.with_(left_shoulder_pitch=pitch, left_shoulder_abduction=abduction,
                                            left_elbow=elbow))

    def _set_base(self, x: float) -> None:
        """The base at ``x`` along the rail: the robot's prismatic rail joint, or (a robot without one) its base
        pose reset kinematically."""
        from robots.bullet import p

        r = self.session.robot
        if self.cart is not None:  # the pedestal rides on the rail with the robot
            pose = self.cart.copy()
            pose[0, 3] += x
            self.session.set_object_pose("pedestal", pose)
        if r.rail is not None:
            r.set_rail(x)
            return
        if x == 0.0 and not self.user.condition.mobile:
            return
        pos = (self.base_xyz + np.array([x, 0.0, 0.0])).tolist()
        _, quat = p.getBasePositionAndOrientation(r.body, physicsClientId=r.client)
        p.resetBasePositionAndOrientation(r.body, pos, quat, physicsClientId=r.client)

    def _unsafe(self, q: np.ndarray, base: np.ndarray) -> str:
        """Why the timed joint path ``q`` may not run ("" when it may): within ``LIMIT_MARGIN`` of a joint
        limit, or closer to the person than the planning margins once the base is driven along ``base``.
        Robot.follow plans in the base's frame with the base where it stands, so with a mobile base its
        collision check sees the arm short of where it will be (a sitting person's thigh was hit that way),
        and it checks the IK waypoints, not the timed path between them."""
        lo, hi = self.robot.lower + LIMIT_MARGIN, self.robot.upper - LIMIT_MARGIN
        if not np.all((q >= lo) & (q <= hi)):
            return f"the path runs within {LIMIT_MARGIN} rad of a joint limit"
        why = ""
        n = len(q)
        for i in list(range(0, n, CLEARANCE_STRIDE)) + [n - 1]:
            self._set_base(float(base[int(round(i / max(n - 1, 1) * (len(base) - 1)))]))
            if not self.robot.checker.valid(q[i]):
                why = f"the path passes {self.robot.checker.blocking()} within the planning margin"
                break
        self._set_base(0.0)
        self.session.robot.set_q(self.q_start)
        self.session.sync()
        return why

    def perform(self, step: Step) -> StepRun:
        from robots.follow import CartesianTrajectory, Motion, MotionStatus, SpeedLimits

        mode, theta = decode(step.args)
        c = self.user.condition
        hand_obs, x_obs = self._obs
        self._set_base(0.0)
        self.session.robot.set_q(self.q_start)
        person = self.kin.person
        person.reset()  # the hand at rest, where it was observed, and drawn there before the path is checked
        self._pose_arm(person.rest)  # (left where it took or chased the last rollout's object, it blocked the next)
        self.session.sync()
        start = self.session.robot.tool_pose()[:3, 3]
        plan = plan_rollout(self.spec, theta, c.mobile, x_obs, start)
        rel = plan.tool - np.column_stack([plan.base, np.zeros((len(plan.base), 2))])  # in the base's frame
        reasons = []
        for pitch in PITCHES:  # the first offer orientation profile the arm can follow (IK, collisions, limits)
            frames = radial_frames(rel, self.shoulder, pitch)
            motion = self.robot.follow(CartesianTrajectory(plan.times, rel, orientations=frames), SpeedLimits(1.0))
            why = motion.result.reason if motion.status is MotionStatus.FAILED else self._unsafe(motion.timed.q, plan.base)
            if not why:
                break
            reasons.append(f"pitch {pitch[0]:g}..{pitch[1]:g}: {why}")
            motion = Motion(self.robot, None, SpeedLimits(), reason="; ".join(reasons))
        dt = self.session.dt
        hands, seen, tools, t = [], [], [], 0.0
        hold = int(round(HOLD_SECONDS / dt))
        if motion.status is MotionStatus.FAILED:
            self.failed += 1
            return StepResult(StepStatus.FAILED, 0.0, ("no motion for this rollout",), {}, motion.result.reason)
        move = self.moves.pop(0) if self.moves else None  # a scripted move waits for a rollout that runs
        try:
            k = 0
            while True:
                if not motion.status.ended:
                    idx = min(len(plan.base) - 1, int(round(motion.progress * (len(plan.base) - 1))))
                    self._set_base(float(plan.base[idx]))
                    status = motion.update()
                    if status is MotionStatus.STOPPED:
                        break
                elif hold <= 0:
                    break
                else:
                    hold -= 1
                    self.session.advance()
                t += dt
                k += 1
                tool = self.session.robot.tool_pose()[:3, 3]
                hand = person.step(to_person(tool, self.kin.distance), t, dt)
                self._pose_arm(hand)
                self.session.sync()
                hw = to_world(hand, self.kin.distance)
                tools.append(tool)
                hands.append(hw)
                seen.append(hw + self.rng.normal(0.0, self.spec.tracking_noise, 3))
                alerts = ()
                if move is not None and motion.progress >= move.at:
                    self.kin.distance += move.move
                    self._pose_arm(person.hand)
                    if abs(move.move) > LOST:
                        alerts = (Alert(AlertKind.TARGET_LOST, f"the person moved {move.move:.2f} m along the rail "
                                        f"after the handover started"),)
                    move = None
                yield Tick(StepStatus.RUNNING, t, min(1.0, motion.progress), alerts)
        except Preempted as stop:
            motion.stop(stop.reason)
            while not motion.update().ended:
                yield Tick(StepStatus.RUNNING, t, motion.progress)
            self._obs = self.kin.observe()
            return StepResult(StepStatus.PREEMPTED, t, (f"stopped: {stop.reason}",), motion.result.stats.to_json(),
                              stop.reason)
        res = motion.result
        stats = res.stats.to_json()
        if res.status is MotionStatus.STOPPED:
            return StepResult(StepStatus.STOPPED, t, ("the safety monitor stopped the rollout",), stats, res.reason)
        rec = evaluate_rollout(self.spec, plan, np.array(tools), np.array(hands), np.array(seen), person.subject,
                               len(res.stats.violations), person.moved)
        rec.extras.update({"peak_speed": stats["peak_speed"], "min_person_distance": stats["min_person_distance"],
                           "planner": res.planner})
        rec.duration = t
        return self._rollout_done(mode, rec)

    def close(self) -> None:
        self.session.close()
