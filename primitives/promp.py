"""Probabilistic movement primitives and the cooperative / interaction ProMP (seed 000).

A trajectory y(phase) in D dims is ``Psi(phase) w`` with normalised Gaussian basis
functions per dim; the weights w (D * n_basis) are Gaussian, learned from demonstrations
by ridge regression per demonstration. Conditioning on observations at given phases
(via points, or the person's shoulder / elbow / hand in the interaction ProMP) is
Gaussian conditioning of the weights:

    K = S H' (H S H' + Sy)^-1,  m' = m + K (y - H m),  S' = S - K H S.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Sequence

import numpy as np

from . import checks
from .checks import PrimitiveError


def basis(phases: np.ndarray, n_basis: int, width: float | None = None) -> np.ndarray:
    """Normalised Gaussian basis (len(phases), n_basis) with centres spread over [0, 1]."""
    phases = np.atleast_1d(np.asarray(phases, dtype=float))
    centres = np.linspace(0.0, 1.0, n_basis)
    h = width if width is not None else (1.0 / max(n_basis - 1, 1)) ** 2 / 2.0
    phi = np.exp(-((phases[:, None] - centres[None]) ** 2) / (2.0 * h))
    return phi / phi.sum(axis=1, keepdims=True)


@dataclass(frozen=True, eq=False)
class ProMP:
    """A fitted ProMP: weight mean (D * n_basis,), covariance, observation noise, names of the dims."""

    mean_w: np.ndarray
    cov_w: np.ndarray
    n_basis: int
    dim: int
    noise: float = 1e-6
    duration: float = 1.0  # seconds of the demonstrations (mean)
    n_steps: int = 100
    dim_names: tuple[str, ...] = ()

    kind = "promp"

    @classmethod
    def fit(cls, trajectories: Sequence[np.ndarray], n_basis: int = 15, ridge: float = 1e-6, reg: float = 1e-6,
            durations: Sequence[float] | None = None, dim_names: Sequence[str] = ()) -> "ProMP":
        """Trajectories (T_i, D), each mapped onto phase [0, 1]."""
        if len(trajectories) < 2:
            raise PrimitiveError("a ProMP needs at least two demonstrations to estimate a covariance", "trajectories",
                                 "pass two or more demonstrations")
        D = np.shape(trajectories[0])[-1]
        W = []
        for i, y in enumerate(trajectories):
            y = checks.finite_array(y, f"trajectories[{i}]", (None, D), "re-record or drop that demonstration")
            if y.shape[0] < 2:
                raise PrimitiveError(f"has {y.shape[0]} sample(s)", f"trajectories[{i}]", "record at least 2 samples")
            Phi = basis(np.linspace(0.0, 1.0, y.shape[0]), n_basis)
            w = np.linalg.solve(Phi.T @ Phi + ridge * np.eye(n_basis), Phi.T @ y)  # (n_basis, D)
            W.append(w.T.reshape(-1))  # dim-major: [dim0 weights, dim1 weights, ...]
        W = np.array(W)
        mean = W.mean(axis=0)
        cov = np.cov(W, rowvar=False, bias=False) + reg * np.eye(W.shape[1])
        residual = [np.mean((basis(np.linspace(0, 1, y.shape[0]), n_basis) @ w.reshape(D, n_basis).T - y) ** 2)
                    for y, w in zip(trajectories, W)]
        dur = float(np.mean(durations)) if durations is not None else 1.0
        steps = int(round(np.mean([y.shape[0] for y in trajectories])))
        return cls(mean, cov, n_basis, D, max(float(np.mean(residual)), 1e-10), dur, steps, tuple(dim_names))

    def psi(self, phases: np.ndarray, dims: Sequence[int] | None = None) -> np.ndarray:
        """Observation matrix (len(phases) * len(dims), D * n_basis), phase-major rows."""
        dims = list(range(self.dim)) if dims is None else list(dims)
        phi = basis(phases, self.n_basis)  # (n, B)
        H = np.zeros((phi.shape[0], len(dims), self.dim * self.n_basis))
        for j, d in enumerate(dims):
            H[:, j, d * self.n_basis:(d + 1) * self.n_basis] = phi
        return H.reshape(-1, self.dim * self.n_basis)

    def condition(self, observed_dims: Sequence[int], values: np.ndarray, at_phase: float | Sequence[float] = 0.0,
                  noise: float | None = None) -> "ProMP":
        """The ProMP given ``values`` (n_phases, len(observed_dims)) of some dims at some phases."""
        phases = np.atleast_1d(checks.finite_array(at_phase, "at_phase", fix="pass phases in [0, 1]"))
        if phases.ndim != 1 or np.any((phases < 0.0) | (phases > 1.0)):
            raise PrimitiveError(f"must be phases in [0, 1], got {at_phase!r}", "at_phase", "pass phases in [0, 1]")
        observed_dims = list(observed_dims)
        bad = [d for d in observed_dims if not 0 <= int(d) < self.dim]
        if bad:
            raise PrimitiveError(f"dim {bad[0]} is not one of the ProMP's {self.dim} dims", "observed_dims",
                                 f"pass dims in 0..{self.dim - 1}")
        values = checks.finite_array(values, "values", fix="condition only on observed (finite) values")
        if values.size != phases.shape[0] * len(observed_dims):
            raise PrimitiveError(f"has {values.size} numbers, expected {phases.shape[0]} phase(s) x {len(observed_dims)} "
                                 f"dims", "values", "pass (n_phases, len(observed_dims)) values")
        y = values.reshape(-1)
        H = self.psi(phases, observed_dims)
        S = self.cov_w
        SH = S @ H.T
        G = H @ SH + (self.noise if noise is None else noise) * np.eye(H.shape[0])
        K = np.linalg.solve(G, SH.T).T
        mean = self.mean_w + K @ (y - H @ self.mean_w)
        cov = S - K @ SH.T
        return replace(self, mean_w=mean, cov_w=0.5 * (cov + cov.T))

    def via_point(self, phase: float, value: np.ndarray, noise: float | None = None) -> "ProMP":
        """Pass through ``value`` (all D dims) at ``phase``."""
        return self.condition(range(self.dim), np.asarray(value).reshape(1, -1), phase, noise)

    def mean_trajectory(self, n_steps: int | None = None) -> np.ndarray:
        phases = np.linspace(0.0, 1.0, n_steps or self.n_steps)
        return (self.psi(phases) @ self.mean_w).reshape(phases.shape[0], self.dim)

    def trajectory_distribution(self, n_steps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Mean (T, D) and per-step covariance (T, D, D)."""
        phases = np.linspace(0.0, 1.0, n_steps or self.n_steps)
        mean = self.mean_trajectory(phases.shape[0])
        cov = np.empty((phases.shape[0], self.dim, self.dim))
        for i, ph in enumerate(phases):
            H = self.psi([ph])
            cov[i] = H @ self.cov_w @ H.T
        return mean, cov

    def sample(self, rng: np.random.Generator, n: int = 1, n_steps: int | None = None) -> np.ndarray:
        """``n`` trajectories (n, T, D) drawn from the weight distribution."""
        phases = np.linspace(0.0, 1.0, n_steps or self.n_steps)
        W = rng.multivariate_normal(self.mean_w, self.cov_w, size=n, method="cholesky")
        return (W @ self.psi(phases).T).reshape(n, phases.shape[0], self.dim)


