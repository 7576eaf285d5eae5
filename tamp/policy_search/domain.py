"""The loaded handover domain, its state, the learning policy (one step = one rollout) and planner."""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ..errors import Collector, InputError, did_you_mean
from ..sdk import (Budget, DataChecked, Domain, DomainInfo, Limits, Personal, Planner, PlanResult, PlanStats, PlanStatus, Policy,
                   Step, UserInfo, WorldSpec)
from ..yamlsource import YList, YMap
from .learner import Session, read_demos
from .spec import Spec
from .users import HandoverUser

ACTION = "handover"


@dataclass(frozen=True)
class Last:
    """The last finished rollout as the world measured it."""

    mode: str  # explore | evaluate
    final_distance: float
    true_distance: float
    jerk: float
    cost: float
    taken: bool
    hand_moved: float
    violations: int


@dataclass(frozen=True)
class HandoverState:
    episode: int  # a token of the world's episode (keys the learning session across replans)
    rollouts: int  # rollouts finished in this episode
    hand: tuple[float, float, float]  # tracked left hand at rest, person frame
    person_x: float  # tracked position of the person along the robot's rail
    condition: str
    mobile: bool
    last: Last | None = None
    still: int = 0  # finished rollouts in a row in which the hand never moved
    failed: int = 0  # rollouts the robot could not execute (no IK, a joint limit): their samples are redrawn


@dataclass(frozen=True)
class StartEvent:
    """``{after: start, set: {...}}``: the visit's condition (posture, sling, base, distance)."""

    set: tuple[tuple[str, Any], ...]


@dataclass(frozen=True)
class MoveEvent:
    """``{during: handover, at: 0.3, move: 0.2}``: the person steps ``move`` m back along the rail mid-rollout."""

    at: float
    move: float


def encode(mode: str, theta: np.ndarray) -> tuple[str, ...]:
    D, b = theta.shape
    return (mode, f"{D}x{b}", *(f"{v:.6f}" for v in theta.ravel()))


def decode(args: tuple[str, ...]) -> tuple[str, np.ndarray]:
    D, b = (int(x) for x in args[1].split("x"))
    return args[0], np.array([float(v) for v in args[2:]]).reshape(D, b)


class HandoverPolicy(Policy):
    """Samples the next rollout's parameters from the search, learns from each finished one, and after the
    schedule hands over with the mean policy (an evaluation rollout): the goal is that the person takes it."""

    def __init__(self, domain: "HandoverDomain", session: Session, stats: PlanStats):
        self.domain, self.session, self.stats = domain, session, stats

    def _consume(self, state: HandoverState) -> None:
        s = self.session
        if state.failed > s.failed_seen:  # the world could not execute the sample: draw another one
            s.failed_seen, s.pending = state.failed, None
            s.redrawn += 1
        if state.rollouts <= s.seen or state.last is None:
            return
        s.seen = state.rollouts
        t0 = time.process_time()
        if state.last.mode == "explore" and s.pending is not None:
            s.record(s.pending, state.last.cost, {"distance": state.last.final_distance, "jerk": state.last.jerk,
                                                  "taken": state.last.taken})
            s.pending = None
        elif state.last.mode == "evaluate":
            s.evaluated = state.last
        s.learn_seconds.append(time.process_time() - t0)

    def decide(self, state: HandoverState) -> Step | None:
        self._consume(state)
        s, L = self.session, self.domain.spec.learning
        if state.still >= L.patience or s.evaluated is not None:
            return None
        s.observe_reference(np.array(state.hand), state.person_x)
        if not s.done:
            if s.pending is None:
                s.pending = s.sample()
            theta, mode = s.condition(s.pending, np.array(state.hand), state.person_x), "explore"
        else:
            theta, mode = s.condition(s.mean(), np.array(state.hand), state.person_x), "evaluate"
        return Step(ACTION, encode(mode, np.round(theta, 6)), motion=True)

    def covers(self, state: Any) -> bool:
        return isinstance(state, HandoverState)


