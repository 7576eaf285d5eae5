"""How the sim world carries a step out, tick by tick (a mixin of :class:`~.sim.SimWorld`).

``perform(step)`` is a generator: it yields a RUNNING :class:`Tick` after every
control tick of the step's motion (``Robot.follow``, one ``Motion.update()`` per
tick) and of its speech and waiting, and returns the :class:`StepResult`.

- ``during:`` scenario events fire at the tick where the step's progress reaches
  their ``at`` (a motion's progress is its elapsed over planned time); their atoms
  are made true physically (``sim_events.apply_event``), so a foot moved out of the workspace
  makes the motion lose its target by geometry on a later tick; ``stop: true``
  yields an :class:`Alert` PERSON_STOP.
- When the tracked body point leaves the workspace the motion brakes and the tick
  carries an Alert TARGET_LOST: the executive decides (it stops the step and
  replans); if nobody stops it, the motion brakes to rest by itself and the step
  ends SUCCEEDED (its outcome is what sensing shows: the person moved away).
- A safety-monitor trip ends the step STOPPED.
- :class:`Preempted` thrown in (the executive called ``stop``): the motion brakes
  to rest (ruckig), the person settles, and the step ends PREEMPTED.
- A step the world cannot carry out (no frame, no IK, no path, no timing) ends
  FAILED with the reason; its modelled effects are not applied.
"""

from __future__ import annotations

import logging
import math
import time
from pathlib import Path
from typing import Callable, Iterator

import numpy as np

from ...errors import InputError
from ...sdk import Alert, AlertKind, Preempted, Step, StepResult, StepRun, StepStatus, Tick
from ..effects import binding_of

log = logging.getLogger(__name__)

WORDS_PER_SECOND = 2.5
SETTLE = 0.5  # s the robot waits after the person answered an ask
GRASP_REACH = 0.05  # m between tool and object for a grasp to close on it
TOWARD = 0.2  # m: a primitive ending this close to its target frame is a motion toward it (it tracks the target)
LOST = "the target left the workspace: the robot stopped"


