"""A minimal cooperative (interaction) ProMP: robot joint trajectories jointly Gaussian with the pose.

Each demonstration is a joint-space trajectory with the person's 9-D pose it was taught for. The
trajectory is projected on normalised Gaussian basis functions over the phase; the weights and the
pose are stacked and modelled as one Gaussian. Conditioning on an observed pose (Gaussian
conditioning) gives the distribution of the robot's trajectory for that pose, as in CoProMP.

Written here because primitives/ had no InteractionProMP when this kind needed one; meant to be
replaced by the primitive library's implementation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def basis(n_steps: int, n_basis: int, width: float | None = None) -> np.ndarray:
    """Normalised Gaussian basis (n_steps, n_basis) over phase 0..1."""
    phase = np.linspace(0.0, 1.0, n_steps)[:, None]
    centres = np.linspace(0.0, 1.0, n_basis)[None, :]
    h = width if width is not None else (1.0 / (n_basis - 1)) ** 2 / 2
    g = np.exp(-((phase - centres) ** 2) / (2 * h))
    return g / g.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class InteractionProMP:
    n_basis: int
    n_steps: int
    n_joints: int
    mean: np.ndarray  # (n_basis * n_joints + 9,)
    cov: np.ndarray
    pose_noise: float  # std of the observation of the pose when conditioning (metres)

    @classmethod
    def fit(cls, poses: np.ndarray, trajectories: np.ndarray, n_basis: int = 6, ridge: float = 1e-6,
            pose_noise: float = 0.02) -> "InteractionProMP":
        """``poses`` (N, 9), ``trajectories`` (N, T, J) in joint space."""
        n, t, j = trajectories.shape
        phi = basis(t, n_basis)
        gram = phi.T @ phi + ridge * np.eye(n_basis)
        weights = np.linalg.solve(gram, phi.T @ trajectories)  # (N, K, J) by ridge regression
        z = np.concatenate([weights.transpose(0, 2, 1).reshape(n, -1), poses], axis=1)
        mean = z.mean(axis=0)
        cov = np.cov(z, rowvar=False) + 1e-6 * np.eye(z.shape[1])
        return cls(n_basis, t, j, mean, cov, pose_noise)

    def condition(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Mean (T, J) trajectory and weight covariance given the observed ``pose``."""
        d = self.n_basis * self.n_joints
        mw, mx = self.mean[:d], self.mean[d:]
        sww, swx, sxx = self.cov[:d, :d], self.cov[:d, d:], self.cov[d:, d:]
        gain = np.linalg.solve(sxx + self.pose_noise ** 2 * np.eye(len(mx)), swx.T).T
        w = mw + gain @ (np.asarray(pose, dtype=float) - mx)
        cov = sww - gain @ swx.T
        phi = basis(self.n_steps, self.n_basis)
        return phi @ w.reshape(self.n_joints, self.n_basis).T, cov

    def to_arrays(self) -> dict[str, np.ndarray]:
        return {"promp_mean": self.mean, "promp_cov": self.cov,
                "promp_shape": np.array([self.n_basis, self.n_steps, self.n_joints]),
                "promp_pose_noise": np.array(self.pose_noise)}

    @classmethod
    def from_arrays(cls, a) -> "InteractionProMP":
        k, t, j = (int(v) for v in a["promp_shape"])
        return cls(k, t, j, np.asarray(a["promp_mean"]), np.asarray(a["promp_cov"]), float(a["promp_pose_noise"]))
