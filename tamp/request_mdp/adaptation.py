"""Episodes with a simulated person, stage-3 refinement (Dyna-Q online), and the pybullet cross-check.

Stage 3 follows Dyna-Q: after each real step the Q-function takes the eq. (2) update on the real
transition, the person's observed displacement joins the response model for that request (weighted
n / (n + PRIOR) against the pooled recordings), and ``planning_steps`` simulated updates from the states
seen with this person use the adapted model.
"""

from __future__ import annotations

import numpy as np

from .models import Stage1
from .person import RAISE, Person
from .qlearn import CostModel, QFunction
from .spec import Spec
from .users import load_people

# How many observations of this person weigh as much as all pooled recordings of a request: this
# person's own responses say much more about them than other people's do.
PRIOR = 2.0


def _td(q: QFunction, x: np.ndarray, a: int, target: float, alpha: float) -> None:
    if q.execute is not None and a == q.theta.shape[0] - 1:
        return  # the exact EXECUTE value is not learned
    phi = q.features(x[None])[0]
    q.theta[a] += alpha * (target - float(phi @ q.theta[a])) * phi


def run_episode(spec: Spec, q: QFunction, s1: Stage1, person: Person, rng: np.random.Generator,
                learner: "OnlineLearner | None" = None) -> dict:
    """One episode in the model world: the person answers, EXECUTE succeeds with the classifier's p."""
    costs = CostModel.of(spec, dict(person.costs))
    ex = len(spec.requests)
    body = person.random_body(rng)
    total, raises, steps, success = 0.0, 0, 0, False
    while steps < spec.learning.max_steps:
        x = np.array(body.pose())
        a = int(np.argmin(q.values(x)[0]))
        steps += 1
        if a == ex:
            success = bool(rng.random() < s1.classifier.probability(x[None])[0])
            c = costs.success if success else costs.failed
            total += c
            if learner:
                learner.step(x, a, c, None)
            break
        if spec.requests[a].name == RAISE:
            raises += 1
        body, _ = person.respond(body, spec.requests[a].name, rng)
        total += costs.requests[a]
        if learner:
            learner.step(x, a, costs.requests[a], np.array(body.pose()))
    return {"reward": -total / costs.C, "actions": steps, "success": success, "raises": raises}


class OnlineLearner:
    """Stage 3 with one person; ``costs`` are theirs, ``own`` their responses from earlier visits."""

    def __init__(self, spec: Spec, q: QFunction, s1: Stage1, rng: np.random.Generator,
                 costs: dict[str, float] | None = None, own: dict[str, np.ndarray] | None = None):
        self.spec, self.q, self.s1, self.rng = spec, q, s1, rng
        self.costs = CostModel.of(spec, costs)
        self.own: list[list[np.ndarray]] = [list((own or {}).get(r.name, ())) for r in spec.requests]
        self.seen: list[np.ndarray] = []
        self.model = self._mixed()

    def _mixed(self):
        model = self.s1.displacements
        for r, own in enumerate(self.own):
            if own:
                model = model.with_samples(r, np.array(own), len(own) / (len(own) + PRIOR))
        return model

    def responses(self) -> dict[str, list[list[float]]]:
        """This person's observed displacements per request (what a profile keeps)."""
        return {r.name: [list(map(float, d)) for d in own] for r, own in zip(self.spec.requests, self.own) if own}

    def step(self, x: np.ndarray, a: int, c: float, x2: np.ndarray | None) -> None:
        alpha, g = self.spec.learning.online_step_size, self.spec.discount
        target = c if x2 is None else c + g * float(np.min(self.q.values(x2)[0]))
        _td(self.q, x, a, target, alpha)
        self.seen.append(x)
        if x2 is not None:
            self.own[a].append(x2 - x)
            self.model = self._mixed()
        self._plan(alpha, g)

    def _plan(self, alpha: float, g: float) -> None:
        ex = len(self.spec.requests)
        for _ in range(self.spec.learning.planning_steps):
            x = self.seen[int(self.rng.integers(len(self.seen)))]
            a = int(self.rng.integers(ex + 1))
            if a == ex:  # the average cost under the classifier's p(success)
                p = float(self.s1.classifier.probability(x[None])[0])
                target = p * self.costs.success + (1.0 - p) * self.costs.failed
            else:
                x2 = x + self.model.sample(a, 1, self.rng)[0]
                target = self.costs.requests[a] + g * float(np.min(self.q.values(x2)[0]))
            _td(self.q, x, a, target, alpha)


def _summary(eps: list[dict]) -> dict:
    r = np.array([e["reward"] for e in eps])
    n = len(eps)
    return {"episodes": n, "reward": round(float(r.mean()), 4), "reward_se": round(float(r.std(ddof=1) / np.sqrt(n)), 4),
            "actions": round(float(np.mean([e["actions"] for e in eps])), 4),
            "success": round(float(np.mean([e["success"] for e in eps])), 4),
            "raise_requests_per_episode": round(float(np.mean([e["raises"] for e in eps])), 4)}


def person_episodes(spec: Spec, q: QFunction, s1: Stage1, episodes: int, seed: int) -> dict:
    """The frozen stage-2 policy with every simulated person (symbolic world)."""
    out = {}
    for name, person in load_people(spec).items():
        rng = np.random.default_rng(seed)
        out[name] = _summary([run_episode(spec, q, s1, person, rng) for _ in range(episodes)])
    return out


def adapt(spec: Spec, q: QFunction, s1: Stage1, person_name: str, episodes: int, evaluate: int, seed: int) -> dict:
    """The frozen stage-2 policy, the first and last episodes while refining online, and the frozen
    refined policy afterwards, all with the same simulated person."""
    person = load_people(spec)[person_name]
    rng = np.random.default_rng(seed)
    before = _summary([run_episode(spec, q, s1, person, rng) for _ in range(evaluate)])
    refined = QFunction(q.features, q.theta.copy(), q.execute)
    learner = OnlineLearner(spec, refined, s1, np.random.default_rng(seed + 1), costs=dict(person.costs))
    during = [run_episode(spec, refined, s1, person, rng, learner) for _ in range(episodes)]
    after = _summary([run_episode(spec, refined, s1, person, rng) for _ in range(evaluate)])
    k = min(50, len(during))
    first = _summary(during[:k])
    return {"person": person_name, "stage2_frozen": before, f"refining_first_{k}": first,
            f"refining_last_{k}": _summary(during[-k:]), "after_refinement_frozen": after, "refinement_episodes": episodes,
            "raise_rate_lowered": after["raise_requests_per_episode"] < before["raise_requests_per_episode"],
            "success_kept_with_refinement": min(first["success"], after["success"]) >= 0.9}
