"""The strap primitive: the primitive library's cooperative (interaction) ProMP over the person's pose
and the robot's joint path, conditioned on the observed pose (CoProMP, as in the paper).

Each demonstration is the robot's joint path (T, 7) taught for one pose of the person; the pose is
stacked onto every step as 9 observed dims, so one Gaussian over the basis weights couples the two.
Conditioning on the observed pose at phase 0 gives the robot's mean joint path for that pose.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

POSE_DIMS = 9


@dataclass(frozen=True)
class StrapPrimitive:
    promp: object  # primitives.promp.InteractionProMP
    n_steps: int
    pose_noise: float  # std of the observed pose (metres) used when conditioning

    @classmethod
    def fit(cls, poses: np.ndarray, trajectories: np.ndarray, n_basis: int = 6, pose_noise: float = 0.02) -> "StrapPrimitive":
        """``poses`` (N, 9), ``trajectories`` (N, T, 7) in joint space."""
        from primitives.promp import InteractionProMP

        t = trajectories.shape[1]
        stacked = [np.hstack([np.repeat(p[None], t, axis=0), q]) for p, q in zip(poses, trajectories)]
        names = [f"{j}_{a}" for j in ("shoulder", "elbow", "hand") for a in "xyz"] + [f"q{i + 1}" for i in range(7)]
        promp = InteractionProMP.fit(stacked, observed=range(POSE_DIMS), n_basis=n_basis, dim_names=names)
        return cls(promp, t, pose_noise)

    @classmethod
    def load(cls, demos: Path) -> "StrapPrimitive":
        with np.load(demos) as a:
            return cls.fit(a["poses"], a["trajectories"])

    def condition(self, pose: np.ndarray) -> np.ndarray:
        """The robot's mean joint path (T, 7) given the person's pose."""
        given = self.promp.condition(None, np.asarray(pose, dtype=float)[None], at_phase=0.0,
                                     noise=self.pose_noise ** 2)
        return given.mean_trajectory(self.n_steps)
