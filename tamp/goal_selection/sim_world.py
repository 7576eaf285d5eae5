"""The pybullet tidying world: a Panda arm over a table grid; blocks (boxes) and baskets
(cylinders) of the object classes' colours; obstacles as dark posts.

``move`` is a collision-free transit (IK to a hover pose above the cell, OMPL through the robot
layer when the straight way is blocked); ``pick`` and ``place`` descend along a straight tool path,
grasp or release, and rise again; every motion runs through :meth:`robots.robot.Robot.follow`, one
control tick per :class:`Tick`. The robot comes from the domain's scene.yaml (``robot: panda`` or
``iiwa``). The observed state is read back from the object poses (nearest cell), so a person moving
an object is seen, not assumed. A scripted ``during: pick, at: 0.3`` event moves objects mid-step;
while the object being picked is off its place, every tick carries a TARGET_LOST alert, and a stop
brakes the motion (PREEMPTED). PNGs (TinyRenderer) of the initial and
final scene are written when a snapshot directory is given.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from robots.follow import MotionStatus
from tamp.sdk import (Alert, AlertKind, Observation, Preempted, Step, StepResult, StepRun, StepStatus, SteppedWorld,
                      Tick)

from .actions import apply
from .model import HELD, Scene, TidyState
from .person import MOVED, SAYS, duration_factor
from .render import COLOURS
from .world import MoveEvent, plain_label

log = logging.getLogger(__name__)

CELL = 0.08  # m
HOVER = 0.16  # tool height above the table during transit
NEAR_ROW = 0.34  # world x of grid row 0
SIZES = {"block": (0.04, 0.04, 0.04), "basket": (0.025, 0.05)}
TARGET_MOVE = 0.02  # m the object being picked may move before the target is lost
HEADINGS = (0.0, np.pi / 2, -np.pi / 2, np.pi)  # tool headings tried over a cell (a quarter turn grasps alike)
LIMIT_CLEARANCE = 0.03  # rad a hover configuration keeps from the joint limits (the descent starts there)


def _rgba(name: str) -> tuple[float, float, float, float]:
    h = COLOURS.get(name, "#888888").lstrip("#")
    return tuple(int(h[i:i + 2], 16) / 255 for i in (0, 2, 4)) + (1.0,)


class SimTidyWorld(SteppedWorld):
    def __init__(self, scene: Scene, state: TidyState, rng: np.random.Generator, events: tuple[MoveEvent, ...] = (),
                 snapshot_dir: Path | None = None, tag: str = "tidying", gui: bool = False, robot: str | None = None,
                 scene_path: Path | None = None):
        """``scene_path``: the domain's scene.yaml (robot, base, camera, margins, extra static objects);
        without one, the Panda at the origin. ``robot`` overrides the scene's ``robot:`` line."""
        from dataclasses import replace

        from robots.description import load_robot
        from robots.robot import Robot
        from robots.scene import CameraSpec, ObjectSpec as Body, Pose2, SceneSpec, load_scene
        from robots.sim import SimSession

        self.scene, self.tag = scene, tag
        self.events, self.fired, self.steps = list(events), set(), 0
        self.snapshot_dir = Path(snapshot_dir) if snapshot_dir is not None else None
        g = scene.grid
        bodies = [Body("table", Pose2((NEAR_ROW + CELL * (g.height - 1) / 2, 0.0, -0.02)), "box",
                       (CELL * g.height + 0.04, CELL * g.width + 0.04, 0.04), color=(0.93, 0.89, 0.80, 1.0))]
        for c in sorted(g.obstacles):
            x, y, _ = self.cell_xyz(c, 0.0)
            bodies.append(Body(f"obstacle_{g.name(c)}", Pose2((x, y, 0.05)), "box", (0.05, 0.05, 0.10),
                               color=(0.1, 0.1, 0.1, 1.0)))
        for o, c in zip(scene.objects, state.cells):
            x, y, _ = self.cell_xyz(c, 0.0)
            size = SIZES[o.shape]
            z = size[-1] / 2
            bodies.append(Body(o.name, Pose2((x, y, z)), "box" if o.shape == "block" else "cylinder", size,
                               color=_rgba(o.cls), movable=True))
        if scene_path is not None:
            base = load_scene(scene_path, robot)
            spec = replace(base, objects=base.objects + tuple(bodies))
        else:
            centre = (NEAR_ROW + CELL * (g.height - 1) / 2, 0.0, 0.0)
            spec = SceneSpec(Path(__file__), load_robot(robot or "panda"), Pose2((0.0, 0.0, 0.0)), None, tuple(bodies),
                             camera=CameraSpec(target=centre, distance=1.0, yaw=-90.0, pitch=-89.0, width=480, height=360))
        self.session = SimSession(spec, gui=gui)
        self.robot = Robot(self.session, rng)
        self.robot_cell = state.robot
        self.held: list[int] = list(state.held)
        self._q_hover: dict[int, np.ndarray] = {}
        self.snapshots: list[Path] = []
        if self.snapshot_dir is not None:
            from .render import render_scene

            self.snapshots.append(self.session.snapshot(self.snapshot_dir / f"{tag}_sim_initial.png"))
            self.snapshots.append(render_scene(scene, state, self.snapshot_dir / f"{tag}_initial.png", f"{tag}: initial"))

    # ------------------------------------------------------------------ geometry
    def cell_xyz(self, cell: int, z: float) -> tuple[float, float, float]:
        """Grid x (columns) runs right to left across the robot's view, grid y away from the robot."""
        x, y = self.scene.grid.xy(cell)
        return NEAR_ROW + CELL * y, CELL * ((self.scene.grid.width - 1) / 2 - x), z

    def _cell_of(self, xy: np.ndarray) -> int:
        g = self.scene.grid
        row = int(round((xy[0] - NEAR_ROW) / CELL))
        col = int(round((g.width - 1) / 2 - xy[1] / CELL))
        return g.cell(min(max(col, 0), g.width - 1), min(max(row, 0), g.height - 1))

    def _tool(self, cell: int, z: float, heading: float = 0.0) -> np.ndarray:
        from robots.cartesian import tool_pose

        return tool_pose(np.array(self.cell_xyz(cell, z)), heading)

    def _hover_q(self, cell: int) -> np.ndarray | None:
        """A collision-free configuration with the tool at hover height over ``cell`` (with what it holds):
        IK from the home pose first, then from the current configuration, then seeded restarts."""
        q0 = self.session.robot.q()
        kin, checker = self.robot.kin, self.robot.checker
        home = np.array(self.session.scene.robot.home)
        try:
            cached = self._q_hover.get(cell)
            if cached is not None and checker.valid(cached):
                return cached
            tries = [dict(seed=home, restarts=0), dict(seed=q0, restarts=0)] + \
                    [dict(restarts=4, rng=np.random.default_rng([cell, k])) for k in range(3)]
            lo, hi = self.robot.lower + LIMIT_CLEARANCE, self.robot.upper - LIMIT_CLEARANCE
            for kw in tries:
                for heading in HEADINGS:  # blocks are square and baskets round: any quarter turn grasps
                    res = kin.ik(self._tool(cell, HOVER, heading), rest=home, **kw)
                    if res.success and np.all((res.q >= lo) & (res.q <= hi)) and checker.valid(res.q):
                        self._q_hover[cell] = res.q
                        return res.q
            return None
        finally:
            self.session.robot.set_q(q0)
            self.session.sync()

    # ------------------------------------------------------------------ world protocol
    def observe(self) -> Observation:
        cells = []
        for i, o in enumerate(self.scene.objects):
            cells.append(HELD if i in self.held else self._cell_of(self.session.object_pose(o.name)[:2, 3]))
        return Observation(TidyState(tuple(cells), self.robot_cell, tuple(self.held)), self.session.frames())

    def _vertical(self, cell: int, z_to: float, factor: float):
        """The straight tool motion from the current height to ``z_to`` above ``cell`` at the duration
        ``factor`` of the person's speed (a Motion, not yet run)."""
        from robots.follow import CartesianTrajectory

        from robots.cartesian import heading_of

        tool = self.session.robot.tool_pose()
        z_from = float(tool[2, 3])
        zs = np.linspace(z_from, z_to, 8)
        x, y, _ = self.cell_xyz(cell, 0.0)
        traj = CartesianTrajectory(np.linspace(0.0, 1.0, len(zs)), np.array([[x, y, z] for z in zs]),
                                   headings=np.full(len(zs), heading_of(tool)))
        return self.robot.follow(traj, factor, ik_stride=1)

    def perform(self, step: Step) -> StepRun:
        state = self.observe().state
        nxt, why = apply(self.scene, state, step)
        if nxt is None:
            return StepResult(StepStatus.FAILED, reason=why)
        t0 = self.session.time
        self._step_events = [k for k, ev in enumerate(self.events) if k not in self.fired and ev.during is not None
                             and ev.runs_during(step)]
        self._happened = []
        checker = self.robot.checker
        if step.action == "move":
            cell = self.scene.grid.parse(step.args[0])
            q = self._hover_q(cell)
            if q is None:
                return StepResult(StepStatus.FAILED, reason=f"no IK solution above {step.args[0]}")
            ended = yield from self._motion_ticks(self.robot.transit_motion(q, duration_factor(step)), step, 0, 1, None)
            if ended.status is not StepStatus.SUCCEEDED:
                return _named(ended, "transit")
            motion = ended.motion
            self.robot_cell = cell
        else:
            i = self.scene.index(step.args[0])
            o = self.scene.objects[i]
            height = SIZES[o.shape][-1]
            target = o.name if step.action == "pick" else None
            checker.ignore = {o.name}  # the gripper closes around the object it picks or places
            try:
                down = yield from self._motion_ticks(self._vertical(self.robot_cell, height * 0.6, duration_factor(step)),
                                                    step, 0, 2, target)
            finally:
                checker.ignore = set()
            if down.status is not StepStatus.SUCCEEDED:
                return _named(down, "descent")
            if step.action == "pick":
                self.robot.grasp(o.name)
                self.held.append(i)
            else:
                self.robot.release(o.name)
                x, y, _ = self.cell_xyz(self.robot_cell, 0.0)
                pose = self.session.object_pose(o.name)
                pose[:3, :3] = np.eye(3)
                pose[:3, 3] = (x, y, height / 2)  # settle upright on the table
                self.session.set_object_pose(o.name, pose)
                self.held.remove(i)
            checker.ignore = ({o.name} if step.action == "place" else set()) | self._touching()
            try:
                up = yield from self._motion_ticks(self._vertical(self.robot_cell, HOVER, duration_factor(step)),
                                                  step, 1, 2, None)
            finally:
                checker.ignore = set()
            if up.status is not StepStatus.SUCCEEDED:
                return _named(up, "rise")
            motion = {"down": down.motion, "up": up.motion}
        self.steps += 1
        happened = list(self._happened)
        for k, ev in enumerate(self.events):
            if k not in self.fired and ev.during is None and (
                    (ev.after_steps is not None and self.steps >= ev.after_steps) or
                    (ev.after_action is not None and ev.names(step))):
                self.fired.add(k)
                happened += self._fire(ev)
        return StepResult(StepStatus.SUCCEEDED, duration=self.session.time - t0, events=tuple(happened), motion=motion)

    def _touching(self) -> set[str]:
        """Objects the robot touches where it stands (an opened gripper beside a neighbour): it is leaving them."""
        checker, out = self.robot.checker, set()
        while not checker.valid() and len(out) < len(self.session.objects):
            name = checker.blocking()
            if name not in self.session.objects or name in out:
                break
            out.add(name)
            checker.ignore = checker.ignore | {name}
        return out

    def _motion_ticks(self, motion, step: Step, index: int, count: int, target: str | None) -> StepRun:
        """Run one motion of a step (``index`` of ``count``) tick by tick: scripted mid-step events fire at
        their fraction of the step; TARGET_LOST while ``target`` (the object being picked) is off its place."""
        t0 = self.session.time
        start = self.session.object_pose(target)[:3, 3].copy() if target is not None else None
        stopped: str | None = None
        while not motion.status.ended:
            motion.update()
            progress = (index + motion.progress) / count
            for k in [k for k in self._step_events if self.events[k].at <= progress]:
                self._step_events.remove(k)
                self.fired.add(k)
                self._happened += [f"{text} at {100 * progress:.0f}% of {plain_label(step)}" for text in self._fire(self.events[k])]
            if motion.status.ended or stopped is not None:
                continue
            alerts: tuple[Alert, ...] = ()
            if start is not None:
                off = float(np.linalg.norm(self.session.object_pose(target)[:3, 3] - start))
                if off > TARGET_MOVE:
                    alerts = (Alert(AlertKind.TARGET_LOST, f"{target} moved {off * 100:.0f} cm while the robot reached for it"),)
            try:
                yield Tick(StepStatus.RUNNING, self.session.time - t0, progress, alerts)
            except Preempted as stop:
                stopped = stop.reason
                motion.stop(stop.reason)
        res = motion.result
        stats = {**res.stats.to_json(), "planner": res.planner}
        duration = self.session.time - t0
        if stopped is not None or res.status is MotionStatus.PREEMPTED:
            return StepResult(StepStatus.PREEMPTED, duration, tuple(self._happened), stats, stopped or res.reason)
        status = {MotionStatus.SUCCEEDED: StepStatus.SUCCEEDED, MotionStatus.STOPPED: StepStatus.STOPPED}.get(
            res.status, StepStatus.FAILED)
        return StepResult(status, duration, tuple(self._happened), stats, res.reason)

    def _fire(self, ev: MoveEvent) -> list[str]:
        out = []
        g = self.scene.grid
        state = self.observe().state
        for i, cell in ev.moves:
            name = self.scene.objects[i].name
            if i in self.held:
                out.append(f"the person wanted to move {name} but the robot holds it")
                continue
            occupied = state.occupied() - {state.cells[i]}
            target = cell if cell not in occupied and cell not in g.obstacles else g.nearest_free(cell, occupied)
            pose = self.session.object_pose(name)
            x, y, _ = self.cell_xyz(target, 0.0)
            pose[0, 3], pose[1, 3] = x, y
            self.session.set_object_pose(name, pose)
            state = state.with_object(i, target)
            out.append(f"{MOVED}{name} to {g.name(target)}")
        if ev.say:
            out.append(SAYS + ev.say)
        return out

    def close(self) -> None:
        if self.session.client is None or self.session.client < 0:
            return
        if self.snapshot_dir is not None:
            from .render import render_scene

            park = np.array(self.session.scene.robot.home, float)
            park[0] += 1.5  # swing the arm beside the table, out of the camera's way
            if self.robot.transit(park).status is not MotionStatus.SUCCEEDED:
                log.info("could not park the arm before the final picture")
            self.snapshots.append(self.session.snapshot(self.snapshot_dir / f"{self.tag}_sim_final.png"))
            state = self.observe().state
            self.snapshots.append(render_scene(self.scene, state, self.snapshot_dir / f"{self.tag}_final.png",
                                               f"{self.tag}: final"))
        self.session.close()


def _named(result: StepResult, part: str) -> StepResult:
    """``result`` with the part of the step that ended it (transit, descent, rise) in its reason."""
    from dataclasses import replace

    return replace(result, reason=f"{part}: {result.reason}" if result.reason else part)
