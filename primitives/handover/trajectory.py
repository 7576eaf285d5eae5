"""The seed's linear-Gaussian time-dependent trajectory: b Gaussian basis functions equally spaced in time.

A trajectory of ``d`` degrees of freedom is ``Psi @ W`` with ``W`` in R^{b x d} (no forcing function, unlike a
DMP). Executed from the robot's current position ``p0``, the motion blends from ``p0`` into the basis path with
a minimum-jerk ramp g(t): ``x(t) = (1 - g(t)) p0 + g(t) Psi(t) W``, so it starts at rest where the robot is and
ends at ``Psi(T) W`` in the person's frame. The basis functions are normalised (they sum to one at every t), so
adding a vector to every row of ``W`` shifts the whole path by it (conditioning on the observed hand).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def min_jerk(s: np.ndarray) -> np.ndarray:
    s = np.clip(s, 0.0, 1.0)
    return s ** 3 * (10.0 - 15.0 * s + 6.0 * s * s)


@dataclass(frozen=True)
class BasisTrajectory:
    """``n_basis`` normalised Gaussians over ``n_steps`` samples of a ``duration`` s motion."""

    n_basis: int
    n_steps: int = 100
    duration: float = 2.5
    width: float = 1.0  # standard deviation of each Gaussian in units of the centre spacing

    @property
    def dt(self) -> float:
        return self.duration / (self.n_steps - 1)

    @property
    def phase(self) -> np.ndarray:
        return np.linspace(0.0, 1.0, self.n_steps)

    @property
    def centres(self) -> np.ndarray:
        return np.linspace(0.0, 1.0, self.n_basis)

    def features(self) -> np.ndarray:
        """Psi, (n_steps, n_basis), rows summing to one."""
        spacing = 1.0 / max(1, self.n_basis - 1)
        sigma = self.width * spacing
        z = (self.phase[:, None] - self.centres[None, :]) / sigma
        g = np.exp(-0.5 * z * z)
        return g / g.sum(axis=1, keepdims=True)

    def ramp(self) -> np.ndarray:
        return min_jerk(self.phase / 0.6)  # reaches the basis path at 60 % of the motion

    def path(self, W: np.ndarray, p0: np.ndarray) -> np.ndarray:
        """x(t), (n_steps, d), from ``p0`` (d,) into ``Psi @ W``."""
        g = self.ramp()[:, None]
        return (1.0 - g) * np.asarray(p0, float)[None, :] + g * (self.features() @ W)

    def fit(self, paths: np.ndarray, ridge: float = 1e-6) -> np.ndarray:
        """Imitation: least-squares weights (n_demos, b, d) of demonstrated paths (n_demos, n_steps, d), each
        blended from its own first sample."""
        psi, g = self.features(), self.ramp()[:, None]
        A = g * psi
        lhs = A.T @ A + ridge * np.eye(self.n_basis)
        out = []
        for y in np.asarray(paths, float):
            rhs = A.T @ (y - (1.0 - g) * y[0][None, :])
            out.append(np.linalg.solve(lhs, rhs))
        return np.array(out)


def jerk_gram(traj: BasisTrajectory) -> np.ndarray:
    """Q (b x b): the squared jerk of the path ``traj.path(W, p0)`` is w^T Q w + (terms linear in w) per degree
    of freedom, w a column of W (third differences of the ramped basis functions, summed over time)."""
    A = np.diff(traj.ramp()[:, None] * traj.features(), n=3, axis=0) / traj.dt ** 3
    return A.T @ A * traj.dt


def time_correlation(n_basis: int, length: float) -> np.ndarray:
    """The Cholesky factor L of a squared-exponential correlation between basis centres (``length`` in
    phase units); ``length <= 0`` gives the identity (uncorrelated exploration)."""
    if length <= 0.0:
        return np.eye(n_basis)
    c = np.linspace(0.0, 1.0, n_basis)
    K = np.exp(-0.5 * ((c[:, None] - c[None, :]) / length) ** 2) + 1e-6 * np.eye(n_basis)
    return np.linalg.cholesky(K)
