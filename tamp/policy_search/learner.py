"""One person's learning session: imitation start, the rollout schedule, conditioning, and the search.

The schedule is the paper's: ``first_rollouts`` rollouts in iteration 1, then ``rollouts`` per iteration, the
search refitted after each iteration, ``iterations`` iterations in all. Each rollout is conditioned on the
person observed at its start: the arm path is shifted by the observed hand's offset from the reference hand
(the mean of the hands observed so far, in the person frame), the base path by the person's offset along the
rail from the reference position.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np
from safeio import ArraySpec, InputProblem, read_npz

from primitives.handover.slsps import SearchSettings, make_search
from primitives.handover.trajectory import BasisTrajectory, jerk_gram, time_correlation

from ..errors import InputError
from .spec import Spec

log = logging.getLogger(__name__)


def read_demos(spec: Spec) -> dict[str, np.ndarray]:
    """The demonstrations (``arm`` (N, T, 3) and ``base`` (N, T, 1) paths), every array checked."""
    try:
        data = read_npz(spec.demos, "demonstrations", {"arm": ArraySpec(shape=(None, None, 3)),
                                                       "base": ArraySpec(shape=(None, None, 1))})
    except InputProblem as exc:
        raise InputError.at(exc.file, None, None, exc.message, exc.fix) from None
    arm, base = data["arm"], data["base"]
    if len(arm) < 2 or arm.shape[1] < 2 or base.shape[:2] != arm.shape[:2]:
        raise InputError.at(spec.demos, None, None, f"arm {arm.shape} and base {base.shape} must hold the same "
                            ">= 2 demonstrations of >= 2 samples", "regenerate them: python -m primitives.handover.teacher")
    return data


def imitation_mean(spec: Spec, mobile: bool) -> np.ndarray:
    """Theta (D x b) fitted to the demonstrations, averaged over them (the imitation policy)."""
    data = read_demos(spec)
    arm, base = data["arm"], data["base"]
    traj = BasisTrajectory(spec.basis.count, arm.shape[1], spec.basis.duration, spec.basis.width)
    W = traj.fit(arm[:, :, list(spec.arm_axes())]).mean(axis=0)  # (b, d_arm)
    if mobile:
        W = np.column_stack([W, traj.fit(base).mean(axis=0)])
    return W.T.copy()


def search_settings(spec: Spec, mobile: bool, correlation: float | None = None) -> SearchSettings:
    L = spec.learning
    groups = spec.dofs(mobile)
    n = min(spec.latent_dim, sum(len(r) for _, r in groups))
    return SearchSettings(groups, n, L.initial_std, L.min_std, L.beta, L.keep, L.vb_iterations,
                          L.correlation if correlation is None else correlation, smoothing=L.smoothing)


@dataclass
class Session:
    """Learning state for one person in one condition; ``state()`` is what a profile keeps."""

    spec: Spec
    mobile: bool
    method: str
    rng: np.random.Generator
    correlation: float | None = None
    iteration: int = 0
    rollouts: int = 0
    batch: list = field(default_factory=list)  # (theta, cost) of the running iteration
    reference: np.ndarray | None = None  # the mean observed start hand (person frame) and person position
    references: int = 0
    history: list = field(default_factory=list)  # per rollout: iteration, distance, jerk, cost, taken
    label: str = ""  # the condition this session learns for
    seen: int = 0  # rollouts of the episode already learned from (the executive's policy)
    pending: np.ndarray | None = None  # the sampled parameters of the rollout under way
    evaluated: object = None  # the evaluation rollout's record, once run
    learn_seconds: list = field(default_factory=list)
    failed_seen: int = 0  # rollouts the world could not execute, already redrawn
    redrawn: int = 0

    def __post_init__(self) -> None:
        mean = imitation_mean(self.spec, self.mobile)
        settings = search_settings(self.spec, self.mobile, self.correlation)
        self.imitation = mean
        if self.method == "cma-es":
            from .cmaes import CmaSearch

            self.search = CmaSearch(mean, settings, int(self.rng.integers(1, 2 ** 31 - 1)), self.spec.learning.rollouts,
                                    time_correlation(mean.shape[1], settings.correlation))
        else:
            traj = BasisTrajectory(self.spec.basis.count, self.spec.basis.steps, self.spec.basis.duration,
                                   self.spec.basis.width)
            self.search = make_search(self.method, mean, time_correlation(mean.shape[1], settings.correlation),
                                      settings, self.rng, jerk_gram(traj))

    # ------------------------------------------------------------------ schedule
    @property
    def done(self) -> bool:
        return self.iteration >= self.spec.learning.iterations

    def batch_size(self) -> int:
        return self.spec.learning.first_rollouts if self.iteration == 0 else self.spec.learning.rollouts

    def sample(self) -> np.ndarray:
        return np.round(self.search.sample(self.rng), 6)

    def mean(self) -> np.ndarray:
        return np.array(self.search.M)

    def record(self, theta: np.ndarray, cost: float, info: dict) -> bool:
        """Add a finished rollout; refit at the end of an iteration (returns True when it refitted)."""
        self.batch.append((np.asarray(theta, float), float(cost)))
        if hasattr(self.search, "observe"):  # CMA-ES is told generation by generation
            self.search.observe(theta, cost)
        self.rollouts += 1
        self.history.append({"iteration": self.iteration + 1, **info})
        if len(self.batch) < self.batch_size():
            return False
        thetas, costs = zip(*self.batch)
        self.search.update(list(thetas), list(costs))
        self.batch = []
        self.iteration += 1
        return True

    # ------------------------------------------------------------------ conditioning
    def observe_reference(self, hand: np.ndarray, person_x: float) -> None:
        v = np.concatenate([np.asarray(hand, float), [person_x]])
        if self.reference is None:
            self.reference, self.references = v, 1
        elif not self.done:
            self.references += 1
            self.reference = self.reference + (v - self.reference) / self.references

    def condition(self, theta: np.ndarray, hand: np.ndarray, person_x: float) -> np.ndarray:
        """``theta`` shifted to the person observed now (identity when conditioning is off)."""
        if not self.spec.learning.condition or self.reference is None:
            return theta
        out = np.array(theta, float)
        shift = np.asarray(hand, float) - self.reference[:3]
        for row, axis in enumerate(self.spec.arm_axes()):
            out[row] += shift[axis]
        if self.mobile:
            out[len(self.spec.arm_axes())] += person_x - self.reference[3]
        return out

    # ------------------------------------------------------------------ persistence
    def state(self) -> dict:
        return {"method": self.method, "mobile": self.mobile, "iteration": self.iteration, "rollouts": self.rollouts,
                "search": self.search.state(), "reference": None if self.reference is None else self.reference.tolist(),
                "references": self.references}

    def restore(self, state: dict) -> None:
        if state.get("method") != self.method or bool(state.get("mobile")) != self.mobile:
            raise ValueError(f"the profile was learned with {state.get('method')} "
                             f"({'mobile' if state.get('mobile') else 'fixed'} base), not {self.method}")
        self.search.restore(state["search"])
        self.iteration, self.rollouts = int(state["iteration"]), int(state["rollouts"])
        self.reference = None if state.get("reference") is None else np.array(state["reference"], float)
        self.references = int(state.get("references", 0))
