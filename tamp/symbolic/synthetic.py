"""Synthetic symbolic domains for tests and benchmarks, built directly as ``SymbolicDomain`` objects.

- :func:`random_domain`: small random domains covering or / not / eq preconditions, const,
  speed, relative, verbosity and rest probabilities, multi-outcome actions and dead ends.
- :func:`fetch_grid`: a scalable assistive fetch task. A robot on a ``size`` x ``size`` grid must
  bring the person's cup to the person's cell; ``n_objects - 1`` other objects can be picked
  and put anywhere, which multiplies the reachable states (about size^2 * (size^2 + 1)^n) while the
  optimal policy never touches them. Moves succeed with a speed-dependent probability; carrying
  the (fragile) cup too fast for the person may break it (a dead end).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .model import (Action, And, Atom, Condition, Eq, Lit, Not, Or, Outcome, PrimitiveBinding, Prob,
                    SpeedPreference, SymbolicDomain, UserModel, VerbosityPreference)

_SOURCE = Path("<synthetic>")
SPEEDS = ("slow", "medium", "quick")
VERBOSITIES = ("informative", "quiet")


def _lit(pred: str, *terms: str, positive: bool = True) -> Lit:
    return Lit(Atom(pred, tuple(terms)), positive)


# ----------------------------------------------------------------------------- random small domains


def _random_prob(rng: np.random.Generator, cap: float) -> Prob:
    """A probability at most ``cap`` for every speed / verbosity / relation."""
    mode = rng.choice(["const", "speed", "relative", "verbosity"])
    if mode == "const":
        return Prob("const", float(rng.uniform(0.05, cap)))
    keys = {"speed": SPEEDS, "relative": ("slower", "match", "quicker"), "verbosity": VERBOSITIES}[str(mode)]
    return Prob(str(mode), table=tuple((k, float(rng.uniform(0.0, cap))) for k in keys))


def _random_condition(rng: np.random.Generator, atoms: list[Atom], params: list[str], depth: int = 0) -> Condition:
    r = rng.random()
    if depth < 2 and r < 0.2:
        return Or(tuple(_random_condition(rng, atoms, params, depth + 1) for _ in range(2)))
    if depth < 2 and r < 0.3:
        return Not(_random_condition(rng, atoms, params, depth + 1))
    if len(params) >= 2 and r < 0.4:
        return Eq(params[0], params[1], bool(rng.random() < 0.5))
    return Lit(atoms[int(rng.integers(len(atoms)))], bool(rng.random() < 0.7))


def random_domain(rng: np.random.Generator, name: str = "random") -> tuple[SymbolicDomain, UserModel]:
    """A small random domain (a few hundred reachable states at most) and a random user."""
    n_obj = int(rng.integers(2, 4))
    objects = tuple((f"o{i}", "thing") for i in range(n_obj))
    # at most 9 fluent atoms (512 states): two objects with the binary r, or three without it
    preds = [("p", ("thing",)), ("q", ("thing",)), ("s", ())]
    if n_obj == 2:
        preds.append(("r", ("thing", "thing")))
    if rng.random() < 0.5:
        preds.append(("fixed", ("thing",)))  # static: never in an effect
    actions = []
    n_actions = int(rng.integers(2, 5))
    for a in range(n_actions):
        n_params = int(rng.integers(1, 3))
        params = [f"x{i}" for i in range(n_params)]
        lifted = [Atom("p", (params[0],)), Atom("q", (params[-1],)), Atom("s")]
        if n_obj == 2:
            lifted.append(Atom("r", (params[0], params[-1])))
        if any(name == "fixed" for name, _ in preds):
            lifted.append(Atom("fixed", (params[0],)))
        pre = And(tuple(_random_condition(rng, lifted, params) for _ in range(int(rng.integers(1, 3)))))
        fluent = [x for x in lifted if x.predicate != "fixed"]
        outcomes = []
        n_out = int(rng.integers(1, 4))
        cap = 1.0 / n_out
        for k in range(n_out):
            add = tuple(x for x in fluent if rng.random() < 0.3)
            delete = tuple(x for x in fluent if rng.random() < 0.2 and x not in add)
            if k == n_out - 1 and (n_out > 1 or rng.random() < 0.5):
                prob = Prob("rest") if n_out > 1 else Prob("const", 1.0)
            else:
                prob = _random_prob(rng, cap) if n_out > 1 else Prob("const", 1.0)
            outcomes.append(Outcome(f"out{k}", prob, add, delete, why=f"outcome {k} of a{a}"))
        motion = bool(rng.random() < 0.6)
        actions.append(Action(
            f"a{a}", tuple((p, "thing") for p in params), pre, tuple(outcomes),
            reward=-float(rng.integers(1, 6)),
            primitive=PrimitiveBinding(f"prim{a}") if motion else None,
            speech=None if motion else "Please help with {x0}.",
            inform=f"I will do a{a} on {{x0}}." if motion else None))
    all_ground = [Atom("p", (o,)) for o, _ in objects] + [Atom("q", (o,)) for o, _ in objects] + [Atom("s")]
    if n_obj == 2:
        all_ground += [Atom("r", (o1, o2)) for o1, _ in objects for o2, _ in objects]
    init = {x for x in all_ground if rng.random() < 0.25}
    if any(name == "fixed" for name, _ in preds):
        init |= {Atom("fixed", (o,)) for o, _ in objects if rng.random() < 0.6}
    goal_atoms = [all_ground[int(i)] for i in rng.choice(len(all_ground), size=int(rng.integers(1, 3)), replace=False)]
    goal: Condition = And(tuple(Lit(x) for x in goal_atoms))
    if rng.random() < 0.3:
        goal = Or((goal, Lit(all_ground[int(rng.integers(len(all_ground)))])))
    domain = SymbolicDomain(
        name=name, source=_SOURCE, types=("thing",), objects=objects, predicates=tuple(preds),
        actions=tuple(actions), init=frozenset(init), goal=goal,
        speed=SpeedPreference(SPEEDS, float(rng.integers(0, 4))),
        verbosity=VerbosityPreference(VERBOSITIES, float(rng.integers(0, 3))),
        dead_end_penalty=float(rng.choice([30.0, 100.0, 1000.0])))
    user = UserModel("random", str(rng.choice(SPEEDS)), str(rng.choice(VERBOSITIES)))
    return domain, user


# ----------------------------------------------------------------------------- scalable family


def fetch_grid(size: int, n_objects: int = 2, speed: str = "medium") -> tuple[SymbolicDomain, UserModel]:
    """The fetch-the-cup family (see the module docstring) and a user preferring ``speed``."""
    cells = [f"c{x}_{y}" for y in range(size) for x in range(size)]
    objs = ["cup"] + [f"thing{i}" for i in range(1, n_objects)]
    adj = set()
    for y in range(size):
        for x in range(size):
            for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1)):
                if 0 <= x + dx < size and 0 <= y + dy < size:
                    adj.add(Atom("adj", (f"c{x}_{y}", f"c{x + dx}_{y + dy}")))
    # a held object is in_hand(o, c) at the robot's cell c, so carrying it is a chain of cells in the
    # delete-free relaxation too (h_max then sees the carrying distance, not only the fetch distance)
    move = Action(
        "move", (("a", "cell"), ("b", "cell")),
        And((_lit("robot_at", "a"), _lit("adj", "a", "b"), _lit("hand_empty"))),
        (Outcome("moved", Prob("speed", table=(("slow", 0.95), ("medium", 0.9), ("quick", 0.8))),
                 add=(Atom("robot_at", ("b",)),), delete=(Atom("robot_at", ("a",)),)),
         Outcome("slipped", Prob("rest"), why="the wheels slipped")),
        reward=-1.0, primitive=PrimitiveBinding("move", (("target", "b"),)), inform="Moving to {b}.")
    pick = Action(
        "pick", (("o", "object"), ("c", "cell")),
        And((_lit("robot_at", "c"), _lit("at", "o", "c"), _lit("hand_empty"))),
        (Outcome("grasped", Prob("const", 0.9), add=(Atom("in_hand", ("o", "c")),),
                 delete=(Atom("at", ("o", "c")), Atom("hand_empty"))),
         Outcome("missed", Prob("rest"), why="the grasp missed")),
        reward=-2.0, primitive=PrimitiveBinding("pick", (("object", "o"),)), inform="Picking up the {o}.")
    place = Action(
        "place", (("o", "object"), ("c", "cell")),
        And((_lit("robot_at", "c"), _lit("in_hand", "o", "c"),
             Or((Not(_lit("fragile", "o")), _lit("person_at", "c"))))),  # the cup goes to the person only
        (Outcome("placed", Prob("const", 1.0), add=(Atom("at", ("o", "c")), Atom("hand_empty")),
                 delete=(Atom("in_hand", ("o", "c")),)),),
        reward=-1.0, primitive=PrimitiveBinding("place", (("target", "c"),)), inform="Putting down the {o}.")
    # carrying the fragile cup faster than the person likes makes them flinch: the cup may break
    carry = Action(
        "carry", (("o", "object"), ("a", "cell"), ("b", "cell")),
        And((_lit("robot_at", "a"), _lit("adj", "a", "b"), _lit("in_hand", "o", "a"), Not(Eq("a", "b")))),
        (Outcome("moved", Prob("speed", table=(("slow", 0.95), ("medium", 0.9), ("quick", 0.85))),
                 add=(Atom("robot_at", ("b",)), Atom("in_hand", ("o", "b"))),
                 delete=(Atom("robot_at", ("a",)), Atom("in_hand", ("o", "a")))),
         Outcome("broke", Prob("relative", table=(("slower", 0.0), ("match", 0.01), ("quicker", 0.05))),
                 add=(Atom("broken", ("o",)),), delete=(Atom("in_hand", ("o", "a")),),
                 why="the person flinched and the object fell"),
         Outcome("slipped", Prob("rest"), why="the wheels slipped")),
        reward=-1.0, primitive=PrimitiveBinding("move", (("target", "b"),)), inform="Bringing the {o} over.")
    last = cells[-1]
    init = {Atom("robot_at", (cells[0],)), Atom("hand_empty"), Atom("person_at", (last,)),
            Atom("fragile", ("cup",)), *adj}
    for i, o in enumerate(objs):
        init.add(Atom("at", (o, cells[(size * (size // 2) + i * (size // 2 + 1)) % len(cells)])))
    domain = SymbolicDomain(
        name=f"fetch_grid_{size}x{size}_{n_objects}", source=_SOURCE, types=("cell", "object"),
        objects=tuple((c, "cell") for c in cells) + tuple((o, "object") for o in objs),
        predicates=(("robot_at", ("cell",)), ("at", ("object", "cell")), ("in_hand", ("object", "cell")),
                    ("hand_empty", ()), ("adj", ("cell", "cell")), ("fragile", ("object",)),
                    ("person_at", ("cell",)), ("broken", ("object",))),
        actions=(move, pick, place, carry), init=frozenset(init),
        goal=And((_lit("at", "cup", last),)),
        speed=SpeedPreference(SPEEDS, 3.0), verbosity=VerbosityPreference(VERBOSITIES, 2.0),
        dead_end_penalty=1000.0)
    return domain, UserModel("fetch_user", speed, "quiet")
