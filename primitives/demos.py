"""Demonstration sets: time series of any dimension observed from P task frames.

A demonstration set on disk is a folder with ``manifest.yaml`` (what the data is,
who made it) and ``demos.npz`` (the arrays). Per demonstration ``i`` the NPZ holds

- ``t_i``: (T,) time stamps in seconds, strictly increasing,
- ``x_i``: (T, D) the state (position, then optionally velocity, orientation...),
- ``A_i``: (P, D, D) or (P, T, D, D) frame rotations, constant or per step,
- ``b_i``: (P, D) or (P, T, D) frame origins.

The manifest names the blocks of the state (``fields``: ordered name -> size, e.g.
``{position: 3, velocity: 3}``) and the frames (``frames: [start, target]``).

A frame acts on the whole state vector: for position + velocity the rotation is
block-diagonal ``diag(R, R)`` and the origin ``[o, 0]`` (velocities rotate but do
not translate). :meth:`Frame.lifted` builds that from a position-only frame.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .checks import PrimitiveError
from .frames import Frame, pose_frame, quat_left_matrix, rotation_quaternion, yaw_frame  # noqa: F401 (re-exported)

log = logging.getLogger(__name__)

FORMAT = "tamp-demos"
FORMAT_VERSION = 1
MANIFEST = "manifest.yaml"
DATA = "demos.npz"


class DemoFileError(ValueError):
    """A demonstration file cannot be used. ``key`` names the manifest key or NPZ array at fault."""

    def __init__(self, file: str | Path, message: str, fix: str = "", key: str | None = None):
        self.file = str(file)
        self.message = message
        self.fix = fix
        self.key = key
        text = f"{self.file}: {message}"
        if fix:
            text += f" (fix: {fix})"
        super().__init__(text)


def frame_arrays(frames: Any, T: int, D: int) -> tuple[np.ndarray, np.ndarray]:
    """Normalise frames to arrays A (P, T, D, D), b (P, T, D)."""
    if isinstance(frames, tuple) and len(frames) == 2 and isinstance(frames[0], np.ndarray) and frames[0].ndim in (3, 4):
        A, b = (np.asarray(frames[0], float), np.asarray(frames[1], float))
    else:
        As, bs = [], []
        for f in frames:
            if not isinstance(f, Frame) and np.asarray(f[0]).ndim == 2:  # a constant (A, b) pair
                f = Frame(f[0], f[1])
            if isinstance(f, Frame):
                f = f.lifted(D) if f.dim != D else f
                As.append(np.broadcast_to(f.A, (T, D, D)))
                bs.append(np.broadcast_to(f.b, (T, D)))
            else:  # per-step (A (T, D, D), b (T, D))
                a, bb = np.asarray(f[0], float), np.asarray(f[1], float)
                if a.ndim == 3 and a.shape[1] != D:
                    a = np.stack([Frame(ai, bi).lifted(D).A for ai, bi in zip(a, bb)])
                    bb = np.concatenate([bb, np.zeros((bb.shape[0], D - bb.shape[1]))], axis=1)
                As.append(a)
                bs.append(bb)
        A = np.stack(As) if As else np.zeros((0, T, D, D))
        b = np.stack(bs) if bs else np.zeros((0, T, D))
    if A.ndim == 3:  # constant: (P, D, D)
        A = np.broadcast_to(A[:, None], (A.shape[0], T) + A.shape[1:])
        b = np.broadcast_to(b[:, None], (b.shape[0], T) + b.shape[1:])
    if A.shape[1:] != (T, D, D) or b.shape[1:] != (T, D) or A.shape[0] != b.shape[0]:
        raise PrimitiveError(f"must be A (P, T, {D}, {D}) / b (P, T, {D}); got A {A.shape}, b {b.shape}", "frames",
                             "pass one Frame per task frame, or per-step (A, b) arrays")
    return np.ascontiguousarray(A), np.ascontiguousarray(b)


@dataclass(frozen=True, eq=False)
class Demonstration:
    """One demonstration: ``t`` (T,), ``x`` (T, D) and P frames.

    ``frames`` may be a list of :class:`Frame` (constant), a list of per-step
    ``(A (T, D, D), b (T, D))`` pairs, or a pair of arrays ``(A, b)`` shaped
    (P, [T,] D, D) / (P, [T,] D). Frames of the position size are lifted to D.
    """

    t: np.ndarray
    x: np.ndarray
    frames: Any = ()
    A: np.ndarray = field(init=False, repr=False)
    b: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float).reshape(-1)
        x = np.asarray(self.x, dtype=float)
        if x.ndim == 1:
            x = x[:, None]
        if x.ndim != 2 or x.shape[0] != t.shape[0]:
            raise PrimitiveError(f"must be (T, D) with T = len(t) = {t.shape[0]}, got {x.shape}", "Demonstration.x",
                                 "store one state row per time stamp")
        A, b = frame_arrays(self.frames, x.shape[0], x.shape[1])
        for name, arr in (("t", t), ("x", x), ("A", A), ("b", b)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "frames", tuple(Frame(A[j, 0], b[j, 0]) for j in range(A.shape[0])))

    @property
    def n_steps(self) -> int:
        return self.x.shape[0]

    @property
    def dim(self) -> int:
        return self.x.shape[1]

    @property
    def n_frames(self) -> int:
        return self.A.shape[0]

    @property
    def dt(self) -> float:
        return float(np.median(np.diff(self.t))) if self.t.shape[0] > 1 else 0.0

    @property
    def frames_constant(self) -> bool:
        return bool(np.allclose(self.A, self.A[:, :1]) and np.allclose(self.b, self.b[:, :1]))

    def frames_at(self, step: int) -> list[Frame]:
        return [Frame(self.A[j, step], self.b[j, step]) for j in range(self.n_frames)]

    def local(self) -> np.ndarray:
        """The data seen from every frame: (P, T, D), ``A_tj^-1 (x_t - b_tj)``."""
        diff = self.x[None] - self.b
        return np.linalg.solve(self.A, diff[..., None])[..., 0]


@dataclass(frozen=True)
class DemoSet:
    """Demonstrations of one primitive, with the names of the state blocks and frames."""

    demos: tuple[Demonstration, ...]
    fields: tuple[tuple[str, int], ...] = ()
    frame_names: tuple[str, ...] = ()
    meta: Mapping[str, Any] = field(default_factory=dict)
    source: str = "<memory>"

    def __post_init__(self) -> None:
        demos = tuple(self.demos)
        object.__setattr__(self, "demos", demos)
        if not demos:
            raise PrimitiveError("a DemoSet needs at least one demonstration", "demos", "pass one or more Demonstrations")
        D, P = demos[0].dim, demos[0].n_frames
        for i, d in enumerate(demos):
            if d.dim != D or d.n_frames != P:
                raise PrimitiveError(f"has D={d.dim}, P={d.n_frames}; demonstration 0 has D={D}, P={P}", f"demos[{i}]",
                                     "give every demonstration the same state blocks and frames")
        # no fields: the layout is unknown (the TP-HSMM then detects position + velocity itself)
        fields = tuple((str(k), int(v)) for k, v in self.fields)
        if fields and sum(v for _, v in fields) != D:
            raise PrimitiveError(f"fields {dict(fields)} add up to {sum(v for _, v in fields)}, the data has D={D}",
                                 "fields", "make the field sizes add up to the state's size")
        object.__setattr__(self, "fields", fields)
        names = tuple(self.frame_names) or tuple(f"frame{j}" for j in range(P))
        if len(names) != P:
            raise PrimitiveError(f"{len(names)} frame names for {P} frames", "frame_names", "name every frame once")
        object.__setattr__(self, "frame_names", names)

    def __len__(self) -> int:
        return len(self.demos)

    def __iter__(self):
        return iter(self.demos)

    def __getitem__(self, i):
        return self.demos[i]

    @property
    def dim(self) -> int:
        return self.demos[0].dim

    @property
    def n_frames(self) -> int:
        return self.demos[0].n_frames

    def block(self, name: str) -> slice | None:
        """Columns of the state block ``name`` (None when absent)."""
        start = 0
        for k, v in self.fields:
            if k == name:
                return slice(start, start + v)
            start += v
        return None

    def without(self, index: int) -> "DemoSet":
        """The set with demonstration ``index`` left out (leave-one-out)."""
        rest = self.demos[:index] + self.demos[index + 1:]
        return DemoSet(rest, self.fields, self.frame_names, self.meta, self.source)

    def with_velocity(self) -> "DemoSet":
        """Position-only demonstrations with the velocity (finite differences in time) appended;
        the frames are lifted so they rotate the velocity too."""
        if self.fields and [k for k, _ in self.fields] != ["position"]:
            raise ValueError(f"with_velocity needs position-only demonstrations, the fields are {dict(self.fields)}")
        D = self.dim
        out = []
        for d in self.demos:
            v = np.gradient(d.x, d.t, axis=0)
            A = np.zeros(d.A.shape[:2] + (2 * D, 2 * D))
            A[..., :D, :D] = d.A
            A[..., D:, D:] = d.A
            b = np.concatenate([d.b, np.zeros_like(d.b)], axis=-1)
            out.append(Demonstration(d.t, np.hstack([d.x, v]), (A, b)))
        return DemoSet(tuple(out), (("position", D), ("velocity", D)), self.frame_names, self.meta, self.source)


# ----------------------------------------------------------------------------- files

def _read_manifest(path: Path) -> Mapping[str, Any]:
    # the safe reader needs pyyaml (a project dependency); imported here so the numeric core needs numpy/scipy only
    from safeio import LIMITS, InputProblem, load_yaml_text, read_text

    try:
        data = load_yaml_text(read_text(path, "manifest", LIMITS.max_text_bytes), path)
    except InputProblem as exc:
        if "not found" in exc.message:
            raise DemoFileError(path, "manifest not found", f"create {MANIFEST} next to {DATA} (see primitives.demos)") from None
        raise DemoFileError(exc.file, f"{exc}", exc.fix) from None
    if not isinstance(data, Mapping):
        raise DemoFileError(path, "manifest must be a mapping (key: value lines)", "see primitives.demos for the keys")
    return data


MAX_SAMPLES = 5_000_000  # values of one demonstration: learning time grows with it


def _check_finite(file: Path, key: str, arr: np.ndarray) -> None:
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise DemoFileError(file, f"{key} contains NaN or infinite values (first at index {tuple(int(i) for i in bad)})",
                            "re-record or drop that demonstration, or interpolate the missing samples", key)


def load_demos(path: str | Path, manifest: Mapping[str, Any] | None = None) -> DemoSet:
    """Load and validate a demonstration folder (or its manifest file).

    ``manifest`` may be passed already parsed (the tamp side does, to keep line numbers).
    Raises :class:`DemoFileError` naming the file, the key and a fix.
    """
    from safeio import ArraySpec, InputProblem, confined, read_npz

    path = Path(path)
    folder = path.parent if path.suffix in (".yaml", ".yml") else path
    mpath = path if path.suffix in (".yaml", ".yml") else folder / MANIFEST
    if not folder.is_dir():
        raise DemoFileError(folder, "demonstration folder not found", "check the demos: path in the domain")
    if manifest is not None and not isinstance(manifest, Mapping):
        raise DemoFileError(mpath, "manifest must be a mapping (key: value lines)", "see primitives.demos for the keys")
    man = dict(manifest) if manifest is not None else dict(_read_manifest(mpath))
    if man.get("format", FORMAT) != FORMAT:
        raise DemoFileError(mpath, f"format is {man.get('format')!r}, expected {FORMAT!r}", f"set format: {FORMAT}", "format")
    version = man.get("format_version", FORMAT_VERSION)
    if version != FORMAT_VERSION:
        raise DemoFileError(mpath, f"format_version {version!r} is not supported (this reader knows {FORMAT_VERSION})",
                            "regenerate the demonstrations with this version of primitives.teacher", "format_version")
    n_demos = man.get("n_demos")
    if not isinstance(n_demos, int) or isinstance(n_demos, bool) or n_demos < 1:
        raise DemoFileError(mpath, f"n_demos must be a positive integer, got {n_demos!r}", "set n_demos: <count>", "n_demos")
    fields_raw = man.get("fields")
    if not isinstance(fields_raw, Mapping) or not fields_raw:
        raise DemoFileError(mpath, "fields must map block names to sizes, e.g. {position: 3, velocity: 3}",
                            "add fields: {position: 3, velocity: 3}", "fields")
    fields = []
    for k, v in fields_raw.items():
        if not isinstance(v, int) or isinstance(v, bool) or v < 1:
            raise DemoFileError(mpath, f"field {k!r} has size {v!r}; sizes are positive integers", "fix the size", "fields")
        fields.append((str(k), v))
    D = sum(v for _, v in fields)
    frame_names = man.get("frames", [])
    if not isinstance(frame_names, (list, tuple)) or not all(isinstance(n, str) for n in frame_names):
        raise DemoFileError(mpath, "frames must be a list of frame names", "write frames: [start, target]", "frames")
    P = len(frame_names)
    try:
        dpath, _ = confined(str(man.get("data", DATA)), folder, mpath, None, "data")
        arrays = read_npz(dpath, "demonstration data", default=ArraySpec(finite=False))  # checked below, by index
    except InputProblem as exc:
        if "not found" in exc.message:
            raise DemoFileError(exc.file, "demonstration data not found",
                                "generate it (python -m primitives.teacher) or fix data:", "data") from None
        raise DemoFileError(exc.file, exc.message, exc.fix, "data") from None
    found = sorted(int(k[2:]) for k in arrays if k.startswith("x_") and k[2:].isdigit())
    if len(found) != n_demos or found != list(range(n_demos)):
        raise DemoFileError(dpath, f"manifest says n_demos: {n_demos}, the data holds {len(found)} demonstrations "
                            f"(x_0 ... x_{len(found) - 1})", "make n_demos match the data or regenerate it", "n_demos")
    demos = []
    for i in range(n_demos):
        keys = {k: f"{k}_{i}" for k in ("t", "x", "A", "b")}
        for k in ("t", "x") + (("A", "b") if P else ()):
            if keys[k] not in arrays:
                raise DemoFileError(dpath, f"array {keys[k]} is missing", "regenerate the file", keys[k])
        t, x = arrays[keys["t"]].astype(float), arrays[keys["x"]].astype(float)
        if t.size * max(D, 1) > MAX_SAMPLES:
            raise DemoFileError(dpath, f"demonstration {i} has {t.size:,} samples of {D} values; the limit is "
                                f"{MAX_SAMPLES:,} values", "downsample the demonstration", keys["t"])
        if x.ndim != 2 or x.shape[1] != D:
            raise DemoFileError(dpath, f"{keys['x']} has shape {x.shape}, expected (T, {D}) from fields {dict(fields)}",
                                "fix fields in the manifest or the data", keys["x"])
        if t.shape != (x.shape[0],):
            raise DemoFileError(dpath, f"{keys['t']} has shape {t.shape}, expected ({x.shape[0]},) like {keys['x']}",
                                "store one time stamp per sample", keys["t"])
        if x.shape[0] < 2:
            raise DemoFileError(dpath, f"demonstration {i} has {x.shape[0]} samples", "record at least 2 samples", keys["x"])
        for k, arr in (("t", t), ("x", x)):
            _check_finite(dpath, keys[k], arr)
        if np.any(np.diff(t) <= 0):
            raise DemoFileError(dpath, f"{keys['t']} is not strictly increasing", "sort the samples by time", keys["t"])
        if P:
            A, b = arrays[keys["A"]].astype(float), arrays[keys["b"]].astype(float)
            T = x.shape[0]
            ok = (A.shape in ((P, D, D), (P, T, D, D)) and b.shape in ((P, D), (P, T, D)) and A.ndim == b.ndim + 1)
            if not ok:
                raise DemoFileError(dpath, f"{keys['A']} {A.shape} / {keys['b']} {b.shape} do not fit {P} frames "
                                    f"({', '.join(frame_names)}) of a {D}-D state: expected ({P}, [T,] {D}, {D}) / ({P}, [T,] {D})",
                                    "make frames in the manifest match the data", keys["A"])
            _check_finite(dpath, keys["A"], A)
            _check_finite(dpath, keys["b"], b)
            if np.any(np.abs(np.linalg.det(A)) < 1e-9):
                raise DemoFileError(dpath, f"{keys['A']} holds a singular frame rotation", "store rotation matrices", keys["A"])
            frames = (A, b)
        else:
            frames = ()
        demos.append(Demonstration(t, x, frames))
    meta = {k: v for k, v in man.items() if k not in ("fields", "frames", "n_demos")}
    return DemoSet(tuple(demos), tuple(fields), tuple(frame_names), meta, str(folder))


def save_demos(demos: DemoSet, folder: str | Path, extra: Mapping[str, Any] | None = None) -> Path:
    """Write ``manifest.yaml`` + ``demos.npz``; frames are stored constant when they are."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    arrays: dict[str, np.ndarray] = {}
    for i, d in enumerate(demos):
        arrays[f"t_{i}"] = d.t
        arrays[f"x_{i}"] = d.x
        if d.n_frames:
            const = d.frames_constant
            arrays[f"A_{i}"] = d.A[:, 0] if const else d.A
            arrays[f"b_{i}"] = d.b[:, 0] if const else d.b
    _write_atomic(folder / DATA, lambda f: np.savez_compressed(f, **arrays))
    man: dict[str, Any] = {"format": FORMAT, "format_version": FORMAT_VERSION}
    man.update({k: v for k, v in dict(demos.meta).items() if k not in ("format", "format_version", "data")})
    man.update(dict(extra or {}))
    man.update({"n_demos": len(demos), "fields": dict(demos.fields or (("state", demos.dim),)), "frames": list(demos.frame_names), "data": DATA})
    text = _dump_manifest(man).encode("utf-8")
    _write_atomic(folder / MANIFEST, lambda f: f.write(text))  # after the data: a reader sees old or new, whole
    return folder


def _write_atomic(path: Path, write: Any) -> None:
    """``write(file)`` into a temporary file of its own in ``path``'s folder, then one rename onto ``path``."""
    import os
    import tempfile

    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            write(f)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _scalar(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    text = str(v)
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _dump_manifest(man: Mapping[str, Any]) -> str:
    """A small, human-readable YAML writer for flat manifests (no pyyaml needed to write)."""
    lines = ["# Demonstration set (see primitives/demos.py for the format)"]
    for k, v in man.items():
        if isinstance(v, Mapping):
            lines.append(f"{k}: {{" + ", ".join(f"{a}: {_scalar(b)}" for a, b in v.items()) + "}")
        elif isinstance(v, (list, tuple)):
            lines.append(f"{k}: [" + ", ".join(_scalar(a) for a in v) + "]")
        else:
            lines.append(f"{k}: {_scalar(v)}")
    return "\n".join(lines) + "\n"
