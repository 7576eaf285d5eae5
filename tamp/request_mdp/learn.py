"""`tamp learn domains/backpack`: stages 1 and 2 (and 3) of Dyna-Q, cached under the domain's cache/ folder.

The cache is an artefact of :mod:`tamp.artifacts`: its key hashes the data files and every YAML
setting that changes the result, so editing the domain or regenerating the data retrains; the same
inputs and seed give the same policy. A truncated or edited cache is reported and retrained.
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .. import artifacts
from ..sdk import Progress

from .models import (DisplacementModel, FourierFeatures, Stage1, SuccessClassifier, fit_stage1, fourier_features,
                     read_responses, require_data)
from .qlearn import CostModel, ExecuteCost, QFunction, Simulator, evaluate_model, new_q, train
from .spec import Spec

log = logging.getLogger(__name__)
CACHE_FORMAT = "request-mdp policy 3"  # change when the npz layout changes: old caches are then retrained
ARRAYS = ("theta", "mean", "scale", "weights", "offset", "report", "starts", "bandwidths", "requests", "clf_mean",
          "clf_scale", "clf_support", "clf_dual", "clf_scalars")


@dataclass(frozen=True)
class Trained:
    q: QFunction
    stage1: Stage1
    report: dict


def cache_key(spec: Spec, seed: int, p: int) -> str:
    require_data(spec)
    from .active import declared_limitations  # stage 3 draws candidates where these people's policies execute

    settings = [asdict(spec.learning), asdict(spec.models), asdict(spec.cost), spec.discount,
                spec.features.gamma, p, seed, list(spec.data.people), spec.actions,
                declared_limitations(spec) if spec.learning.active_labels > 0 else []]
    files = (Path(spec.data.responses), Path(spec.data.poses)) + ((Path(spec.data.stage3),) if spec.data.stage3 else ())
    return artifacts.input_key(files, settings, CACHE_FORMAT)


def _bar(progress: Progress | None) -> Progress:
    return progress if progress is not None else Progress()


def execute_cost(spec: Spec, s1: Stage1, exact: bool | None = None) -> ExecuteCost | None:
    exact = spec.learning.exact_execute if exact is None else exact
    costs = CostModel.of(spec)
    return ExecuteCost(s1.classifier, costs.success, costs.failed) if exact else None


def train_policy(spec: Spec, seed: int, p: int | None = None, iterations: int | None = None,
                 progress: Progress | None = None, stage1: Stage1 | None = None, exact: bool | None = None,
                 every: int = 2500, on_checkpoint: Callable[[int, QFunction], None] | None = None,
                 costs: dict[str, float] | None = None) -> Trained:
    """Fit stage 1 (unless given) and run stage 2 from the generator seeded with ``seed``, with the
    domain's costs overridden by ``costs`` (a person's declared limitation); ``progress`` gets the bar
    "stage 2 Q-learning" over the iterations."""
    progress = _bar(progress)
    rng = np.random.default_rng(seed)
    s1_seed = int(rng.integers(2 ** 31))  # drawn even when stage 1 is given, so the rest is the same
    s1 = stage1 if stage1 is not None else fit_stage1(spec, s1_seed)
    p = p or spec.features.p
    iterations = iterations or spec.learning.iterations
    # standardised on every recorded pose (both postures), not only the hanging-arm start poses
    rec = read_responses(spec.data.responses)
    features = fourier_features(rec.before[np.isin(rec.person, spec.data.people)], p, spec.features.gamma,
                                int(rng.integers(2 ** 31)))
    cost_model = CostModel.of(spec, costs)
    q = new_q(features, len(spec.actions), execute_cost(spec, s1, exact))

    def checkpoint(it: int, qf: QFunction) -> None:
        progress.bar("stage 2 Q-learning iterations", it, iterations)
        if on_checkpoint is not None:
            on_checkpoint(it, qf)

    t0 = time.process_time()
    train(q, Simulator.of(s1), cost_model, iterations, spec.learning.step_size, spec.learning.exploration,
          spec.learning.max_steps, rng, callback=checkpoint, every=min(every, iterations))
    seconds = time.process_time() - t0
    report = {"seed": seed, "p": p, "iterations": iterations, "train_cpu_seconds": round(seconds, 3),
              "request_costs": dict(zip(spec.requests_names, cost_model.requests)),
              "exact_execute": q.execute is not None,
              "kde_bandwidths": dict(zip(s1.displacements.requests, s1.displacements.bandwidths)),
              "svm": {"C": s1.classifier.C, "gamma": s1.classifier.gamma, "cv_accuracy": round(s1.classifier.cv_accuracy, 3)}}
    return Trained(q, s1, report)


def build(spec: Spec, progress: Progress | None = None) -> Trained:
    """Stages 1 and 2, then (when ``learning.active_labels`` > 0) stage 3 against the pybullet world:
    strap checks where the classifier is unsure refit it, and stage 2 is rerun on the refitted model
    (:mod:`.active`). ``progress`` gets the bars "stage 2 Q-learning iterations" and "stage 3 pybullet labels"."""
    progress = _bar(progress)
    trained = train_policy(spec, spec.learning.seed, progress=progress)
    labels = spec.learning.active_labels
    if labels <= 0:
        return trained
    from .active import refine
    from .simrefine import StrapCheck

    progress.say(f"stage 3: {labels} strap checks in pybullet where the classifier is unsure")
    check = StrapCheck(spec)
    try:
        s1, q, report = refine(spec, trained.stage1,
                               lambda s, costs=None: train_policy(spec, spec.learning.seed, stage1=s, costs=costs).q,
                               labels, spec.learning.active_batch, spec.learning.seed + 7, check,
                               on_label=lambda done, total: progress.bar("stage 3 pybullet labels", done, total))
    finally:
        check.close()
    log.info("stage 3 against pybullet: %s", report)
    c = s1.classifier  # the report's svm is the deployed (refitted) classifier's
    svm = {"C": c.C, "gamma": c.gamma, "cv_accuracy": round(c.cv_accuracy, 3)}
    return Trained(q, s1, {**trained.report, "svm": svm, "stage1_svm": trained.report["svm"], "active_learning": report})


def _arrays(trained: Trained) -> dict[str, np.ndarray]:
    f, s1 = trained.q.features, trained.stage1
    c, d = s1.classifier, s1.displacements
    disp = {f"disp_{i}": x for i, x in enumerate(d.samples)}
    return dict(theta=trained.q.theta, mean=f.mean, scale=f.scale, weights=f.weights, offset=f.offset,
                report=np.array(json.dumps(trained.report)), starts=s1.starts, bandwidths=np.array(d.bandwidths),
                requests=np.array(d.requests), clf_mean=c.mean, clf_scale=c.scale, clf_support=c.support,
                clf_dual=c.dual, clf_scalars=np.array([c.intercept, c.gamma, c.prob_a, c.prob_b, c.C, c.cv_accuracy]),
                **disp, **_labelled(s1))


def _labelled(s1: Stage1) -> dict[str, np.ndarray]:
    """The classifier's training labels, kept so it can be refitted or analysed without pybullet."""
    if s1.labelled is None:
        return {}
    poses, feasible = s1.labelled
    return {"labelled_poses": np.asarray(poses, dtype=float), "labelled_feasible": np.asarray(feasible, dtype=float)}