class HandoverPlanner(Planner):
    def __init__(self, domain: "HandoverDomain", user: HandoverUser):
        self.domain, self.user = domain, user

    def solve(self, state: HandoverState, budget: Budget | None = None) -> PlanResult:
        t0 = time.perf_counter()
        sessions = self.domain.sessions
        session = sessions.get(state.episode) if state.rollouts or state.last is not None else None
        if session is None:
            session = self.domain.new_session(self.user, state)
            sessions[state.episode] = session
            while len(sessions) > 32:
                sessions.pop(next(iter(sessions)))
        L = self.domain.spec.learning
        left = max(0, L.first_rollouts + L.rollouts * (L.iterations - 1) - session.rollouts)
        stats = PlanStats(time.perf_counter() - t0, session.rollouts, -float(session.iteration), 1.0, float(left + 1),
                          f"{session.method}, iteration {session.iteration}/{L.iterations}")
        return PlanResult(PlanStatus.SOLVED, stats, HandoverPolicy(self.domain, session, stats))


SYMBOLIC_WORLD = WorldSpec("symbolic", "kinematic: the person's reaching hand and 2 cm hand tracking in numpy",
                           "tamp.policy_search.worlds:SymbolicWorld")
SIM_WORLD = WorldSpec("sim", "pybullet: the rollout runs on the robot (and its rail) beside the reaching person",
                      "tamp.policy_search.sim_world:SimWorld", motion=True)


