"""Immutable model of a symbolic (PDDL-like, probabilistic) domain and its user models.

The loader (``tamp.symbolic.loader``) builds these from YAML after validation;
the grounder and planner only read them. Terms in lifted conditions and effects
are parameter names or object names; ``Action.params`` says which are which.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Mapping, Union

# ----------------------------------------------------------------------------- atoms and conditions


@dataclass(frozen=True, order=True)
class Atom:
    """A predicate applied to terms (parameters when lifted, objects when ground)."""

    predicate: str
    terms: tuple[str, ...] = ()

    def __str__(self) -> str:
        if not self.terms:  # zero-arity atoms print as written: flattire, not flattire()
            return self.predicate
        return f"{self.predicate}({', '.join(self.terms)})"

    def ground(self, binding: Mapping[str, str]) -> "Atom":
        """This atom with parameters replaced by the objects ``binding`` gives them."""
        return Atom(self.predicate, tuple(binding.get(t, t) for t in self.terms))


@dataclass(frozen=True)
class Lit:
    atom: Atom
    positive: bool = True


@dataclass(frozen=True)
class Eq:
    left: str
    right: str
    positive: bool = True


@dataclass(frozen=True)
class And:
    parts: tuple["Condition", ...]


@dataclass(frozen=True)
class Or:
    parts: tuple["Condition", ...]


@dataclass(frozen=True)
class Not:
    part: "Condition"


@dataclass(frozen=True)
class Forall:
    """``part`` holds for every binding of ``params`` (variable, type) to objects."""

    params: tuple[tuple[str, str], ...]
    part: "Condition"


@dataclass(frozen=True)
class Exists:
    """``part`` holds for some binding of ``params`` (variable, type) to objects."""

    params: tuple[tuple[str, str], ...]
    part: "Condition"


Condition = Union[Lit, Eq, And, Or, Not, Forall, Exists]
TRUE = And(())

# ----------------------------------------------------------------------------- probabilities

# How an outcome's probability depends on the step and the person:
#   "const"     value                        p: 0.8
#   "speed"     by the chosen speed level    p: {slow: 0.95, medium: 0.9, quick: 0.7}
#   "relative"  chosen speed vs the user's   p: {slower: 0.1, match: 0.02, quicker: 0.4}
#   "verbosity" by the chosen verbosity      p: {informative: 0.05, quiet: 0.15}
#   "rest"      1 - the others               p: rest
RELATIVE_KEYS = ("slower", "match", "quicker")

#: probability modes that need a chosen speed or verbosity, so only motions may use them
STYLE_MODES = ("speed", "relative", "verbosity")


@dataclass(frozen=True)
class Prob:
    mode: str  # const | speed | relative | verbosity | rest
    value: float = 0.0
    table: tuple[tuple[str, float], ...] = ()

    def resolve(self, speed: str | None, verbosity: str | None, user: "UserModel", speed_levels: tuple[str, ...]) -> float:
        """The probability for this step and person (``rest`` is resolved by the caller)."""
        if self.mode == "const":
            return self.value
        table = dict(self.table)
        if self.mode == "speed":
            return table[speed] if speed is not None else table.get(user.speed, next(iter(table.values())))
        if self.mode == "verbosity":
            return table[verbosity] if verbosity is not None else table.get(user.verbosity, next(iter(table.values())))
        if self.mode == "relative":
            if speed is None:
                return table["match"]
            diff = speed_levels.index(speed) - speed_levels.index(user.speed)
            return table["slower" if diff < 0 else "quicker" if diff > 0 else "match"]
        raise ValueError(f"'{self.mode}' probabilities are resolved by the caller")


# ----------------------------------------------------------------------------- actions


@dataclass(frozen=True)
class CondEffect:
    """A conditional and/or universal effect: for every binding of ``params`` under which ``cond``
    holds in the state before the step, delete ``delete`` and add ``add`` (PDDL ``forall``/``when``)."""

    params: tuple[tuple[str, str], ...]
    cond: "Condition"
    add: tuple[Atom, ...] = ()
    delete: tuple[Atom, ...] = ()


@dataclass(frozen=True)
class Outcome:
    name: str
    prob: Prob
    add: tuple[Atom, ...] = ()
    delete: tuple[Atom, ...] = ()
    why: str = ""
    person: str | None = None  # a reaction of the scene's vocabulary the simulated person performs (sim world)
    reward: float = 0.0  # added to the action's reward when this outcome happens
    when: tuple[CondEffect, ...] = ()  # effects that depend on the state (evaluated before the step)


@dataclass(frozen=True)
class PrimitiveBinding:
    """Which learned primitive carries out a motion action, and which frames it tracks."""

    name: str
    frames: tuple[tuple[str, str], ...] = ()  # frame role -> action parameter or object name


# How an action's reward depends on the step and the person: rules tried in order, the first
# whose tests all hold gives the reward (Canal's ``.pref`` rules and RDDL if-else chains).
#   chosen level:  ("speed", ("slow",))  ("speed", ("match",))  ("speed", ("mismatch",))
#   user's level:  ("user.speed", ("unknown",))  ("user.information", ("always", "randomly"))
MATCH, MISMATCH = "match", "mismatch"


@dataclass(frozen=True)
class RewardRule:
    value: float
    tests: tuple[tuple[str, tuple[str, ...]], ...] = ()  # all must hold; () always holds


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[tuple[str, str], ...]  # (parameter name, type)
    pre: Condition
    outcomes: tuple[Outcome, ...]
    reward: float = -1.0
    primitive: PrimitiveBinding | None = None
    speech: str | None = None  # template such as "Could you put your {f} back, please?"
    inform: str | None = None  # what an informative robot says before this motion
    plain: bool = False  # neither a motion nor speech (e.g. an imported PPDDL action)
    reward_rules: tuple[RewardRule, ...] = ()  # when given, they decide the reward (``reward`` is their fallback)
    penalties: tuple[tuple[str, float], ...] = ()  # per-action weight of a speed / verbosity mismatch

    def penalty(self, axis: str, default: float) -> float:
        return dict(self.penalties).get(axis, default)

    @property
    def is_motion(self) -> bool:
        return self.primitive is not None


# ----------------------------------------------------------------------------- preferences and users


@dataclass(frozen=True)
class SpeedPreference:
    levels: tuple[str, ...] = ("slow", "medium", "quick")
    penalty: float = 3.0
    duration_factors: tuple[tuple[str, float], ...] = (("slow", 1.5), ("medium", 1.0), ("quick", 0.6))


@dataclass(frozen=True)
class VerbosityPreference:
    levels: tuple[str, ...] = ("informative", "quiet")
    penalty: float = 2.0
    informs: str | None = "informative"  # the level at which the robot speaks before a motion; None: never


@dataclass(frozen=True)
class PreferenceAxis:
    """A further preference the domain declares (force, information, ...): the user's level feeds reward rules."""

    name: str
    levels: tuple[str, ...]


