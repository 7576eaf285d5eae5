"""One learning run outside the executive (benchmarks, tests): the session's schedule against a world's
rollout function, exactly as the policy runs it step by step."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from robots.reaching import ReachingPerson

from .learner import Session
from .model import Condition, RolloutRecord, plan_rollout, simulate_kinematic, to_world
from .spec import Spec
from .users import HandoverUser


@dataclass
class Run:
    """Per rollout records and per iteration summaries of one learning run."""

    records: list[RolloutRecord] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)  # the iteration (1-based) of each rollout
    evaluation: list[RolloutRecord] = field(default_factory=list)  # the mean policy after each iteration (0 = imitation)
    learn_seconds: list[float] = field(default_factory=list)  # learner time per rollout (sampling + update)
    session: Session | None = None

    def rollouts_to(self, threshold: float) -> int | None:
        """Rollouts until the mean policy's evaluation first ends within ``threshold`` m (None: never)."""
        done = 0
        for k, ev in enumerate(self.evaluation):
            if ev.final_distance <= threshold:
                return done
            if k < len(self.evaluation) - 1:
                done += sum(1 for it in self.iterations if it == k + 1)
        return None


    def rollouts_to_by_rollout(self, threshold: float, window: int = 5) -> int | None:
        """Rollouts until the median final distance of the last ``window`` learning rollouts is first within
        ``threshold`` m (None: never): the learning curve of the rollouts the person lives through, one point
        per rollout (the evaluations move only once per iteration, 20 rollouts apart at first)."""
        d = [rec.final_distance for rec in self.records]
        for k in range(window, len(d) + 1):
            if float(np.median(d[k - window:k])) <= threshold:
                return k
        return None


TORSO_FRAMES = 25  # 1 s of skeleton tracking at 25 Hz


class KinematicWorld:
    """The symbolic world's physics without the step protocol: observe the person, run one rollout."""

    def __init__(self, spec: Spec, user: HandoverUser, rng: np.random.Generator):
        self.spec, self.user, self.rng = spec, user, rng
        c = user.condition
        self.person = ReachingPerson(user.subject, c.standing, c.sling)
        self.distance = c.distance

    def observe(self) -> tuple[np.ndarray, float]:
        """The hand (person frame, one tracked frame) and the person's position along the rail (the torso
        tracked over the second before the rollout: the mean of ``TORSO_FRAMES`` frames), both noisy."""
        n = self.spec.tracking_noise
        torso = self.distance + float(np.mean(self.rng.normal(0.0, n, TORSO_FRAMES)))
        return self.person.rest + self.rng.normal(0.0, n, 3), torso

    def rollout(self, theta: np.ndarray, observed_distance: float) -> RolloutRecord:
        plan = plan_rollout(self.spec, theta, self.user.condition.mobile, observed_distance,
                            np.array(self.spec.robot.start))
        return simulate_kinematic(self.spec, plan, self.person, self.distance, self.rng)


def learn(spec: Spec, user: HandoverUser, method: str, seed: int, *, world_factory: Callable | None = None,
          correlation: float | None = None, evaluate: bool = True) -> Run:
    """The full schedule for one subject in one condition; the mean policy is evaluated after each iteration
    (evaluations are not learning rollouts and do not count toward the budget)."""
    rng = np.random.default_rng(seed)
    world = (world_factory or KinematicWorld)(spec, user, np.random.default_rng(seed + 10_000))
    session = Session(spec, user.condition.mobile, method, rng, correlation)
    run = Run(session=session)

    def measure() -> None:
        hand, x = world.observe()
        session.observe_reference(hand, x)
        run.evaluation.append(world.rollout(session.condition(session.mean(), hand, x), x))

    if evaluate:
        measure()
    while not session.done:
        t0 = time.process_time()
        theta = session.sample()
        dt_sample = time.process_time() - t0
        hand, x = world.observe()
        session.observe_reference(hand, x)
        rec = world.rollout(session.condition(theta, hand, x), x)
        it = session.iteration + 1
        t0 = time.process_time()
        refit = session.record(theta, rec.cost, {"distance": rec.final_distance})
        run.learn_seconds.append(dt_sample + time.process_time() - t0)
        run.records.append(rec)
        run.iterations.append(it)
        if refit and evaluate:
            measure()
    return run


__all__ = ["Condition", "KinematicWorld", "Run", "learn", "to_world"]
