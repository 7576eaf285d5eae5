"""Profile acquisition by repeated interactions with a simulated user (paper Sec. 6.3, Fig. 6).

One interaction: a scene of scattered objects; when the robot already has a profile it first
proposes its own goal and the user labels it (the corrective feedback of Sec. 1.1); then, as in the
paper's training, the user instructs the robot step by step in words (parsed by ``commands``) from
the scattered scene until it is tidy to them.
Every state reached is recorded as bad unless the user says "this is tidy". The teacher's noise
(``users.Noise``) flips the labels they give, nudges the robot's placements and garbles words.
Each instruction is scored as in the paper's Table 1: a success when the robot did what the person
meant, else a language failure (the words heard parse differently from the words meant, or not
at all) or a robot failure. After each interaction
the profile is refitted and, for the curve, used to self-select goals on held-out test scenes that
the user judges.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from .actions import apply
from .annealing import AnnealConfig, anneal
from .commands import History, parse, resolve
from .features import feature_map
from .model import HELD, ObjectSpec, Placement, Scene, TidyState
from .profile import Dataset, Profile, ProfileConfig, fit_profile
from .users import SimUser

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class AcquisitionConfig:
    train_objects: int = 4
    test_objects: tuple[int, int] = (4, 4)  # inclusive range of object counts (the paper: four objects)
    test_scenes: int = 15
    max_instructions: int = 40
    shapes: tuple[str, ...] = ("block", "basket")


@dataclass(frozen=True)
class Interaction:
    records: tuple[tuple[tuple[int, ...], int], ...]  # (placement, label)
    instructions: tuple[str, ...]
    robot_goal_accepted: bool | None
    scene: Scene = field(compare=False)
    outcomes: tuple[str, ...] = ()  # per instruction: success | robot failure | language failure
    tidy_at_end: bool = False  # the scene was tidy to the person when the interaction ended
    noise: tuple[tuple[str, ...], ...] = ()  # per instruction: the teacher's noise that struck it (NOISE_EVENTS)


# What struck one instruction, so Table 1's accounting can say which noise turned into failures: a
# slip of the tongue, words heard that parse differently from the words meant (or not at all), and
# a placement that came to rest on a neighbouring cell.
NOISE_EVENTS = ("slip", "parsed otherwise", "misplaced")


def select_goal(profile: Profile, scene: Scene, state: TidyState, rng: np.random.Generator,
                config: AnnealConfig = AnnealConfig()) -> tuple[Placement, int]:
    """The unrestricted planner's goal for ``scene`` (one chain starts at the current placement)."""
    free = scene.grid.free_cells()
    start = None if HELD in state.cells else np.array(state.cells)
    return anneal(profile, feature_map(scene), free, len(scene.objects), rng, config, start)


def random_scene(base: Scene, n_objects: int, rng: np.random.Generator, shapes: tuple[str, ...],
                 unique: bool) -> tuple[Scene, TidyState]:
    """A scene on ``base``'s grid with every class present and objects on random free cells."""
    classes = base.classes
    n = max(n_objects, len(classes))
    combos = [(c, s) for c in classes for s in shapes]
    chosen = [(c, shapes[int(rng.integers(len(shapes)))]) for c in classes]
    pool = [x for x in combos if x not in chosen] if unique else combos
    while len(chosen) < n and pool:
        k = int(rng.integers(len(pool)))
        chosen.append(pool.pop(k) if unique else pool[k])
    counts: dict[tuple[str, str], int] = {}
    objects = []
    for c, s in chosen:
        counts[(c, s)] = counts.get((c, s), 0) + 1
        objects.append(ObjectSpec(f"{c}_{s}" + (f"_{counts[(c, s)]}" if counts[(c, s)] > 1 else ""), c, s))
    scene = base.with_objects(tuple(objects))
    free = base.grid.free_cells()
    cells = free[rng.permutation(len(free))[: len(objects) + 1]]
    return scene, TidyState(tuple(int(c) for c in cells[:-1]), int(cells[-1]))