@dataclass(frozen=True)
class UserModel:
    """A person's preferences, and optionally how they really respond (used only to simulate them)."""

    name: str
    speed: str
    verbosity: str
    # action -> outcome name -> probability: the simulated person's own responses
    responses: tuple[tuple[str, tuple[tuple[str, Prob], ...]], ...] = ()
    adapt: bool = True
    source: Path | None = None
    description: str = ""
    levels: tuple[tuple[str, str], ...] = ()  # the user's level on each further axis (unknown ones left out)
    # what the robot believes about preferences the person did not state: ((axis levels...), probability)
    # over the joint levels of ``belief_axes``; empty: the stated levels are taken as known
    belief_axes: tuple[str, ...] = ()
    belief: tuple[tuple[tuple[str, ...], float], ...] = ()
    adaptation: str = "bayes"  # bayes | heuristic (the two-evidence rule of tamp.symbolic.adapt)
    actual: tuple[tuple[str, str], ...] = ()  # how the simulated person really is, where the robot is unsure

    def marginal(self, axis: str) -> dict[str, float]:
        """The belief over ``axis``'s levels (a point mass on a stated level)."""
        if axis not in self.belief_axes:
            return {self.level(axis): 1.0}
        k = self.belief_axes.index(axis)
        out: dict[str, float] = {}
        for values, w in self.belief:
            out[values[k]] = out.get(values[k], 0.0) + w
        return out

    def believing(self, belief: tuple[tuple[tuple[str, ...], float], ...]) -> "UserModel":
        """This user with a new belief over the same axes; the stated-looking levels become the most probable."""
        user = replace(self, belief=belief)
        best = {axis: max(m, key=m.get) for axis in self.belief_axes for m in [user.marginal(axis)]}
        return replace(user, speed=best.get("speed", self.speed), verbosity=best.get("verbosity", self.verbosity),
                       levels=tuple(sorted({**dict(self.levels), **{k: v for k, v in best.items()
                                                                   if k not in ("speed", "verbosity")}}.items())))

    def stated(self, **levels: str) -> "UserModel":
        """This user with ``levels`` known (what the person said, or what an adaptation concluded)."""
        keep = [k for k, axis in enumerate(self.belief_axes) if axis not in levels]
        merged: dict[tuple[str, ...], float] = {}
        for values, w in self.belief:
            if all(values[k] == levels[axis] for k, axis in enumerate(self.belief_axes) if axis in levels):
                key = tuple(values[k] for k in keep)
                merged[key] = merged.get(key, 0.0) + w
        total = sum(merged.values())
        belief = tuple((v, w / total) for v, w in merged.items()) if keep and total > 0 else ()
        extra = {k: v for k, v in levels.items() if k not in ("speed", "verbosity")}
        return replace(self, speed=levels.get("speed", self.speed), verbosity=levels.get("verbosity", self.verbosity),
                       levels=tuple(sorted({**dict(self.levels), **extra}.items())),
                       belief_axes=tuple(self.belief_axes[k] for k in keep), belief=belief)

    def simulated(self) -> "UserModel":
        """The person as the simulated worlds act them out: the ``actual`` levels, else the most probable."""
        return self.stated(**dict(self.actual)) if self.actual else self.stated(
            **{axis: self.level(axis) for axis in self.belief_axes})

    def level(self, axis: str) -> str | None:
        """The user's level on ``axis`` (speed, verbosity or a further axis); None when unknown."""
        if axis == "speed":
            return self.speed
        if axis == "verbosity":
            return self.verbosity
        return dict(self.levels).get(axis)

    def types(self) -> tuple[tuple["UserModel", float], ...]:
        """The user types the belief mixes, each a user model with every believed axis fixed, and its weight."""
        if not self.belief:
            return ((self, 1.0),)
        out = []
        for values, weight in self.belief:
            fixed = dict(zip(self.belief_axes, values))
            extra = {k: v for k, v in self.levels if k not in fixed}
            extra.update({k: v for k, v in fixed.items() if k not in ("speed", "verbosity")})
            out.append((replace(self, speed=fixed.get("speed", self.speed), verbosity=fixed.get("verbosity", self.verbosity),
                                levels=tuple(sorted(extra.items())), belief_axes=(), belief=()), weight))
        return tuple(out)

    def response(self, action: str, outcome: str) -> Prob | None:
        for act, table in self.responses:
            if act == action:
                return dict(table).get(outcome)
        return None


