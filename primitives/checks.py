"""Input checks for the public entry points of ``primitives`` (fit, generate, generate_online,
condition, load): one :class:`PrimitiveError` that names the argument, the demonstration or frame
index, and the fix, instead of a numpy error (or NaN trajectories) deep inside the numerics.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

# a frame's A with a condition number above this cannot be inverted reliably in float64
MAX_CONDITION = 1e10


class PrimitiveError(ValueError):
    """Bad input to a primitive. ``argument`` names the parameter (e.g. ``demos[3].t``,
    ``frames[1].A``), ``fix`` says what to change."""

    def __init__(self, message: str, argument: str | None = None, fix: str = ""):
        self.argument = argument
        self.message = message
        self.fix = fix
        text = f"{argument}: {message}" if argument else message
        super().__init__(text + (f" (fix: {fix})" if fix else ""))


def finite_array(value: Any, argument: str, shape: tuple[int | None, ...] | None = None,
                 fix: str = "pass finite numbers") -> np.ndarray:
    """``value`` as a float array of ``shape`` (None: any size on that axis), all finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise PrimitiveError(f"is not numeric ({type(value).__name__})", argument, "pass an array of numbers") from None
    if shape is not None and (arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape))):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + (",)" if len(shape) == 1 else ")")
        raise PrimitiveError(f"has shape {arr.shape}, expected {want}", argument, fix="pass an array of that shape")
    if not np.all(np.isfinite(arr)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(arr))[0])
        raise PrimitiveError(f"contains NaN or infinite values (first at index {bad})", argument, fix)
    return arr


def positive(value: Any, argument: str, fix: str) -> float:
    """A finite number > 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise PrimitiveError(f"must be a number, got {value!r}", argument, fix) from None
    if not np.isfinite(v) or v <= 0.0:
        raise PrimitiveError(f"must be a finite number > 0, got {value!r}", argument, fix)
    return v


def time_stamps(t: np.ndarray, argument: str) -> None:
    """Strictly increasing time stamps."""
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0))
        raise PrimitiveError(f"time stamps are not strictly increasing (t[{i}] = {t[i]:g}, t[{i + 1}] = {t[i + 1]:g})",
                             argument, "sort the samples by time and drop duplicates")


def invertible(A: np.ndarray, argument: str) -> None:
    """Frame matrices (..., D, D) that can be inverted: finite and well conditioned."""
    A = np.asarray(A, dtype=float)
    if not np.all(np.isfinite(A)):
        raise PrimitiveError("contains NaN or infinite values", argument, "pass the frame's rotation as finite numbers")
    cond = np.linalg.cond(A.reshape((-1,) + A.shape[-2:]))
    if np.any(~np.isfinite(cond) | (cond > MAX_CONDITION)):
        k = int(np.argmax(~np.isfinite(cond) | (cond > MAX_CONDITION)))
        where = f" (step {k})" if A.ndim > 2 else ""
        raise PrimitiveError(f"is singular{where}: a frame's A must be invertible (a rotation, or a rotation "
                             f"times a positive scale)", argument, "build the frame from a rotation matrix (pose_frame)")


def demonstrations(demos: Sequence, n_states: int | None = None) -> None:
    """What a TP-HSMM fit needs: finite data, increasing time, invertible frames, motion, and at least
    as many samples as states (and one demonstration with a sample per state)."""
    if len(demos) == 0:
        raise PrimitiveError("no demonstrations", "demos", "pass at least one Demonstration")
    for i, d in enumerate(demos):
        if d.n_steps < 2:
            raise PrimitiveError(f"has {d.n_steps} sample(s)", f"demos[{i}]", "record at least 2 samples")
        finite_array(d.t, f"demos[{i}].t", fix="re-record or drop that demonstration")
        finite_array(d.x, f"demos[{i}].x", fix="re-record or drop that demonstration, or interpolate the gaps")
        time_stamps(d.t, f"demos[{i}].t")
        finite_array(d.b, f"demos[{i}].frames b", fix="pass finite frame origins")
        for j in range(d.n_frames):
            invertible(d.A[j], f"demos[{i}].frames[{j}].A")
    X = np.concatenate([d.x for d in demos])
    if np.all(np.ptp(X, axis=0) <= 1e-12 * max(1.0, float(np.abs(X).max()))):
        raise PrimitiveError("every demonstration is the same motionless sample: there is nothing to learn",
                             "demos", "record demonstrations of the motion (and check the recording's units)")
    if n_states is not None:
        total = sum(d.n_steps for d in demos)
        if n_states > total:
            raise PrimitiveError(f"{n_states} states but only {total} samples in {len(demos)} demonstrations",
                                 "n_states", f"use at most {total} states, or states: auto")


def frames(frames: Sequence, n_frames: int, argument: str = "frames") -> None:
    """Frames handed to generate: the model's number, each invertible with finite origins."""
    if len(frames) != n_frames:
        raise PrimitiveError(f"the model has {n_frames} frames, {len(frames)} given", argument,
                             "pass one frame per model frame, in the model's order")
    for j, f in enumerate(frames):
        A, b = (f.A, f.b) if hasattr(f, "A") else (f[0], f[1])
        invertible(A, f"{argument}[{j}].A")
        finite_array(b, f"{argument}[{j}].b", fix="pass the frame's origin as finite numbers")