@dataclass(frozen=True)
class HandoverDomain(Domain, Personal, DataChecked):
    spec: Spec
    sessions: dict = field(default_factory=dict, compare=False, repr=False, hash=False)

    def check_data(self) -> None:
        read_demos(self.spec)

    @property
    def info(self) -> DomainInfo:
        s, L = self.spec, self.spec.learning
        budget = L.first_rollouts + L.rollouts * (L.iterations - 1)
        groups = ", ".join(f"{g}: [{', '.join(a)}]" for g, a in s.groups)
        return DomainInfo(name=s.name, kind="policy-search", source=s.source,
                          summary=(f"{L.method} over {s.basis.count} basis functions x ({groups}), latent dim "
                                   f"{s.latent_dim}, {L.iterations} iterations ({L.first_rollouts} + {L.rollouts} "
                                   f"rollouts), C = D + {s.costs.jerk_weight:g} S, in the {s.frame} frame"),
                          actions=(ACTION,), outcomes=(),
                          limits=Limits(max_steps=2 * budget + 12, max_replans=budget))  # failed rollouts are redrawn

    def new_session(self, user: HandoverUser, state: HandoverState) -> Session:
        L = self.spec.learning
        session = Session(self.spec, state.mobile, L.method, np.random.default_rng([L.seed, state.episode % 2 ** 32]),
                          label=state.condition)
        stored = (user.profile or {}).get("conditions", {}).get(state.condition)
        if stored is not None:
            session.restore(stored)
        return session

    def planner(self, user: HandoverUser) -> HandoverPlanner:
        return HandoverPlanner(self, user)

    def initial_state(self, user: HandoverUser) -> HandoverState:
        c = user.condition
        from robots.reaching import ReachingPerson

        hand = ReachingPerson(user.subject, c.standing, c.sling).rest
        return HandoverState(0, 0, tuple(float(v) for v in hand), c.distance, c.label, c.mobile)

    def is_goal(self, state: HandoverState) -> bool:
        return state.last is not None and state.last.mode == "evaluate" and state.last.taken

    def same_state(self, a: HandoverState, b: HandoverState) -> bool:
        return (a.episode, a.rollouts, a.last, a.still, a.failed) == (b.episode, b.rollouts, b.last, b.still, b.failed)

    def describe_state(self, state: HandoverState) -> dict:
        last = None if state.last is None else {
            "mode": state.last.mode, "final_distance": round(state.last.final_distance, 4),
            "true_distance": round(state.last.true_distance, 4), "jerk": round(state.last.jerk, 5),
            "cost": round(state.last.cost, 6), "taken": state.last.taken, "violations": state.last.violations}
        return {"rollouts": state.rollouts, "failed": state.failed, "condition": state.condition, "hand": [round(v, 3) for v in state.hand],
                "person_x": round(state.person_x, 3), "still": state.still, "last": last}

    def why_stopped(self, state: HandoverState) -> str:
        L = self.spec.learning
        if state.still >= L.patience:
            closest = f"; the last rollout ended {state.last.final_distance:.2f} m from the hand" if state.last else ""
            return (f"the person never reached for the object: the hand did not move in {state.still} rollouts in a "
                    f"row{closest}")
        if state.last is not None and state.last.mode == "evaluate" and not state.last.taken:
            return (f"after the learning schedule the handover ends {state.last.true_distance:.2f} m from the hand "
                    f"and the person did not take the object")
        return ""

    def load_user(self, path: Path) -> HandoverUser:
        from .users import load_user

        return load_user(Path(path))

    def default_user(self) -> HandoverUser:
        return self.load_user(self.spec.users / f"{self.spec.default_user}.yaml")

    def user_info(self, user: HandoverUser) -> UserInfo:
        c = user.condition
        return UserInfo(user.subject.name, {"condition": c.label})

    def remember(self, user: HandoverUser, policy: Policy | None) -> dict[str, Any]:
        conditions = dict((user.profile or {}).get("conditions", {}))
        if isinstance(policy, HandoverPolicy) and policy.session.method != "cma-es":
            s = policy.session
            conditions[s.label] = s.state()
        return {"subject": user.subject.name, "conditions": conditions}

    def recall(self, user: HandoverUser, profile: Mapping[str, Any]) -> HandoverUser:
        conditions = profile.get("conditions")
        if not isinstance(conditions, Mapping):
            raise ValueError("the profile has no 'conditions' mapping of learned handover policies")
        for label, state in conditions.items():
            if not isinstance(state, Mapping) or not {"search", "iteration", "method"} <= set(state):
                raise ValueError(f"the profile's policy for {label} lacks search, iteration or method")
        return replace(user, profile={"conditions": dict(conditions)})

    def load_events(self, node: Any, source: Path) -> tuple[Any, ...]:
        """``{after: start, set: {posture, sling, base, distance}}``; ``{during: handover, at: 0..1, move: m}``."""
        if node is None:
            return ()
        c = Collector(source)
        if not isinstance(node, YList):
            raise InputError.at(source, *(getattr(node, "pos", None) or (None, None)), "events: must be a list",
                                "write events: [{after: start, set: {posture: sitting}}]")
        from .users import CONDITION_KEYS

        out: list[Any] = []
        for i, ev in enumerate(node):
            if not isinstance(ev, YMap):
                c.error(node.where(i), "an event must be a mapping", "write {during: handover, at: 0.3, move: 0.2}")
                continue
            if "during" in ev:
                c.unknown_keys(ev, ("during", "at", "move"), "a during: event")
                if ev["during"] != ACTION:
                    c.error(ev.where("during"), f"during: '{ev['during']}' is not an action{did_you_mean(ev['during'], (ACTION,))}",
                            f"write during: {ACTION}")
                at, move = ev.get("at", 0.5), ev.get("move", 0.2)
                if isinstance(at, bool) or not isinstance(at, (int, float)) or not 0.0 <= at <= 1.0:
                    c.error(ev.where("at"), "at: must be a fraction of the rollout, 0 to 1", "write at: 0.3")
                    at = 0.5
                if isinstance(move, bool) or not isinstance(move, (int, float)):
                    c.error(ev.where("move"), "move: must be metres along the rail", "write move: 0.2")
                    move = 0.2
                out.append(MoveEvent(float(at), float(move)))
            else:
                c.unknown_keys(ev, ("after", "set"), "an after: event")
                if ev.get("after") != "start":
                    c.error(ev.where("after"), "after: must be start (the visit's condition)", "write after: start")
                sets = ev.get("set")
                if not isinstance(sets, YMap):
                    c.error(ev.where("set") if "set" in ev else ev.where(), "set: must map condition keys to values",
                            f"keys: {', '.join(CONDITION_KEYS)}")
                    continue
                c.unknown_keys(sets, CONDITION_KEYS, "set:")
                out.append(StartEvent(tuple((str(k), v) for k, v in sets.items())))
        c.raise_if_errors()
        return tuple(out)

    def worlds(self) -> tuple[WorldSpec, ...]:
        return (SYMBOLIC_WORLD, SIM_WORLD)
