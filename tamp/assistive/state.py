"""The observed workbench state: task progress, cues, who leads, and what happened in the subtasks."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Attempt:
    behaviour: str
    instantiation: str
    seconds: float  # from the start of the attempt to its end (the subtask's end, or the rejection)
    outcome: str  # helped | rejected | waited | failed (its motion could not be planned or ended early)
    confidence: float = 0.0  # rejection confidence when it ended
    target: str = ""  # the ground skill the robot meant to help with (its belief)

    def to_json(self) -> dict[str, Any]:
        return {"behaviour": self.behaviour, "instantiation": self.instantiation, "target": self.target,
                "seconds": round(self.seconds, 3),
                "outcome": self.outcome, "confidence": round(self.confidence, 3)}


@dataclass(frozen=True)
class Subtask:
    skill: str  # the ground skill the worker did (known once its effect is observed)
    leader: str
    attempts: tuple[Attempt, ...]
    duration: float  # d(s): seconds spent in the task state

    def transition_seconds(self) -> tuple[float, ...]:
        """Seconds of each attempt's transition, together d(s): the first one starts with the task state, so it also
        carries the lead-in (the worker already on this subtask while the arm still finished the step before: its
        chores, its way home), which no attempt's own clock saw. Without it a choice whose preparation spills into
        the task state would look cheaper than it is."""
        lead_in = max(0.0, self.duration - sum(a.seconds for a in self.attempts))
        return tuple(a.seconds + (lead_in if k == 0 else 0.0) for k, a in enumerate(self.attempts))

    def to_json(self) -> dict[str, Any]:
        return {"skill": self.skill, "leader": self.leader, "duration": round(self.duration, 3),
                "attempts": [a.to_json() for a in self.attempts]}


@dataclass(frozen=True)
class BenchState:
    atoms: frozenset[str]  # task-progress atoms
    cues: frozenset[str] = frozenset()  # what the robot sees of the worker's intention
    leader: str = ""
    rejected: tuple[str, ...] = ()  # behaviours rejected (or failed) so far in the current subtask
    done: tuple[str, ...] = ()  # skills completed this episode, in order (the worker's T_pi so far)
    history: tuple[Subtask, ...] = ()
    clock: float = 0.0

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"atoms": sorted(self.atoms), "cues": sorted(self.cues), "leader": self.leader,
                               "rejected": list(self.rejected), "done": list(self.done), "clock": round(self.clock, 3)}
        if self.history:
            out["last_subtask"] = self.history[-1].to_json()
        return out