def interact(user: SimUser, scene: Scene, state: TidyState, profile: Profile | None, rng: np.random.Generator,
             anneal_config: AnnealConfig, max_instructions: int = 40) -> Interaction:
    records: list[tuple[tuple[int, ...], int]] = []
    accepted = None
    if profile is not None and profile.alpha.any():
        goal, _ = select_goal(profile, scene, state, rng, anneal_config)
        accepted = user.label(scene, goal.cells, rng)
        records.append((goal.cells, int(accepted)))
    records.append((state.cells, int(user.label(scene, state.cells, rng))))
    history, said, spoken, outcomes, noise = History(), [], [], [], []
    for _ in range(max_instructions):
        utt = user.instruction(scene, state, said, rng)
        if utt is None:
            break
        spoken.append(utt.text)
        heard = parse(utt.text, scene.classes)
        misheard = not heard.ok or heard.clauses != parse(utt.clean, scene.classes).clauses
        events = ["slip"] * (utt.text != utt.clean) + ["parsed otherwise"] * misheard
        res = resolve(heard, scene, state, history)
        history = res.history
        before = state
        for step in res.steps:
            nxt, why = apply(scene, state, step)
            if nxt is None:
                log.debug("command %r gave an inapplicable step %s: %s", utt.text, step.label(), why)
                break
            state = _misplace(scene, nxt, step, rng, user.noise.misplace)
            if state != nxt:
                events.append("misplaced")
        noise.append(tuple(events))
        if _did_as_meant(scene, before, state, utt):
            outcomes.append("success")
        elif misheard:
            outcomes.append("language failure")
        else:
            outcomes.append("robot failure")
        if not state.held:
            records.append((state.cells, 0))
    tidy = user.judge(scene, state.cells)
    if tidy != (rng.random() < user.noise.mislabel):  # "this is tidy", said (or held back) by mistake
        spoken.append("this is tidy")
        records[-1] = (state.cells, 1)
    return Interaction(tuple(records), tuple(spoken), accepted, scene, tuple(outcomes), tidy, tuple(noise))


def _misplace(scene: Scene, state: TidyState, step, rng: np.random.Generator, rate: float) -> TidyState:
    """After a place, at ``rate`` the object comes to rest on a free neighbouring cell instead."""
    if step.action != "place" or rate <= 0 or rng.random() >= rate:
        return state
    grid = scene.grid
    i = scene.index(step.args[0])
    x, y = grid.xy(state.cells[i])
    occupied = state.occupied()
    spots = [grid.cell(x + dx, y + dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)
             if (dx or dy) and 0 <= x + dx < grid.width and 0 <= y + dy < grid.height]
    spots = [c for c in spots if c not in occupied and c not in grid.obstacles]
    return state.with_object(i, int(rng.choice(spots))) if spots else state


def _did_as_meant(scene: Scene, before: TidyState, after: TidyState, utt) -> bool:
    """Whether the robot did what the person meant: took the object they meant, and put it where
    they meant (near the cell they meant, when they meant one)."""
    obj = utt.obj if utt.obj is not None else (before.held[-1] if before.held else None)
    if obj is None or after.cells[obj] == before.cells[obj] and obj not in before.held:
        return False
    if utt.near is None:  # "get the ..." (now in the hand) or "put it down" (anywhere)
        return after.cells[obj] == HELD if utt.obj is not None else after.cells[obj] != HELD
    if after.cells[obj] == HELD:
        return False
    return scene.grid.chebyshev(after.cells[obj], utt.near) <= (utt.within or 0)


def held_out_scenes(base: Scene, count: int, rng: np.random.Generator,
                config: AcquisitionConfig = AcquisitionConfig()) -> list[tuple[Scene, TidyState]]:
    lo, hi = config.test_objects
    return [random_scene(base, int(rng.integers(lo, hi + 1)), rng, config.shapes, unique=False)
            for _ in range(count)]


def success_rate(user: SimUser, profile: Profile, scenes: list[tuple[Scene, TidyState]],
                 rng: np.random.Generator, anneal_config: AnnealConfig) -> float:
    """Fraction of test scenes whose self-selected goal the user calls tidy."""
    ok = [user.judge(s, select_goal(profile, s, st, rng, anneal_config)[0].cells) for s, st in scenes]
    return float(np.mean(ok)) if ok else 0.0


