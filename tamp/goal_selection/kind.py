"""The ``goal-selection`` domain kind: a tidying domain whose goal is chosen by a learned profile."""

from __future__ import annotations

import json
import logging
import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from safeio import InputProblem, read_json

from tamp.sdk import (Budget, Domain, DomainInfo, DomainKind, Learnable, Limits, Personal, Planner, PlanResult, PlanStats, PlanStatus, Progress,
                      UserInfo, WorldConfig, WorldSpec)
from tamp.errors import Collector, InputError
from tamp.errors import did_you_mean
from tamp.yamlsource import YMap, load_file, inside_domain

from .acquisition import acquire, held_out_scenes, select_goal
from .features import feature_map
from .loader import DomainParts, parse_cell, parse_domain
from .commands import History, Resolution, parse, resolve
from .model import HELD, Scene, TidyState
from .plan import StepPolicy, assign, expand, relocations, rollout
from .profile import Dataset, Profile, fit_profile
from .restricted import RestrictedConfig, restricted_plan
from .person import SPEEDS, VERBOSITY, FeedbackAdapter, styled
from .users import Noise, Rule, SimUser
from .world import MoveEvent, SymbolicTidyWorld

log = logging.getLogger(__name__)


@dataclass
class _Active:
    """The goal test of the latest solve (the domain is otherwise immutable)."""

    profile: Profile | None = None
    tau: float = 1.0


def _symbolic_world(domain: "TidyingDomain", config: WorldConfig) -> SymbolicTidyWorld:
    return SymbolicTidyWorld(domain.scene, domain.init, tuple(config.events), config.snapshot_dir, config.user.name)


def _sim_world(domain: "TidyingDomain", config: WorldConfig):
    from .sim_world import SimTidyWorld

    return SimTidyWorld(domain.scene, domain.init, config.rng, tuple(config.events), config.snapshot_dir,
                        config.user.name, config.gui, robot=config.robot, scene_path=domain.parts.scene_path)


SYMBOLIC_WORLD = WorldSpec("symbolic", "placements change exactly as planned; scripted moves by the person",
                           _symbolic_world)
SIM_WORLD = WorldSpec("sim", "pybullet: pick-and-place on the table, placements read back from geometry",
                      _sim_world, motion=True)


