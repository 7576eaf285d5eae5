"""The person the robot tidies for: their speed and verbosity preferences shape the robot's steps
(as in the symbolic kind: a slower or quicker motion, an announcement before each motion when they
want to be informed), and what they do and say during a run teaches their profile.

Feedback (paper Sec. 1.1): a person who moves an object the robot just placed corrects the robot,
so the placement the robot produced is labelled bad; "this is tidy" / "this is not tidy" labels the
state as it is. Each piece of feedback refits the profile (``profile.add_labels``); the executive
then replans with it, and ``tamp run --person ID`` keeps the refitted profile for the next visit.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, Callable, Sequence

import numpy as np

from tamp.sdk import Expected, Step, StepResult, StepStatus, UserAdapter

from .actions import apply
from .commands import parse
from .features import feature_map
from .model import HELD, Scene, TidyState
from .profile import ProfileConfig, add_labels

SPEEDS = ("slow", "medium", "quick")
VERBOSITY = ("informative", "quiet")
DURATION_FACTORS = {"slow": 1.5, "medium": 1.0, "quick": 0.6}  # the symbolic kind's defaults
SAYS = "the person says: "  # how a world reports speech in a step's events
MOVED = "the person moved "


def styled(scene: Scene, steps: Sequence[Step], speed: str, verbosity: str) -> list[Step]:
    """``steps`` at the person's speed; announced first when they want to be informed."""
    return [replace(s, speed=speed, verbosity=verbosity,
                    utterance=announcement(scene, s) if verbosity == "informative" else None) for s in steps]


def announcement(scene: Scene, step: Step) -> str:
    def say(name: str) -> str:
        return name.replace("_", " ")

    if step.action == "move":
        return f"I am going over to {step.args[0]}."
    if step.action == "pick":
        return f"I am going to pick up the {say(step.args[0])}."
    return f"I am going to put the {say(step.args[0])} down at {step.args[1]}."


def duration_factor(step: Step) -> float:
    return DURATION_FACTORS.get(step.speed or "", 1.0)


class FeedbackAdapter(UserAdapter):
    """Turns a person's corrections and spoken labels into labelled states and refits their profile."""

    def __init__(self, scene: Scene, user: Any, profile_of: Callable[[Any], Any], config: ProfileConfig):
        self.scene = scene
        self.user = user  # the current user model (its ``learned`` profile grows with the feedback)
        self.profile_of = profile_of  # user -> their current Profile
        self.config = config

    def update(self, state: TidyState, step: Step, expected: Sequence[Expected], observed: TidyState,
               result: StepResult) -> tuple[Any, str] | None:
        cells, labels, why = [], [], []
        if result.status is StepStatus.SUCCEEDED and any(e.startswith(MOVED) for e in result.events):
            produced, _ = apply(self.scene, state, step)
            if produced is not None and HELD not in produced.cells and produced.cells != observed.cells:
                cells.append(produced.cells)
                labels.append(0.0)
                why.append("moved what the robot had placed (that placement is labelled bad)")
        for event in result.events:
            if not event.startswith(SAYS):
                continue
            said = event[len(SAYS):]
            label = next((c.label for c in parse(said, self.scene.classes).clauses if c.action == "label"), None)
            if label is not None and HELD not in observed.cells:
                cells.append(observed.cells)
                labels.append(1.0 if label else 0.0)
                why.append(f'said "{said}" (the state is labelled {"good" if label else "bad"})')
        if not cells:
            return None
        profile = add_labels(self.profile_of(self.user), feature_map(self.scene)(np.array(cells)),
                             np.array(labels), self.config)
        self.user = replace(self.user, learned=profile)
        return self.user, "the person " + "; ".join(why) + "; profile refitted"
