"""The sim world: pybullet through ``robots/``: the arm on its pedestal and a standing worker at the bench.

Each behaviour's motion is its instantiation's primitive (a TP-HSMM taught by a worker) generated
from the gripper to the behaviour's target frame (the offer point at the worker's hand, the part,
the spot above the workpiece) and followed with ``Robot.follow`` under the safety monitor, one Tick
per control tick. Retrieval first picks the tool where it lies (an OMPL transit to above it, a
collision-checked descent, the grasp, the lift), then hands it over (the worker takes it from the
gripper: ``take_object``) or sets it down on the tray (the worker picks it up there). The worker lays a
used tool down (``set_down:``) and the robot returns it to the rack by a real pick and place whenever its arm
is free (the worker has the next tool, or it waits), after preparing the tool the policy expects next; the
worker's body moves on during the arm's motions.
A failed motion sends the arm home and counts against the behaviour like a rejection (:meth:`SimBench._failed`).
Stabilisation presses the fingertips onto the part and holds it under a contact force measured
in pybullet (:class:`robots.contact.ContactHold`, watched for the worker's clearance like a motion); the
worker's work goes faster only while that contact holds, and the way home rises off the part first. Every atom the robot sees is sensed from the scene with the domain's ``sensing:``
tests: the part positions the worker's finished skills leave (``effects:`` in ``simulation.yaml``),
the tool in the worker's hand, the worker's hand at a plate. Rejecting, the worker ignores a
handover, takes the part away (``withdraw_hand``) or pushes the arm away (``push_arm_away``); the
rejection monitor watches the stalled phase, the robot then goes back home (OMPL transit). How fast
the worker's work goes with the help comes from the shared worker model
(:mod:`tamp.assistive.simulation`). pybullet clients are reused across episodes (reset to the
scene), headless and without sleeping.
"""

from __future__ import annotations

import logging
import math
from dataclasses import replace

import numpy as np

from ..errors import InputError
from ..sdk import Observation, Preempted, Step, StepResult, StepRun, StepStatus, SteppedWorld, WorldConfig, Tick
from .model import WAIT, AssistiveModel
from .rejection import RejectionMonitor
from .simulation import WorkerSim, read_sim_settings
from .state import Attempt
from .workers import PHRASES

log = logging.getLogger(__name__)

REACTIONS = {"take_part_away": "withdraw_hand", "push_arm_away": "push_arm_away"}
DURATION_FACTOR = 0.75  # toppra duration factor of the behaviours' motions (peak tool speeds stay near 0.5 m/s)
SMALL_OBJECTS = ("base", "left", "right", "tray", "drill", "driver")  # the gripper may touch these (it holds, places, lights them)
PICK_HOVER = 0.12  # m above a tool where the pick's transit ends and its descent starts
GRASP_HEIGHT = 0.01  # m of the tool centre point above the tool's origin when the fingers close
HOLD_FORCE = 10.0  # N the stabilising fingertips press the part with
HOLD_CLEARANCE = 0.01  # m above the part's top where the descent to the contact stops
CLEARANCE_WAIT = 3.0  # s the arm stands still at most, waiting for the worker to be clear of it before it moves off
_IDLE: dict[tuple, object] = {}  # idle pybullet sessions by (scene file, robot): reused, reset to the scene


def _closest(stats: dict) -> str | None:
    return stats.get("closest_motion", stats.get("motion"))


def _merged(stats: dict, *others: dict) -> dict:
    """The behaviour's motion figures with those of the pick and the way home: every violation, the closer
    approach and the motion that came closest (``closest_motion``)."""
    out = dict(stats)
    if out.get("min_person_distance") is not None:
        out["closest_motion"] = _closest(out)
    for o in others:
        if not o:
            continue
        out["violations"] = list(out.get("violations", [])) + list(o.get("violations", []))
        mine, theirs = out.get("min_person_distance"), o.get("min_person_distance")
        if theirs is not None and (mine is None or theirs < mine):
            out["min_person_distance"], out["closest_motion"] = theirs, _closest(o)
    return out


_SCENES: dict[tuple, object] = {}  # parsed scene files by (path, robot, mtime, size)
_PRIMITIVES: dict[tuple, object] = {}  # fitted primitives by (domain folder, name, spec)


def _scene(path, robot, load_scene):
    from pathlib import Path

    st = Path(path).stat()
    key = (str(path), robot, st.st_mtime_ns, st.st_size)
    if key not in _SCENES:
        _SCENES.clear()
        _SCENES[key] = load_scene(path, robot)
    return _SCENES[key]


def _session(scene, key: tuple, gui: bool):
    """A session with ``scene`` as loaded: an idle one reset (objects, arm, gripper, person) or a new one."""
    from robots.sim import SimSession, pose_matrix, quat_yaw

    s = None if gui else _IDLE.pop(key, None)
    if s is None:
        return SimSession(scene, gui=gui)
    s.held.clear()
    s.carried_by_person.clear()
    for o in scene.objects:
        s.set_object_pose(o.name, pose_matrix(o.pose.xyz, quat_yaw(o.pose.yaw)))
        s.stop_object(o.name)  # a pose reset keeps the body's velocity: a pressed part would start moving
    s.robot.set_q(scene.robot.home)
    s.robot.set_gripper(scene.robot.gripper.open)
    s.hold_motors = None  # made afresh by the first hold, as in a new session
    if s.person is not None:
        s.person.set_posture(scene.person.posture)
    s.time = 0.0
    return s


