"""Simulated users: a hidden profile (rules the person judges tidiness by), and how they speak.

The robot never reads the rules; it only hears the user's commands and labels (paper Sec. 6.3).
Rules select objects (``all``, a colour, or ``others`` = not selected by an earlier rule) and ask
them to be ``near`` a landmark (Chebyshev distance <= ``within`` cells), ``clustered`` with the
objects of their own colour (distance to the group's most central object <= ``within``), or
``beside`` the nearest object of another colour (an inter-class rule).

People are not exact teachers (``Noise``): a label they give is the wrong one at the rate
``mislabel``, the robot's placement lands on a neighbouring cell at the rate ``misplace`` (the
paper's motor errors), an instruction names a different target than the one they will later
insist on at the rate ``inconsistent``, and a word of what they say comes out garbled at the rate
``slips`` (the paper's language failures).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .model import HELD, Scene, TidyState

GET_PHRASES = ("get the {o}", "pick up the {o}", "get me the {o}", "please grab the {o}", "take the {o}",
               "fetch the {o}")
PUT_PHRASES = ("put it in the {t} corner", "place it in the {t} corner", "put it in the {t} hand corner",
               "drop it in the {t} corner")
SHORT_PUT = ("put it in the corner", "put it in the corner, put it in the corner", "same corner please")
NEXT_PHRASES = ("put it next to the {o}", "place it beside the {o}", "put it near the {o}")
BOTH_PHRASES = ("get the {o} and put it in the {t} corner", "move the {o} to the {t} corner",
                "bring the {o} to the {t} corner")
SAY = {"top_left": ("upper left", "top left"), "top_right": ("upper right", "top right"),
       "bottom_left": ("lower left", "bottom left"), "bottom_right": ("lower right", "bottom right")}


@dataclass(frozen=True)
class Rule:
    objects: str  # all | others | <colour>
    near: str | None = None  # landmark name
    clustered: bool = False
    within: int = 2
    beside: str | None = None  # a colour: each object within ``within`` of the nearest of that colour


@dataclass(frozen=True)
class Noise:
    """How imprecise this teacher is (rates per label, placement, instruction and utterance)."""

    mislabel: float = 0.0
    misplace: float = 0.0
    inconsistent: float = 0.0
    slips: float = 0.0

    def as_dict(self) -> dict:
        return {"mislabel": self.mislabel, "misplace": self.misplace, "inconsistent": self.inconsistent,
                "slips": self.slips}


@dataclass(frozen=True)
class Utterance:
    """What the person says and what they mean by it (their intent is hidden from the robot)."""

    text: str  # as heard (with any slip)
    clean: str  # as meant
    obj: int | None = None  # the object they mean to be picked (None: whatever is in the hand)
    near: int | None = None  # the cell the object should end up near
    within: int | None = None  # ... within this many cells (None: anywhere)


@dataclass(frozen=True)
class SimUser:
    """A simulated person with a hidden profile and a way to acquire the robot's profile of them."""

    name: str
    description: str
    rules: tuple[Rule, ...]
    interactions: int = 13  # at most this many teaching interactions
    target_fraction: float = 0.9  # stop teaching once this fraction of test scenes comes out right
    seed: int = 0
    dataset: Path | None = None  # a labelled dataset to learn from instead of interacting
    source: Path | None = None
    noise: Noise = Noise()
    speed: str = "medium"  # how fast they like the robot to move (slow, medium, quick)
    verbosity: str = "quiet"  # informative: announce each motion first
    learned: Any = field(default=None, compare=False)  # the Profile learned on earlier visits (their person profile)

    def selected(self, scene: Scene) -> list[list[int]]:
        """The object indices each rule applies to."""
        taken: set[int] = set()
        out = []
        for r in self.rules:
            if r.objects == "all":
                idx = list(range(len(scene.objects)))
            elif r.objects == "others":
                idx = [i for i in range(len(scene.objects)) if i not in taken]
            else:
                idx = [i for i, o in enumerate(scene.objects) if o.cls == r.objects]
            taken |= set(idx)
            out.append(idx)
        return out

    def violations(self, scene: Scene, cells: tuple[int, ...]) -> list[tuple[Rule, int, int | None]]:
        """(rule, misplaced object, anchor object for clustered rules) for every broken rule."""
        grid = scene.grid
        lm = dict(grid.landmarks)
        out: list[tuple[Rule, int, int | None]] = []
        for rule, idx in zip(self.rules, self.selected(scene)):
            if rule.near is not None:
                out += [(rule, i, None) for i in idx
                        if cells[i] == HELD or grid.chebyshev(cells[i], lm[rule.near]) > rule.within]
            if rule.beside is not None:
                for i in idx:
                    anchors = [j for j, o in enumerate(scene.objects)
                               if o.cls == rule.beside and j != i and cells[j] != HELD]
                    if not anchors:
                        continue  # nothing of that colour on the table: nothing to stand beside
                    if cells[i] == HELD:
                        out.append((rule, i, anchors[0]))
                        continue
                    near = min(anchors, key=lambda j: (grid.chebyshev(cells[i], cells[j]), j))
                    if grid.chebyshev(cells[i], cells[near]) > rule.within:
                        out.append((rule, i, near))
            if rule.clustered:
                for cls in sorted({scene.objects[i].cls for i in idx}):
                    members = [i for i in idx if scene.objects[i].cls == cls and cells[i] != HELD]
                    held = [i for i in idx if scene.objects[i].cls == cls and cells[i] == HELD]
                    if not members:
                        out += [(rule, i, None) for i in held]
                        continue
                    spread = [sum(grid.chebyshev(cells[i], cells[j]) for j in members) for i in members]
                    anchor = members[int(np.argmin(spread))]
                    out += [(rule, i, anchor) for i in held]
                    out += [(rule, i, anchor) for i in members
                            if i != anchor and grid.chebyshev(cells[i], cells[anchor]) > rule.within]
        return out

    def judge(self, scene: Scene, cells: tuple[int, ...]) -> bool:
        """Whether this person calls the placement tidy."""
        return HELD not in cells and not self.violations(scene, cells)

    def label(self, scene: Scene, cells: tuple[int, ...], rng: np.random.Generator) -> bool:
        """The label this person gives a state: their judgement, wrong at the rate ``mislabel``."""
        return self.judge(scene, cells) != (rng.random() < self.noise.mislabel)

    def instruction(self, scene: Scene, state: TidyState, said_before: list[str],
                    rng: np.random.Generator) -> Utterance | None:
        """The next thing this person says; None when the scene is tidy to them."""
        bad = self.violations(scene, state.cells)
        if not bad:
            return None
        if state.held:  # finish the object in the hand first
            mine = [b for b in bad if b[1] == state.held[-1]]
            rule, obj, anchor = mine[0] if mine else (self._rule_for(scene, state.held[-1]), state.held[-1], None)
            text, near, within = self._target_phrase(scene, state, rule, anchor, said_before, rng)
            return Utterance(self._slip(text, rng), text, None, near, within)
        grid = scene.grid
        rule, obj, anchor = min(bad, key=lambda b: (grid.chebyshev(state.cells[b[1]], state.robot), b[1]))
        what = scene.objects[obj].describe()
        if rule.near is not None and rng.random() < 0.25:
            lm = self._landmark(rule, rng)
            said_before.append(lm)
            text = str(rng.choice(BOTH_PHRASES)).format(o=what, t=SAY[lm][int(rng.integers(2))])
            return Utterance(self._slip(text, rng), text, obj, dict(grid.landmarks)[lm], rule.within)
        text = str(rng.choice(GET_PHRASES)).format(o=what)
        return Utterance(self._slip(text, rng), text, obj)

    def _rule_for(self, scene: Scene, obj: int) -> Rule:
        for rule, idx in zip(self.rules, self.selected(scene)):
            if obj in idx:
                return rule
        return self.rules[-1]

    def _landmark(self, rule: Rule, rng: np.random.Generator) -> str:
        """The landmark they name: the rule's, or at the rate ``inconsistent`` another one."""
        if rng.random() < self.noise.inconsistent:
            return str(rng.choice([n for n in SAY if n != rule.near]))
        return str(rule.near)

    def _target_phrase(self, scene: Scene, state: TidyState, rule: Rule, anchor: int | None,
                       said_before: list[str], rng: np.random.Generator) -> tuple[str, int | None, int | None]:
        """What they say to place the object in the hand, the cell they mean and how close to it."""
        if rule.near is None:
            if anchor is None:
                return "put it down", None, None
            if rng.random() < self.noise.inconsistent:  # they name another object than they will insist on
                others = [j for j in range(len(scene.objects)) if j != anchor and state.cells[j] != HELD]
                anchor = int(rng.choice(others)) if others else anchor
            text = str(rng.choice(NEXT_PHRASES)).format(o=scene.objects[anchor].describe())
            return text, state.cells[anchor], max(rule.within, 1)
        lm = self._landmark(rule, rng)
        cell = dict(scene.grid.landmarks)[lm]
        # Once a corner was named, people shorten it (the robot fills the slot from the history).
        if said_before and said_before[-1] == lm and rng.random() < 0.5:
            return str(rng.choice(SHORT_PUT)), cell, rule.within
        said_before.append(lm)
        return str(rng.choice(PUT_PHRASES)).format(t=SAY[lm][int(rng.integers(2))]), cell, rule.within

    def _slip(self, text: str, rng: np.random.Generator) -> str:
        """At the rate ``slips``, one word of four letters or more loses or swaps a letter."""
        words = text.split()
        long = [k for k, w in enumerate(words) if len(w) >= 4]
        if not long or rng.random() >= self.noise.slips:
            return text
        k = int(rng.choice(long))
        w = words[k]
        i = int(rng.integers(1, len(w) - 1))
        words[k] = w[:i] + w[i + 1:] if rng.random() < 0.5 else w[:i - 1] + w[i] + w[i - 1] + w[i + 1:]
        return " ".join(words)

    def relevant_features(self, classes: tuple[str, ...], landmarks: tuple[str, ...]) -> dict[str, list[str]]:
        """The features this person's rules name (``direct``) and those the rules fix as a consequence
        (``implied``: objects near one corner are also close together and near each other)."""
        direct: set[str] = set()
        implied: set[str] = set()
        claimed: set[str] = set()
        corner_of: dict[str, str] = {}
        for rule in self.rules:
            if rule.objects == "all":
                cls = list(classes)
            elif rule.objects == "others":
                cls = [c for c in classes if c not in claimed]
            else:
                cls = [rule.objects]
            claimed |= set(cls)
            for c in cls:
                if rule.near is not None:
                    corner_of[c] = rule.near
                    direct |= {f"{c}.to_{rule.near}_x", f"{c}.to_{rule.near}_y", f"{c}.position_x",
                               f"{c}.position_y"}
                    implied |= {f"{c}.dispersion_x", f"{c}.dispersion_y"}
                    implied |= {f"{c}.to_{lm}_{ax}" for lm in landmarks for ax in "xy"}  # one corner fixes all
                if rule.clustered:
                    direct |= {f"{c}.dispersion_x", f"{c}.dispersion_y"}
                if rule.beside is not None:
                    a, b = sorted((c, rule.beside), key=classes.index)
                    direct |= {f"{a}-{b}.distance_x", f"{a}-{b}.distance_y"}
                    implied |= {f"{c}.dispersion_x", f"{c}.dispersion_y"}
        for i, a in enumerate(classes):
            for b in classes[i + 1:]:
                if a in corner_of and b in corner_of:
                    implied |= {f"{a}-{b}.distance_x", f"{a}-{b}.distance_y"}
        return {"direct": sorted(direct), "implied": sorted(implied - direct)}
