"""The strap primitive: the primitive library's cooperative (interaction) ProMP over the person's pose
and the robot's joint path, conditioned on the observed pose (CoProMP, as in the paper).

Each demonstration is the robot's joint path (T, 7) taught for one pose of the person; the pose is
stacked onto every step as 9 observed dims, so one Gaussian over the basis weights couples the two.
Conditioning on the observed pose at phase 0 gives the robot's mean joint path for that pose.

The teacher demonstrates in two postures (arm raised to the side, arm hanging): the two motions are
different families (one Gaussian over both reproduced only 16 of 23 demonstrations), so each posture
gets its own CoProMP and EXECUTE runs the one whose demonstrated poses are closest to the observed
pose (Mahalanobis distance under each set's pose Gaussian). A person who cannot raise the arm can
then still be helped where the hanging-arm motion is feasible.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from safeio import ArraySpec, InputProblem, read_npz

from ..errors import InputError

POSE_DIMS = 9
POSE_FLOOR = 0.03  # metres: pose std floor for the selection (the shoulder height never varies)


@dataclass(frozen=True)
class _Family:
    promp: object  # primitives.promp.InteractionProMP
    mean: np.ndarray  # (9,) mean demonstrated pose
    precision: np.ndarray  # (9, 9) inverse of the (floored) pose covariance

    def distance(self, pose: np.ndarray) -> float:
        d = pose - self.mean
        return float(np.sqrt(d @ self.precision @ d))


def _fit_family(poses: np.ndarray, trajectories: np.ndarray, n_basis: int) -> _Family:
    from primitives.promp import InteractionProMP

    t = trajectories.shape[1]
    stacked = [np.hstack([np.repeat(p[None], t, axis=0), q]) for p, q in zip(poses, trajectories)]
    names = [f"{j}_{a}" for j in ("shoulder", "elbow", "hand") for a in "xyz"] + [f"q{i + 1}" for i in range(7)]
    promp = InteractionProMP.fit(stacked, observed=range(POSE_DIMS), n_basis=n_basis, dim_names=names)
    cov = np.cov(poses.T) + POSE_FLOOR ** 2 * np.eye(POSE_DIMS)
    return _Family(promp, poses.mean(axis=0), np.linalg.inv(cov))


@dataclass(frozen=True)
class StrapPrimitive:
    families: tuple[_Family, ...]
    n_steps: int
    pose_noise: float  # std of the observed pose (metres) used when conditioning

    @classmethod
    def fit(cls, poses: np.ndarray, trajectories: np.ndarray, n_basis: int = 6, pose_noise: float = 0.02,
            groups: np.ndarray | None = None) -> "StrapPrimitive":
        """``poses`` (N, 9), ``trajectories`` (N, T, 7) in joint space; ``groups`` (N,) labels the
        demonstration set (posture) of each demonstration, one CoProMP per set (default: one set)."""
        poses, trajectories = np.asarray(poses, dtype=float), np.asarray(trajectories, dtype=float)
        groups = np.zeros(len(poses), dtype=int) if groups is None else np.asarray(groups)
        fams = tuple(_fit_family(poses[groups == g], trajectories[groups == g], n_basis) for g in np.unique(groups))
        return cls(fams, trajectories.shape[1], pose_noise)

    @classmethod
    def load(cls, demos: Path) -> "StrapPrimitive":
        a = read_strap_demos(demos)
        return cls.fit(a["poses"], a["trajectories"], groups=a.get("posture"))

    def family(self, pose: np.ndarray) -> int:
        """Which demonstration set's CoProMP runs at ``pose``: the one with the nearest pose distribution."""
        pose = np.asarray(pose, dtype=float)
        return int(np.argmin([f.distance(pose) for f in self.families]))

    def condition(self, pose: np.ndarray) -> np.ndarray:
        """The robot's mean joint path (T, 7) given the person's pose."""
        pose = np.asarray(pose, dtype=float)
        given = self.families[self.family(pose)].promp.condition(None, pose[None], at_phase=0.0,
                                                                  noise=self.pose_noise ** 2)
        return given.mean_trajectory(self.n_steps)


def read_strap_demos(path: Path) -> dict[str, np.ndarray]:
    """The strap demonstrations: ``poses`` (N, 9), ``trajectories`` (N, T, 7), optional ``posture`` (N,)."""
    try:
        a = read_npz(path, "strap demonstrations", {"poses": ArraySpec(shape=(None, 9)),
                                                    "trajectories": ArraySpec(shape=(None, None, 7))})
    except InputProblem as exc:
        raise InputError.at(exc.file, None, None, exc.message, exc.fix) from None
    n = len(a["poses"])
    if n < 2 or len(a["trajectories"]) != n or ("posture" in a and a["posture"].shape != (n,)):
        raise InputError.at(path, None, None, f"poses, trajectories and posture must hold the same >= 2 "
                            f"demonstrations (poses {a['poses'].shape}, trajectories {a['trajectories'].shape})",
                            "regenerate them: python -m tamp.request_mdp.datagen")
    return a