class SimBench(SteppedWorld):
    def __init__(self, model: AssistiveModel, config: WorldConfig):
        from robots.robot import Robot
        from robots.scene import load_scene

        from ..symbolic.worlds.person_sim import PersonSim
        from ..symbolic.worlds.sensing import check_names, parse_sensing

        self.model = model
        self.settings = read_sim_settings(model)
        self._key = (str(model.scene), config.robot)
        scene = _scene(model.scene, config.robot, load_scene)
        self.session = _session(scene, self._key, config.gui)
        self.robot = Robot(self.session, config.rng)
        self.person = PersonSim(self.session.person, config.rng, scene.person.reactions)
        self.home = self.session.robot.q()
        self.tool_rest = {name: self.session.object_pose(name) for name in dict(self.settings.tools).values()}
        self.tests = parse_sensing(model.task.model)
        self.workspaces = {w.name: w for w in scene.workspaces}
        check_names(self.tests, model.task.model, set(self.session.frames()) | set(self.workspaces))
        self._effects = dict(self.settings.effects)
        self._check_effects()
        # what the worker's finished skills move may land beside the gripper (the cover over a holding hand)
        self._worker_parts = {n.format_map(dict(zip((p for p, _ in sk.ground.action.params), sk.args)))
                              for sk in model.task.skills for e in self._effects.get(sk.name, ()) for n in (e.move, *e.carry)}
        self.sim = WorkerSim(model, config.user, config.rng, self.settings, tuple(config.events))
        self._models: dict = {}
        self._hold = None
        self._leave: np.ndarray | None = None  # the tool position above a hold where the way home starts (see _press)
        self._closing: tuple | None = None  # set while the arm is free (see _worker_tick)
        self._ready: str | None = None  # the tool prepared in the gripper for the retrieval expected next
        self._stopped = ""  # why a motion of this step was stopped by the safety monitor ("" while none was)
        self.violations = 0
        self.min_distance = math.inf
        self.sensing_mismatches: list[str] = []  # observations whose sensed atoms differ from the worker's real progress
        self._pose_for_skill()
        self._settle(1.0)

    def _check_effects(self) -> None:
        """Every name an effect forms for a ground skill must be in the scene (else exit 2 at its line)."""
        from pathlib import Path

        frames = set(self.session.frames())
        path = Path(self.model.source).parent / "simulation.yaml"
        for skill in self.model.task.skills:
            binding = dict(zip((p for p, _ in skill.ground.action.params), skill.args))
            for e in self._effects.get(skill.name, ()):
                names = [("move", e.move), *(("carry", c) for c in e.carry)] + ([("to", e.to)] if isinstance(e.to, str) else [])
                for key, raw in names:
                    try:
                        name = raw.format_map(binding)
                    except (KeyError, ValueError, IndexError):
                        name = None
                    if name is None or name not in (frames if key == "to" else self.session.objects):
                        raise InputError.at(path, e.line, None, f"effects.{skill.name}: {key}: '{raw}' is not "
                                            f"{'a frame' if key == 'to' else 'an object'} of the scene for {skill.label}",
                                            f"use one of: {', '.join(sorted(frames if key == 'to' else self.session.objects))}"
                                            + (f" (parameters: {', '.join('{' + k + '}' for k in binding)})" if binding else ""))

    # ------------------------------------------------------------------ the worker's body and hands
    def _pose_for_skill(self) -> None:
        skill = self.sim.skill
        postures, which = dict(self.settings.postures), "rest"
        if skill is not None and skill.args and skill.args[0] in postures:
            which = skill.args[0]  # at the plate
        elif skill is not None and skill.name in postures:
            which = skill.name
        angles = dict(dict(self.settings.postures).get(which, ()))
        self.person.target = self.person.nominal.with_(**angles) if angles else self.person.nominal
        self.person.rate = 2.0

    def _apply_effects(self, skill) -> None:
        """The worker's finished skill in the scene: its parts where ``effects:`` puts them."""
        s = self.session
        binding = dict(zip((p for p, _ in skill.ground.action.params), skill.args))
        for e in self._effects.get(skill.name, ()):
            name = e.move.format_map(binding)
            old = s.object_pose(name)
            new = old.copy()
            ref = s.frames()[e.to.format_map(binding)][:3, 3] if isinstance(e.to, str) else np.asarray(e.to)
            new[:3, 3] = ref + np.asarray(e.offset)
            riders = {c.format_map(binding): np.linalg.inv(old) @ s.object_pose(c.format_map(binding)) for c in e.carry}
            s.set_object_pose(name, new)
            for c, rel in riders.items():
                s.set_object_pose(c, new @ rel)

    def _tick(self) -> None:
        dt = self.session.dt
        self.person.advance(dt)
        self.session.advance(dt)
        if self._hold is not None:
            self._hold.update(dt)
        self.session.sync()

    def _settle(self, seconds: float) -> None:
        for _ in range(int(seconds / self.session.dt)):
            self._tick()

    def _sensed(self) -> frozenset:
        from ..symbolic.worlds.sensing import SensedWorld, sense

        frames = self.session.frames()
        return sense(self.tests, self.model.task.model, SensedWorld(frames, frames, set(self.session.held), self.workspaces))

    def _sensed_atoms(self) -> frozenset[str]:
        """The task-progress atoms the scene shows now."""
        cue_preds = self.model.task.cue_predicates
        return frozenset(str(a) for a in self._sensed() if a.predicate not in cue_preds)

    def observe(self) -> Observation:
        frames = self.session.frames()
        sensed = self._sensed()
        cue_preds = self.model.task.cue_predicates
        atoms = frozenset(str(a) for a in sensed if a.predicate not in cue_preds)
        cues = frozenset(str(a) for a in sensed if a.predicate in cue_preds)
        state = self.sim.observe()  # who leads, the subtasks' history (what the robot itself timed)
        if atoms != state.atoms:
            self.sensing_mismatches.append(f"sensed {sorted(atoms)}, the worker's progress is {sorted(state.atoms)}")
            log.warning("sensing: %s", self.sensing_mismatches[-1])
        return Observation(replace(state, atoms=atoms, cues=cues), frames)

    # ------------------------------------------------------------------ motions
    def _primitive(self, name: str):
        if name not in self._models:
            from pathlib import Path

            from ..learning import load_primitive

            spec = dict(self.model.primitives)[name]
            key = (str(Path(self.model.source).parent), name, repr(spec))
            if key not in _PRIMITIVES:
                _PRIMITIVES[key] = load_primitive(Path(self.model.source).parent, name, spec)
            self._models[name] = _PRIMITIVES[key]
        return self._models[name]

    def _target(self, behaviour) -> np.ndarray:
        frame = self.session.frames()[behaviour.target]
        pose = frame.copy()
        pose[:3, 3] = frame[:3, 3] + frame[:3, :3] @ np.asarray(behaviour.offset)
        return pose

    def _work(self, factor: float) -> bool:
        """One control tick of the worker's work (and the simulator); True when the subtask is done."""
        self._tick()
        return self.sim.work_for(self.session.dt, factor)

    def _worker_tick(self, dt: float, factor: float, hold_at_end: bool = False) -> bool:
        """The worker's work during one tick of a robot motion; True once the subtask is done. While the arm is
        free (``self._closing``: the attempt's behaviour, instantiation, confidence, target and the step's clock)
        a finished subtask is closed at once and the worker goes on with the next, without help yet;
        otherwise ``hold_at_end`` keeps the subtask just short of done (the step ends it after the motion)."""
        sim = self.sim
        if self._closing is not None and self._closing[-1]:  # closed: the next subtask, unhelped
            factor, hold_at_end = 1.0, True
        if sim.skill is None:
            return False
        if hold_at_end:
            sim.progress = min(sim.progress + dt / (sim.work * factor), 0.999)
            sim.elapsed += dt
            sim.clock += dt
            return False
        done = sim.work_for(dt, factor)
        if done and self._closing is not None:
            b, inst, confidence, target, t, events, _ = self._closing
            self._close_subtask(Attempt(b, inst, t[0], "helped" if b != WAIT else "waited", confidence, target), events)
            self._closing = self._closing[:-1] + (True,)
            return False
        return done

    def _free_arm(self, closing: tuple, factor: float, t: list, events: list, prepare: str | None) -> StepRun:
        """The arm is free while the worker works (they have the tool, or nothing is helping): the tool of the
        retrieval the policy expects next (``prepare``) is picked first, from wherever it lies, since the next
        help waits for it; with the gripper still empty the tools lying about go back to the rack; then the arm
        goes home, unless the worker has moved on meanwhile and the arm holds the prepared tool: then the next
        help starts from here (a way home and back would only delay it). Returns (the motions' figures, whether
        the subtask closed)."""
        self._closing = closing + (t, events, False)
        try:
            chores: list = []
            yield from self._prepare(prepare, factor, t, chores, events)
            # the chores wait while the next help's tool is in the worker's hand: it is laid down when the subtask is
            # done, and the arm must be free to bring it then
            if prepare is None or (prepare not in self.session.held and prepare not in self.session.carried_by_person):
                yield from self._tidy(factor, t, chores, events, keep=prepare)
                yield from self._prepare(prepare, factor, t, chores, events)  # a tool that was held before is back now
            if prepare is not None and prepare in self.session.held:
                self._ready = prepare
            home = {} if self._waits_ready() else (yield from self._go_home(t, factor))
            return [*chores, home] if home else chores, self._closing[-1]
        finally:
            self._closing = None

    def _waits_ready(self) -> bool:
        """Whether the arm holds the tool prepared for the retrieval expected next while the worker is already on
        that next subtask (waiting for help): the next step starts from where the arm is, not from home."""
        closed = self._closing is None or self._closing[-1]
        return closed and self._ready is not None and self._ready in self.session.held

    def _prepare(self, tool: str | None, factor: float, t: list, stats: list, events: list) -> StepRun:
        """Pick ``tool`` into the empty gripper from wherever it lies, while the current subtask is still on."""
        s = self.session
        if tool is None or self._stopped or self._closing[-1] or s.held or tool in s.carried_by_person:
            return
        _, why = yield from self._pick(tool, factor, t, stats)
        events.append(f"the {tool} is not prepared: {why}" if why else f"prepared the {tool}")

    def _moving(self, motion, factor: float, t: list, hold_at_end: bool = False) -> StepRun:
        """Follow ``motion`` tick by tick while the worker works; returns whether the subtask finished."""
        finished = False
        while not self._body_then(motion).ended:
            t[0] += self.session.dt
            if self._hold is not None:
                self._hold.update(self.session.dt)
            finished = self._worker_tick(self.session.dt, factor, hold_at_end) or finished
            yield Tick(StepStatus.RUNNING, t[0], min(self.sim.progress, 0.99))
        res = motion.result
        self.violations += len(res.stats.violations)
        self.min_distance = min(self.min_distance, res.stats.min_person_distance)
        return finished

    def _body_then(self, motion):
        """One tick of a robot motion, the worker's body moving on meanwhile (toward its posture, or a reaction):
        the safety check of the tick sees the body where it is now."""
        self.person.advance(self.session.dt)
        return motion.update()

    def _motion_to(self, pose: np.ndarray, inst: str):
        from primitives import yaw_frame
        from robots.cartesian import heading_of, nearest_heading
        from robots.follow import CartesianTrajectory, SpeedLimits

        s = self.session
        tool0 = s.robot.tool_pose()
        start, goal = tool0[:3, 3], pose[:3, 3]
        traj = self._primitive(inst).generate([yaw_frame(start, 0.0, 6), yaw_frame(goal, heading_of(pose), 6)],
                                              np.concatenate([start, np.zeros(3)]), dt=s.dt)
        h0 = heading_of(tool0)
        h1 = nearest_heading(h0, heading_of(pose))
        n = len(traj.x)
        headings = h0 + (h1 - h0) * np.minimum(1.0, np.arange(n) / max(1, n - 1) * 1.5)
        return self.robot.follow(CartesianTrajectory(traj.t, traj.x, headings), SpeedLimits(DURATION_FACTOR))

    def _vertical(self, z_to: float):
        """A straight vertical tool motion from where the tool is to height ``z_to`` (IK at every sample)."""
        from robots.cartesian import heading_of
        from robots.follow import CartesianTrajectory

        tool = self.session.robot.tool_pose()
        zs = np.linspace(float(tool[2, 3]), z_to, 8)
        xyz = np.array([[tool[0, 3], tool[1, 3], z] for z in zs])
        return self.robot.follow(CartesianTrajectory(np.linspace(0.0, 1.0, len(zs)), xyz, np.full(len(zs), heading_of(tool))),
                                 DURATION_FACTOR, ik_stride=3)  # IK (collision-checked) every 4 cm of a 12 cm move

    def _ik(self, pose: np.ndarray) -> np.ndarray | None:
        """A collision-free configuration for ``pose`` (seeded from here, then from home), or None."""
        s, kin = self.session, self.robot.kin
        q0 = s.robot.q()
        try:
            for seed in (q0, self.home):
                res = kin.ik(pose, rest=self.home, seed=seed, restarts=2, rng=self.robot.rng)
                if res.success and self.robot.checker.valid(res.q):
                    return res.q
            return None
        finally:
            s.robot.set_q(q0)
            s.sync()

    def _run(self, motion, what: str, factor: float, t: list, stats: list, hold_at_end: bool = False) -> StepRun:
        """Run one motion of a behaviour; returns (finished, why it failed or None). A motion the safety
        monitor stopped is remembered (``self._stopped``: why): the step then ends STOPPED, not FAILED, and the
        arm's only motion after it is the way home."""
        if motion.timed is None:
            return False, f"{what}: {motion.result.reason}"
        finished = yield from self._moving(motion, factor, t, hold_at_end)
        out = motion.result.stats.to_json()
        out["violations"] = [f"{what}: {v}" for v in out.get("violations", [])]  # which motion, for the bench's list
        stats.append({**out, "planner": motion.result.planner, "motion": what})
        if motion.result.status.name == "STOPPED":
            self._stopped = f"{what}: {motion.result.reason}"
            return finished, self._stopped
        return finished, None

    def _pick(self, tool: str, factor: float, t: list, stats: list) -> StepRun:
        """Pick ``tool`` where it lies: transit to above it, descend, grasp, lift. Returns (finished, why not)."""
        from robots.cartesian import heading_of, nearest_heading, tool_pose

        s, checker = self.session, self.robot.checker
        at = s.object_pose(tool)
        heading = nearest_heading(heading_of(s.robot.tool_pose()), heading_of(at))  # fingers close across the tool
        grasp_z = float(at[2, 3]) + GRASP_HEIGHT
        checker.contacts, checker.held_contacts = set(), set()
        checker.ignore = set(s.held)
        finished, why = yield from self._transit_above(tool_pose(np.r_[at[:2, 3], grasp_z + PICK_HOVER], heading),
                                                       f"pick {tool}", "above it", factor, t, stats)
        if why:
            return finished, why
        checker.ignore = {tool}  # the fingers close around it
        f2, why = yield from self._run(self._vertical(grasp_z), f"pick {tool} (descent)", factor, t, stats)
        if why:
            return finished or f2, why
        self.robot.grasp(tool)
        f3, why = yield from self._run(self._vertical(grasp_z + PICK_HOVER), f"pick {tool} (lift)", factor, t, stats)
        return finished or f2 or f3, why

    def _transit_above(self, pose: np.ndarray, what: str, where: str, factor: float, t: list, stats: list) -> StepRun:
        """Transit to a collision-free configuration at ``pose`` (where a descent starts)."""
        q_above = self._ik(pose)
        if q_above is None:
            return False, f"{what}: no collision-free configuration {where}"
        return (yield from self._run(self.robot.transit_motion(q_above, DURATION_FACTOR), f"{what} (transit)",
                                     factor, t, stats))

    def _place_on(self, tool: str, factor: float, t: list, stats: list) -> StepRun:
        """Set the held ``tool`` down where the gripper is (descend onto what is below, release, rise)."""
        s = self.session
        lo = s.object_bounds(tool)[0]
        below = s.robot.tool_pose()[2, 3] - lo[2]  # tool centre point above the tool's bottom
        tray_top = s.object_bounds("tray")[1][2] if "tray" in s.objects else lo[2]
        z0 = float(s.robot.tool_pose()[2, 3])
        finished, why = yield from self._run(self._vertical(tray_top + below + 0.005), f"place {tool} (descent)", factor, t, stats)
        if why:
            return finished, why
        self.robot.release(tool)
        s.drop(tool)
        self.robot.checker.ignore = set(SMALL_OBJECTS)
        f2, why = yield from self._run(self._vertical(z0), f"place {tool} (rise)", factor, t, stats)
        return finished or f2, why

    def _at_rest(self, tool: str) -> bool:
        return tool not in self.session.held and tool not in self.session.carried_by_person and \
            float(np.linalg.norm(self.session.object_pose(tool)[:3, 3] - self.tool_rest[tool][:3, 3])) < 0.01

    def _put_back(self, tool: str, factor: float, t: list, stats: list) -> StepRun:
        """Carry the held ``tool`` back to its rack place: transit to above it, descend, release, rise.
        Returns (finished, why not)."""
        from robots.cartesian import heading_of, tool_pose

        s = self.session
        self._checker_for(None)
        goal = self.tool_rest[tool].copy()
        goal[2, 3] += 0.005  # released just above the bench; it drops onto it
        grip = goal @ np.linalg.inv(s.held[tool])  # the tool centre point that puts the tool there as it is held
        heading = heading_of(grip)
        finished, why = yield from self._transit_above(tool_pose(np.r_[grip[:2, 3], grip[2, 3] + PICK_HOVER], heading),
                                                       f"return {tool}", "above its rack place", factor, t, stats)
        if why:
            return finished, why
        f2, why = yield from self._run(self._vertical(float(grip[2, 3])), f"return {tool} (descent)", factor, t, stats)
        if why:
            return finished or f2, why
        self.robot.release(tool)
        s.drop(tool)
        self._checker_for(None)
        f3, why = yield from self._run(self._vertical(float(grip[2, 3]) + PICK_HOVER), f"return {tool} (rise)", factor, t, stats)
        return finished or f2 or f3, why

    def _tidy(self, factor: float, t: list, stats: list, events: list, keep: str | None = None) -> StepRun:
        """While the arm is free: every tool the worker has laid down goes back to the rack (a real pick and
        place, the worker working on at ``factor``)."""
        for tool in self.tool_rest:
            if self._closing is not None and self._closing[-1]:
                break  # the worker is on the next skill: the arm goes home, ready to help with it
            if self._at_rest(tool) or tool in self.session.carried_by_person or tool == keep:
                continue
            if tool not in self.session.held:
                _, why = yield from self._pick(tool, factor, t, stats)
                if why:
                    log.warning("tidying: %s", why)
                    events.append(f"the {tool} stays where it lies: {why}")
                    if self._stopped:
                        return  # after a safety stop the arm only goes home
                    continue
            _, why = yield from self._put_back(tool, factor, t, stats)
            if why:
                log.warning("tidying: %s", why)
                events.append(f"the {tool} is not back on the rack: {why}")
                if self._stopped:
                    return
                continue
            events.append(f"returned the {tool} to the rack")

    def _press(self, part: str, factor: float, t: list, stats: list) -> StepRun:
        """Down onto ``part`` and hold it under HOLD_FORCE (pybullet contact forces). Returns (finished, why not)."""
        from robots.contact import PRESS_RANGE, ContactHold

        s = self.session
        top = float(s.object_bounds(part)[1][2])
        self._leave = s.robot.tool_pose()[:3, 3].copy()  # the way out of the hold is the way in: straight up to here
        finished, why = yield from self._run(self._vertical(top + HOLD_CLEARANCE), f"hold {part} (descent)", factor, t, stats)
        if why:
            return finished, why
        tip = s.robot.fingertip_height()
        surface = s.robot.tool_pose()
        surface[2, 3] += top - tip + 0.002  # the fingertips just above the part's top (2 mm)
        pressed = surface.copy()
        pressed[2, 3] -= PRESS_RANGE
        q, here = [], s.robot.q()
        for pose in (surface, pressed):
            res = self.robot.kin.ik(pose, rest=q[-1] if q else here, seed=q[-1] if q else here, restarts=0, rng=self.robot.rng)
            s.robot.set_q(here)  # IK moved the model: the arm stays where the descent left it
            if not res.success:
                return finished, f"hold {part}: no IK solution at the part's surface"
            q.append(res.q)
        self._hold = ContactHold(self.robot, part, HOLD_FORCE, q[0], q[1])
        return finished, None

    def _end_hold(self) -> dict:
        """Stop pressing (the arm stays where the hold left it, until the way home rises from it); the hold's
        measured contact."""
        if self._hold is None:
            return {}
        self._hold.release()
        out = self._hold.stats.to_json(HOLD_FORCE)
        out["part"] = self._hold.part
        self._hold = None
        return out

    @staticmethod
    def _with_hold(stats: dict, contact: dict) -> dict:
        """The step's motion figures with the hold's: its contact, its closest approach and any violation."""
        if not contact:
            return stats
        what = f"hold {contact['part']}"
        hold = {"motion": what, "min_person_distance": contact["min_person_distance"],
                "violations": [f"{what}: {v}" for v in contact["violations"]]}
        return {**_merged(stats, hold), "contact": contact}

    def _hold_stopped(self) -> str:
        """Why the safety monitor stops the hold now ("" while it holds safely); remembered as a stop."""
        if self._hold is None or not self._hold.violation:
            return ""
        self._stopped = self._stopped or f"hold {self._hold.part}: {self._hold.violation}"
        return self._stopped

    def _leave_hold(self, t: list, factor: float) -> StepRun:
        """After a hold the way home starts straight up, the way the fingers came down, before any transit:
        monitored like every motion (no contact with the person allowed), the worker working on meanwhile."""
        start, self._leave = self._leave, None
        if start is None:
            return []
        tool = self.session.robot.tool_pose()[:3, 3]
        if np.linalg.norm(tool[:2] - start[:2]) > 0.01 or tool[2] >= start[2] - 1e-3:
            return []  # the arm is elsewhere by now (a preempted step moved on)
        self._checker_for(None)
        out: list = []
        _, why = yield from self._run(self._vertical(float(start[2])), "leave hold (rise)", factor, t, out,
                                      hold_at_end=self._closing is None)
        if why and not self._stopped:
            log.warning("leaving the hold: %s", why)
        return out

    # ------------------------------------------------------------------ a step
    def _end_subtask(self, attempt: Attempt, t: list, events: list[str], stats: dict) -> StepRun:
        """The worker's skill took effect (:meth:`_close_subtask`), then the robot's way home (:meth:`_after_subtask`)."""
        stats = self._with_hold(stats, self._end_hold())
        self._close_subtask(attempt, events)
        return (yield from self._after_subtask(t, events, stats))

    def _close_subtask(self, attempt: Attempt, events: list[str]) -> None:
        """The worker's skill took effect: its parts are where the skill leaves them, the tool in the worker's
        hand is laid down (``set_down:``; the robot returns it to the rack when its arm is free), the worker
        turns to the next skill."""
        done = self.sim.skill
        events += self.sim.finish_subtask(attempt)
        if done is not None:
            self._apply_effects(done)
        spots = dict(self.settings.set_down)
        for tool in [o for o in self.session.carried_by_person if o in self.tool_rest]:
            self._set_down(tool, spots)
        self._pose_for_skill()

    def _after_subtask(self, t: list, events: list[str], stats: dict) -> StepRun:
        """A tool still in the gripper goes back to the rack, the robot goes home while the worker starts the next
        skill, the worker's arm reaches its posture; then the step ends."""
        back: list = []
        for tool in [o for o in self.session.held if o in self.tool_rest and o != self._ready]:  # ended before it was given
            if self._stopped:
                break  # after a safety stop the arm only goes home
            _, why = yield from self._put_back(tool, 1.0, t, back)
            events.append(f"returned the {tool} to the rack" if not why else f"the {tool} is not back on the rack: {why}")
        if back:
            stats = _merged(stats, *back)
        home = {} if self._waits_ready() else (yield from self._go_home(t))
        still = yield from self._arm_settles(t)
        stats = {**_merged(stats, home, still), "sensing_match": self._sensed_atoms() == self.sim.observe().atoms}
        return self._step_end(t, events, stats)

    def _step_end(self, t: list, events: list[str], stats: dict) -> StepResult:
        """The step's result once its motions are over: SUCCEEDED, or STOPPED if the safety monitor stopped one."""
        if self._stopped:
            return StepResult(StepStatus.STOPPED, t[0], tuple(events), stats, reason=self._stopped)
        return StepResult(StepStatus.SUCCEEDED, t[0], tuple(events), stats)

    def _set_down(self, tool: str, spots: dict) -> None:
        """The worker lays the tool down when the subtask is done (their hands are kinematic, as in ``effects:``):
        upright at its ``set_down:`` spot, or where it is when there is none."""
        s = self.session
        s.carried_by_person.pop(tool, None)
        pose = self.tool_rest[tool].copy()
        pose[:3, 3] = spots[tool] if tool in spots else s.object_pose(tool)[:3, 3]
        s.set_object_pose(tool, pose)
        if tool not in spots:
            s.drop(tool)

    def _arm_settles(self, t: list, limit: float = 1.0) -> StepRun:
        """The worker's arm reaches the next skill's posture (the robot observes it after that). An arm that waits
        away from home (holding a prepared tool) is watched like a motion: the worker's clearance every tick.
        Returns those figures ({} at home)."""
        waited, away = 0.0, np.max(np.abs(self.session.robot.q() - self.home)) >= 1e-3
        closest, what = math.inf, f"wait with the {self._ready}" if self._ready else "wait away from home"
        while self.person.moving and waited < limit:
            waited += self.session.dt
            t[0] += self.session.dt
            self._tick()
            if away:
                closest = min(closest, self.robot.checker.person_distance(horizon=0.2))
            if self.sim.skill is not None:
                self.sim.progress = min(self.sim.progress + self.session.dt / self.sim.work, 0.999)
                self.sim.elapsed += self.session.dt
                self.sim.clock += self.session.dt
            yield Tick(StepStatus.RUNNING, t[0], min(self.sim.progress, 0.99))
        if not away:
            return {}
        limit = self.robot.monitor.min_person_distance
        bad = [f"{what}: person_distance: {closest:.4g} exceeds {limit:.4g}"] if closest < limit else []
        if bad:
            self._stopped = self._stopped or bad[0]
        return {"motion": what, "min_person_distance": None if closest == math.inf else round(closest, 4), "violations": bad}

    def _go_home(self, t: list, factor: float = 1.0) -> StepRun:
        """Back to the home configuration while the worker goes on with the current subtask (at ``factor``:
        with the help they have, e.g. the tool in hand). The arm first waits, still, until the worker is clear of it
        (after a stop they may be right at it), and from a hold it rises off the part (:meth:`_leave_hold`)."""
        yield from self._await_clearance(t, factor)
        rise = yield from self._leave_hold(t, factor)
        home = yield from self._transit_home(t, factor)
        return _merged(home, *rise) if rise and home else (rise[0] if rise else home)

    def _await_clearance(self, t: list, factor: float) -> StepRun:
        """Stand still while the worker is within the person margin of the arm (no motion may start there), at
        most CLEARANCE_WAIT seconds; the worker works on meanwhile."""
        margin, waited = self.session.scene.person_margin, 0.0
        while waited < CLEARANCE_WAIT and self.robot.checker.person_distance(horizon=margin) < margin:
            waited += self.session.dt
            t[0] += self.session.dt
            self._tick()
            self._worker_tick(self.session.dt, factor, hold_at_end=self._closing is None)
            yield Tick(StepStatus.RUNNING, t[0], min(self.sim.progress, 0.99))

    def _transit_home(self, t: list, factor: float) -> StepRun:
        if np.max(np.abs(self.session.robot.q() - self.home)) < 1e-3:
            return {}
        self._checker_for(None)
        back = self.robot.transit_motion(self.home, DURATION_FACTOR)
        if back.timed is None:
            log.warning("no way home: %s", back.result.reason)
            return {"home": back.result.reason}
        while not self._body_then(back).ended:
            t[0] += self.session.dt
            self._worker_tick(self.session.dt, factor, hold_at_end=self._closing is None)  # a free arm: the worker goes on
            yield Tick(StepStatus.RUNNING, t[0], min(self.sim.progress, 0.99))
        self.violations += len(back.result.stats.violations)
        if back.result.status.name == "STOPPED":
            self._stopped = self._stopped or f"home: {back.result.reason}"
        out = back.result.stats.to_json()
        out["violations"] = [f"home: {v}" for v in out.get("violations", [])]
        out["home_duration"], out["motion"] = out.get("duration"), "home"
        return out

    def _checker_for(self, behaviour) -> None:
        s, checker = self.session, self.robot.checker
        near_hand = behaviour is not None and behaviour.target in {p.name for p in s.scene.person.points}
        checker.contacts = s.person.contact_segments("right_hand") if near_hand else set()
        checker.held_contacts = set(checker.contacts)
        checker.ignore = set(SMALL_OBJECTS) | self._worker_parts | set(s.held) | set(s.carried_by_person)

    def _give(self, tool: str, b, events: list[str]) -> None:
        """The worker takes the tool: from the gripper (a handover) or from the tray, into the working hand."""
        s = self.session
        s.detach(tool)
        rel = np.linalg.inv(s.person.frames["right_hand"]) @ s.object_pose(tool)
        rel[:3, 3] = 0.0  # in the palm
        s.carried_by_person[tool] = ("right_hand", rel)
        s.set_object_pose(tool, s.person.frames["right_hand"] @ rel)
        events.append(f"{self.sim.worker.name} takes the {tool}" + ("" if b.name == "hand_tool" else " from the tray"))

    def _failed(self, t: list, events: list, stats: list, why: str, tried: Attempt) -> StepRun:
        """A motion of the behaviour could not be planned or ended early: the arm goes back home (a planned
        transit; the worker works on meanwhile) and the failure is evidence against the behaviour in this task
        state, as a rejection is (``WorkerSim.reject``: tried in this subtask, then counted by the learner). After a
        safety stop the held tool is not returned: the arm's only motion is the way home."""
        contact = self._end_hold()
        self._pose_for_skill()
        back: list = []
        self._ready = None
        for tool in [o for o in self.session.held if o in self.tool_rest and not self._stopped]:  # a stop: home only
            _, not_back = yield from self._put_back(tool, 1.0, t, back)
            events.append(f"returned the {tool} to the rack" if not not_back else f"the {tool} is not back on the rack: {not_back}")
        stats = list(stats) + back
        home = yield from self._go_home(t)
        self.sim.reject(replace(tried, seconds=t[0]))
        events.append(f"{tried.behaviour} failed after {t[0]:.1f} s: {why}")
        merged = self._with_hold(_merged(stats[0], *stats[1:], home) if stats else home, contact)
        status = StepStatus.STOPPED if self._stopped else StepStatus.FAILED
        return StepResult(status, t[0], tuple(events), merged, reason=self._stopped or why)

    def perform(self, step: Step) -> StepRun:
        sim, dt = self.sim, self.session.dt
        if sim.skill is None:
            return StepResult(StepStatus.FAILED, reason="the task is finished: nothing to help with")
        behaviour, inst = step.action, (step.args[0] if step.args else WAIT)
        target = step.args[1] if len(step.args) > 1 else ""
        ahead = step.args[2:4]  # the retrieval the policy expects next, (behaviour, skill): its tool may be prepared
        prepare = dict(self.settings.tools).get(ahead[1].split("(")[0]) if len(ahead) == 2 and \
            self.model.behaviour(ahead[0]).cls == "retrieval" else None
        t, events = [0.0], []
        self._stopped = ""
        try:
            if behaviour == WAIT:
                chores, closed = yield from self._free_arm((WAIT, WAIT, 0.0, target), 1.0, t, events, prepare)
                stats = _merged(chores[0], *chores[1:]) if chores else {}
                if closed:
                    return (yield from self._after_subtask(t, events, stats))
                if self._stopped:  # a chore was stopped: the step ends (the arm went home)
                    return self._step_end(t, events, stats)
                while not self._work(1.0):
                    t[0] += dt
                    yield Tick(StepStatus.RUNNING, t[0], min(sim.progress, 0.99))
                return (yield from self._end_subtask(Attempt(WAIT, WAIT, t[0], "waited", 0.0, target), t, events, stats))
            b = self.model.behaviour(behaviour)
            tried = Attempt(behaviour, inst, 0.0, "failed", 0.0, target)
            rejects = sim.rejects(behaviour, target)
            slow = sim.worker.simulated.interference if rejects else 1.0
            tool = dict(self.settings.tools).get(target.split("(")[0]) if b.cls == "retrieval" else None
            motions: list[dict] = []
            finished = False
            for other in [o for o in self.session.held if o in self.tool_rest and o != tool]:  # prepared for help not given
                f, why = yield from self._put_back(other, slow, t, motions)
                finished = finished or f
                if why:
                    return (yield from self._failed(t, events, motions, why, tried))
                events.append(f"returned the {other} to the rack")
            self._ready = None
            if tool is not None and tool in self.session.held:
                events.append(f"the {tool} was ready in the gripper")
            elif tool is not None:  # from wherever it lies, a real pick
                f, why = yield from self._pick(tool, slow, t, motions)
                finished = finished or f
                if why:
                    return (yield from self._failed(t, events, motions, why, tried))
                events.append(f"picked the {tool}")
            self._checker_for(b)
            motion = self._motion_to(self._target(b), inst)
            main = len(motions)  # the behaviour's own motion: its figures head the step's
            f2, why = yield from self._run(motion, inst, slow, t, motions)
            finished = finished or f2
            if why:
                return (yield from self._failed(t, events, motions, why, tried))
            if tool is not None and b.name != "hand_tool":  # set down on the tray
                f3, why = yield from self._place_on(tool, slow, t, motions)
                finished = finished or f3
                if why:
                    return (yield from self._failed(t, events, motions, why, tried))
                events.append(f"placed the {tool} on the tray")
            if b.cls == "stabilisation":
                f4, why = yield from self._press(b.target, slow, t, motions)
                finished = finished or f4
                if why:
                    return (yield from self._failed(t, events, motions, why, tried))
            stats = _merged(motions[main], *(m for k, m in enumerate(motions) if k != main))
            if len(motions) > 1:
                stats["motions"] = [{k: m.get(k) for k in ("motion", "duration", "planner")} for m in motions]
            if finished:
                return (yield from self._end_subtask(Attempt(behaviour, inst, t[0], "waited", 0.0, target), t, events, stats))
            # the worker's part, watched by the rejection monitor
            monitor = RejectionMonitor(b.phases, self.model.rejection)
            engage = None if rejects else sim.sample_engagement(behaviour)
            react_at = sim.sample_engagement(behaviour)
            in_phase = 0.0
            while True:
                t[0] += dt
                in_phase += dt
                done = self._work(slow)
                if self._hold_stopped():  # the worker came too close to the holding arm: a safety stop
                    return (yield from self._failed(t, events, [stats], self._stopped, tried))
                if done:
                    return (yield from self._end_subtask(Attempt(behaviour, inst, t[0], "waited", monitor.confidence, target), t, events, stats))
                if engage is not None and in_phase >= engage:
                    if tool is not None:
                        self._give(tool, b, events)
                    break
                if rejects in REACTIONS and react_at is not None and in_phase >= react_at:
                    self.person.perform(REACTIONS[rejects])
                    events.append(f"{sim.worker.name}: {REACTIONS[rejects]}")
                    react_at = None
                if monitor.update(b.worker_phase, in_phase):
                    sim.reject(Attempt(behaviour, inst, t[0], "rejected", monitor.confidence, target))
                    events.append(f"{behaviour} rejected: the worker {PHRASES.get(rejects, rejects)} (confidence {monitor.confidence:.2f} "
                                  f"after {in_phase:.1f} s in {b.phases[b.worker_phase].name})")
                    contact = self._end_hold()
                    self._pose_for_skill()  # the worker goes back to the work while the arm rises and goes home
                    back: list = []
                    if tool is not None and tool in self.session.held and not self._stopped:  # the tool nobody took: to the rack
                        _, not_back = yield from self._put_back(tool, slow, t, back)
                        events.append(f"returned the {tool} to the rack" if not not_back else
                                      f"the {tool} is not back on the rack: {not_back}")
                    home = yield from self._go_home(t)
                    return self._step_end(t, events, self._with_hold(_merged(stats, *back, home), contact))
                yield Tick(StepStatus.RUNNING, t[0], min(sim.progress, 0.99))
            factor = sim.help_factor(behaviour, inst, target)
            if tool is not None:  # the worker has the tool: the arm is free to tidy and go home meanwhile
                chores, closed = yield from self._free_arm((behaviour, inst, monitor.confidence, target), factor, t, events,
                                                           prepare)
                stats = _merged(stats, *chores)
                if closed:
                    return (yield from self._after_subtask(t, events, stats))
                if self._stopped:  # a chore was stopped: the step ends, counted like a failed motion of the behaviour
                    return (yield from self._failed(t, events, [stats], self._stopped, tried))
            while True:
                # a stabilising hold helps only while its contact holds
                done = self._work(factor if self._hold is None or self._hold.in_contact() else 1.0)
                if self._hold_stopped():
                    return (yield from self._failed(t, events, [stats], self._stopped, tried))
                if done:
                    break
                t[0] += dt
                yield Tick(StepStatus.RUNNING, t[0], min(sim.progress, 0.99))
            return (yield from self._end_subtask(Attempt(behaviour, inst, t[0], "helped", monitor.confidence, target), t, events, stats))
        except Preempted as stop:
            self._end_hold()
            return StepResult(StepStatus.PREEMPTED, t[0], tuple(events), reason=stop.reason)

    def close(self) -> None:
        self._end_hold()
        if self.session.gui or self._key in _IDLE:
            self.session.close()
        else:
            _IDLE[self._key] = self.session  # reused by the next episode of this scene