@dataclass(frozen=True)
class TidyingDomain(Domain, Learnable, Personal):
    domain_name: str
    domain_source: Path
    parts: DomainParts
    _profiles: dict = field(default_factory=dict, compare=False, repr=False)
    _active: _Active = field(default_factory=_Active, compare=False, repr=False)

    @property
    def info(self) -> DomainInfo:
        s = self.scene
        return DomainInfo(
            name=self.domain_name, kind="goal-selection", source=self.domain_source,
            summary=(f"{s.grid.width} x {s.grid.height} grid, {len(s.objects)} objects, "
                     f"planner {self.parts.planner.method}"),
            actions=("move", "pick", "place"), preferences={"speed": SPEEDS, "verbosity": VERBOSITY},
            limits=Limits(max_steps=60, max_replans=10))

    @property
    def scene(self) -> Scene:
        return self.parts.scene

    @property
    def init(self) -> TidyState:
        return self.parts.init

    # ------------------------------------------------------------------ users and profiles
    def load_user(self, path: Path) -> SimUser:
        user = load_user(Path(path), self.scene)
        if user.dataset is not None:  # read it now, so a broken dataset is reported by validate, not mid-run
            load_dataset(user.dataset, feature_map(self.scene).names)
        return user

    def user_info(self, user: SimUser) -> UserInfo:
        return UserInfo(user.name, {"speed": user.speed, "verbosity": user.verbosity})

    def adapter(self, user: SimUser) -> FeedbackAdapter:
        """Corrections and labels the person gives during a run refit their profile."""
        return FeedbackAdapter(self.scene, user, self.profile_for, self.parts.profile)

    def remember(self, user: SimUser, policy: Any) -> dict:
        """The fitted profile of this person (what tidy means to them), so a later visit need not teach it again."""
        prof = self.profile_for(user)
        return {"names": list(prof.names), "points": prof.points.tolist(), "alpha": prof.alpha.tolist(),
                "beta": prof.beta.tolist(), "bandwidth": prof.bandwidth.tolist(), "alpha0": prof.alpha0,
                "beta0": prof.beta0, "selected_below": prof.selected_below}

    def recall(self, user: SimUser, profile) -> SimUser:
        names = feature_map(self.scene).names
        if list(profile.get("names", [])) != list(names):
            raise ValueError("its profile was learned over other state features than this domain's")
        try:
            points = np.asarray(profile["points"], float).reshape(-1, len(names))
            alpha, beta = np.asarray(profile["alpha"], float), np.asarray(profile["beta"], float)
            bandwidth = np.asarray(profile["bandwidth"], float)
            prof = Profile(points, alpha, beta, bandwidth, float(profile["alpha0"]), float(profile["beta0"]),
                           tuple(names), selected_below=float(profile["selected_below"]))
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"its profile arrays are incomplete or malformed ({exc})") from None
        arrays = (prof.points, prof.alpha, prof.beta, prof.bandwidth)
        if len(alpha) != len(points) or len(beta) != len(points) or len(bandwidth) != len(names) \
                or not all(np.all(np.isfinite(a)) for a in arrays) or np.any(bandwidth <= 0):
            raise ValueError("its profile arrays do not fit together or are not finite")
        return replace(user, learned=prof)

    def initial_state(self, user: SimUser) -> TidyState:
        return self.init

    def stale_artifacts(self, world: str) -> list[str]:  # every world plans with the learned profiles
        from .datasets import stale

        return stale(self)

    def learn(self, progress: Progress, force: bool = False, plot: bool = False) -> list[str]:
        """(Re)write the labelled dataset of every user under users/ by simulated interactions."""
        from .datasets import write_dataset

        lines = []
        for path in sorted((self.source.parent / "users").glob("*.yaml")):
            user = load_user(path, self.scene, require_dataset=False)
            if user.dataset is None:
                lines.append(f"{user.name}: no dataset: path, learns by interaction when planning")
                continue
            if user.dataset.is_file() and not force:
                lines.append(f"{user.name}: {user.dataset.name} exists (use --force to relearn)")
                continue
            progress.say(f"{user.name}: {user.interactions} simulated interactions ...")
            out = write_dataset(self, user, user.dataset)
            self._profiles.pop(user.name, None)
            prof = self.profile_for(load_user(path, self.scene))
            lines.append(f"{user.name}: wrote {out.name}; selected features {', '.join(prof.selected()[:6])}")
        return lines

    def default_user(self) -> SimUser:
        path = self.source.parent / "users" / "top_right.yaml"
        if path.is_file():
            return self.load_user(path)
        return SimUser("top_right", "all objects in the top-right corner", (Rule("all", near="top_right"),))

    def profile_for(self, user: SimUser) -> Profile:
        """The user's learned profile: from an earlier visit, their labelled dataset, else by simulated interactions."""
        if user.learned is not None:
            return user.learned
        if user.name in self._profiles:
            return self._profiles[user.name]
        names = feature_map(self.scene).names
        if user.dataset is not None:
            data = load_dataset(user.dataset, names)
            profile = fit_profile(data, names, self.parts.profile)
        else:
            # Teach by simulated interactions until the user accepts the robot's own goals on
            # held-out scenes (the paper's criterion for a good profile), at most user.interactions.
            base = self.scene.with_objects(())
            rng = np.random.default_rng([self.parts.learning.seed, user.seed])
            tests = held_out_scenes(base, self.parts.learning.test_scenes, np.random.default_rng(user.seed + 1000))
            acq = acquire(user, base, rng, self.parts.profile, self.parts.planner.annealing, tests=tests,
                          until_good=True, max_interactions=user.interactions)
            log.info("learned %s's profile in %d interactions (success %s)", user.name, acq.interactions, acq.curve)
            profile = acq.profile
        log.info("profile of %s: features selected %s", user.name, profile.selected()[:8])
        self._profiles[user.name] = profile
        return profile

    # ------------------------------------------------------------------ planning
    def planner(self, user: SimUser) -> "TidyPlanner":
        profile = self.profile_for(user)
        self._active.profile = profile
        self._active.tau = self.parts.planner.threshold
        return TidyPlanner(self, profile, user)

    def command(self, text: str, state: TidyState, history: History = History(),
                user: SimUser | None = None) -> Resolution:
        """Steps for a spoken command; missing slots come from the history, the planner's next
        relocation (with ``user``'s profile), or the nearest object. Never raises on bad text."""
        suggest = None
        if user is not None:
            profile = self.profile_for(user)

            def suggest(s: TidyState) -> tuple[int, int] | None:
                if s.held:
                    return None
                rng = np.random.default_rng([self.parts.planner.seed] + list(s.cells))
                goal, _ = select_goal(profile, self.scene, s, rng, self.parts.planner.annealing)
                moves = relocations(self.scene, s.cells, assign(self.scene, s.cells, goal.cells))
                return moves[0] if moves else None
        return resolve(parse(text, self.scene.classes), self.scene, state, history, suggest)

    def value(self, state: TidyState, profile: Profile | None = None) -> float:
        profile = profile or self._active.profile
        if profile is None:
            return 0.0
        return float(profile.value(feature_map(self.scene)(np.array([state.cells])))[0])

    def is_goal(self, state: TidyState) -> bool:
        if self._active.profile is None or state.held or HELD in state.cells:
            return False
        return self.value(state) >= self._active.tau

    def describe_state(self, state: TidyState) -> dict:
        g = self.scene.grid
        return {"objects": {o.name: ("held" if c == HELD else g.name(c)) for o, c in zip(self.scene.objects, state.cells)},
                "robot": g.name(state.robot), "held": [self.scene.objects[i].name for i in state.held]}

    # ------------------------------------------------------------------ worlds and events
    def worlds(self) -> tuple[WorldSpec, ...]:
        return (SIM_WORLD, SYMBOLIC_WORLD)  # sim first: the default world of a domain with a scene (DESIGN)

    def load_events(self, node: Any, source: Path) -> tuple[MoveEvent, ...]:
        c = Collector(source)
        events: list[MoveEvent] = []
        if node is None:
            return ()
        if not isinstance(node, list):
            c.error(getattr(node, "pos", None), "events must be a list", "write events: [{after: 3, move: {obj: [x, y]}}]")
            c.raise_if_errors()
        names = [o.name for o in self.scene.objects]
        for k, ev in enumerate(node):
            pos = node.where(k) if hasattr(node, "where") else None
            if not isinstance(ev, YMap):
                c.error(pos, "an event must be a mapping with after: and move: (or say:)",
                        "write {after: 3, move: {obj: [x, y]}} or {after: 3, say: this is not tidy}")
                continue
            c.unknown_keys(ev, ("during", "at", "move", "say") if "during" in ev else ("after", "move", "say"),
                           "an event")
            after = ev.get("after")
            steps = action = during = None
            at = ev.get("at", 0.5)
            if "during" in ev:
                during = ev.get("during")
                if str(during).split("(")[0] not in ("move", "pick", "place"):
                    c.error(ev.where("during"), f"during: must be an action (move, pick, place), got {during!r}",
                            "write during: pick, or a step label such as during: pick(pink_block)")
                if isinstance(at, bool) or not isinstance(at, (int, float)) or not 0.0 <= at <= 1.0:
                    c.error(ev.where("at") if "at" in ev else ev.where(), "at: must be a fraction of the step, 0 to 1",
                            "write at: 0.3")
            elif isinstance(after, int) and not isinstance(after, bool) and after >= 1:
                steps = after
            elif isinstance(after, str) and after:
                action = str(after)
            else:
                c.error(ev.where("after"), "after: must be a step count >= 1 or an action (move, pick, place)",
                        "write after: 3 or after: place")
            mv = ev.get("move")
            moves = []
            say = ev.get("say")
            if say is not None and (not isinstance(say, str) or not say.strip()):
                c.error(ev.where("say"), "say: must be what the person says", 'write say: "this is not tidy"')
            speaks_only = say is not None and mv is None
            if not speaks_only and (not isinstance(mv, YMap) or not mv):
                c.error(ev.where("move") if "move" in ev else ev.where(), "move: must map objects to cells",
                        "write move: {pink_block: [4, 2]}")
            elif not speaks_only:
                for oname, cell in mv.items():
                    if oname not in names:
                        c.error(mv.where_key(oname), f"unknown object '{oname}'{did_you_mean(oname, names)}",
                                f"use one of: {', '.join(names)}")
                        continue
                    idx = parse_cell(c, self.scene.grid, cell, mv.where(oname), f"target of '{oname}'")
                    if idx is not None:
                        moves.append((names.index(oname), idx))
            events.append(MoveEvent(tuple(moves), steps, action, None if during is None else str(during),
                                    float(at) if isinstance(at, (int, float)) else 0.5,
                                    str(say) if isinstance(say, str) else None))
        c.raise_if_errors()
        return tuple(events)


