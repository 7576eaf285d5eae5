"""The symbolic tidying world: placements change only by the robot's steps and scripted events
(a person moves an object), so the executive sees surprises and replans."""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

from tamp.sdk import Observation, Step, StepResult, StepRun, StepStatus, SteppedWorld

from .actions import apply
from .model import HELD, Scene, TidyState
from .person import MOVED, SAYS, duration_factor
from .render import render_scene

SPEECH_SECONDS = 2.0

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class MoveEvent:
    """After ``after_steps`` steps, or after the first step whose action (or label) is
    ``after_action``, the person moves objects to cells and says ``say``; with ``during`` instead,
    while the first step of that action (or label) runs, at the fraction ``at`` of it (sim world;
    the symbolic world's steps have no middle, so it ignores them)."""

    moves: tuple[tuple[int, int], ...]  # (object index, cell)
    after_steps: int | None = None
    after_action: str | None = None
    during: str | None = None
    at: float = 0.5
    say: str | None = None  # what the person says then ("this is not tidy")

    def names(self, step: Step) -> bool:
        """Whether ``step`` is the one ``after_action`` names: its action, or its action and arguments
        (``pick(pink_block)``) whatever the speed and verbosity it runs at."""
        return self.after_action in (step.action, plain_label(step))

    def runs_during(self, step: Step) -> bool:
        return self.during in (step.action, plain_label(step))


def plain_label(step: Step) -> str:
    """``pick(pink_block)``: the step's label without its speed and verbosity."""
    return f"{step.action}({', '.join(step.args)})"


class SymbolicTidyWorld(SteppedWorld):
    def __init__(self, scene: Scene, state: TidyState, events: tuple[MoveEvent, ...] = (),
                 snapshot_dir: Path | None = None, tag: str = "tidying"):
        self.scene = scene
        self.state = state
        self.events = list(events)
        self.fired: set[int] = set()
        self.steps = 0
        self.snapshot_dir = snapshot_dir
        self.tag = tag
        self.snapshots: list[Path] = []
        if snapshot_dir is not None:
            self.snapshots.append(render_scene(scene, state, Path(snapshot_dir) / f"{tag}_initial.png",
                                               f"{tag}: initial"))

    def observe(self) -> Observation:
        return Observation(self.state)

    def perform(self, step: Step) -> StepRun:
        return self._execute_now(step)
        yield  # noqa: the step takes one tick until this world runs motions tick by tick

    def _execute_now(self, step: Step) -> StepResult:
        nxt, why = apply(self.scene, self.state, step)
        if nxt is None:
            return StepResult(StepStatus.FAILED, reason=why)
        self.state = nxt
        self.steps += 1
        happened = []
        for k, ev in enumerate(self.events):
            if k in self.fired:
                continue
            due = (ev.after_steps is not None and self.steps >= ev.after_steps) or \
                  (ev.after_action is not None and ev.names(step))
            if due:
                self.fired.add(k)
                happened += self._fire(ev)
        # nominal seconds, scaled by the person's speed; an announcement adds its speaking time
        duration = duration_factor(step) + (SPEECH_SECONDS if step.utterance else 0.0)
        return StepResult(StepStatus.SUCCEEDED, duration=duration, events=tuple(happened))

    def _fire(self, ev: MoveEvent) -> list[str]:
        out = []
        grid = self.scene.grid
        for i, cell in ev.moves:
            name = self.scene.objects[i].name
            if self.state.cells[i] == HELD:
                out.append(f"the person wanted to move {name} but the robot holds it")
                continue
            occupied = self.state.occupied() - {self.state.cells[i]}
            target = cell if cell not in occupied and cell not in grid.obstacles else grid.nearest_free(cell, occupied)
            self.state = self.state.with_object(i, target)
            out.append(f"{MOVED}{name} to {grid.name(target)}")
        if ev.say:
            out.append(SAYS + ev.say)
        log.info("; ".join(out))
        return out

    def close(self) -> None:
        if self.snapshot_dir is not None:
            self.snapshots.append(render_scene(self.scene, self.state, Path(self.snapshot_dir) / f"{self.tag}_final.png",
                                               f"{self.tag}: final"))