@dataclass(frozen=True, eq=False)
class InteractionProMP:
    """Cooperative ProMP: one joint weight distribution over observed (person) and controlled
    (robot) dims. Observing the person's points gives the robot's trajectory distribution."""

    promp: ProMP
    observed: tuple[int, ...]  # dims of the person (e.g. shoulder, elbow, hand: 9)
    controlled: tuple[int, ...]  # dims of the robot (e.g. end-effector position: 3)

    kind = "interaction-promp"

    @classmethod
    def fit(cls, trajectories: Sequence[np.ndarray], observed: Sequence[int], n_basis: int = 15, ridge: float = 1e-6,
            reg: float = 1e-6, durations: Sequence[float] | None = None, dim_names: Sequence[str] = ()) -> "InteractionProMP":
        D = trajectories[0].shape[1]
        obs = tuple(int(i) for i in observed)
        ctrl = tuple(i for i in range(D) if i not in obs)
        if not obs or not ctrl:
            raise PrimitiveError("an interaction ProMP needs observed and controlled dims", "observed",
                                 f"observe some but not all of the {D} dims")
        return cls(ProMP.fit(trajectories, n_basis, ridge, reg, durations, dim_names), obs, ctrl)

    def condition(self, observed_dims: Sequence[int] | None, values: np.ndarray,
                  at_phase: float | Sequence[float] = 0.0, noise: float | None = None) -> "InteractionProMP":
        """Condition on the person's dims (``observed_dims`` None = all observed dims)."""
        dims = self.observed if observed_dims is None else tuple(observed_dims)
        return replace(self, promp=self.promp.condition(dims, values, at_phase, noise))

    def robot_distribution(self, n_steps: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        mean, cov = self.promp.trajectory_distribution(n_steps)
        c = list(self.controlled)
        return mean[:, c], cov[:, c][:, :, c]

    def mean_trajectory(self, n_steps: int | None = None) -> np.ndarray:
        """The robot's mean trajectory (T, len(controlled))."""
        return self.promp.mean_trajectory(n_steps)[:, list(self.controlled)]

    def sample(self, rng: np.random.Generator, n: int = 1, n_steps: int | None = None) -> np.ndarray:
        return self.promp.sample(rng, n, n_steps)[:, :, list(self.controlled)]
