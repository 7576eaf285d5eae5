"""The symbolic world: samples the modelled outcomes and applies scripted events.

Fast and exact to the model, for tests and for planning experiments. The person
is simulated by the user file's own ``responses`` where given, so the planner's
model can be wrong about them and surprises happen.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

from ...sdk import Alert, AlertKind, Observation, Preempted, Step, StepResult, StepRun, StepStatus, SteppedWorld, Tick, WorldConfig
from ..conditions import holds
from ..effects import binding_of, check_invariants, outcome_distribution
from ..events import PERSON_REACTS, Event
from ..model import Atom, SymbolicDomain, UserModel

#: nominal simulated durations (s) per step, scaled by the speed's duration factor
MOTION_SECONDS = 4.0
SPEECH_SECONDS = 2.0
TICK = 0.1  # s of simulated time per control tick


class SymbolicWorld(SteppedWorld):
    def __init__(self, domain: SymbolicDomain, config: WorldConfig):
        self.domain = domain
        self.person: UserModel = config.user.simulated()  # the person as they are, not as the robot believes
        self.rng = config.rng
        self.events: tuple[Event, ...] = tuple(config.events)
        self.state: frozenset[Atom] = domain.init
        self.executions: Counter[str] = Counter()
        self.steps = 0
        self.fired: set[int] = set()

    def observe(self) -> Observation:
        return Observation(self.state)

    def perform(self, step: Step) -> StepRun:
        """Sample the outcome, let the step's nominal time pass tick by tick (``during:`` events fire at
        their fraction; a motion whose precondition stops holding raises TARGET_LOST), then apply it."""
        action = self.domain.action(step.action)
        outcomes = outcome_distribution(self.domain, action, step.args, step.speed, step.verbosity, self.person,
                                        use_responses=True)
        probs = [o.probability for o in outcomes]
        chosen = outcomes[int(self.rng.choice(len(outcomes), p=[p / sum(probs) for p in probs]))]
        self.executions[step.action] += 1
        self.steps += 1
        notes: list[str] = []
        duration = self._duration(step)
        ticks = max(1, int(round(duration / TICK)))
        binding = binding_of(action, step.args)
        try:
            for k in range(1, ticks + 1):
                progress = k / ticks
                alerts = self._during(step, progress, notes)
                if step.motion and not holds(action.pre, self.state, binding, self.domain.objects_of):
                    alerts.append(Alert(AlertKind.TARGET_LOST, f"{step.label()}: its precondition no longer holds"))
                yield Tick(StepStatus.RUNNING, progress * duration, progress, tuple(alerts))
        except Preempted as stop:
            notes.append(f"stopped at {100 * progress:.0f}% of the step: {stop.reason}")
            return StepResult(StepStatus.PREEMPTED, progress * duration, tuple(notes), reason=stop.reason)
        self.state = chosen.apply(self.state)
        check_invariants(self.domain, self.state, f"{step.label()} (outcome '{chosen.outcome.name}')")
        notes.insert(0, f"outcome: {chosen.outcome.name}" + (f" ({chosen.outcome.why})" if chosen.outcome.why else ""))
        if chosen.outcome.person:  # what the person visibly does, as the sim world reports it
            notes.insert(1, f"{PERSON_REACTS}{chosen.outcome.person}")
        for index, event in enumerate(self.events):
            if index not in self.fired and event.fires(step.action, self.executions[step.action], self.steps):
                self._apply(index, event, notes)
        return StepResult(StepStatus.SUCCEEDED, duration=duration, events=tuple(notes))

    def _during(self, step: Step, progress: float, notes: list[str]) -> list[Alert]:
        alerts = []
        for index, event in enumerate(self.events):
            if index not in self.fired and event.fires_during(step.action, self.executions[step.action], progress):
                self._apply(index, event, notes)
                if event.stop:
                    alerts.append(Alert(AlertKind.PERSON_STOP, "the person said stop"))
        return alerts

    def _apply(self, index: int, event: Event, notes: list[str]) -> None:
        self.fired.add(index)
        self.state = (self.state - event.delete) | event.add
        if event.user:
            self.person = replace(self.person, **dict(event.user))
        notes.extend(event.describe())

    def _duration(self, step: Step) -> float:
        if not step.motion:
            return SPEECH_SECONDS
        factor = dict(self.domain.speed.duration_factors).get(step.speed, 1.0)
        return MOTION_SECONDS * factor + (SPEECH_SECONDS if step.utterance else 0.0)
