"""A recording (CSV export of end-effector and frame poses) -> a demonstration set (docs/teaching.md).

One row per sample, a header naming the columns::

    demo, t, x, y, z, [qw, qx, qy, qz,] NAME.x, NAME.y, NAME.z, NAME.qw, NAME.qx, NAME.qy, NAME.qz, ...

``demo`` numbers the demonstrations (rows of one demonstration together, in time order), ``t`` is
in seconds, ``x y z`` the end effector's position (m), ``qw qx qy qz`` its orientation (optional),
and every frame NAME (a tracked object: the foot, the hand) has its world pose per row. The
demonstrations get the frames ``start`` (world axes at the first end-effector position, unless the
recording has a frame called start) then the recorded ones in header order; velocity is the finite
difference of position. A frame that never moves is stored constant.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from primitives import DemoSet, Demonstration, pose_frame

from .errors import InputError

POSE = ("x", "y", "z", "qw", "qx", "qy", "qz")


def _quat_matrix(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _header(path: Path, header: list[str]) -> tuple[dict[str, int], bool, list[str]]:
    cols = {name.strip(): i for i, name in enumerate(header)}
    missing = [k for k in ("demo", "t", "x", "y", "z") if k not in cols]
    if missing:
        raise InputError.at(path, 1, 1, f"the header has no column {missing[0]!r}",
                            "name the columns demo, t, x, y, z[, qw, qx, qy, qz], then NAME.x ... NAME.qz per frame")
    ori = [k in cols for k in POSE[3:]]
    if any(ori) and not all(ori):
        raise InputError.at(path, 1, 1, "the end-effector orientation needs all of qw, qx, qy, qz", "add the missing columns")
    frames = []
    for name in header:
        base = name.strip().rsplit(".", 1)
        if len(base) == 2 and base[1] == "x" and base[0] not in frames:
            missing = [f"{base[0]}.{k}" for k in POSE if f"{base[0]}.{k}" not in cols]
            if missing:
                raise InputError.at(path, 1, header.index(name) + 1, f"frame {base[0]!r} has no column {missing[0]!r}",
                                    "record each frame's full pose: NAME.x, NAME.y, NAME.z, NAME.qw, NAME.qx, NAME.qy, NAME.qz")
            frames.append(base[0])
    if not frames:
        raise InputError.at(path, 1, 1, "the recording has no frame poses (columns NAME.x ... NAME.qz)",
                            "record the pose of the object the motion is about (e.g. hand.x ... hand.qz)")
    return cols, all(ori), frames


def read_recording(path: Path) -> DemoSet:
    """The demonstrations in a recording CSV; problems are InputErrors with line and column."""
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
    except OSError as exc:
        raise InputError.at(path, None, None, f"cannot read the recording ({exc.strerror})", "check the path") from None
    if len(rows) < 3:
        raise InputError.at(path, 1, 1, "a recording needs a header and at least two samples", "export the whole recording")
    cols, has_ori, names = _header(path, rows[0])
    values = np.empty((len(rows) - 1, len(rows[0])))
    for r, row in enumerate(rows[1:], start=2):
        if len(row) != len(rows[0]):
            raise InputError.at(path, r, 1, f"row has {len(row)} cells, the header {len(rows[0])}", "export complete rows")
        for c, cell in enumerate(row):
            try:
                values[r - 2, c] = float(cell)
            except ValueError:
                values[r - 2, c] = np.nan
            if not np.isfinite(values[r - 2, c]):
                raise InputError.at(path, r, c + 1, f"{rows[0][c].strip()} is {cell!r}, not a finite number",
                                    "drop or interpolate the missing sample")
    own_start = "start" in names
    frame_names = tuple(names if own_start else ["start"] + names)
    fields = (("position", 3), ("velocity", 3)) + ((("orientation", 4),) if has_ori else ())
    demos = []
    ids = values[:, cols["demo"]]
    for demo_id in dict.fromkeys(ids):
        idx = np.flatnonzero(ids == demo_id)
        line = int(idx[0]) + 2
        if idx.shape[0] < 2 or np.any(np.diff(idx) != 1):
            raise InputError.at(path, line, cols["demo"] + 1, f"demo {demo_id:g} has {idx.shape[0]} row(s) or is split",
                                "keep each demonstration's rows together, at least two")
        rec = values[idx]
        t = rec[:, cols["t"]]
        if np.any(np.diff(t) <= 0):
            bad = int(np.argmax(np.diff(t) <= 0)) + 1
            raise InputError.at(path, line + bad, cols["t"] + 1, f"t does not increase in demo {demo_id:g}",
                                "sort the rows by time and drop duplicates")
        pos = rec[:, [cols[k] for k in "xyz"]]
        parts = [pos, np.gradient(pos, t, axis=0)]
        if has_ori:
            q = rec[:, [cols[k] for k in POSE[3:]]]
            parts.append(q / np.linalg.norm(q, axis=1, keepdims=True))
        frames = [] if own_start else [pose_frame(np.eye(3), pos[0], fields)]
        for name in names:
            pose = rec[:, [cols[f"{name}.{k}"] for k in POSE]]
            norms = np.linalg.norm(pose[:, 3:], axis=1)
            if np.any(norms < 1e-6):
                k = int(np.argmax(norms < 1e-6))
                raise InputError.at(path, line + k, cols[f"{name}.qw"] + 1, f"frame {name!r} has a zero quaternion",
                                    "export unit quaternions (w, x, y, z)")
            steps = [pose_frame(_quat_matrix(p[3:]), p[:3], fields) for p in pose]
            if np.allclose(pose, pose[0]):
                frames.append(steps[0])
            else:
                frames.append((np.stack([f.A for f in steps]), np.stack([f.b for f in steps])))
        demos.append(Demonstration(t, np.hstack(parts), frames))
    return DemoSet(tuple(demos), fields, frame_names, {"recorded_from": path.name})