def _decode(a: dict) -> tuple[QFunction, dict, Stage1]:
    """The policy, its report and the stage-1 models from the arrays of a cache (KeyError, ValueError
    when they are incomplete: the store then reports the cache and it is retrained)."""
    f = FourierFeatures(a["mean"], a["scale"], a["weights"], a["offset"])
    q = QFunction(f, a["theta"].copy())
    if q.theta.shape[1] != f.weights.shape[1]:
        raise artifacts.ArtifactError(f"theta {q.theta.shape} does not fit {f.weights.shape[1]} features")
    requests = tuple(str(r) for r in a["requests"])
    disp = DisplacementModel(requests, tuple(a[f"disp_{i}"] for i in range(len(requests))),
                             tuple(float(b) for b in a["bandwidths"]))
    ic, g, pa, pb, C, acc = (float(v) for v in a["clf_scalars"])
    clf = SuccessClassifier(a["clf_mean"], a["clf_scale"], a["clf_support"], a["clf_dual"], ic, g, pa, pb, C, acc)
    labelled = (a["labelled_poses"], a["labelled_feasible"].astype(int)) if "labelled_poses" in a else None
    return q, json.loads(str(a["report"])), Stage1(disp, clf, a["starts"], labelled)


def _read(path: Path) -> tuple[QFunction, dict, Stage1]:
    return _decode(artifacts.read_npz(ARRAYS)(path))


def save(path: Path, trained: Trained) -> None:
    """The Q-function and the stage-1 models (so loading needs no refit) in one npz, written atomically
    (no sidecar: :func:`load_or_train` caches through :func:`artifact`)."""
    with artifacts.atomic_path(Path(path)) as tmp:
        artifacts.write_npz(_arrays(trained))(tmp)


def load_q(path: Path) -> tuple[QFunction, dict]:
    q, report, _ = _read(path)
    return q, report


def load_stage1(path: Path) -> Stage1:
    return _read(path)[2]


