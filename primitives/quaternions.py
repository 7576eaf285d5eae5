"""Sign-consistent unit quaternions in a Gaussian model.

q and -q are the same rotation, but a Gaussian over quaternion components sees them as opposite
points. A quaternion block (w, x, y, z) is therefore kept in one hemisphere wherever Gaussians are
estimated or multiplied: the demonstrations seen from each frame (:func:`align_views`), the frames'
world Gaussians of one state before their product (:func:`hemisphere_signs`), and consecutive
references along a generated motion (:func:`continuous_references`). Flipping the block's sign is
the linear map S = diag(1, ..., -1 on the block), so a Gaussian N(m, C) becomes N(S m, S C S).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .frames import Frame, quat_left_matrix, rotation_quaternion


def align_views(views: Sequence[np.ndarray], block: slice) -> list[np.ndarray]:
    """Local views (P, T, D) per demonstration with every frame's quaternions put in the hemisphere
    of that frame's mean quaternion in the first demonstration."""
    out = [v.copy() for v in views]
    for j in range(out[0].shape[0]):
        ref = _continuous(out[0][j, :, block]).mean(axis=0)
        for v in out:
            q = v[j, :, block]
            q[q @ ref < 0] *= -1.0
    return out


def _continuous(q: np.ndarray) -> np.ndarray:
    """A quaternion sequence (T, 4) without sign jumps between consecutive samples."""
    q = q.copy()
    for t in range(1, q.shape[0]):
        if q[t] @ q[t - 1] < 0:
            q[t] *= -1.0
    return q


def hemisphere_signs(means: np.ndarray, precisions: np.ndarray, block: slice) -> np.ndarray:
    """Signs (..., J) that put the J Gaussians' quaternion means (..., J, D) in the hemisphere of the
    most precise one (largest trace of its quaternion precision)."""
    q = means[..., block]
    sharp = np.trace(precisions[..., block, block], axis1=-2, axis2=-1)
    ref = np.take_along_axis(q, np.argmax(sharp, axis=-1)[..., None, None], axis=-2)
    return np.where(np.sum(q * ref, axis=-1) < 0, -1.0, 1.0)


def flip(mean: np.ndarray, cov: np.ndarray, signs: np.ndarray, block: slice) -> tuple[np.ndarray, np.ndarray]:
    """Gaussians (..., D), (..., D, D) with their quaternion block multiplied by ``signs`` (...)."""
    D = mean.shape[-1]
    s = np.ones(signs.shape + (D,))
    s[..., block] = signs[..., None]
    return mean * s, cov * s[..., :, None] * s[..., None, :]


def continuous_references(mean: np.ndarray, prec: np.ndarray, block: slice) -> tuple[np.ndarray, np.ndarray]:
    """Per-step references (T, D), (T, D, D) whose quaternion means never jump hemisphere."""
    signs = np.ones(mean.shape[0])
    prev = mean[0, block]
    for t in range(1, mean.shape[0]):
        if mean[t, block] @ prev < 0:
            signs[t] = -1.0
        prev = signs[t] * mean[t, block]
    return flip(mean, prec, signs, block)


def lift_pose_frame(frame: Frame, n_pos: int, has_velocity: bool, n_extra: int, orientation: bool) -> Frame:
    """A frame of the position's size (or position + velocity) acting on the whole model state:
    position gets A and b, velocity A, a quaternion block the quaternion matrix of A's rotation
    (local q = q_A^-1 * q), any other extra block is left as it is."""
    D = n_pos * (2 if has_velocity else 1) + n_extra
    if frame.dim == D:
        return frame
    if frame.dim not in (n_pos, 2 * n_pos):
        return frame.lifted(D)
    R = frame.A[:n_pos, :n_pos]
    A = np.zeros((D, D))
    A[:n_pos, :n_pos] = R
    if has_velocity:
        A[n_pos:2 * n_pos, n_pos:2 * n_pos] = R
    e = D - n_extra
    if orientation and n_pos == 3:
        A[e:, e:] = quat_left_matrix(rotation_quaternion(R))
    else:
        A[e:, e:] = np.eye(n_extra)
    b = np.zeros(D)
    b[:n_pos] = frame.b[:n_pos]
    return Frame(A, b)