class TidyPlanner(Planner):
    """Selects the goal with the profile, then plans pick-and-place steps toward it."""

    def __init__(self, domain: TidyingDomain, profile: Profile, user: SimUser):
        self.domain = domain
        self.profile = profile
        self.user = user

    def solve(self, state: TidyState, budget: Budget | None = None) -> PlanResult:
        policy = self.policy(state, budget)
        return PlanResult(PlanStatus.SOLVED, policy.stats, policy)

    def policy(self, state: TidyState, budget: Budget | None = None) -> StepPolicy:
        budget = budget or Budget()
        cfg = self.domain.parts.planner
        scene = self.domain.scene
        t0 = time.perf_counter()
        if cfg.method == "restricted" and not state.held:
            return self._restricted(state, budget, t0)
        rng = np.random.default_rng([cfg.seed] + [c + 1 for c in state.cells] + [state.robot])
        goal, evaluated = select_goal(self.profile, scene, state, rng, cfg.annealing)
        # The goal: a placement the profile rates (almost) as well as the best one found. A looser
        # test (any V above a fixed threshold) would stop with objects still out of place.
        tau = (1.0 - cfg.slack) * goal.value
        if goal.value < cfg.threshold:
            log.warning("the best placement found has V = %.2f < threshold %.2f: the profile knows little "
                        "about this user yet", goal.value, cfg.threshold)
        self.domain._active.profile, self.domain._active.tau = self.profile, tau
        if not state.held and self.domain.value(state, self.profile) >= tau:
            steps: list = []
            value = self.domain.value(state, self.profile)
        else:
            target = assign(scene, state.cells, goal.cells)
            steps = expand(scene, state, relocations(scene, state.cells, target))
            value = goal.value
        return self._policy(state, steps, value, tau, evaluated, "unrestricted annealing", t0)

    def _restricted(self, state: TidyState, budget: Budget, t0: float) -> StepPolicy:
        """The restricted planner alone: its goal test comes from the profile and its own search."""
        cfg = self.domain.parts.planner
        scene = self.domain.scene
        rconf = RestrictedConfig(slack=cfg.slack, max_states=min(cfg.max_states, budget.max_states))
        plan = restricted_plan(self.profile, scene, feature_map(scene), state.cells, rconf)
        self.domain._active.profile, self.domain._active.tau = self.profile, plan.tau
        steps = expand(scene, state, list(plan.search.path))
        method = "restricted A*" if plan.shortest else "restricted beam search (A* budget)"
        return self._policy(state, steps, plan.search.value, plan.tau, plan.search.generated, method, t0)

    def _policy(self, state: TidyState, steps: list, value: float, tau: float, evaluated: int, method: str,
                t0: float) -> StepPolicy:
        scene = self.domain.scene
        fmap = feature_map(scene)
        steps = styled(scene, steps, self.user.speed, self.user.verbosity)
        states = rollout(scene, state, steps)
        stats = PlanStats(seconds=time.perf_counter() - t0, states_expanded=int(evaluated), value=float(value),
                          goal_probability=float(value), expected_steps=float(len(steps)), method=method)
        placed = [s for s in states if not s.held]
        vals = dict(zip(placed, self.profile.value(fmap(np.array([s.cells for s in placed]))).tolist()))
        return StepPolicy(scene, states, tuple(steps), stats, tuple(states[-1].cells),
                          {"threshold": tau, "selected_features": self.profile.selected()[:8]},
                          _carry(vals.get(s) for s in states))


