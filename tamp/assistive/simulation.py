"""The simulated worker at the bench, shared by both worlds: which skill they do next, how fast
the work goes with the help they get, and when they engage with (or reject) a behaviour.

Work on a subtask is progress from 0 to 1 at the rate ``1 / (T0 * f)``: ``T0`` the skill's nominal
duration times the worker's speed and log-normal noise, ``f`` 1 while nothing helps, the
worker's factor for the behaviour (times the instantiation's quality) once the help is in place,
and ``interference`` while a behaviour they reject is in the way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..yamlsource import YMap, load_file
from .model import WAIT, AssistiveModel
from .state import Attempt, BenchState, Subtask
from .task import Skill
from .workers import Worker


@dataclass(frozen=True)
class SimSettings:
    tick: float = 0.1  # seconds per control tick of the symbolic world
    ambiguity: float = 0.0  # probability that the cues also show another applicable skill
    quality: tuple[tuple[str, float], ...] = ()  # instantiation -> factor on the help (1 = as good as taught)
    postures: tuple[tuple[str, tuple[tuple[str, float], ...]], ...] = ()  # sim world: arm angles (rad) per plate
    tools: tuple[tuple[str, str], ...] = ()  # sim world: skill -> the tool object a retrieval brings
    effects: tuple[tuple[str, tuple["Effect", ...]], ...] = ()  # sim world: skill -> where its parts go when it is done
    set_down: tuple[tuple[str, tuple[float, float, float]], ...] = ()  # sim world: tool -> where the worker lays it when done


@dataclass(frozen=True)
class Effect:
    """A finished skill moves ``move`` to ``to`` (a frame, or a fixed xyz) plus ``offset``; ``carry`` ride along.
    Names may contain the skill's parameters: ``screw_{p}`` is ``screw_left`` for drill(left)."""

    move: str
    to: str | tuple[float, float, float]
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    carry: tuple[str, ...] = ()
    line: int | None = None


_READ: dict[tuple, SimSettings] = {}  # by (path, mtime, size): every episode's world reads the file


def read_sim_settings(model: AssistiveModel) -> SimSettings:
    """``simulation.yaml`` beside the domain file (defaults when there is none)."""
    path = Path(model.source).parent / "simulation.yaml"
    if not path.exists():
        return SimSettings()
    st = path.stat()
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size)
    if key not in _READ:
        _READ.clear()
        _READ[key] = _read(path)
    return _READ[key]


def _read(path: Path) -> SimSettings:
    node = load_file(path, "simulation file", finite=True)
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "the simulation file must be a mapping", "write tick:, ambiguity:, quality:")
    for key in ("quality", "postures", "tools", "effects", "set_down"):
        if key in node and not isinstance(node[key], YMap):
            raise InputError.at(path, *(node.where(key) or (None, None)), f"{key}: must be a mapping", f"write {key}: {{...}}")
    import math

    def number(where: YMap, key, lo: float, hi: float, what: str) -> float:
        value = where.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not lo <= value <= hi:
            raise InputError.at(path, *(where.where(key) or (None, None)), f"{what}: must be a number from {lo:g} to {hi:g}, "
                                f"not {str(value)[:40]!r}", f"write a number such as {(lo + hi) / 2:g}")
        return float(value)

    for key, default in (("tick", 0.1), ("ambiguity", 0.0)):
        node.setdefault(key, default)
    postures = []
    for k, v in (node.get("postures") or {}).items():
        if not isinstance(v, YMap):
            raise InputError.at(path, *(node["postures"].where(k) or (None, None)), f"postures.{k}: must map joints to degrees",
                                "write e.g. left: {right_elbow: 72.6}")
        postures.append((str(k), tuple((str(j), math.radians(number(v, j, -360, 360, f"postures.{k}.{j}"))) for j in v)))
    quality = node.get("quality") or YMap()
    effects = tuple((str(k), _effects(path, node["effects"], k)) for k in (node.get("effects") or {}))
    set_down = []
    for k, v in (node.get("set_down") or {}).items():
        if not isinstance(v, list) or len(v) != 3 or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            raise InputError.at(path, *(node["set_down"].where(k) or (None, None)), f"set_down.{k}: must be [x, y, z] in metres",
                                "write e.g. drill: [0.60, -0.33, 0.91]")
        set_down.append((str(k), tuple(float(x) for x in v)))
    return SimSettings(number(node, "tick", 1e-3, 10, "tick"), number(node, "ambiguity", 0, 1, "ambiguity"),
                       tuple((str(k), number(quality, k, 0.01, 100, f"quality.{k}")) for k in quality), tuple(postures),
                       tuple((str(k), str(v)) for k, v in (node.get("tools") or {}).items()), effects, tuple(set_down))


