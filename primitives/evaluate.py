"""Leave-one-out generalisation of a TP-HSMM: each held-out demonstration is reproduced from its
own frames and start only (the state sequence comes from the duration model; no peeking).

RMSE is over time: the reproduction is resampled onto the demonstration's length on normalised
time when their lengths differ. With an orientation block the rotation angle between the generated
and demonstrated quaternions is reported too (RMS over time, and at the end), in degrees. The spatial RMSE compares the two paths by arc length (timing
ignored); the final error is between the last points.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .demos import DemoSet, Demonstration, Frame
from .tphsmm import TPHSMM


def resample(x: np.ndarray, n: int) -> np.ndarray:
    """(T, d) -> (n, d) on normalised time."""
    if x.shape[0] == n:
        return x
    u, v = np.linspace(0, 1, x.shape[0]), np.linspace(0, 1, n)
    return np.stack([np.interp(v, u, x[:, j]) for j in range(x.shape[1])], axis=1)


def by_arc_length(x: np.ndarray, n: int = 300) -> np.ndarray:
    """The path (T, d) resampled at ``n`` points equally spaced along its length."""
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    u = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(u, s, x[:, j]) for j in range(x.shape[1])], axis=1)


def rms(a: np.ndarray, b: np.ndarray) -> float:
    """Root mean square of the Euclidean distance between matching rows."""
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def angle_deg(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Rotation angle (degrees) between matching rows of unit quaternions, whatever their signs."""
    dot = np.abs(np.sum(q1 * q2, axis=-1)) / (np.linalg.norm(q1, axis=-1) * np.linalg.norm(q2, axis=-1))
    return np.degrees(2.0 * np.arccos(np.clip(dot, 0.0, 1.0)))


def reproduce(model: TPHSMM, demo: Demonstration, n_pos: int | None = None):
    """``demo`` reproduced from its own frames and start only. The robot knows its tool's orientation:
    an oriented model starts from the demo's full state; otherwise from its position (at rest). Model
    selection scores candidates with this same start as the leave-one-out evaluation does."""
    n = n_pos or model.layout.n_pos
    return model.generate(demo.frames, demo.x[0] if model.layout.orientation else demo.x[0, :n])


def world_frame_only(demos: DemoSet) -> DemoSet:
    """The demonstrations with one identity frame: the baseline without task parameters."""
    D = demos.dim
    eye = Frame(np.eye(D), np.zeros(D))
    return DemoSet(tuple(Demonstration(d.t, d.x, [eye]) for d in demos), demos.fields, ("world",))


def leave_one_out(demos: DemoSet, make_model: Callable[[], TPHSMM] = lambda: TPHSMM(6),
                  n_pos: int | None = None) -> dict:
    """Mean / max RMSE, final-point error and spatial RMSE (metres, or the data's units) over folds,
    and the number of states each fold's model has (``make_model().fit`` may choose it, see
    :class:`primitives.selection.AutoStates`: it then sees the training demonstrations only)."""
    if n_pos is None:
        blk = demos.block("position")
        n_pos = blk.stop if blk is not None else None
    rmse, final, spatial, states, ori, ori_final = [], [], [], [], [], []
    for i in range(len(demos)):
        model = make_model().fit(demos.without(i))
        states.append(model.n_states)
        n = n_pos or model.layout.n_pos
        d = demos[i]
        tr = reproduce(model, d, n)
        rmse.append(rms(resample(tr.x, d.n_steps), d.x[:, :n]))
        final.append(float(np.linalg.norm(tr.x[-1] - d.x[-1, :n])))
        spatial.append(rms(by_arc_length(tr.x), by_arc_length(d.x[:, :n])))
        if model.layout.orientation:
            err = angle_deg(resample(tr.q, d.n_steps), d.x[:, model.layout.quaternion])
            ori.append(float(np.sqrt(np.mean(err ** 2))))
            ori_final.append(float(err[-1]))
    r = lambda v: round(float(v), 5)  # noqa: E731
    out = {"rmse_m": r(np.mean(rmse)), "rmse_max_m": r(np.max(rmse)), "final_error_m": r(np.mean(final)),
            "final_error_max_m": r(np.max(final)), "spatial_rmse_m": r(np.mean(spatial)), "folds": len(demos),
            "rmse_per_fold_m": [r(v) for v in rmse],
            "states_per_fold": states}
    if ori:
        out.update(orientation_rmse_deg=round(float(np.mean(ori)), 3), orientation_final_deg=round(float(np.mean(ori_final)), 3),
                   orientation_final_max_deg=round(float(np.max(ori_final)), 3))
    return out