def _carry(values: Any) -> tuple[float, ...]:
    """Values along a plan; a state with an object in the hand keeps the last placed state's V."""
    out: list[float] = []
    for v in values:
        out.append(float(v) if v is not None else (out[-1] if out else 0.0))
    return tuple(out)


def load_dataset(path: Path, names: tuple[str, ...]) -> Dataset:
    """The labelled states of ``path`` (JSON: feature_names, features rows, labels 0/1), every part checked."""
    try:
        raw = read_json(path, "labelled dataset")
    except InputProblem as exc:
        fix = "check the dataset: path" if "not found" in exc.message else exc.fix
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, fix) from None
    regen = "regenerate it (tamp learn --force on the domain)"
    if not isinstance(raw, dict):
        raise InputError.at(path, 1, 1, f"the dataset must be a JSON object, not a {type(raw).__name__}", regen)
    if list(raw.get("feature_names", [])) != list(names):
        raise InputError.at(path, None, None, "the dataset's features do not match this domain's classes/landmarks", regen)
    features, labels = raw.get("features"), raw.get("labels")
    if not isinstance(features, list) or not isinstance(labels, list):
        missing = "features" if not isinstance(features, list) else "labels"
        raise InputError.at(path, None, None, f"the dataset has no list '{missing}'", regen)
    for i, row in enumerate(features):
        if not isinstance(row, list) or len(row) != len(names) or \
                not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in row):
            raise InputError.at(path, None, None, f"features row {i} is not {len(names)} finite numbers", regen)
    if len(labels) != len(features) or any(v not in (0, 1) or isinstance(v, bool) for v in labels):
        raise InputError.at(path, None, None, f"labels must be {len(features)} values 0 or 1 (one per features row)", regen)
    return Dataset(np.array(features, float).reshape(-1, len(names)), np.array(labels, float))


