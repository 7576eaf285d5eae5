"""Save and load fitted primitives as NPZ with a format version.

Every file holds ``format_version``, ``kind`` (``tp-hsmm``, ``promp``, ``interaction-promp``),
a JSON ``meta`` string (hyperparameters, names, and whatever the caller adds, e.g. the
demonstration hash the learning cache checks) and the model's arrays. No pickles.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from .checks import PrimitiveError
from .hsmm import DurationModel
from .promp import InteractionProMP, ProMP
from .tphsmm import TPHSMM, Layout
from .tpgmm import TPGMMParams

FORMAT_VERSION = 1


class ModelFormatError(PrimitiveError):
    """A model file that this version cannot read (unknown version or kind, missing arrays)."""


Model = TPHSMM | ProMP | InteractionProMP


def _promp_arrays(p: ProMP, prefix: str = "") -> dict[str, np.ndarray]:
    return {prefix + "mean_w": p.mean_w, prefix + "cov_w": p.cov_w}


def _promp_meta(p: ProMP) -> dict:
    return {"n_basis": p.n_basis, "dim": p.dim, "noise": p.noise, "duration": p.duration, "n_steps": p.n_steps,
            "dim_names": list(p.dim_names)}


def save_model(model: Model, path: str | Path, extra: Mapping[str, Any] | None = None) -> Path:
    """Write ``model`` to ``path`` (.npz). ``extra`` is stored in the JSON meta."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    meta: dict[str, Any] = {"extra": dict(extra or {})}
    if isinstance(model, TPHSMM):
        model._check_fitted()
        p, d = model.params, model.durations
        arrays = {"priors": p.priors, "mu": p.mu, "sigma": p.sigma, "history": p.history, "loglik": p.loglik,
                  "dur_mean": d.mean, "dur_std": d.std, "trans": d.trans, "init": d.init}
        lay = model.layout
        meta.update(hyper=model.hyper(), dt=model.dt, frame_names=list(model.frame_names),
                    layout=[lay.n_pos, lay.has_velocity, lay.n_extra, lay.orientation], scale=list(model.scale))
    elif isinstance(model, InteractionProMP):
        arrays = _promp_arrays(model.promp)
        meta.update(promp=_promp_meta(model.promp), observed=list(model.observed), controlled=list(model.controlled))
    elif isinstance(model, ProMP):
        arrays = _promp_arrays(model)
        meta.update(promp=_promp_meta(model))
    else:
        raise TypeError(f"cannot save a {type(model).__name__}")
    # a temporary name of its own in the target folder, then one rename: concurrent savers never share a
    # temporary file and a reader sees the old model or the whole new one, never a part
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez_compressed(f, format_version=np.array(FORMAT_VERSION), kind=np.array(model.kind),
                                meta=np.array(json.dumps(meta)), **arrays)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; the model is an ordinary file
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return path


def read_meta(path: str | Path) -> tuple[int, str, dict]:
    """(format_version, kind, meta) without building the model."""
    z = _arrays(path)
    if "format_version" not in z or "kind" not in z or "meta" not in z:
        raise ModelFormatError(f"{path}: not a primitive model file (no format_version / kind / meta)")
    try:
        meta = json.loads(str(z["meta"]))
        return int(z["format_version"]), str(z["kind"]), meta if isinstance(meta, dict) else {}
    except (ValueError, TypeError) as exc:
        raise ModelFormatError(f"{path}: cannot read model file ({exc})") from None


def _arrays(path: str | Path) -> dict[str, np.ndarray]:
    """Every array of a model file, read safely (no pickles, headers and finiteness checked)."""
    from safeio import ArraySpec, InputProblem, read_npz  # here: safeio brings pyyaml, the numeric core needs numpy only

    try:
        return read_npz(path, "model file", default=ArraySpec(text=True, finite=False))  # finiteness: load_model
    except InputProblem as exc:
        raise ModelFormatError(f"{path}: cannot read model file ({exc.message})") from None


def load_model(path: str | Path) -> Model:
    """Read a model written by :func:`save_model`; a file of another format version is an error."""
    version, kind, meta = read_meta(path)
    if version != FORMAT_VERSION:
        raise ModelFormatError(f"{path}: model format_version {version} is not supported (this code reads "
                               f"{FORMAT_VERSION}); refit it (tamp learn --force)")
    a = _arrays(path)
    bad = next((k for k, v in a.items() if v.dtype.kind == "f" and not np.all(np.isfinite(v))), None)
    if bad is not None:
        raise ModelFormatError(f"array {bad} holds NaN or infinite values", str(path), "refit it (tamp learn --force)")
    try:
        if kind == "tp-hsmm":
            h = meta["hyper"]
            m = TPHSMM(**h)
            m.params = TPGMMParams(a["priors"], a["mu"], a["sigma"], a["history"], a["loglik"])
            m.durations = DurationModel(a["dur_mean"], a["dur_std"], a["trans"], a["init"])
            m.layout = Layout(int(meta["layout"][0]), bool(meta["layout"][1]), int(meta["layout"][2]), bool(meta["layout"][3]))
            m.dt = float(meta["dt"])
            m.frame_names = tuple(meta["frame_names"])
            m.scale = (float(meta["scale"][0]), float(meta["scale"][1]))
            return m
        if kind in ("promp", "interaction-promp"):
            pm = meta["promp"]
            p = ProMP(a["mean_w"], a["cov_w"], int(pm["n_basis"]), int(pm["dim"]), float(pm["noise"]),
                      float(pm["duration"]), int(pm["n_steps"]), tuple(pm["dim_names"]))
            if kind == "promp":
                return p
            return InteractionProMP(p, tuple(meta["observed"]), tuple(meta["controlled"]))
    except (KeyError, IndexError, TypeError, ValueError) as exc:
        raise ModelFormatError(f"{path}: {kind} model is incomplete ({type(exc).__name__}: {exc}); refit it") from None
    raise ModelFormatError(f"{path}: unknown model kind {kind!r}")


def model_extra(path: str | Path) -> dict:
    """The ``extra`` mapping stored with the model (e.g. the demonstration hash)."""
    return dict(read_meta(path)[2].get("extra", {}))
