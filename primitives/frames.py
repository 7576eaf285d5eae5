"""Task frames: ``world = A @ local + b`` acting on the whole state vector.

For position + velocity the rotation is block-diagonal ``diag(R, R)`` and the origin
``[o, 0]`` (velocities rotate but do not translate); a quaternion block gets the
quaternion matrix of R (seed 002, the transformation T_t^j).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .checks import PrimitiveError


@dataclass(frozen=True, eq=False)
class Frame:
    """A task frame: ``world = A @ local + b``; ``A`` (D, D) invertible, ``b`` (D,)."""

    A: np.ndarray
    b: np.ndarray

    def __post_init__(self) -> None:
        A = np.array(self.A, dtype=float)
        b = np.array(self.b, dtype=float).reshape(-1)
        if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] != b.shape[0]:
            raise PrimitiveError(f"needs A (D, D) and b (D,), got A {A.shape} and b {b.shape}", "Frame",
                                 "pass a square rotation and an origin of the same size")
        A.setflags(write=False)
        b.setflags(write=False)
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "b", b)

    @property
    def dim(self) -> int:
        return self.b.shape[0]

    def lifted(self, dim: int) -> "Frame":
        """This frame acting on a state of ``dim`` = k * own dim (position, velocity, ...).

        Position gets the full transform; every further block is rotated only.
        """
        d = self.dim
        if dim == d:
            return self
        if dim % d:
            raise PrimitiveError(f"cannot lift a {d}-D frame to a {dim}-D state (not a multiple)", "frames",
                                 "pass frames of the position's size or of the model's state size")
        A = np.kron(np.eye(dim // d), self.A)
        b = np.concatenate([self.b, np.zeros(dim - d)])
        return Frame(A, b)

    def to_local(self, x: np.ndarray) -> np.ndarray:
        """Points (..., D) expressed in this frame."""
        return np.linalg.solve(self.A, (np.asarray(x) - self.b).T).T

    def to_world(self, x_local: np.ndarray) -> np.ndarray:
        return np.asarray(x_local) @ self.A.T + self.b


def quat_left_matrix(q: Sequence[float]) -> np.ndarray:
    """L(q) with ``q * p = L(q) p`` for quaternions (w, x, y, z)."""
    w, x, y, z = np.asarray(q, dtype=float)
    return np.array([[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]])


def rotation_quaternion(R: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) of a 3x3 rotation matrix, w >= 0."""
    R = np.asarray(R, dtype=float)
    w = np.sqrt(max(0.0, 1.0 + np.trace(R))) / 2.0
    if w > 1e-6:
        q = np.array([w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)])
    else:  # 180-degree rotation: take the axis from the largest diagonal entry
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        v = np.zeros(3)
        v[i] = np.sqrt(max(0.0, 1.0 + R[i, i] - R[j, j] - R[k, k])) / 2.0
        v[j] = (R[j, i] + R[i, j]) / (4 * v[i])
        v[k] = (R[k, i] + R[i, k]) / (4 * v[i])
        q = np.r_[(R[k, j] - R[j, k]) / (4 * v[i]), v]
    return q / np.linalg.norm(q)


def pose_frame(R: np.ndarray, origin: Sequence[float], fields: Sequence[tuple[str, int]]) -> Frame:
    """A frame on a state made of named blocks (seed 002): ``position`` gets ``R`` and the origin,
    ``velocity`` gets ``R``, a 4-D ``orientation`` (quaternion w, x, y, z) gets the quaternion
    matrix of R (local q = q_R^-1 * q), any other block is left as it is."""
    R = np.asarray(R, dtype=float)
    blocks, offset = [], []
    for name, size in fields:
        if name == "position":
            blocks.append(R)
            offset.append(np.asarray(origin, dtype=float))
        elif name == "velocity":
            blocks.append(R)
            offset.append(np.zeros(size))
        elif name == "orientation" and size == 4 and R.shape == (3, 3):
            blocks.append(quat_left_matrix(rotation_quaternion(R)))
            offset.append(np.zeros(4))
        else:
            blocks.append(np.eye(size))
            offset.append(np.zeros(size))
    D = sum(size for _, size in fields)
    A = np.zeros((D, D))
    i = 0
    for blk in blocks:
        n = blk.shape[0]
        A[i:i + n, i:i + n] = blk
        i += n
    return Frame(A, np.concatenate(offset))


def yaw_frame(position: Sequence[float], yaw: float, dim: int | None = None) -> Frame:
    """A frame rotated by ``yaw`` about the vertical axis at ``position`` (2-D or 3-D),
    lifted to ``dim`` (e.g. 6 for 3-D position + velocity)."""
    p = np.asarray(position, dtype=float)
    c, s = np.cos(yaw), np.sin(yaw)
    if p.shape[0] == 2:
        R = np.array([[c, -s], [s, c]])
    elif p.shape[0] == 3:
        R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    else:
        raise ValueError("yaw_frame needs a 2-D or 3-D position")
    f = Frame(R, p)
    return f.lifted(dim) if dim else f
