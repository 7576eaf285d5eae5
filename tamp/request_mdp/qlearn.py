"""Dyna-Q with linear function approximation (stages 2 and 3 of the paper), vectorised with numpy.

Q(x, a) = phi(x)^T theta_a over random Fourier features; the update is the paper's eq. (2):
theta_a += alpha * phi(x) * (c + gamma * min_a' Q(x', a') - Q(x, a)). Costs are minimised.
EXECUTE ends an episode. The paper estimates "the average cost c(x, a)" of EXECUTE with the success
classifier: here its calibrated probability p(x), so learning takes the expectation
p(x) (-C) + (1 - p(x)) 5C as the cost of EXECUTE (the exact Q(x, EXECUTE) is that expectation), and
an evaluated episode succeeds with probability p(x). Each request has its own cost (``CostModel.requests``: the paper's rule
for physically demanding requests). An episode that reaches ``max_steps`` is cut off (bootstrapped in
learning, counted as a failure in evaluation).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .models import DisplacementModel, FourierFeatures, Stage1, SuccessClassifier
from .spec import Spec


@dataclass(frozen=True)
class CostModel:
    C: float
    failed: float
    requests: tuple[float, ...]  # per request, in the order of spec.requests
    success: float
    discount: float

    @classmethod
    def of(cls, spec: Spec, costs: dict[str, float] | None = None) -> "CostModel":
        """The domain's costs; ``costs`` (a user's ``costs:``, multiples of C) overrides single requests."""
        c = spec.cost
        table = {**spec.request_costs, **(costs or {})}
        return cls(c.C, c.failed * c.C, tuple(table[r.name] * c.C for r in spec.requests), c.success * c.C,
                   spec.discount)


@dataclass(frozen=True)
class ExecuteCost:
    """The exact Q of the terminal EXECUTE: its average cost under the classifier's p(success)."""

    classifier: SuccessClassifier
    success: float
    failed: float

    def __call__(self, x: np.ndarray) -> np.ndarray:
        p = self.classifier.probability(np.atleast_2d(x))
        return p * self.success + (1.0 - p) * self.failed


