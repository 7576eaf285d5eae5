"""Workers: the user model (who leads, what the robot remembers of them) and, for simulation, how
a simulated worker really responds (subtask durations by help received, rejections, orderings)."""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

from ..errors import Collector, InputError, did_you_mean
from ..yamlsource import YList, YMap, load_file

USER_KEYS = ("worker", "description", "simulated")
PROBABILITIES = ("ordering_noise", "hesitant")  # the others are factors and spreads
SIM_KEYS = ("speed", "noise", "help", "rejects", "ordering", "ordering_noise", "response", "interference", "hesitant")
REJECTIONS = ("ignore_handover", "take_part_away", "push_arm_away")
PHRASES = {"ignore_handover": "ignores the handover", "take_part_away": "takes the part away",
           "push_arm_away": "pushes the arm away"}


@dataclass(frozen=True)
class SimulatedWorker:
    """How the simulated person really works (only the worlds read this)."""

    speed: float = 1.0  # multiplies the skills' nominal durations
    noise: float = 0.05  # log-normal sigma of every duration
    help: tuple[tuple[str, float], ...] = ()  # behaviour -> factor on the work left once the help is in place
    rejects: tuple[tuple[str, str], ...] = ()  # behaviour -> how it is rejected (REJECTIONS)
    ordering: tuple[str, ...] = ()  # preferred skills first (lifted names or ground labels)
    ordering_noise: float = 0.1  # probability of picking another applicable skill
    response: float = 0.8  # mean seconds to engage with an accepted behaviour
    interference: float = 1.05  # factor on the work while a rejected behaviour is in the way
    hesitant: float = 0.0  # probability that their hands also show another skill they could do next (ambiguous cues)

    def factor(self, behaviour: str) -> float:
        return dict(self.help).get(behaviour, 1.0)

    def rejection(self, behaviour: str) -> str | None:
        return dict(self.rejects).get(behaviour)


@dataclass(frozen=True)
class Worker:
    """The lead worker a run is for, and what the robot remembered of them (a profile, as JSON)."""

    name: str
    description: str = ""
    simulated: SimulatedWorker = field(default_factory=SimulatedWorker)
    memory: str = "{}"  # JSON of the reward layers (tamp.assistive.layers.Layers.to_json)
    source: Path | None = None

    def remembered(self) -> dict[str, Any]:
        return json.loads(self.memory)

    def with_memory(self, data: Mapping[str, Any]) -> "Worker":
        return replace(self, memory=json.dumps(data, sort_keys=True))


def _mapping(raw: YMap, key: str, c: Collector, example: str) -> YMap:
    value = raw.get(key) or YMap()
    if not isinstance(value, YMap):
        c.error(raw.where(key), f"simulated: {key} must be a mapping", example)
        return YMap()
    return value


def load_worker(path: Path, behaviours: tuple[str, ...], skills: tuple[str, ...]) -> Worker:
    path = Path(path)
    node = load_file(path, "worker file", finite=True)
    c = Collector(path)
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "a worker file must be a mapping", "start with 'worker: NAME'")
    c.unknown_keys(node, USER_KEYS, "the worker file")
    name = node.get("worker")
    if not isinstance(name, str) or not name:
        c.error(node.where("worker") or node.pos, "the worker file has no 'worker:' name", "add worker: ana")
    sim = SimulatedWorker()
    raw = node.get("simulated")
    if isinstance(raw, YMap):
        c.unknown_keys(raw, SIM_KEYS, "simulated:")
        helps = _mapping(raw, "help", c, "write e.g. help: {hand_tool: 0.6}")
        for b, f in helps.items():
            if b not in behaviours:
                c.error(helps.where_key(b), f"help: names '{b}', which is not a behaviour{did_you_mean(b, behaviours)}",
                        f"use one of: {', '.join(behaviours)}")
            if not isinstance(f, (int, float)) or isinstance(f, bool) or f <= 0:
                c.error(helps.where(b), f"help: {b} must be a positive factor", "write e.g. hand_tool: 0.6")
        rejects = _mapping(raw, "rejects", c, "write e.g. rejects: {hand_tool: ignore_handover}")
        for b, how in rejects.items():
            if b not in behaviours:
                c.error(rejects.where_key(b), f"rejects: names '{b}', which is not a behaviour{did_you_mean(b, behaviours)}",
                        f"use one of: {', '.join(behaviours)}")
            if how not in REJECTIONS:
                c.error(rejects.where(b), f"rejects: {b}: '{how}' is not a way to reject{did_you_mean(how, REJECTIONS)}",
                        f"use one of: {', '.join(REJECTIONS)}")
        order = raw.get("ordering") or YList()
        if not isinstance(order, YList):
            c.error(raw.where("ordering"), "simulated: ordering must be a list of skills", "write e.g. ordering: [place_base, wire]")
            order = YList()
        order = [str(s) for s in order]
        for i, s in enumerate(order):
            if s.split("(")[0] not in skills:
                c.error(raw["ordering"].where(i), f"ordering: '{s}' is not a skill{did_you_mean(s, skills)}",
                        f"use skills of the task: {', '.join(skills)}")
        nums = {}
        for k in ("speed", "noise", "ordering_noise", "response", "interference", "hesitant"):
            if k in raw:
                v = raw[k]
                hi = 1.0 if k in PROBABILITIES else 100.0
                if not isinstance(v, (int, float)) or isinstance(v, bool) or not 0 <= v <= hi:
                    c.error(raw.where(k), f"simulated: {k} must be a number from 0 to {hi:g}", f"write e.g. {k}: 0.5")
                else:
                    nums[k] = float(v)
        if not c.errors:
            sim = SimulatedWorker(help=tuple((str(b), float(f)) for b, f in helps.items()),
                                  rejects=tuple((str(b), str(h)) for b, h in rejects.items()), ordering=tuple(order), **nums)
    elif raw is not None:
        c.error(node.where("simulated"), "simulated: must be a mapping", "write simulated: {speed: 1.0, help: {...}}")
    c.raise_if_errors()
    return Worker(str(name), str(node.get("description", "")), sim, "{}", path)