def sim_bench(domain, users, quick: bool, seed: int = 6, only: tuple[str, ...] | None = None) -> dict:
    """The task-time figures in pybullet: per worker, the learning assistant from nothing over the
    benchmark's episodes (its time after episode 30, as in the symbolic world), no assistance and the
    best non-personalised fixed policy over as many episodes, with every motion's safety figures, the
    stabilising holds' measured contact forces, the picks, and whether the sensed atoms matched the
    worker's real progress after every subtask. ``only`` runs these workers alone (a block that fits
    the CPU); the fixed policy is still the best one over all ``users``."""
    import time

    from ..executive import run_seeded
    from .baselines import best_fixed_mapping, no_assistance, run_fixed

    cpu0 = time.process_time()
    settings = read_sim_settings(domain.model)
    fixed = best_fixed_mapping(domain.model, list(users.values()), settings)
    n = 6 if quick else 50
    late = min(30, n - 3) if quick else 30
    out: dict = {"available": True, "episodes_per_policy": n, "learned_time_over_episodes": [late + 1, n], "workers": {}}
    results: list = []
    episodes = 0
    for w, user in users.items():
        if only is not None and w not in only:
            continue
        u = replace(user, memory="{}")
        learned = []
        for e in range(n):
            ep = run_seeded(domain, u, "sim", seed * 10_000 + e)
            results += [line.result for line in ep.lines]
            learned.append(ep.final_state["clock"] if ep.succeeded else float("nan"))
            episodes += 1
        base = {}
        for name, mapping in (("none", no_assistance(domain.model)), ("best_fixed", fixed)):
            base[name] = float(np.mean([run_fixed(domain, user, mapping, "sim", (seed + 1) * 10_000 + e, results=results)
                                        for e in range(n)]))
            episodes += n
        t = float(np.nanmean(learned[late:]))
        out["workers"][w] = {"learned_time": round(t, 3), "no_assistance_time": round(base["none"], 3),
                             "best_fixed_time": round(base["best_fixed"], 3), "cut_vs_none": round(1 - t / base["none"], 4),
                             "gain_vs_best_fixed": round(1 - t / base["best_fixed"], 4),
                             "episodes_reaching_goal": int(np.sum(np.isfinite(learned))),
                             "task_time_per_episode": [round(float(x), 2) for x in learned]}
    out.update(_sim_figures(results))
    out["episodes"] = episodes
    out["cpu_seconds"] = round(time.process_time() - cpu0, 1)
    out["cpu_seconds_per_episode"] = round(out["cpu_seconds"] / max(episodes, 1), 2)
    return out