def save_dataset(path: Path, data: Dataset, names: tuple[str, ...], meta: dict) -> None:
    from tamp.artifacts import write_text_atomic  # a reader never sees half a dataset

    write_text_atomic(Path(path), json.dumps({**meta, "feature_names": list(names),
                                              "features": np.round(data.features, 6).tolist(),
                                              "labels": data.labels.astype(int).tolist()}) + "\n")


USER_KEYS = ("user", "description", "hidden_profile", "interactions", "target_fraction", "seed", "dataset", "noise",
             "speed", "verbosity")
RULE_KEYS = ("objects", "near", "clustered", "within", "beside")
NOISE_KEYS = ("mislabel", "misplace", "inconsistent", "slips")


def load_user(path: Path, scene: Scene, require_dataset: bool = True) -> SimUser:
    node = load_file(path, "user file", finite=True)
    c = Collector(path)
    if not isinstance(node, YMap):
        raise InputError.at(path, 1, 1, "a user file must be a mapping", "start with 'user: <name>'")
    c.unknown_keys(node, USER_KEYS, "the user file")
    rules = []
    hp = node.get("hidden_profile")
    lms = [n for n, _ in scene.grid.landmarks]
    if not isinstance(hp, list) or not hp:
        c.error(node.where("hidden_profile"), "hidden_profile must be a non-empty list of rules",
                "write hidden_profile: [{objects: all, near: top_right, within: 2}]")
        hp = []
    for k, r in enumerate(hp):
        if not isinstance(r, YMap):
            c.error(hp.where(k), "a rule must be a mapping", "write {objects: all, near: top_right}")
            continue
        c.unknown_keys(r, RULE_KEYS, "a hidden_profile rule")
        objs = r.get("objects", "all")
        if objs not in ("all", "others") + scene.classes:
            c.error(r.where("objects"), f"rule objects {objs!r} is not all, others or a class"
                    f"{did_you_mean(objs, ('all', 'others') + scene.classes)}", f"use all, others or one of {scene.classes}")
        near = r.get("near")
        if near is not None and near not in lms:
            c.error(r.where("near"), f"unknown landmark {near!r}{did_you_mean(near, lms)}", f"use one of: {', '.join(lms)}")
        clustered = bool(r.get("clustered", False))
        beside = r.get("beside")
        if beside is not None and beside not in scene.classes:
            c.error(r.where("beside"), f"beside: {beside!r} is not a class{did_you_mean(beside, scene.classes)}",
                    f"use one of: {', '.join(scene.classes)}")
        if near is None and not clustered and beside is None:
            c.error(r.where(), "a rule needs near: <landmark>, clustered: true or beside: <class>",
                    "add near: top_right")
        within = r.get("within", 2)
        if isinstance(within, bool) or not isinstance(within, int) or within < 0:
            c.error(r.where("within"), "within must be an integer >= 0 (cells)", "write within: 2")
            within = 2
        rules.append(Rule(str(objs), None if near is None else str(near), clustered, within,
                          None if beside is None else str(beside)))
    dataset = None
    if node.get("dataset") is not None:
        dataset = inside_domain(node["dataset"], path, node.where("dataset"), "dataset")
        if require_dataset and not dataset.is_file():
            c.error(node.where("dataset"), f"dataset '{node['dataset']}' not found",
                    "give a path relative to the user file, or remove dataset: to learn by interaction")

    def num(key: str, default: Any, kind: type, lo: float, hi: float) -> Any:
        v = node.get(key, default)
        if isinstance(v, bool) or not isinstance(v, kind) or not lo <= v <= hi:
            c.error(node.where(key), f"{key} must be {'a whole number' if kind is int else 'a number'} "
                    f"from {lo} to {hi}, not {v!r}", f"write {key}: {default}")
            return default
        return v

    user = SimUser(str(node.get("user", path.stem)), str(node.get("description", "")), tuple(rules),
                   int(num("interactions", 13, int, 1, 10_000)), float(num("target_fraction", 0.9, (int, float), 0, 1)),
                   int(num("seed", 0, int, 0, 2**32 - 1)), dataset, path, _noise(c, node),
                   _level(c, node, "speed", SPEEDS, "medium"), _level(c, node, "verbosity", VERBOSITY, "quiet"))
    c.raise_if_errors()
    return user