def goal_report(user: SimUser, profile: Profile, scenes: list[tuple[Scene, TidyState]],
                rng: np.random.Generator, anneal_config: AnnealConfig) -> dict:
    """What drives success: V of the self-selected goals against V at the demonstrated tidy states,
    and how often a goal merely reproduces a demonstrated tidy state (identical features, which
    includes every class-wise permutation of a demonstrated placement)."""
    good = profile.points[profile.alpha > 0]
    v_demo = float(profile.value(good).max()) if len(good) else float("nan")
    ok, vs, dist = [], [], []
    for s, st in scenes:
        goal, _ = select_goal(profile, s, st, rng, anneal_config)
        ok.append(user.judge(s, goal.cells))
        vs.append(goal.value)
        if len(good):
            f = feature_map(s)(np.array([goal.cells]))
            dist.append(float(np.sqrt(((f - good) ** 2).sum(1)).min()))
    d = np.array(dist)
    return {"success": round(float(np.mean(ok)), 3), "median_v_selected": round(float(np.median(vs)), 4),
            "best_v_at_demonstrated_tidy": round(v_demo, 4),
            "copies_of_demonstrated_tidy": round(float(np.mean(d < 1e-9)), 3) if len(d) else 0.0,
            "median_feature_distance_to_nearest_tidy": round(float(np.median(d)), 4) if len(d) else None}


@dataclass
class Acquired:
    profile: Profile
    dataset: Dataset
    curve: list[float]
    instructions: list[int]
    interactions: int
    profiles: list[Profile] = field(default_factory=list)  # after each interaction
    outcomes: list[tuple[str, ...]] = field(default_factory=list)  # per interaction, per instruction
    noise: list[tuple[tuple[str, ...], ...]] = field(default_factory=list)  # per interaction, per instruction


def acquire(user: SimUser, base: Scene, rng: np.random.Generator, profile_config: ProfileConfig = ProfileConfig(),
            anneal_config: AnnealConfig = AnnealConfig(), config: AcquisitionConfig = AcquisitionConfig(),
            tests: list[tuple[Scene, TidyState]] | None = None, until_good: bool = True,
            max_interactions: int | None = None) -> Acquired:
    """Interact until the profile is good on ``tests`` (or for ``max_interactions`` without tests).

    Scoring the test scenes draws from its own stream, spawned from ``rng`` without advancing it, so
    measuring the curve never changes what is taught; every score restarts that stream (common random
    numbers), so two points of the curve differ by their profiles, not by the annealer's draws."""
    scoring = rng.spawn(1)[0].bit_generator.seed_seq
    names = feature_map(base).names
    data = Dataset.empty(len(names))
    profile = fit_profile(data, names, profile_config)
    curve: list[float] = []
    spoken: list[int] = []
    history: list[Profile] = []
    outcomes: list[tuple[str, ...]] = []
    noise: list[tuple[tuple[str, ...], ...]] = []
    limit = max_interactions or user.interactions
    k = 0
    for k in range(1, limit + 1):
        scene, state = random_scene(base, config.train_objects, rng, config.shapes, unique=True)
        inter = interact(user, scene, state, profile if k > 1 else None, rng, anneal_config, config.max_instructions)
        fmap = feature_map(scene)
        cells = np.array([r[0] for r in inter.records])
        data = data.extend(fmap(cells), np.array([r[1] for r in inter.records], float))
        profile = fit_profile(data, names, profile_config)
        history.append(profile)
        spoken.append(len(inter.instructions))
        outcomes.append(inter.outcomes)
        noise.append(inter.noise)
        if tests is not None:
            curve.append(success_rate(user, profile, tests, np.random.default_rng(scoring), anneal_config))
            log.info("%s: interaction %d, %d instructions, success %.2f", user.name, k, len(inter.instructions),
                     curve[-1])
            if until_good and curve[-1] >= user.target_fraction:
                break
    return Acquired(profile, data, curve, spoken, k, history, outcomes, noise)
