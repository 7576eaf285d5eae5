"""The small contracts every domain kind, planner, policy and world satisfies.

Plans and steps are plain data (names and arguments), never simulator handles,
so a trace can be written as JSON and a scenario replayed from it.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np


class RunStatus(enum.Enum):
    """How an episode ended."""

    GOAL_REACHED = "goal reached"
    DEAD_END = "dead end"
    NO_PROGRESS = "no progress"
    STEP_BUDGET = "step budget exhausted"
    REPLAN_BUDGET = "replan budget exhausted"
    SAFETY_STOP = "stopped by the safety monitor"


class StepStatus(enum.Enum):
    """How one dispatched step ended in the world."""

    DONE = "done"
    FAILED = "failed"  # the world could not carry the step out (no IK, no path, ...)
    STOPPED = "stopped"  # the safety monitor stopped the motion


@dataclass(frozen=True)
class Step:
    """One decision: an action with its arguments and the chosen interaction style."""

    action: str
    args: tuple[str, ...] = ()
    speed: str | None = None
    verbosity: str | None = None
    utterance: str | None = None  # spoken before (inform) or as (ask) the action

    def label(self) -> str:
        text = f"{self.action}({', '.join(self.args)})"
        extras = [x for x in (self.speed, self.verbosity) if x]
        return text + (f" [{', '.join(extras)}]" if extras else "")

    def to_json(self) -> dict[str, Any]:
        return {"action": self.action, "args": list(self.args), "speed": self.speed,
                "verbosity": self.verbosity, "utterance": self.utterance}


@dataclass(frozen=True)
class Expected:
    """One outcome the model expects from a step: its probability, reason and successor state."""

    probability: float
    why: str
    state: Any
    outcome: str = ""  # the outcome's name in the domain, when it has one


@dataclass(frozen=True)
class Observation:
    """What the world shows: the kind's state plus the continuous task frames."""

    state: Any
    frames: Mapping[str, np.ndarray] = field(default_factory=dict)


@dataclass(frozen=True)
class StepResult:
    """What happened when a step was dispatched."""

    status: StepStatus
    duration: float = 0.0  # simulated seconds
    events: tuple[str, ...] = ()  # e.g. scripted events or simulated-person reactions
    motion: Mapping[str, Any] = field(default_factory=dict)  # path length, peak speed, min distance, ...
    reason: str = ""
    snapshot: str | None = None  # path of a PNG of the scene, if one was taken


@dataclass(frozen=True)
class PlanStats:
    """What a planner reports about a solve."""

    seconds: float
    states_expanded: int
    value: float
    goal_probability: float
    expected_steps: float
    method: str


@dataclass(frozen=True)
class Budget:
    """Limits for one solve."""

    seconds: float = 10.0
    max_states: int = 5_000_000


@runtime_checkable
class Policy(Protocol):
    stats: PlanStats

    def decide(self, state: Any) -> Step | None:
        """The step to take in ``state``; None when the goal holds or the policy does not cover it."""

    def covers(self, state: Any) -> bool:
        """Whether the policy was computed for ``state``."""

    def expected(self, state: Any, step: Step) -> Sequence[Expected]:
        """Modelled outcomes of ``step`` from ``state``; empty when the kind has no discrete model."""


class Planner(Protocol):
    def solve(self, state: Any, budget: Budget | None = None) -> Policy: ...


class World(Protocol):
    def observe(self) -> Observation: ...

    def execute(self, step: Step) -> StepResult: ...

    def close(self) -> None: ...


class UserAdapter(Protocol):
    """Watches the person's reactions and proposes a corrected user model."""

    def update(self, state: Any, step: Step, expected: Sequence[Expected], observed: Any,
               result: StepResult) -> tuple[Any, str] | None:
        """A (new user model, reason) when the reactions contradict the current model."""


@dataclass(frozen=True)
class WorldConfig:
    """Everything a world needs besides the domain."""

    name: str  # "symbolic" or "sim"
    user: Any
    rng: np.random.Generator
    events: tuple[Any, ...] = ()
    gui: bool = False
    snapshot_dir: Path | None = None


class Domain(Protocol):
    """A loaded, validated, immutable domain of some kind."""

    name: str
    kind: str
    source: Path

    def planner(self, user: Any) -> Planner: ...

    def is_goal(self, state: Any) -> bool: ...

    def same_state(self, a: Any, b: Any) -> bool: ...

    def describe_state(self, state: Any) -> Any:
        """A JSON-serialisable form of ``state`` for traces."""

    def load_user(self, path: Path) -> Any: ...

    def default_user(self) -> Any: ...

    def load_events(self, node: Any, source: Path) -> tuple[Any, ...]:
        """Scripted scenario events in this kind's format."""

    def worlds(self) -> tuple[str, ...]:
        """Names of the worlds this domain can run in, default first."""

    def make_world(self, config: WorldConfig) -> World: ...

    def adapter(self, user: Any) -> UserAdapter | None: ...


class DomainKind(Protocol):
    """A registered kind: turns a YAML mapping into a Domain."""

    name: str

    def load(self, node: Mapping[str, Any], source: Path) -> Domain: ...
