"""The sim world: a pybullet scene with the robot, a simulated person and the domain's objects.

Steps are carried out physically, tick by tick (motions by learned primitives through
``Robot.follow``, speech logged with its text; see :mod:`.sim_steps`) and the symbolic state is read back
from geometry with the domain's ``sensing:`` tests, so outcomes emerge from what
the robot and the simulated person actually did.
"""

from __future__ import annotations

import logging
from collections import Counter, deque
from pathlib import Path

import numpy as np

from ...sdk import Observation, Step, SteppedWorld, WorldConfig
from ...errors import InputError
from ..model import SymbolicDomain
from .person_sim import PersonSim
from .sim_person import PersonActs
from .sim_steps import SteppedSim
from .sensing import SensedWorld, check_names, parse_sensing, sense

log = logging.getLogger(__name__)

STILL_WINDOW = 0.5  # s: "<param>_rest" in a sensing test is that frame this long before the observation
RELEASE_SLACK = 0.02  # m beyond the fit tolerance at which a released shoe still stays on the foot


def _scene_path(domain: SymbolicDomain) -> Path:
    if domain.scene is None:
        raise InputError.at(domain.source, None, None, "this domain has no scene, so it cannot run in the sim world",
                            "add 'scene: scene.yaml' to the domain, or run with --world symbolic")
    return Path(domain.scene)  # the loader resolved it against the domain file


def load_scene_for(domain: SymbolicDomain, robot: str | None = None):
    """The domain's scene; description problems become :class:`InputError` with the same place and fix."""
    from robots.errors import DescriptionError
    from robots.scene import load_scene

    try:
        return load_scene(_scene_path(domain), robot_override=robot)
    except DescriptionError as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None


class SimWorld(SteppedSim, PersonActs, SteppedWorld):
    """``World`` over a pybullet session; ``robot`` overrides the scene's ``robot:`` line."""

    release_slack = RELEASE_SLACK
    still_window = STILL_WINDOW

    def __init__(self, domain: SymbolicDomain, config: WorldConfig, robot: str | None = None,
                 planner: str = "RRTConnect", track: bool = True):
        from robots.robot import Robot
        from robots.sim import SimSession

        self.domain = domain
        self.user = config.user.simulated()  # the person as they are, not as the robot believes
        self.rng = config.rng
        self.events = tuple(config.events)
        self.snapshot_dir = Path(config.snapshot_dir) if config.snapshot_dir else None
        self.track = track
        scene = load_scene_for(domain, robot)
        self.tests = parse_sensing(domain)
        self.session = SimSession(scene, gui=config.gui, dynamics=config.dynamics)
        try:
            known = set(self.session.frames()) | {w.name for w in scene.workspaces}
            check_names(self.tests, domain, known)
            self.robot = Robot(self.session, self.rng, planner=planner)
        except Exception:
            self.session.close()
            raise
        # what the person can do: the scene's reaction vocabulary (robots/people/default_reactions.yaml by default)
        self.reactions = scene.person.reactions if scene.person is not None else None
        self.person = PersonSim(self.session.person, self.rng, self.reactions) if self.session.person is not None else None
        sensed = {t.predicate for t in self.tests}
        # predicates without a test keep their symbolic value, updated by the sampled outcome's effects
        self.unsensed = frozenset(a for a in domain.init if a.predicate not in sensed)
        self._sensed_predicates = sensed
        # "<param>_rest" frames: where those body points / objects were STILL_WINDOW seconds ago
        types = dict(domain.predicates)
        self._rest_names = sorted({o for t in self.tests for i, a in enumerate(t.args)
                                   if a.endswith("_rest") and a[:-5] in t.params
                                   for o in domain.objects_of(types[t.predicate][t.params.index(a[:-5])])})
        self._history: deque = deque(maxlen=max(1, int(round(STILL_WINDOW / self.session.dt))) + 1)
        self._record()
        self.executions: Counter[str] = Counter()
        self.steps = 0
        self.fired: set[int] = set()
        self.sim_time = 0.0
        self.wall_time = 0.0
        self.speech: list[str] = []
        self._models: dict[str, object] = {}
        self._grasp = {t.params[0] for t in self.tests if t.kind == "attached"}
        self._warm_up()

    def _warm_up(self) -> None:
        """Import the motion stack and load every primitive now, so steps time only their own work."""
        import ruckig  # noqa: F401
        import toppra  # noqa: F401  (its import alone takes seconds: it pulls in matplotlib)

        for name, _ in self.domain.primitives:
            self._primitive(name)

    # ------------------------------------------------------------------ observation
    def _sensed(self) -> SensedWorld:
        s = self.session
        rest = self._history[0] if self._history else {}
        return SensedWorld(s.frames(), rest, set(s.held), {w.name: w for w in s.scene.workspaces})

    def _record(self) -> None:
        if self._rest_names:
            self._history.append({n: self._frame_of(n).copy() for n in self._rest_names})

    def observe(self) -> Observation:
        world = self._sensed()
        state = sense(self.tests, self.domain, world) | self.unsensed
        return Observation(state, dict(world.frames))

    def _frame_of(self, name: str) -> np.ndarray:
        s = self.session
        if s.person is not None and name in s.person.frames:
            return s.person.frames[name]
        if name in s.objects:
            return s.object_pose(name)
        return s.frames()[name]

    def _fitted_on(self, obj: str, slack: float = 0.0) -> str | None:
        """The body point ``obj`` sits on (within a fitting test's tolerance plus ``slack``), if any."""
        s = self.session
        if s.person is None:
            return None
        pos = s.object_pose(obj)[:3, 3]
        for t in self.tests:
            if t.kind == "within" and not t.args[1].endswith("_rest"):
                for name, frame in s.person.frames.items():
                    if np.linalg.norm(frame[:3, 3] - pos) <= float(t.args[2]) + slack:
                        return name
        return None

    # ------------------------------------------------------------------ the person
    def _update_unsensed(self, action, step: Step, reaction) -> None:
        if not self.unsensed and all(a.predicate in self._sensed_predicates for o in action.outcomes for a in o.add + o.delete):
            return
        from ..effects import outcome_distribution

        outs = outcome_distribution(self.domain, action, step.args, step.speed, step.verbosity, self.user, use_responses=True)
        chosen = next((o for o in outs if reaction is not None and o.outcome.name == reaction.outcome), None)
        chosen = chosen or max(outs, key=lambda o: o.probability)
        keep = lambda atoms: frozenset(a for a in atoms if a.predicate not in self._sensed_predicates)  # noqa: E731
        self.unsensed = (self.unsensed - keep(chosen.delete)) | keep(chosen.add)

    # ------------------------------------------------------------------ scripted events
    def _scripted_events(self, step: Step, events: list[str]) -> None:
        from .sim_events import apply_scripted_events

        apply_scripted_events(self, step, events)

    # ------------------------------------------------------------------ life cycle
    def real_time_factor(self) -> float:
        return self.sim_time / self.wall_time if self.wall_time > 0 else float("inf")

    def snapshot(self, path: str | Path) -> Path:
        return self.session.snapshot(path)

    def close(self) -> None:
        self.session.close()