def _effects(path: Path, node: YMap, skill) -> tuple[Effect, ...]:
    from ..yamlsource import YList

    where = node.where(skill) or (None, None)
    items = node[skill]
    example = "write e.g. drill: [{move: \"screw_{p}\", to: \"{p}\", offset: [0, 0, 0.025]}]"
    if not isinstance(items, YList):
        raise InputError.at(path, *where, f"effects.{skill}: must be a list of moves", example)
    out = []
    for i, item in enumerate(items):
        at = items.where(i) or where
        if not isinstance(item, YMap) or not isinstance(item.get("move"), str) or "to" not in item \
                or set(item) - {"move", "to", "offset", "carry"}:
            raise InputError.at(path, *at, f"effects.{skill}[{i}]: needs move: (an object) and to: (a frame or [x, y, z]), "
                                "optionally offset: and carry:", example)

        def xyz(value, what: str) -> tuple[float, float, float]:
            if not isinstance(value, list) or len(value) != 3 or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                raise InputError.at(path, *at, f"effects.{skill}[{i}].{what}: must be [x, y, z] in metres", example)
            return tuple(float(v) for v in value)

        to = item["to"]
        carry = item.get("carry") or []
        if not isinstance(carry, list) or not all(isinstance(c, str) for c in carry):
            raise InputError.at(path, *at, f"effects.{skill}[{i}].carry: must be a list of objects", "write carry: [left, right]")
        out.append(Effect(item["move"], to if isinstance(to, str) else xyz(to, "to"),
                          xyz(item["offset"], "offset") if "offset" in item else (0.0, 0.0, 0.0), tuple(carry), at[0]))
    return tuple(out)