def _level(c: Collector, node: YMap, key: str, levels: tuple[str, ...], default: str) -> str:
    v = node.get(key, default)
    if v not in levels:
        c.error(node.where(key), f"{key} {v!r} is not one of {', '.join(levels)}{did_you_mean(str(v), levels)}",
                f"write {key}: {default}")
        return default
    return str(v)


def _noise(c: Collector, node: YMap) -> Noise:
    """The teacher's stated noise rates (each a probability; absent: an exact teacher)."""
    raw = node.get("noise")
    if raw is None:
        return Noise()
    if not isinstance(raw, YMap):
        c.error(node.where("noise"), "noise must be a mapping of rates",
                "write noise: {mislabel: 0.1, misplace: 0.1, inconsistent: 0.1, slips: 0.05}")
        return Noise()
    c.unknown_keys(raw, NOISE_KEYS, "noise")
    rates = {}
    for key in NOISE_KEYS:
        v = raw.get(key, 0.0)
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0.0 <= v <= 1.0:
            c.error(raw.where(key), f"noise {key} must be a probability between 0 and 1", f"write {key}: 0.1")
            v = 0.0
        rates[key] = float(v)
    return Noise(**rates)


class GoalSelectionKind(DomainKind):
    name = "goal-selection"
    worlds = (SIM_WORLD, SYMBOLIC_WORLD)

    def load(self, node: YMap, source: Path) -> TidyingDomain:
        parts = parse_domain(node, Path(source))
        return TidyingDomain(parts.name, Path(source), parts)
