"""`tamp learn`: fit every primitive a domain names from its demonstrations, with a cache.

A domain's ``primitives:`` section maps a primitive name to its spec::

    primitives:
      insert_shoe: {demos: demos/insert_shoe, model: tp-hsmm}            # states: auto (the default)
      grasp_cup: {demos: demos/grasp_cup, model: tp-hsmm, states: 6}     # a fixed number of states
      strap: {demos: demos/strap, model: promp, observed: [shoulder, elbow, hand], basis: 15}

``states: auto`` picks K per primitive by leave-one-out reproduction error over the
demonstrations (:mod:`primitives.selection` says why); the result and the candidates' scores are
reported, and a fixed K the data cannot support gets a warning.

Fitted models go to ``<domain>/cache/<primitive>.npz`` through the artefact store
(:mod:`tamp.artifacts`): keyed by a hash of the demonstration files, the spec with its defaults and
the model format, so a second run refits only what changed, and a truncated or edited cache is
reported and refitted.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

from primitives import DemoFileError, DemoSet, InteractionProMP, PrimitiveError, TPHSMM, load_demos, load_model, save_model
from primitives.demos import MANIFEST
from primitives.persistence import FORMAT_VERSION
from primitives.selection import AutoStates, Selection, support_warnings

from . import artifacts
from .errors import InputError, Problem
from .sdk import Progress
from .yamlsource import YMap, load_file, inside_domain

log = logging.getLogger(__name__)

MODELS = ("tp-hsmm", "promp")
SPEC_KEYS = {"demos", "model", "states", "reg", "control_weight", "init", "basis", "observed", "seed"}


@dataclass(frozen=True)
class LearnResult:
    name: str
    model: str
    cache: Path
    refit: bool  # False: the cached model was still valid
    seconds: float
    n_demos: int
    demo_hash: str
    plots: tuple[Path, ...] = ()
    states: str = ""  # how K was set, e.g. "K=6 (fixed)" or the auto selection's table
    warnings: tuple[str, ...] = ()

    def __str__(self) -> str:
        what = f"fitted in {self.seconds:.2f} s" if self.refit else "cached model is current"
        text = f"{self.name}: {self.model}, {self.n_demos} demonstrations, {what} -> {self.cache}"
        if self.states:
            text += f"\n  states: {self.states}"
        text += "".join(f"\n  warning: {w}" for w in self.warnings)
        if self.plots:
            text += f" (plots: {', '.join(p.name for p in self.plots)})"
        return text


def _spec_error(domain_dir: Path, spec: Mapping, key: str | None, message: str, fix: str) -> InputError:
    pos = spec.where(key) if isinstance(spec, YMap) else None
    return InputError.at(domain_dir / "domain.yaml", pos[0] if pos else None, pos[1] if pos else None, message, fix)


def _demo_dir(domain_dir: Path, name: str, spec: Mapping) -> Path:
    if not isinstance(spec, Mapping):
        raise InputError.at(domain_dir / "domain.yaml", None, None, f"primitive {name}: spec must be a mapping",
                            "write e.g. {demos: demos/NAME, model: tp-hsmm, states: 6}")
    unknown = sorted(set(spec) - SPEC_KEYS)
    if unknown:
        raise _spec_error(domain_dir, spec, unknown[0], f"primitive {name}: unknown key {unknown[0]!r}",
                          f"use only {', '.join(sorted(SPEC_KEYS))}")
    if "demos" not in spec:
        raise _spec_error(domain_dir, spec, None, f"primitive {name}: no demos: path", f"add demos: demos/{name}")
    model = spec.get("model", "tp-hsmm")
    if model not in MODELS:
        raise _spec_error(domain_dir, spec, "model", f"primitive {name}: unknown model {model!r}",
                          f"use one of {', '.join(MODELS)}")
    where = spec.where("demos") if isinstance(spec, YMap) else None
    return inside_domain(str(spec["demos"]), domain_dir / "domain.yaml", where, f"primitive {name}: demos")


def _load(demo_dir: Path) -> DemoSet:
    """Load demonstrations, turning file problems into InputErrors with manifest line numbers."""
    mpath = demo_dir / MANIFEST
    manifest = load_file(mpath, "demonstration manifest", finite=True) if mpath.exists() else None
    try:
        return load_demos(demo_dir, manifest)
    except DemoFileError as exc:
        pos = manifest.where(exc.key) if isinstance(manifest, YMap) and exc.key in manifest else None
        raise InputError(Problem(exc.file, pos[0] if pos else None, pos[1] if pos else None, exc.message, exc.fix)) from None


def check_demos(domain_dir: Path, specs: Mapping[str, Mapping]) -> None:
    """Read and check every primitive's demonstrations that are there (a missing folder only matters to
    the sim world, which says so); raises :class:`InputError` like ``tamp learn`` would."""
    for name, spec in specs.items():
        demo_dir = _demo_dir(domain_dir, name, spec)
        if demo_dir.is_dir():
            _load(demo_dir)


AUTO = "auto"
SELECTION = "leave-one-out reproduction RMSE, every candidate, v2"  # part of the cache key: a new criterion refits


def _tphsmm(spec: Mapping, n_states: int | None = None) -> TPHSMM:
    """The unfitted model a tp-hsmm spec asks for (defaults filled in; ``n_states`` for states: auto)."""
    states = spec.get("states", AUTO)
    return TPHSMM(n_states=int(n_states if n_states is not None else (6 if states == AUTO else states)),
                  reg=float(spec.get("reg", 1e-4)), init=str(spec.get("init", "time")),
                  control_weight=float(spec.get("control_weight", 1e-2)), seed=int(spec.get("seed", 0)))


def _demo_files(demo_dir: Path) -> list[Path]:
    return sorted(p for p in demo_dir.iterdir() if p.is_file() and p.suffix in (".yaml", ".npz"))


def _resolved(spec: Mapping) -> dict:
    resolved = {str(k): v for k, v in spec.items()}
    if spec.get("model", "tp-hsmm") == "tp-hsmm":
        resolved["hyper"] = _tphsmm(spec).hyper()
        if spec.get("states", AUTO) == AUTO:
            resolved["hyper"]["n_states"] = AUTO
            resolved["selection"] = SELECTION
    return resolved


def demo_hash(demo_dir: Path, spec: Mapping) -> str:
    """Hash of the demonstration files, the spec with its defaults resolved and the model format:
    any change means refit."""
    return artifacts.input_key(_demo_files(demo_dir), _resolved(spec), f"primitive {FORMAT_VERSION}")


def artifact(domain_dir: Path, name: str, spec: Mapping) -> artifacts.Artifact:
    """The cache entry of primitive ``name`` (its key is empty when the demonstration folder is missing)."""
    domain_dir = Path(domain_dir)
    demo_dir = _demo_dir(domain_dir, name, spec)
    digest = demo_hash(demo_dir, spec) if demo_dir.is_dir() else ""
    return artifacts.Artifact(domain_dir / "cache" / f"{name}.npz", f"primitive {name}", digest,
                              f"primitive {FORMAT_VERSION}")


@dataclass(frozen=True)
class Fitted:
    model: object
    states: str = ""  # how K was set
    warnings: tuple[str, ...] = ()


def _em_progress(progress: Progress | None, name: str, after_s: float = 2.0):
    """An EM callback that shows a bar once a fit has taken longer than ``after_s``."""
    if progress is None:
        return None
    t0 = time.perf_counter()

    def report(it: int, max_iter: int) -> None:
        if time.perf_counter() - t0 > after_s:
            progress.bar(f"{name}: EM iterations", it, max_iter)
    return report


def _fit_tphsmm(demos: DemoSet, spec: Mapping, name: str, domain_dir: Path, progress: Progress | None) -> Fitted:
    states = spec.get("states", AUTO)
    try:
        if states == AUTO:
            auto = AutoStates(lambda k: _tphsmm(spec, k))
            bar = (lambda done, total: progress.bar(f"{name}: choosing K", done, total)) if progress else None
            model = auto.fit(demos, bar)
            sel: Selection = auto.selection
            return Fitted(model, f"auto -> {sel.describe()}", sel.warnings)
        warnings = support_warnings(demos, int(states))
        model = _tphsmm(spec).fit(demos, _em_progress(progress, name))
        return Fitted(model, f"K={int(states)} (fixed)", warnings)
    except PrimitiveError as exc:
        key = "states" if exc.argument == "n_states" else "demos"
        raise _spec_error(domain_dir, spec, key if key in spec else None, f"primitive {name}: {exc.message}", exc.fix) from None


def fit_spec(demos: DemoSet, spec: Mapping, name: str = "?", domain_dir: Path = Path("."),
             progress: Progress | None = None) -> Fitted:
    """Fit the model a spec asks for."""
    model = spec.get("model", "tp-hsmm")
    if model == "tp-hsmm":
        if demos.n_frames == 0:
            raise _spec_error(domain_dir, spec, "model", f"primitive {name}: a tp-hsmm needs task frames, the demos have none",
                              "use model: promp, or record frames with the demonstrations")
        return _fit_tphsmm(demos, spec, name, domain_dir, progress)
    names = [k for k, _ in demos.fields]
    observed = [str(o) for o in spec.get("observed", [k for k in names if k != "position"])]
    missing = [o for o in observed if demos.block(o) is None]
    if missing:
        raise _spec_error(domain_dir, spec, "observed", f"primitive {name}: observed field {missing[0]!r} is not in the demos",
                          f"use fields of the demos: {', '.join(names)}")
    dims = [i for o in observed for i in range(demos.block(o).start, demos.block(o).stop)]
    return Fitted(InteractionProMP.fit([d.x for d in demos], dims, n_basis=int(spec.get("basis", 15)),
                                       durations=[d.t[-1] - d.t[0] for d in demos],
                                       dim_names=tuple(f"{k}{i}" for k, n in demos.fields for i in range(n))))


def _fit_and_save(art: artifacts.Artifact, demos: DemoSet, spec: Mapping, name: str, domain_dir: Path,
                  progress: Progress | None = None) -> Fitted:
    fitted = fit_spec(demos, spec, name, domain_dir, progress)
    for w in fitted.warnings:
        log.warning("primitive %s: %s", name, w)
    artifacts.save(art, lambda tmp: save_model(fitted.model, tmp, {"primitive": name}),
                   {"n_demos": len(demos), "states": fitted.states, "warnings": list(fitted.warnings)})
    return fitted


def stale_primitives(domain_dir: Path, specs: Mapping[str, Mapping]) -> list[str]:
    """The primitives ``tamp run`` would have to fit first, as "primitive NAME (reason)" lines
    ([] when every cache is current). Cheap: reads the sidecars and hashes files, fits nothing."""
    out = []
    for name, spec in specs.items():
        art = artifact(Path(domain_dir), str(name), spec)
        why = artifacts.problem(art) if art.key else "its demonstration folder is missing"
        if why is not None:
            out.append(f"{art.what} ({why})")
    return out


def load_primitive(domain_dir: Path, name: str, spec: Mapping, progress: Progress | None = None):
    """The fitted model of primitive ``name``, from the cache when it is current, else fitted
    (saying so through ``progress`` and the log) and cached."""
    domain_dir = Path(domain_dir)
    art = artifact(domain_dir, name, spec)
    say = progress.say if progress is not None else None
    model = artifacts.load(art, load_model, say) if art.key else None
    if model is None:
        demos = _load(_demo_dir(domain_dir, name, spec))
        if say is not None:
            say(f"fitting {art.what} ({len(demos)} demonstrations)")
        model = _fit_and_save(art, demos, spec, name, domain_dir, progress).model
    return model


def learn_domain(domain_dir: Path, specs: Mapping[str, Mapping], plot: bool = False, force: bool = False,
                 progress: Progress | None = None) -> list[LearnResult]:
    """Fit (or reuse) every primitive in ``specs``; optionally write PNGs to ``cache/plots``.
    ``progress`` gets a line per primitive and a bar over the primitives."""
    domain_dir = Path(domain_dir)
    progress = progress or Progress()
    results = []
    for i, (name, spec) in enumerate(specs.items()):
        demo_dir = _demo_dir(domain_dir, str(name), spec)
        if not demo_dir.is_dir():
            raise _spec_error(domain_dir, spec, "demos", f"primitive {name}: demonstration folder {demo_dir} not found",
                              f"generate it (python -m primitives.teacher) or fix demos: {spec['demos']}")
        art = artifact(domain_dir, str(name), spec)
        t0 = time.perf_counter()
        model = None if force else artifacts.load(art, load_model, progress.say)
        refit = model is None
        demos = _load(demo_dir) if refit or plot else None
        if refit:
            progress.say(f"fitting {name} ({len(demos)} demonstrations)")
            model = _fit_and_save(art, demos, spec, str(name), domain_dir, progress).model
        else:
            progress.say(f"{name}: cached model is current")
        seconds = time.perf_counter() - t0
        plots: tuple[Path, ...] = ()
        if plot:
            from primitives.plots import plot_primitive  # matplotlib only when asked for

            progress.say(f"plotting {name}")
            plots = tuple(plot_primitive(model, demos, domain_dir / "cache" / "plots", str(name)))
        side = artifacts.read_sidecar(art) or {}
        n = len(demos) if demos is not None else int(side.get("meta", {}).get("n_demos", 0) or 0)
        meta = side.get("meta", {})
        results.append(LearnResult(str(name), str(spec.get("model", "tp-hsmm")), art.path, refit, seconds, n, art.key, plots,
                                   str(meta.get("states", "")), tuple(str(w) for w in meta.get("warnings", ()))))
        progress.bar("primitives", i + 1, len(specs))
    return results