class SteppedSim:
    """Needs the attributes :class:`~.sim.SimWorld` sets up (session, robot, person, domain, tests, events, ...)."""

    _moving = False  # a motion is running: its own ticks let time pass
    _step: Step | None = None
    _sim0 = 0.0
    _events: list[str] = []

    # ------------------------------------------------------------------ time passing
    def _tick(self, t: float = 0.0) -> None:
        if self.person is not None:
            self.person.advance(self.session.dt)
        self.session.sync()
        self._record()

    def _waiting(self, seconds: float) -> Iterator[None]:
        """Simulated time passes with the robot still, one control tick per iteration."""
        for _ in range(int(round(seconds / self.session.dt))):
            self.session.advance()
            self._tick()
            yield

    def _idle(self, seconds: float) -> None:
        """Let simulated time pass with the robot still (speech, waiting for the person).

        While a motion runs, its own ticks let time pass: waiting asked for then (a scripted
        event acted out mid-motion) returns at once instead of freezing the arm mid-way.
        """
        if self._moving:
            return
        for _ in self._waiting(seconds):
            pass

    def _settling(self, limit: float = 3.0) -> Iterator[None]:
        """The robot holds still until the person has finished moving (and a stillness window more)."""
        waited = 0.0
        while self.person is not None and self.person.moving and waited < limit:
            self.session.advance()
            self._tick()
            waited += self.session.dt
            yield
        yield from self._waiting(self.still_window)

    def _settle(self, limit: float = 3.0) -> None:
        for _ in self._settling(limit):
            pass

    def _speaking(self, text: str, events: list[str]) -> Iterator[None]:
        self.speech.append(text)
        events.append(f"say: {text}")
        log.info("robot says: %s", text)
        yield from self._waiting(self._speech_seconds(text))

    def _speak(self, text: str, events: list[str]) -> float:
        for _ in self._speaking(text, events):
            pass
        return self._speech_seconds(text)

    @staticmethod
    def _speech_seconds(text: str) -> float:
        return max(1.0, len(text.split()) / WORDS_PER_SECOND)

    # ------------------------------------------------------------------ ticks
    def _report(self, progress: float, alerts: tuple[Alert, ...] = ()) -> Tick:
        """The RUNNING tick of the running step, after firing the ``during:`` events now due."""
        alerts = tuple(alerts) + self._during_events(progress)
        return Tick(StepStatus.RUNNING, self.session.time - self._sim0, progress, alerts)

    def _ticked(self, ticks: Iterator[None], progress: Callable[[], float]) -> Iterator[Tick]:
        for _ in ticks:
            yield self._report(min(1.0, progress()))

    def _during_events(self, progress: float) -> tuple[Alert, ...]:
        from .sim_events import apply_event

        step, notes, alerts = self._step, self._events, []
        if step is None:
            return ()
        for index, event in enumerate(self.events):
            if index in self.fired or not event.fires_during(step.action, self.executions[step.action], progress):
                continue
            apply_event(self, index, event, notes)
            if event.stop:
                alerts.append(Alert(AlertKind.PERSON_STOP, "the person said stop"))
        return tuple(alerts)

    # ------------------------------------------------------------------ the step
    def perform(self, step: Step) -> StepRun:
        """Carry ``step`` out tick by tick; see the module docstring."""
        wall0, sim0 = time.perf_counter(), self.session.time
        action = self.domain.action(step.action)
        binding = binding_of(action, step.args)
        events: list[str] = []
        self.executions[step.action] += 1  # counts the running step (``during:`` events read it)
        self._step, self._sim0, self._events = step, sim0, events
        reaction = None
        if self.person is not None:
            reaction = self.person.sample(self.domain, action, step.args, step.speed, step.verbosity, self.user)
        status, reason, motion = StepStatus.SUCCEEDED, "", {}
        try:
            if action.is_motion:
                # where held objects sit before the robot speaks: a shoe on the foot stays on the foot
                # even if the foot fidgets while the robot announces the release
                seated = {obj: self._fitted_on(obj, slack=self.release_slack) for obj in self.session.held}
                if step.utterance:
                    yield from self._ticked(self._speaking(step.utterance, events), lambda: 0.0)
                status, reason, motion = yield from self._motion(action, binding, step, reaction, events, seated)
            else:
                text = step.utterance or (action.speech or "").format(**binding)
                span = (self._speech_seconds(text) if text else 0.0) + SETTLE
                elapsed = lambda: (self.session.time - sim0) / span  # noqa: E731
                if text:
                    yield from self._ticked(self._speaking(text, events), elapsed)
                if reaction is not None:
                    self.act_out(reaction.name, events)
                    yield from self._ticked(self._settling(limit=6.0), elapsed)
                else:
                    yield from self._ticked(self._waiting(SETTLE), elapsed)
        except Preempted as stop:  # between motions (speech, waiting): nothing to brake
            status, reason = StepStatus.PREEMPTED, stop.reason
            events.append(f"stopped: {stop.reason}")
            yield from self._ticked(self._settling(), lambda: 1.0)
        if status is StepStatus.SUCCEEDED:  # a step not carried out has none of its modelled effects
            self._update_unsensed(action, step, reaction)
        self._step = None
        self.steps += 1
        self._scripted_events(step, events)
        snapshot = None
        if self.snapshot_dir is not None:
            snapshot = str(self.session.snapshot(self.snapshot_dir / f"step_{self.steps:03d}_{step.action}.png"))
        duration = self.session.time - sim0
        self.sim_time += duration
        self.wall_time += time.perf_counter() - wall0
        return StepResult(status, duration, tuple(events), motion, reason, snapshot)

    # ------------------------------------------------------------------ motion
    def _primitive(self, name: str):
        if name not in self._models:
            from ...learning import load_primitive

            specs = dict(self.domain.primitives)
            if name not in specs:
                raise InputError.at(self.domain.source, None, None, f"primitive '{name}' has no entry in 'primitives:'",
                                    f"add `{name}: {{demos: demos/{name}, model: tp-hsmm, states: 6}}` under primitives:")
            self._models[name] = load_primitive(Path(self.domain.source).parent, name, specs[name])
        return self._models[name]

    def _motion(self, action, binding, step: Step, reaction, events: list[str], seated: dict[str, str | None]):
        """Generate the primitive toward its target and follow it tick by tick: yields Ticks, returns
        ``(status, reason, motion figures)``."""
        from robots.follow import MotionStatus, SpeedLimits, Tracked

        from .sim_targets import PrimitiveTargets, rotation_angle

        s = self.session
        roles = dict(action.primitive.frames)
        target = binding.get(roles.get("target", ""), roles.get("target", ""))
        if target not in s.frames():
            return StepStatus.FAILED, f"no frame '{target}' in the scene for {action.name}", {}
        grasps = [binding.get(p, p) for p in self._grasp_params(action, adds=True)]
        releases = [binding.get(p, p) for p in self._grasp_params(action, adds=False)]
        checker = self.robot.checker
        person_points = set(s.person.frames) if s.person is not None else set()  # body points and scene points
        # declared contacts: the body point dressed and the segment it hangs from (foot and shin),
        # the body point an object to grasp sits on, and segments the gripper starts next to
        # (it is leaving them). The gripper and a held object may touch them; the arm links may not.
        contacts: set[str] = set()
        if s.person is not None:
            points = {target} if target in person_points else set()
            if target in s.carried_by_person:
                points.add(s.carried_by_person[target][0])
            contacts = {x for p in points for x in s.person.contact_segments(p)}
            checker.contacts = set()
            contacts |= {n for n in s.person.bodies if checker.person_segment_distance(n) < checker.person_margin}
        checker.contacts = contacts
        checker.held_contacts = set(contacts)
        if s.motors is not None:
            s.motors.declare_contacts(contacts)
        checker.ignore = ({target} & set(s.objects)) | set(releases) | {o for o in s.carried_by_person}
        for obj in releases:
            if obj in s.held:
                on_person = seated.get(obj) or self._fitted_on(obj, slack=self.release_slack)
                s.detach(obj, onto_person_frame=on_person)
                if on_person is None:
                    s.drop(obj)
                events.append(f"release {obj}" + (f" onto {on_person}" if on_person else ""))
                if reaction is not None and self._react_to_release(reaction.name, obj, events):
                    reaction = None
        held = next(iter(s.held), None)
        offset = np.zeros(3)
        if held is not None and held != target:
            offset = s.robot.tool_pose()[:3, 3] - s.object_pose(held)[:3, 3]
        factor = dict(self.domain.speed.duration_factors).get(step.speed or "", 1.0)

        # the primitive moves the tool in the current frames; carrying something, the target is where the tool must be
        tool0, frame = s.robot.tool_pose(), self._frame_of(target)
        target_pos = frame[:3, 3] + offset
        model = self._primitive(action.primitive.name)
        targets = PrimitiveTargets(model, tool0, offset)
        traj = targets.generate(frame, factor, s.dt)
        n = len(traj.x)

        def regenerate(moved: np.ndarray, elapsed: float, tool: np.ndarray, velocity: np.ndarray):
            """The rest of the primitive for the moved target frame, from the tool's current state."""
            # the HSMM resumes from the state it is in (its residual durations: the motion runs on the
            # reference's own clock, so on schedule); a foot still moving once the learned duration is
            # over is not chased (the motion ends, sensing tells what happened)
            if elapsed >= n * s.dt:
                return None
            now = s.robot.tool_pose()
            rest = model.generate_online(targets.frames(moved), targets.state(now, velocity), elapsed,
                                         duration_scale=factor, dt=s.dt, on_schedule=True)
            if len(rest.t) < 2:
                return None
            return targets.cartesian(rest, moved, now[:3, :3], n)

        def in_reach() -> bool:
            if target not in person_points:
                return True
            pos = self._frame_of(target)[:3, 3]
            return any(w.contains(pos) for w in s.scene.workspaces) if s.scene.workspaces else True

        # only a motion that ends at its target follows it (or brakes when it leaves the workspace);
        # one that moves away from it (a retreat) just completes
        toward = float(np.linalg.norm(traj.x[-1] - target_pos)) < TOWARD
        track = (Tracked(lambda: self._frame_of(target), in_reach, retarget=self.track, regenerate=regenerate)
                 if toward else None)
        fired = {"done": reaction is None}
        running: list = []

        def on_tick(t: float) -> None:  # inside each control tick, before the safety check
            if not fired["done"] and t >= reaction.at * running[0].duration:  # a fraction of the planned motion
                if self._reaction_due(reaction.name):
                    fired["done"] = True
                    self.act_out(reaction.name, events)
            self._tick(t)

        motion = self.robot.follow(targets.cartesian(traj, frame, tool0[:3, :3], n), SpeedLimits(factor), track, on_tick)
        if s.motors is not None:
            s.motors.reset_contacts()
        running.append(motion)
        preempted = None
        self._moving = True
        try:
            alerted = False
            while not motion.update().ended:
                alerts = ()
                if motion.target_lost and not alerted:
                    alerted = True
                    alerts = (Alert(AlertKind.TARGET_LOST, f"{target} left the workspace"),)
                yield self._report(motion.progress, alerts)
        except Preempted as stop:
            preempted = stop.reason
            motion.stop(stop.reason)
            while not motion.update().ended:
                yield self._report(motion.progress)
        finally:
            self._moving = False
        res = motion.result
        if not fired["done"]:  # the motion ended before the reaction's moment: the person reacts now
            self.act_out(reaction.name, events)
        if reaction is not None:
            try:
                yield from self._ticked(self._settling(), lambda: 1.0)
            except Preempted as stop:  # the robot is already still: settling is what a stop asks for
                preempted = preempted or stop.reason
                self._settle()
        for obj in grasps:
            if res.status in (MotionStatus.SUCCEEDED, MotionStatus.TARGET_LOST) and obj not in s.held:
                gap = float(np.linalg.norm(s.robot.tool_pose()[:3, 3] - s.object_pose(obj)[:3, 3]))
                if gap < GRASP_REACH:
                    s.attach(obj)
                    events.append(f"grasp {obj}")
                else:
                    events.append(f"grasp {obj} missed by {gap:.3f} m")
        reason = LOST if res.status is MotionStatus.TARGET_LOST else res.reason
        if preempted is not None:
            reason = f"stopped: {preempted}"
        if reason:
            events.append(reason)
        stats = {}
        if motion.timed is not None:
            stats = res.stats.to_json()
            stats.update({"retargets": res.retargets, "primitive_steps": n, "planner": res.planner,
                          "regenerations": res.regenerations,
                          "regenerated_at_s": [round(t, 6) for t in res.regenerated_at], "jerk_violations": res.jerk_violations,
                          **{k: round(v, 6) for k, v in res.timing.items()},
                          **{k: round(v, 5) for k, v in (("retimed_fraction", res.retimed_fraction),
                                                         ("path_rmse_m", res.path_rmse),
                                                         ("tracking_rmse_m", res.tracking_rmse)) if v is not None}})
            if s.motors is not None:
                stats["peak_person_contact_n"] = round(s.motors.peak_contact_force, 3)
            wanted = targets.final_orientation(self._frame_of(target))
            if wanted is not None:  # the learned final orientation, relative to the target where it is now
                stats["final_orientation_error_deg"] = round(math.degrees(rotation_angle(s.robot.tool_pose()[:3, :3], wanted)), 3)
        if preempted is not None:
            return StepStatus.PREEMPTED, reason, stats
        status = {MotionStatus.SUCCEEDED: StepStatus.SUCCEEDED, MotionStatus.TARGET_LOST: StepStatus.SUCCEEDED,
                  MotionStatus.STOPPED: StepStatus.STOPPED, MotionStatus.PREEMPTED: StepStatus.PREEMPTED}
        return status.get(res.status, StepStatus.FAILED), reason, stats

    def _grasp_params(self, action, adds: bool) -> list[str]:
        """Parameters the action grasps (an outcome adds an ``attached`` predicate) or releases (all delete it)."""
        preds = {t.predicate: t for t in self.tests if t.kind == "attached"}
        out = []
        for pred, test in preds.items():
            added = [a for o in action.outcomes for a in o.add if a.predicate == pred]
            deleted = [a for o in action.outcomes for a in o.delete if a.predicate == pred]
            if adds and added:
                out += [a.terms[0] for a in added]
            if not adds and deleted and not added and all(any(d.predicate == pred for d in o.delete) for o in action.outcomes):
                out += [a.terms[0] for a in deleted]
        return list(dict.fromkeys(out))