@dataclass
class WorkerSim:
    """The worker and the task as they really are (the robot only sees BenchState)."""

    model: AssistiveModel
    worker: Worker
    rng: np.random.Generator
    settings: SimSettings
    events: tuple = ()
    mask: int = 0
    skill: Skill | None = None
    work: float = 0.0  # seconds of unassisted work the current subtask needs
    progress: float = 0.0
    elapsed: float = 0.0  # in the current subtask
    clock: float = 0.0
    attempts: list[Attempt] = field(default_factory=list)
    rejected: list[str] = field(default_factory=list)
    done: list[str] = field(default_factory=list)
    history: list[Subtask] = field(default_factory=list)
    cues: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        self.mask = self.model.task.init
        self._next_subtask()

    # -- the worker's choices
    def _pick(self) -> Skill | None:
        task = self.model.task
        options = task.applicable(self.mask)
        if not options:
            return None
        sim = self.worker.simulated
        ranked = sorted(options, key=lambda s: min([k for k, name in enumerate(sim.ordering) if name in (s.label, s.name)]
                                                   or [len(sim.ordering)]))
        if len(options) > 1 and self.rng.random() < sim.ordering_noise:
            return options[int(self.rng.integers(len(options)))]
        return ranked[0]

    def _cues_of(self, skill: Skill) -> set[str]:  # self is unused (the policy table calls it without a worker)
        out = set()
        if skill.cue is None:
            return out
        binding = dict(zip((p for p, _ in skill.ground.action.params), skill.args))
        from ..symbolic.model import And, Lit

        parts = skill.cue.parts if isinstance(skill.cue, And) else (skill.cue,)
        for part in parts:
            if isinstance(part, Lit) and part.positive:
                out.add(str(part.atom.ground(binding)))
        return out

    def _next_subtask(self) -> None:
        task = self.model.task
        self.skill = None if task.is_goal(self.mask) else self._pick()
        self.progress, self.elapsed, self.attempts, self.rejected = 0.0, 0.0, [], []
        if self.skill is None:
            self.cues = frozenset()
            return
        sim = self.worker.simulated
        self.work = self.skill.nominal * sim.speed * float(np.exp(self.rng.normal(0.0, sim.noise)))
        cues = self._cues_of(self.skill)
        others = [s for s in task.applicable(self.mask) if s is not self.skill]
        if others and self.rng.random() < max(self.settings.ambiguity, self.worker.simulated.hesitant):
            cues |= self._cues_of(others[int(self.rng.integers(len(others)))])
        self.cues = frozenset(cues)

    # -- what the robot sees
    def observe(self) -> BenchState:
        return BenchState(self.model.task.work_atoms(self.mask), self.cues, self.worker.name, tuple(self.rejected),
                          tuple(self.done), tuple(self.history), self.clock)

    # -- the help
    def aimed_right(self, behaviour: str, target: str) -> bool:
        """Whether help meant for ``target`` is help with what the worker is doing (tool, part, spot)."""
        return (self.skill is not None and self.skill.name in self.model.behaviour(behaviour).skills
                and (not target or target == self.skill.label))

    def help_factor(self, behaviour: str, inst: str, target: str = "") -> float:
        if behaviour == WAIT or self.skill is None:
            return 1.0
        if not self.aimed_right(behaviour, target):
            return 1.0
        return self.worker.simulated.factor(behaviour) * dict(self.settings.quality).get(inst, 1.0)

    def rejects(self, behaviour: str, target: str = "") -> str | None:
        """How the worker rejects this behaviour now (None: they take part in it)."""
        if behaviour == WAIT or self.skill is None:
            return None
        if not self.aimed_right(behaviour, target):
            return "ignores it (not what they are doing)"
        return self.worker.simulated.rejection(behaviour)

    def sample_engagement(self, behaviour: str) -> float:
        phase = self.model.behaviour(behaviour).phases[self.model.behaviour(behaviour).worker_phase]
        scale = self.worker.simulated.response / 0.8
        return max(0.05, float(self.rng.normal(phase.mean * scale, phase.std * 0.8)))

    def work_for(self, dt: float, factor: float) -> bool:
        """Advance the worker by ``dt`` seconds at ``factor``; True when the subtask is finished."""
        self.progress += dt / (self.work * factor)
        self.elapsed += dt
        self.clock += dt
        return self.progress >= 1.0

    def finish_subtask(self, attempt: Attempt) -> list[str]:
        """Close the subtask (the worker's skill took effect); returns events in words."""
        self.attempts.append(attempt)
        assert self.skill is not None
        self.history.append(Subtask(self.skill.label, self.worker.name, tuple(self.attempts), self.elapsed))
        self.mask = self.model.task.apply(self.mask, self.skill)
        self.done.append(self.skill.label)
        events = [f"{self.worker.name} finished {self.skill.label} in {self.elapsed:.1f} s"]
        for ev in self.events:
            if ev.after == len(self.history):
                self.worker = ev.worker
                events.append(f"leader switch: {ev.worker.name} leads now")
        self._next_subtask()
        return events

    def reject(self, attempt: Attempt) -> None:
        self.attempts.append(attempt)
        self.rejected.append(attempt.behaviour)


def oracle_duration(model: AssistiveModel, worker: Worker, settings: SimSettings, skill: Skill, behaviour: str,
                    inst: str) -> float:
    """Expected seconds of ``skill`` with ``behaviour`` for this worker (no noise): the ground truth
    the benchmark compares with. Engagement starts after the phases before the worker's part."""
    sim = worker.simulated
    work = skill.nominal * sim.speed * float(np.exp(sim.noise ** 2 / 2))
    if behaviour == WAIT:
        return work
    b = model.behaviour(behaviour)
    if skill.name not in b.skills:
        return work
    lead = sum(p.mean for p in b.phases[:b.worker_phase])
    if sim.rejection(behaviour):
        detect = lead + model.rejection.detection_time(b.phases[b.worker_phase])
        return work + detect * (sim.interference - 1.0)  # then the robot waits (the best it can do is beside the point)
    engage = lead + b.phases[b.worker_phase].mean * sim.response / 0.8
    f = sim.factor(behaviour) * dict(settings.quality).get(inst, 1.0)
    if engage >= work:
        return work
    return engage + (work - engage) * f