def _sim_figures(results: list) -> dict:
    """Safety, failures, picks, contact forces and sensing over every step of the pybullet episodes."""
    motion = [r.motion or {} for r in results]
    holds = [m["contact"] for m in motion if m.get("contact")]
    picks = sum(1 for r in results for e in r.events if e.startswith("picked the "))
    checked = [m["sensing_match"] for m in motion if "sensing_match" in m]
    closest = min((m for m in motion if m.get("min_person_distance") is not None), key=lambda m: m["min_person_distance"],
                  default=None)
    out = {"steps": len(results), "safety_violations": sum(len(m.get("violations", [])) for m in motion),
           "failed_steps": sum(1 for r in results if r.status.value == "failed"),
           "stopped_steps": sum(1 for r in results if r.status.value == "stopped"),
           "failures": sorted({r.reason for r in results if r.status.value in ("failed", "stopped")})[:5],
           "min_person_distance": closest["min_person_distance"] if closest else None,
           "closest_motion": _closest(closest) if closest else None,
           "violations": sorted({v for m in motion for v in m.get("violations", [])})[:10],
           "retrieval": {"picks": picks, "handed_over": sum(1 for r in results for e in r.events if " takes the " in e
                                                             and "tray" not in e),
                         "set_on_tray": sum(1 for r in results for e in r.events if e.startswith("placed the ")),
                         "returned_to_rack": sum(1 for r in results for e in r.events if e.startswith("returned the ")),
                         "prepared": sum(1 for r in results for e in r.events if e.startswith("prepared the ")),
                         "prepared_used": sum(1 for r in results for e in r.events if e.endswith(" was ready in the gripper")),
                         "not_returned": sum(1 for r in results for e in r.events if " is not back on the rack" in e
                                             or " stays where it lies" in e)},
           "sensing": {"subtasks_checked": len(checked), "sensed_equals_progress": int(sum(checked))}}
    if holds:
        means = [h["mean_force"] for h in holds]
        out["stabilisation"] = {"holds": len(holds), "target_force": holds[0]["target_force"],
                                "mean_force": round(float(np.mean(means)), 2), "min_mean_force": round(float(np.min(means)), 2),
                                "max_mean_force": round(float(np.max(means)), 2),
                                "min_force": round(float(np.min([h["min_force"] for h in holds])), 2),
                                "peak_force": round(float(np.max([h["max_force"] for h in holds])), 2),
                                "settled": sum(1 for h in holds if h["settle_seconds"] is not None),
                                "median_settle_seconds": float(np.median([h["settle_seconds"] for h in holds
                                                                          if h["settle_seconds"] is not None] or [np.nan])),
                                "in_contact_fraction": round(float(np.sum([h["in_contact_seconds"] for h in holds]) /
                                                                   max(1e-9, np.sum([h["hold_seconds"] for h in holds]))), 4),
                                "person_contact_force_max": float(np.max([h["person_contact_force"] for h in holds]))}
    return out