# ----------------------------------------------------------------------------- the domain


@dataclass(frozen=True)
class SymbolicDomain:
    name: str
    source: Path
    types: tuple[str, ...]
    objects: tuple[tuple[str, str], ...]  # (object, type)
    predicates: tuple[tuple[str, tuple[str, ...]], ...]  # (name, argument types)
    actions: tuple[Action, ...]
    init: frozenset[Atom]
    goal: Condition
    speed: SpeedPreference = field(default_factory=SpeedPreference)
    verbosity: VerbosityPreference = field(default_factory=VerbosityPreference)
    sensing: tuple[tuple[str, str], ...] = ()  # atom pattern -> geometric test (sim world)
    scene: Path | None = None
    primitives: tuple[tuple[str, Mapping], ...] = ()  # primitive name -> learning spec (demos, model, states)
    dead_end_penalty: float = 1000.0
    max_steps: int = 60
    max_replans: int = 20
    plan_seconds: float = 10.0  # budget of one solve
    plan_states: int = 5_000_000
    description: str = ""
    # the person reactions outcomes may name (the scene's vocabulary, else robots' default one):
    # reaction name -> evidence class for adaptation (too_quick, too_slow, uninformed, complying) or None
    reactions: tuple[tuple[str, str | None], ...] = ()
    type_parents: tuple[tuple[str, str], ...] = ()  # (subtype, its parent type) for type hierarchies
    invariants: tuple[Condition, ...] = ()  # conditions every reachable state must satisfy
    axes: tuple[PreferenceAxis, ...] = ()  # further preference axes (beyond speed and verbosity)
    goal_reward: float = 0.0  # paid on reaching the goal
    horizon: int | None = None  # plan at most this many steps (finite horizon, exact); None: goal-directed
    # Ties between equally good choices always go to the first in file order: action, then speed level,
    # then verbosity level (tamp validate warns about actions that tie everywhere for a user).

    def axis_levels(self, axis: str) -> tuple[str, ...] | None:
        """The levels of a preference axis, or None when the domain has no such axis."""
        if axis == "speed":
            return self.speed.levels
        if axis == "verbosity":
            return self.verbosity.levels
        return next((a.levels for a in self.axes if a.name == axis), None)

    def action(self, name: str) -> Action:
        for act in self.actions:
            if act.name == name:
                return act
        raise KeyError(name)

    def objects_of(self, type_name: str) -> tuple[str, ...]:
        """The objects of ``type_name`` and of its subtypes, in declaration order."""
        parents = dict(self.type_parents)
        return tuple(o for o, t in self.objects if is_subtype(t, type_name, parents))

    @property
    def predicate_arity(self) -> dict[str, int]:
        return {name: len(args) for name, args in self.predicates}


def is_subtype(sub: str, sup: str, parents: Mapping[str, str]) -> bool:
    """Whether type ``sub`` is ``sup`` or one of its descendants under ``parents`` (child -> parent)."""
    seen = set()
    while sub not in seen:
        if sub == sup:
            return True
        seen.add(sub)
        if sub not in parents:
            return False
        sub = parents[sub]
    return False
