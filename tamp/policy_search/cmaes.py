"""CMA-ES (the ``cma`` package) on the same parameters and rollout budget, as a baseline learner.

It searches the whitened weights Y = Theta L^-T (L the exploration's correlation over time, as in
``primitives.handover.slsps``), so its first generation is drawn from the same distribution as the other
learners' first iteration: the same per-weight spread and the same correlation in time. Searching Theta
with an isotropic start instead explores the end point with about 0.6x their spread (the end is a sum of
the last few weights, which correlated exploration moves together) and jerkier paths."""

from __future__ import annotations

import numpy as np

from primitives.handover.slsps import SearchSettings


class CmaSearch:
    """ask/tell CMA-ES with the population the schedule's iteration size; ``sample`` pops one candidate."""

    method = "cma-es"

    def __init__(self, mean: np.ndarray, settings: SearchSettings, seed: int, popsize: int, L: np.ndarray | None = None):
        import cma

        self.shape = mean.shape
        self.L = np.eye(mean.shape[1]) if L is None else np.asarray(L, float)
        self.es = cma.CMAEvolutionStrategy((np.asarray(mean, float) @ np.linalg.inv(self.L).T).ravel(), settings.initial_std,
                                           {"seed": seed, "popsize": popsize, "verbose": -9, "CMA_diagonal": False})
        self.pending: list[np.ndarray] = []
        self.told: list[tuple[np.ndarray, float]] = []

    @property
    def M(self) -> np.ndarray:
        return np.asarray(self.es.mean).reshape(self.shape) @ self.L.T

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        if not self.pending:
            self._tell()
            self.pending = [np.asarray(x) for x in self.es.ask()]
        return self.pending.pop(0).reshape(self.shape) @ self.L.T

    def observe(self, theta: np.ndarray, cost: float) -> None:
        """One finished rollout (CMA-ES is told each full generation before it is asked for the next)."""
        self.told.append(((np.asarray(theta, float) @ np.linalg.inv(self.L).T).ravel(), float(cost)))

    def _tell(self) -> None:
        pop = self.es.popsize
        if len(self.told) >= pop:
            chunk, self.told = self.told[:pop], self.told[pop:]
            self.es.tell([x for x, _ in chunk], [c for _, c in chunk])

    def exploration_std(self) -> float:
        return float(self.es.sigma)

    def update(self, thetas: list[np.ndarray], costs: list[float]) -> None:
        """The end of an iteration: tell the last full generation (the first iteration holds two)."""
        self._tell()

    def group_relevance(self) -> dict:
        return {}

    def state(self) -> dict:
        return {"method": self.method, "mean": self.M.tolist(), "sigma": float(self.es.sigma)}

    def restore(self, state: dict) -> None:
        raise ValueError("a CMA-ES session is not kept in a profile")
