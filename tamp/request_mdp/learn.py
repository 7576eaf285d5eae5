"""`tamp learn domains/backpack`: stages 1 and 2 of Dyna-Q, cached under the domain's cache/ folder.

The cache key hashes the data files and every YAML setting that changes the result, so editing the
domain or regenerating the data retrains; the same inputs and seed give the same policy.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .models import (DisplacementModel, FourierFeatures, Stage1, SuccessClassifier, fit_stage1, fourier_features,
                     require_data)
from .qlearn import CostModel, ExecuteCost, QFunction, Simulator, evaluate_model, new_q, train
from .spec import Spec

log = logging.getLogger(__name__)
Progress = Callable[[int, int], None]
CACHE_FORMAT = "request-mdp cache 2"  # change when the npz layout changes: old caches are then ignored


@dataclass(frozen=True)
class Trained:
    q: QFunction
    stage1: Stage1
    report: dict


def cache_key(spec: Spec, seed: int, p: int) -> str:
    require_data(spec)
    h = hashlib.sha256(CACHE_FORMAT.encode())
    for path in (spec.data.responses, spec.data.poses):
        h.update(Path(path).read_bytes())
    h.update(json.dumps([asdict(spec.learning), asdict(spec.models), asdict(spec.cost), spec.discount,
                         spec.features.gamma, p, seed, list(spec.data.people), spec.actions], default=str).encode())
    return h.hexdigest()[:16]


def execute_cost(spec: Spec, s1: Stage1, exact: bool | None = None) -> ExecuteCost | None:
    exact = spec.learning.exact_execute if exact is None else exact
    costs = CostModel.of(spec)
    return ExecuteCost(s1.classifier, costs.success, costs.failed) if exact else None


def train_policy(spec: Spec, seed: int, p: int | None = None, iterations: int | None = None,
                 progress: Progress | None = None, stage1: Stage1 | None = None, exact: bool | None = None,
                 every: int = 2500, on_checkpoint: Callable[[int, QFunction], None] | None = None) -> Trained:
    """Fit stage 1 (unless given) and run stage 2 from the generator seeded with ``seed``."""
    rng = np.random.default_rng(seed)
    s1_seed = int(rng.integers(2 ** 31))  # drawn even when stage 1 is given, so the rest is the same
    s1 = stage1 if stage1 is not None else fit_stage1(spec, s1_seed)
    p = p or spec.features.p
    iterations = iterations or spec.learning.iterations
    features = fourier_features(s1.starts, p, spec.features.gamma, int(rng.integers(2 ** 31)))
    costs = CostModel.of(spec)
    q = new_q(features, len(spec.actions), execute_cost(spec, s1, exact))

    def checkpoint(it: int, qf: QFunction) -> None:
        if progress is not None:
            progress(it, iterations)
        if on_checkpoint is not None:
            on_checkpoint(it, qf)

    t0 = time.process_time()
    train(q, Simulator.of(s1), costs, iterations, spec.learning.step_size, spec.learning.exploration,
          spec.learning.max_steps, rng, callback=checkpoint, every=min(every, iterations))
    seconds = time.process_time() - t0
    report = {"seed": seed, "p": p, "iterations": iterations, "train_cpu_seconds": round(seconds, 3),
              "exact_execute": q.execute is not None,
              "kde_bandwidths": dict(zip(s1.displacements.requests, s1.displacements.bandwidths)),
              "svm": {"C": s1.classifier.C, "gamma": s1.classifier.gamma, "cv_accuracy": round(s1.classifier.cv_accuracy, 3)}}
    return Trained(q, s1, report)


def build(spec: Spec, progress: Progress | None = None) -> Trained:
    """Stages 1 and 2, then (when ``learning.sim_refinement`` > 0) stage 3 against the pybullet world:
    real strap outcomes refit the classifier and Dyna planning updates the policy."""
    trained = train_policy(spec, spec.learning.seed, progress=progress)
    episodes = spec.learning.sim_refinement
    if episodes <= 0:
        return trained
    from dataclasses import replace

    from .simrefine import refine_with_pybullet

    report, q, clf = refine_with_pybullet(spec, trained.q, trained.stage1, episodes, 0, spec.learning.seed + 7)
    log.info("refined against pybullet over %d episodes: %s", episodes, report)
    return Trained(q, replace(trained.stage1, classifier=clf), {**trained.report, "pybullet_refinement": report})


def save(path: Path, trained: Trained) -> None:
    """The Q-function and the stage-1 models (so loading needs no refit) in one npz."""
    f, s1 = trained.q.features, trained.stage1
    c, d = s1.classifier, s1.displacements
    path.parent.mkdir(parents=True, exist_ok=True)
    disp = {f"disp_{i}": x for i, x in enumerate(d.samples)}
    np.savez(path, theta=trained.q.theta, mean=f.mean, scale=f.scale, weights=f.weights, offset=f.offset,
             report=json.dumps(trained.report), starts=s1.starts, bandwidths=np.array(d.bandwidths),
             requests=np.array(d.requests), clf_mean=c.mean, clf_scale=c.scale, clf_support=c.support, clf_dual=c.dual,
             clf_scalars=np.array([c.intercept, c.gamma, c.prob_a, c.prob_b, c.C, c.cv_accuracy]), **disp)


def load_q(path: Path) -> tuple[QFunction, dict]:
    with np.load(path) as a:
        f = FourierFeatures(a["mean"], a["scale"], a["weights"], a["offset"])
        return QFunction(f, a["theta"].copy()), json.loads(str(a["report"]))


def load_stage1(path: Path) -> Stage1:
    with np.load(path) as a:
        requests = tuple(str(r) for r in a["requests"])
        disp = DisplacementModel(requests, tuple(a[f"disp_{i}"] for i in range(len(requests))),
                                 tuple(float(b) for b in a["bandwidths"]))
        ic, g, pa, pb, C, acc = (float(v) for v in a["clf_scalars"])
        clf = SuccessClassifier(a["clf_mean"], a["clf_scale"], a["clf_support"], a["clf_dual"], ic, g, pa, pb, C, acc)
        return Stage1(disp, clf, a["starts"])


def cache_path(spec: Spec, seed: int | None = None) -> Path:
    seed = spec.learning.seed if seed is None else seed
    return spec.root / "cache" / f"policy_p{spec.features.p}_seed{seed}_{cache_key(spec, seed, spec.features.p)}.npz"


def learn(domain, progress: Progress | None = None, force: bool = False) -> dict:
    """Train (or reuse) the cached policy for ``domain``; returns a JSON-able report."""
    spec: Spec = domain.spec
    path = cache_path(spec)
    if path.exists() and not force:
        _q, report = load_q(path)
        return {**report, "cache": str(path), "cached": True}
    trained = build(spec, progress=progress)
    ev = evaluate_model(trained.q, Simulator.of(trained.stage1), CostModel.of(spec), 2500, spec.learning.max_steps,
                        np.random.default_rng(spec.learning.seed + 1))
    report = {**trained.report, "evaluation_in_model": ev.summary()}
    save(path, Trained(trained.q, trained.stage1, report))
    log.info("trained %s in %.1f s cpu: %s", spec.name, trained.report["train_cpu_seconds"], ev.summary())
    return {**report, "cache": str(path), "cached": False}


def load_or_train(spec: Spec) -> tuple[QFunction, Stage1]:
    """The cached policy (training it when missing) and the stage-1 models it was trained with."""
    path = cache_path(spec)
    if not path.exists():
        trained = build(spec)
        save(path, trained)
        return trained.q, trained.stage1
    q, _ = load_q(path)
    s1 = load_stage1(path)
    q.execute = execute_cost(spec, s1)
    return q, s1
