"""The loaded backpack-style request-MDP domain, its state, policy (with stage-3 refinement) and planner."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from ..sdk import (Budget, DataChecked, Domain, DomainInfo, Expected, Learnable, Limits, OutcomeRow, Personal, Planner, PlanResult, PlanStats,
                   PlanStatus, Policy, PolicyRow, Progress, Rewarded, Step, StepResult, StepStatus, Tabulated, UserInfo, WorldConfig, WorldSpec)
from ..errors import Collector, InputError
from ..errors import did_you_mean
from ..yamlsource import YList, YMap
from .person import Person
from .spec import Spec

STATS_ROLLOUTS = 50  # model rollouts behind a solve's goal probability and expected steps
BODY_FIELDS = ("x", "y", "elevation", "swing", "flexion")


@dataclass(frozen=True)
class PoseState:
    """The person's right shoulder, elbow and hand (9 floats) and how the strap motion went."""

    pose: tuple[float, ...]
    executed: bool = False
    succeeded: bool = False
    steps: int = 0


@dataclass(frozen=True)
class Event:
    """A scripted change of the person's posture after an action (``after: start`` sets the start)."""

    after: str
    set: tuple[tuple[str, float], ...]


@dataclass
class RequestPolicy(Policy, Tabulated):
    """Greedy in Q; with a ``learner`` it keeps learning from what the person did (stage 3)."""

    spec: Spec
    q: Any  # QFunction (theta is copied: refinement never touches the cache)
    classifier: Any
    stats: PlanStats
    learner: Any = None  # adaptation.OnlineLearner when refining online, else None
    start: PoseState | None = None
    displacements: Any = None  # the stage-1 response model: the decision's one-step backup, the table's rollout
    costs: Any = None  # qlearn.CostModel of this person (their declared costs)
    _last: tuple[np.ndarray, int] | None = field(default=None, repr=False)

    def _learn(self, state: PoseState) -> None:
        """Stage 3 on the step just observed: eq. (2) on it, the person's displacement into the response
        model, and Dyna planning updates (the same learner the benchmark's adaptation uses)."""
        if self.learner is None or self._last is None:
            return
        x, a = self._last
        self._last = None
        c = self.learner.costs
        if state.executed:
            self.learner.step(x, a, c.success if state.succeeded else c.failed, None)
        else:
            self.learner.step(x, a, c.requests[a], np.array(state.pose))

    def observe(self, step: Step, result: StepResult, state: PoseState) -> None:
        if result.status is not StepStatus.SUCCEEDED:  # a stopped or failed step taught nothing about the person
            self._last = None
            return
        self._learn(state)

    def decide(self, state: PoseState) -> Step | None:
        self._learn(state)  # a no-op when observe() already learned from this state
        if state.executed or state.steps >= self.spec.learning.max_steps:
            return None
        x = np.array(state.pose)
        a = int(np.argmin(self._values(x)))
        self._last = (x, a)
        if a == len(self.spec.requests):
            return Step(action=self.spec.execute.name, utterance=self.spec.execute.speech, motion=True)
        r = self.spec.requests[a]
        return Step(action=r.name, utterance=r.speech)

    def _values(self, x: np.ndarray) -> np.ndarray:
        """Q at ``x`` after one backup through the response model (this person's, once adapted)."""
        from .qlearn import Lookahead

        model = self.learner.model if self.learner is not None else self.displacements
        return Lookahead(model, self.costs).values(self.q, x)[0]

    def covers(self, state: Any) -> bool:
        return isinstance(state, PoseState)

    def expected(self, state: Any, step: Step) -> list[Expected]:
        return []  # continuous responses: no discrete outcome model to compare with

    def table(self) -> list[PolicyRow]:
        """The most likely course from the solve state: greedy steps, each request moving the person
        by its mean recorded displacement."""
        if self.start is None:
            return []
        rows = []
        x = np.array(self.start.pose)
        ex = len(self.spec.requests)
        for _ in range(self.spec.learning.max_steps):
            values = self._values(x)
            a = int(np.argmin(values))
            p = float(self.classifier.probability(x[None])[0])
            name = self.spec.actions[a]
            speech = self.spec.execute.speech if a == ex else self.spec.requests[a].speech
            state = self._atoms(x) + (f"p_success={p:.2f}",)
            step = Step(action=name, utterance=speech, motion=a == ex)
            if a == ex:
                ok = bool(self.classifier.predict(x[None])[0])
                out = OutcomeRow("strap on" if ok else "strap fails", p, "the classifier's calibrated probability of success")
                rows.append(PolicyRow(state, step, float(values[a]), p, outcomes=(out,)))
                break
            x = x + self.displacements.samples[a].mean(axis=0)
            out = OutcomeRow("mean response", 1.0,
                             f"the person moves by the mean of {len(self.displacements.samples[a])} recorded responses",
                             self._atoms(x))
            rows.append(PolicyRow(state, step, float(values[a]), p, outcomes=(out,)))
        return rows

    def _atoms(self, x: np.ndarray) -> tuple[str, ...]:
        return tuple(f"{j}=({', '.join(f'{v:.2f}' for v in x[3 * i:3 * i + 3])})" for i, j in enumerate(self.spec.joints))

    def q_values(self, state: PoseState) -> dict[str, float]:
        return dict(zip(self.spec.actions, (float(v) for v in self._values(np.array(state.pose)))))


