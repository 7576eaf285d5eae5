"""Profile acquisition by repeated interactions with a simulated user (paper Sec. 6.3, Fig. 6).

One interaction: a scene of scattered objects; when the robot already has a profile it first
proposes its own goal and the user labels it (the corrective feedback of Sec. 1.1); then, as in the
paper's training, the user instructs the robot step by step in words (parsed by ``commands``) from
the scattered scene until it is tidy to them.
Every state reached is recorded as bad unless the user says "this is tidy". After each interaction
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
        accepted = user.judge(scene, goal.cells)
        records.append((goal.cells, int(accepted)))
    records.append((state.cells, int(user.judge(scene, state.cells))))
    history, said, spoken = History(), [], []
    for _ in range(max_instructions):
        text = user.instruction(scene, state, said, rng)
        if text is None:
            break
        spoken.append(text)
        res = resolve(parse(text, scene.classes), scene, state, history)
        history = res.history
        for step in res.steps:
            nxt, why = apply(scene, state, step)
            if nxt is None:
                log.debug("command %r gave an inapplicable step %s: %s", text, step.label(), why)
                break
            state = nxt
        if not state.held:
            records.append((state.cells, 0))
    if user.judge(scene, state.cells):
        spoken.append("this is tidy")
        records[-1] = (state.cells, 1)
    return Interaction(tuple(records), tuple(spoken), accepted, scene)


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


def acquire(user: SimUser, base: Scene, rng: np.random.Generator, profile_config: ProfileConfig = ProfileConfig(),
            anneal_config: AnnealConfig = AnnealConfig(), config: AcquisitionConfig = AcquisitionConfig(),
            tests: list[tuple[Scene, TidyState]] | None = None, until_good: bool = True,
            max_interactions: int | None = None) -> Acquired:
    """Interact until the profile is good on ``tests`` (or for ``max_interactions`` without tests)."""
    names = feature_map(base).names
    data = Dataset.empty(len(names))
    profile = fit_profile(data, names, profile_config)
    curve: list[float] = []
    spoken: list[int] = []
    history: list[Profile] = []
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
        if tests is not None:
            curve.append(success_rate(user, profile, tests, rng, anneal_config))
            log.info("%s: interaction %d, %d instructions, success %.2f", user.name, k, len(inter.instructions),
                     curve[-1])
            if until_good and curve[-1] >= user.target_fraction:
                break
    return Acquired(profile, data, curve, spoken, k, history)