def artifact(spec: Spec, seed: int | None = None) -> artifacts.Artifact:
    """The cache entry of the policy of ``spec`` trained from ``seed`` (default: the learning seed)."""
    seed = spec.learning.seed if seed is None else seed
    p = spec.features.p
    return artifacts.Artifact(spec.root / "cache" / f"policy_p{p}_seed{seed}.npz",
                              f"{spec.name} request policy (p={p}, seed {seed})", cache_key(spec, seed, p), CACHE_FORMAT)


def cache_path(spec: Spec, seed: int | None = None) -> Path:
    return artifact(spec, seed).path


def stale(spec: Spec) -> list[str]:
    """What ``tamp run`` would have to train first, as "WHAT (reason)" lines ([] when the cached
    policy is current). Reads the cache's sidecar and hashes the data files; trains nothing."""
    art = artifact(spec)
    why = artifacts.problem(art)
    return [] if why is None else [f"{art.what} ({why})"]


def _train_and_save(spec: Spec, art: artifacts.Artifact, progress: Progress) -> Trained:
    trained = build(spec, progress=progress)
    ev = evaluate_model(trained.q, Simulator.of(trained.stage1), CostModel.of(spec), 2500, spec.learning.max_steps,
                        np.random.default_rng(spec.learning.seed + 1))
    trained = Trained(trained.q, trained.stage1, {**trained.report, "evaluation_in_model": ev.summary()})
    artifacts.save(art, artifacts.write_npz(_arrays(trained)), {"report": trained.report})
    for old in art.path.parent.glob(f"{art.path.stem}_*.npz"):  # caches of the layout before tamp.artifacts
        old.unlink(missing_ok=True)
    log.info("trained %s in %.1f s cpu: %s", spec.name, trained.report["train_cpu_seconds"], ev.summary())
    return trained


def learn(domain, progress: Progress | None = None, force: bool = False) -> dict:
    """Train (or reuse) the cached policy for ``domain``; returns a JSON-able report."""
    spec: Spec = domain.spec
    progress = _bar(progress)
    art = artifact(spec)
    cached = None if force else artifacts.load(art, _read, progress.say)
    if cached is not None:
        return {**cached[1], "cache": str(art.path), "cached": True}
    trained = _train_and_save(spec, art, progress)
    return {**trained.report, "cache": str(art.path), "cached": False}


def declared_costs(spec: Spec, costs: dict[str, float] | None) -> dict[str, float]:
    """The entries of a person's ``costs:`` that differ from the domain's request costs."""
    return {k: float(v) for k, v in sorted((costs or {}).items()) if spec.request_costs.get(k) != v}


def cost_artifact(spec: Spec, costs: dict[str, float]) -> artifacts.Artifact:
    """The cache entry of the policy retrained (stage 2 on the stage-3 models) for a person's costs."""
    base = artifact(spec)
    tag = "-".join(f"{k}{v:g}" for k, v in costs.items())
    key = artifacts.input_key((base.path,), [base.key, sorted(costs.items())], CACHE_FORMAT)
    return artifacts.Artifact(base.path.with_name(f"{base.path.stem}.costs-{tag}.npz"),
                              f"{base.what} with costs {costs}", key, CACHE_FORMAT)


def load_or_train(spec: Spec, progress: Progress | None = None,
                  costs: dict[str, float] | None = None) -> tuple[QFunction, Stage1]:
    """The cached policy and the stage-1 models it was trained with; when the cache is missing,
    stale or broken it is trained (saying so through ``progress`` and the log) and cached. With
    ``costs`` (a person's declared limitation) that differ from the domain's, the policy is stage 2
    rerun with those costs on the same (stage-3) models, cached beside it."""
    progress = _bar(progress)
    art = artifact(spec)
    cached = artifacts.load(art, _read, progress.say)
    if cached is None:
        log.warning("training %s (no current cache); `tamp learn %s` trains it ahead of time", art.what, spec.root)
        progress.say(f"training {art.what} (no current cache) ...")
        trained = _train_and_save(spec, art, progress)
        q, s1 = trained.q, trained.stage1
    else:
        q, _report, s1 = cached
    declared = declared_costs(spec, costs)
    if declared:
        q = _for_costs(spec, s1, declared, progress)
    q = QFunction(q.features, q.theta, execute_cost(spec, s1))
    return q, s1


def _for_costs(spec: Spec, s1: Stage1, costs: dict[str, float], progress: Progress) -> QFunction:
    art = cost_artifact(spec, costs)
    cached = artifacts.load(art, _read, progress.say)
    if cached is not None:
        return cached[0]
    progress.say(f"training {art.what} ...")
    trained = train_policy(spec, spec.learning.seed, stage1=s1, costs=costs)
    artifacts.save(art, artifacts.write_npz(_arrays(trained)), {"report": trained.report})
    return trained.q