class RequestPlanner(Planner):
    def __init__(self, domain: "RequestMdpDomain", user: Any):
        self.domain, self.user = domain, user

    def solve(self, state: PoseState, budget: Budget | None = None) -> PlanResult:
        """The learned policy from ``state`` (always SOLVED: it acts everywhere; ``stats`` estimate its worth)."""
        policy = self.policy(state)
        return PlanResult(PlanStatus.SOLVED, policy.stats, policy)

    def policy(self, state: PoseState) -> RequestPolicy:
        from .learn import load_or_train
        from .qlearn import CostModel, Lookahead, QFunction, Simulator, evaluate_model

        t0 = time.perf_counter()
        spec = self.domain.spec
        costs = dict(self.user.costs)
        q, s1 = load_or_train(spec, costs=costs)
        theta = q.theta.copy() if self.user.refined_theta is None else np.array(self.user.refined_theta)
        q = QFunction(q.features, theta, q.execute)
        x = np.array(state.pose)
        cost_model = CostModel.of(spec, costs)
        value = float(Lookahead(s1.displacements, cost_model).values(q, x)[0].min())
        # goal probability and expected steps: greedy rollouts from this pose in the learned model (each
        # decision's backup reads the classifier at ~500 poses: 200 rollouts cost ~5 CPU-s, most of an episode)
        sim = Simulator(s1.displacements, s1.classifier, x[None])
        ev = evaluate_model(q, sim, cost_model, STATS_ROLLOUTS, spec.learning.max_steps, np.random.default_rng(0),
                            Lookahead(s1.displacements, cost_model))
        stats = PlanStats(time.perf_counter() - t0, STATS_ROLLOUTS, value, float(ev.success.mean()), float(ev.actions.mean()),
                          "dyna-q, random Fourier features")
        learner = None
        if spec.learning.online_step_size > 0:
            from .adaptation import OnlineLearner

            own = {k: np.array(v) for k, v in self.user.own_responses}
            learner = OnlineLearner(spec, q, s1, np.random.default_rng(spec.learning.seed + 3), costs, own)
        return RequestPolicy(spec, q, s1.classifier, stats, learner, start=state, displacements=s1.displacements,
                             costs=cost_model)


SYMBOLIC_WORLD = WorldSpec("symbolic", "the person responds as recorded; EXECUTE judged by the success classifier",
                           "tamp.request_mdp.worlds:SymbolicWorld")
SIM_WORLD = WorldSpec("sim", "pybullet: the strap motion runs on the robot beside the posed person",
                      "tamp.request_mdp.worlds:SimWorld", motion=True)