@dataclass
class QFunction:
    """Q(x, a) = phi(x)^T theta_a; with ``execute`` set, Q(x, EXECUTE) is that exact cost instead.

    EXECUTE ends the episode, so Q*(x, EXECUTE) = c(x, EXECUTE), which the classifier already
    gives; the paper approximates it with the features too (the default), which smooths the steep
    edge of the feasible region and so executes a little outside it more often.
    """

    features: FourierFeatures
    theta: np.ndarray  # (n_actions, p); the last action is EXECUTE
    execute: ExecuteCost | None = None

    def values(self, x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        v = self.features(x) @ self.theta.T
        if self.execute is not None:
            v[:, -1] = self.execute(x)
        return v

    def greedy(self, x: np.ndarray) -> np.ndarray:
        return np.argmin(self.values(x), axis=1)


@dataclass(frozen=True)
class Lookahead:
    """Dyna planning at decision time: each request's Q after one backup through the response model,
    c(a) + discount * mean_d min_a' Q(x + d, a') over every displacement the model holds for a
    (deterministic: the recorded responses, and this person's own when adapted).

    Why: with p random Fourier features Q(x, request) is a smooth average over a wide neighbourhood;
    where feasible poses are small islands (the arm hanging) it is too high near them, and the greedy
    policy then executes at a pose it believes will fail rather than step onto the island. One backup
    reads Q(x', EXECUTE) (the classifier's average cost) at the poses a request leads to, where the
    error matters. EXECUTE keeps its own value."""

    displacements: DisplacementModel
    costs: CostModel

    def values(self, q: "QFunction", x: np.ndarray) -> np.ndarray:
        x = np.atleast_2d(x)
        v = q.values(x)
        for a, d in enumerate(self.displacements.samples):
            after = (x[:, None, :] + d[None, :, :]).reshape(-1, x.shape[1])
            best = q.values(after).min(axis=1).reshape(len(x), len(d))
            v[:, a] = self.costs.requests[a] + self.costs.discount * best.mean(axis=1)
        return v

    def greedy(self, q: "QFunction", x: np.ndarray) -> np.ndarray:
        return np.argmin(self.values(q, x), axis=1)


@dataclass(frozen=True)
class Simulator:
    """The stage-1 simulation model: start poses, x' = x + d(a) with d ~ KDE, success with p(x)."""

    displacements: DisplacementModel
    classifier: SuccessClassifier
    starts: np.ndarray

    @classmethod
    def of(cls, s1: Stage1) -> "Simulator":
        return cls(s1.displacements, s1.classifier, s1.starts)

    def start(self, n: int, rng: np.random.Generator) -> np.ndarray:
        return self.starts[rng.integers(0, len(self.starts), n)]


def train(q: QFunction, sim: Simulator, costs: CostModel, iterations: int, step_size: float, exploration: float,
          max_steps: int, rng: np.random.Generator, callback=None, every: int = 2500) -> QFunction:
    """Stage 2: Q-learning on simulated experience; ``callback(iteration, q)`` every ``every`` iterations."""
    n_actions = q.theta.shape[0]
    ex = n_actions - 1
    w, b, mean, scale = q.features.weights, q.features.offset, q.features.mean, q.features.scale
    norm = np.sqrt(2.0 / q.features.p)
    theta = q.theta
    # all randomness drawn up front: exploration, random actions, KDE picks and noise, restarts
    explore = rng.random(iterations) < exploration
    random_a = rng.integers(0, n_actions, iterations)
    picks = [rng.integers(0, len(s), iterations) for s in sim.displacements.samples]
    noise = rng.normal(0.0, 1.0, (iterations, w.shape[0]))
    restarts = sim.start(iterations + 1, rng)
    bw = np.array(sim.displacements.bandwidths)
    samples = sim.displacements.samples
    success = sim.classifier
    exact = q.execute
    # a step-size sequence alpha_t = alpha / (1 + 4 t / T): large early, small at the end for convergence
    decay = 1.0 / (1.0 + 4.0 * np.arange(iterations) / iterations)
    x = restarts[0]
    phi = norm * np.cos(((x - mean) / scale) @ w + b)
    t_ep, n_start = 0, 1
    for it in range(iterations):
        qx = theta @ phi
        if exact is not None:
            qx[ex] = exact(x)[0]
        a = int(random_a[it]) if explore[it] else int(np.argmin(qx))
        if a == ex:  # the average cost of EXECUTE, as the paper estimates it with the classifier
            p_ok = float(success.probability(x[None])[0])
            target = p_ok * costs.success + (1.0 - p_ok) * costs.failed
            done = True
        else:
            x2 = x + samples[a][picks[a][it]] + bw[a] * noise[it]
            phi2 = norm * np.cos(((x2 - mean) / scale) @ w + b)
            q2 = theta @ phi2
            if exact is not None:
                q2[ex] = exact(x2)[0]
            target = costs.requests[a] + costs.discount * float(np.min(q2))
            done = False
        if exact is None or a != ex:  # an exact EXECUTE value has nothing to learn
            theta[a] += step_size * decay[it] * (target - qx[a]) * phi
        t_ep += 1
        if done or t_ep >= max_steps:
            x = restarts[n_start]
            n_start += 1
            phi = norm * np.cos(((x - mean) / scale) @ w + b)
            t_ep = 0
        else:
            x, phi = x2, phi2
        if callback is not None and ((it + 1) % every == 0 or it + 1 == iterations):
            callback(it + 1, q)
    return q


@dataclass
class EvalResult:
    reward: np.ndarray  # (episodes,) undiscounted sum of -cost, in units of C
    actions: np.ndarray  # (episodes,) requests + EXECUTE
    success: np.ndarray  # (episodes,) bool
    requests: np.ndarray  # (episodes, n_requests) counts per request
    extra: dict = field(default_factory=dict)

    def summary(self) -> dict:
        n = len(self.reward)
        return {"episodes": n, "reward": float(self.reward.mean()), "reward_se": float(self.reward.std(ddof=1) / np.sqrt(n)),
                "actions": float(self.actions.mean()), "actions_se": float(self.actions.std(ddof=1) / np.sqrt(n)),
                "success": float(self.success.mean()),
                "timeouts": int(((self.actions >= self.actions.max()) & ~self.success).sum()) if n else 0}


def evaluate_model(q: QFunction, sim: Simulator, costs: CostModel, episodes: int, max_steps: int,
                   rng: np.random.Generator, lookahead: Lookahead | None = None) -> EvalResult:
    """Greedy episodes in the simulation model, all at once (greedy after ``lookahead``'s backup when given,
    as the deployed policy decides; plain greedy in Q is what Fig. 4's learning curves show)."""
    n_actions = q.theta.shape[0]
    ex = n_actions - 1
    x = sim.start(episodes, rng)
    active = np.ones(episodes, bool)
    cost = np.zeros(episodes)
    actions = np.zeros(episodes, int)
    success = np.zeros(episodes, bool)
    requests = np.zeros((episodes, ex), int)
    p_exec = np.zeros(episodes)
    for _ in range(max_steps):
        idx = np.flatnonzero(active)
        if len(idx) == 0:
            break
        if lookahead is None:
            a = q.greedy(x[idx])
        else:  # the backup is costly: once per distinct pose (every rollout of a solve starts at one pose)
            uniq, back = np.unique(x[idx], axis=0, return_inverse=True)
            a = lookahead.greedy(q, uniq)[back.reshape(-1)]
        actions[idx] += 1
        run = idx[a == ex]
        p_exec[run] = sim.classifier.probability(x[run])
        ok = rng.random(len(run)) < p_exec[run]
        cost[run] += np.where(ok, costs.success, costs.failed)
        success[run] = ok
        active[run] = False
        for r in range(ex):
            sel = idx[a == r]
            if len(sel):
                x[sel] = x[sel] + sim.displacements.sample(r, len(sel), rng)
                cost[sel] += costs.requests[r]
                requests[sel, r] += 1
    return EvalResult(-cost / costs.C, actions, success, requests, {"p_success": p_exec})


def new_q(features: FourierFeatures, n_actions: int, execute: ExecuteCost | None = None) -> QFunction:
    return QFunction(features, np.zeros((n_actions, features.p)), execute)