@dataclass(frozen=True)
class RequestMdpDomain(Domain, Learnable, Personal, DataChecked, Rewarded):
    spec: Spec

    @property
    def info(self) -> DomainInfo:
        spec = self.spec
        return DomainInfo(
            name=spec.name, kind="request-mdp", source=spec.source,
            summary=(f"{len(spec.requests)} requests + {spec.execute.name}, p = {spec.features.p} random Fourier "
                     f"features, {spec.learning.iterations} iterations, at most {spec.learning.max_steps} actions"),
            actions=tuple(spec.actions), outcomes=(), limits=Limits(max_steps=60, max_replans=20))

    def planner(self, user: Any) -> RequestPlanner:
        return RequestPlanner(self, user)

    def initial_state(self, user: Any) -> PoseState:
        from .worlds import SymbolicWorld

        return SymbolicWorld(self, WorldConfig("symbolic", user, np.random.default_rng(0))).observe().state

    def user_info(self, user: Person) -> UserInfo:
        return UserInfo(user.name)

    def episode_reward(self, user: Person, lines, reached_goal: bool) -> float:
        """Minus the costs (units of C, the person's own costs first) of the requests made and of the
        strap motion's outcome when it ran (C_success or C_failed)."""
        spec = self.spec
        costs = {**spec.request_costs, **dict(user.costs)}
        actions = [line.step.action for line in lines]
        executed = spec.execute.name in actions
        outcome = (-spec.cost.success if reached_goal else -spec.cost.failed) if executed else 0.0
        return outcome - sum(costs[a] for a in actions if a in costs)

    def check_data(self) -> None:
        """The recordings and strap demonstrations that are there (datagen writes missing ones)."""
        from .models import read_poses, read_responses
        from .promp import read_strap_demos

        data, demos = self.spec.data, self.spec.execute.demos
        if self.spec.scene is not None and not demos.exists():  # the sim world executes the strap motion from them
            raise InputError.at(demos, None, None, "strap demonstrations not found (the sim world needs them)",
                                f"record them: python -m tamp.request_mdp.datagen {self.spec.root}")
        for path, read in ((data.responses, read_responses), (data.poses, read_poses), (demos, read_strap_demos)):
            if path.exists():
                read(path)

    def learn(self, progress: Progress, force: bool = False, plot: bool = False) -> list[str]:
        """``tamp learn``: train and cache the policy, with progress bars for each stage."""
        from .learn import learn

        r = learn(self, progress=progress, force=force)
        lines = [f"{'cached' if r['cached'] else 'trained'} policy: {r['cache']}",
                 f"p = {r['p']}, {r['iterations']} iterations, {r['train_cpu_seconds']} s cpu; "
                 f"KDE bandwidths {r['kde_bandwidths']}; SVM C = {r['svm']['C']}, gamma = {r['svm']['gamma']}"]
        if "evaluation_in_model" in r:
            e = r["evaluation_in_model"]
            lines.append(f"in the simulation model: reward {e['reward']:.3f} +- {e['reward_se']:.3f}, "
                         f"{e['actions']:.2f} actions, success {e['success']:.1%} ({e['episodes']} episodes)")
        return lines

    def remember(self, user: Person, policy: Policy | None) -> dict:
        """The Q weights as online refinement with this person left them (stage 3 on their own
        responses), those responses (the adapted response model) and the costs the weights are for."""
        if not isinstance(policy, RequestPolicy):
            return {}
        own = policy.learner.responses() if policy.learner is not None else {}
        return {"p": self.spec.features.p, "seed": self.spec.learning.seed, "costs": dict(user.costs),
                "exact_execute": self.spec.learning.exact_execute, "theta": policy.q.theta.tolist(), "responses": own}

    def recall(self, user: Person, profile) -> Person:
        if "theta" not in profile:
            return user
        theta = np.asarray(profile["theta"], dtype=float)
        spec = self.spec
        shape = (len(spec.actions), spec.features.p)
        if (profile.get("p"), profile.get("seed")) != (spec.features.p, spec.learning.seed) or theta.shape != shape:
            raise ValueError(f"its Q weights are for p = {profile.get('p')}, seed {profile.get('seed')}, shape {theta.shape}; "
                             f"this domain uses p = {spec.features.p}, seed {spec.learning.seed}, shape {shape}")
        if profile.get("costs", {}) != dict(user.costs) or profile.get("exact_execute", spec.learning.exact_execute) \
                != spec.learning.exact_execute:
            raise ValueError(f"its Q weights are for costs {profile.get('costs', {})} and exact_execute "
                             f"{profile.get('exact_execute')}; this run has costs {dict(user.costs)} and exact_execute "
                             f"{spec.learning.exact_execute}")
        if not np.all(np.isfinite(theta)):
            raise ValueError("its Q weights are not all finite")
        own = profile.get("responses", {})
        if not isinstance(own, dict) or any(k not in spec.requests_names for k in own):
            raise ValueError("its responses must map request names to displacements")
        responses = []
        for k, v in own.items():
            d = np.asarray(v, dtype=float)
            if d.ndim != 2 or d.shape[1] != 9 or not np.all(np.isfinite(d)):
                raise ValueError(f"its responses to {k} must be finite 9-D displacements")
            responses.append((k, tuple(map(tuple, d.tolist()))))
        return replace(user, refined_theta=tuple(map(tuple, theta.tolist())), own_responses=tuple(responses))

    def stale_artifacts(self, world: str) -> list[str]:  # every world acts by the learned policy
        from .learn import stale

        return stale(self.spec)

    def is_goal(self, state: PoseState) -> bool:
        return state.executed and state.succeeded

    def same_state(self, a: PoseState, b: PoseState) -> bool:
        return (a.executed, a.succeeded) == (b.executed, b.succeeded) and np.allclose(a.pose, b.pose, atol=1e-3)

    def describe_state(self, state: PoseState) -> dict:
        p = state.pose
        return {"shoulder": [round(v, 3) for v in p[0:3]], "elbow": [round(v, 3) for v in p[3:6]],
                "hand": [round(v, 3) for v in p[6:9]], "executed": state.executed, "succeeded": state.succeeded,
                "steps": state.steps}

    def why_stopped(self, state: PoseState) -> str:
        if state.executed and not state.succeeded:
            return "the strap motion failed at this pose"
        if state.steps >= self.spec.learning.max_steps:
            return f"no successful execution within {self.spec.learning.max_steps} actions"
        return "the policy has nothing left to do"

    def load_user(self, path: Path) -> Person:
        from .users import load_person

        return load_person(Path(path), tuple(r.name for r in self.spec.requests))

    def default_user(self) -> Person:
        return self.load_user(self.spec.users / f"{self.spec.default_user}.yaml")

    def load_events(self, node: Any, source: Path) -> tuple[Any, ...]:
        """``{after: <action|start>, set: {...}}`` between steps, ``{during: <action>, at: 0..1, set: {...}}`` mid-step."""
        from .events import DuringEvent

        c = Collector(source)
        if node is None:
            return ()
        if not isinstance(node, YList):
            raise InputError.at(source, *(getattr(node, "pos", None) or (None, None)), "events: must be a list",
                                "write events: [{after: start, set: {x: 0.5, y: 0.3, elevation: 80}}]")
        names = ("start",) + self.spec.actions
        events = []
        for i, ev in enumerate(node):
            if not isinstance(ev, YMap):
                c.error(node.where(i), "an event must be a mapping with after: and set:", "write {after: start, set: {x: 0.5}}")
                continue
            keys = ("during", "at", "set") if "during" in ev else ("after", "set")
            for key in ev:
                if key not in keys:
                    c.error(ev.where_key(key), f"unknown key '{key}' in an event{did_you_mean(key, keys)}",
                            "an event has after: and set:, or during:, at: and set:")
            after = ev.get("during", ev.get("after"))
            at = ev.get("at", 0.5)
            if "during" in ev and (isinstance(at, bool) or not isinstance(at, (int, float)) or not 0.0 <= at <= 1.0):
                c.error(ev.where("at") if "at" in ev else ev.where(), "at: must be a fraction of the step, 0 to 1",
                        "write at: 0.5 (half way through the step)")
            if "during" in ev and after not in self.spec.actions:
                c.error(ev.where("during"), f"during: '{after}' is not an action{did_you_mean(after, self.spec.actions)}",
                        f"use one of: {', '.join(self.spec.actions)}")
            elif "during" not in ev and after not in names:
                c.error(ev.where("after"), f"after: '{after}' is not an action{did_you_mean(after, names)}",
                        f"use one of: {', '.join(names)}")
            sets = ev.get("set")
            pairs = []
            if not isinstance(sets, YMap) or not sets:
                c.error(ev.where("set") if "set" in ev else ev.where(), "set: must map body fields to numbers",
                        f"fields: {', '.join(BODY_FIELDS)} (metres; angles in degrees)")
            else:
                for k, v in sets.items():
                    if k not in BODY_FIELDS:
                        c.error(sets.where_key(k), f"unknown body field '{k}'{did_you_mean(k, BODY_FIELDS)}",
                                f"fields: {', '.join(BODY_FIELDS)}")
                    elif isinstance(v, bool) or not isinstance(v, (int, float)):
                        c.error(sets.where(k), f"{k}: must be a number", "write e.g. elevation: 80")
                    else:
                        pairs.append((str(k), math.radians(v) if k in ("elevation", "swing", "flexion") else float(v)))
            events.append(DuringEvent(str(after), float(at), tuple(pairs)) if "during" in ev
                          else Event(str(after), tuple(pairs)))
        c.raise_if_errors()
        return tuple(events)

    def worlds(self) -> tuple[WorldSpec, ...]:
        return (SIM_WORLD, SYMBOLIC_WORLD)

    # no user adapter: stage-3 refinement happens inside the policy (it changes Q, not the user model)
