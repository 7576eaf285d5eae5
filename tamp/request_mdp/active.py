"""Stage 3 against pybullet by active learning: label poses where the classifier is unsure.

The 96 stage-1 labels leave the feasibility boundary vague where it matters. Each round draws a
pool of candidate poses, half where the current policies execute in the simulation model (the
domain's, and one per limitation a shipped person declares, e.g. the broken arm's costly raise: that
policy executes with the arm hanging, where the feasible poses are small islands) and half random
poses of the training people with the arm raised and hanging in equal parts (start areas
widened by ``WIDEN``: requests take people beyond them); the ``batch`` candidates with the largest
p (1 - p), spread out by farthest-point selection among the most uncertain, are labelled by the
pybullet strap check; the classifier is refitted on every label so far (same grid search), and
stage 2 is rerun with it so the next pool follows the new policy.

The labels are costly (a strap check each) and a fact of the pybullet world, so the domain may keep
those of earlier runs (``data.stage3_labels``, written by ``datagen --keep-stage3``): stage 3 then
fits the classifier on them first and adds ``labels`` more where it is still unsure.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Callable

import numpy as np

from .users import load_people
from .models import Stage1, SuccessClassifier, fit_classifier, read_poses
from .qlearn import QFunction, Simulator
from .simrefine import posture_poses
from .spec import Spec

POOL = 1500  # candidates per round
WIDEN = 0.15  # metres added to the start areas on every side for random candidates
SHORTLIST = 4  # the batch is picked among the SHORTLIST x batch most uncertain candidates


def executed_poses(q: QFunction, sim: Simulator, n: int, max_steps: int, rng: np.random.Generator) -> np.ndarray:
    """Where the greedy policy runs EXECUTE in ``n`` model episodes (cut-off episodes give none)."""
    ex = q.theta.shape[0] - 1
    x = sim.start(n, rng)
    active = np.ones(n, bool)
    out = []
    for _ in range(max_steps):
        idx = np.flatnonzero(active)
        if len(idx) == 0:
            break
        a = q.greedy(x[idx])
        out.append(x[idx[a == ex]])
        active[idx[a == ex]] = False
        for r in range(ex):
            sel = idx[a == r]
            if len(sel):
                x[sel] = x[sel] + sim.displacements.sample(r, len(sel), rng)
    return np.concatenate(out) if out else np.zeros((0, x.shape[1]))


def select(classifier: SuccessClassifier, candidates: np.ndarray, batch: int) -> np.ndarray:
    """Indices of ``batch`` candidates: most uncertain first, then each farthest from those already picked."""
    p = classifier.probability(candidates)
    short = np.argsort(-(p * (1.0 - p)))[:SHORTLIST * batch]
    z = (candidates[short] - classifier.mean) / classifier.scale
    picked = [0]
    dist = np.linalg.norm(z - z[0], axis=1)
    while len(picked) < min(batch, len(short)):
        k = int(np.argmax(dist))
        picked.append(k)
        dist = np.minimum(dist, np.linalg.norm(z - z[k], axis=1))
    return short[picked]


def declared_limitations(spec: Spec) -> list[dict[str, float]]:
    """The distinct request costs the shipped people declare beyond the domain's (their limitations)."""
    from .learn import declared_costs

    out: list[dict[str, float]] = []
    for person in load_people(spec).values():
        costs = declared_costs(spec, dict(person.costs))
        if costs and costs not in out:
            out.append(costs)
    return out


def labelled_so_far(spec: Spec) -> tuple[list, list, int]:
    """The poses and labels of poses.csv, then the stage-3 labels kept from earlier runs
    (``data.stage3_labels``), and how many of those there are."""
    poses, known = (list(a) for a in read_poses(spec.data.poses))
    if spec.data.stage3 is None:
        return poses, known, 0
    more, labels = read_poses(spec.data.stage3)
    return poses + list(more), known + [int(v) for v in labels], len(labels)


def refine(spec: Spec, s1: Stage1, retrain: Callable[..., QFunction], labels: int, batch: int, seed: int,
           check, on_label: Callable[[int, int], None] | None = None) -> tuple[Stage1, QFunction, dict]:
    """``labels`` pybullet labels in rounds of ``batch``; returns the stage-1 models with the refitted
    classifier, the policy retrained on them, and a report. ``check.feasible_all(poses)`` labels poses;
    ``retrain(stage1, costs=None)`` runs stage 2 (with a person's declared ``costs``)."""
    rng = np.random.default_rng(seed)
    people = [p for name, p in load_people(spec).items() if name in spec.data.people]
    limitations = declared_limitations(spec)
    poses, known, kept = labelled_so_far(spec)
    m = spec.models
    if kept:  # continue where the kept stage-3 labels left off
        clf = fit_classifier(np.array(poses), np.array(known), m.svm_C, m.svm_gamma, m.svm_folds, int(rng.integers(2 ** 31)))
        s1 = replace(s1, classifier=clf, labelled=(np.array(poses), np.array(known)))
    q = retrain(s1)
    rounds = []
    done = 0
    while done < labels:
        k = min(batch, labels - done)
        sim = Simulator.of(s1)
        policies = [q] + [retrain(s1, costs=c) for c in limitations]
        share = POOL // 2 // len(policies)
        pool = np.concatenate([executed_poses(qp, sim, share, spec.learning.max_steps, rng) for qp in policies]
                              + [posture_poses(people, POOL // 2, rng, widen=WIDEN)])
        chosen = pool[select(s1.classifier, pool, k)]
        found = check.feasible_all(chosen)  # sweep jobs when a backend is current
        poses.extend(chosen)
        known.extend(int(f) for f in found)
        done += k
        clf = fit_classifier(np.array(poses), np.array(known), m.svm_C, m.svm_gamma, m.svm_folds, int(rng.integers(2 ** 31)))
        s1 = replace(s1, classifier=clf, labelled=(np.array(poses), np.array(known)))
        q = retrain(s1)
        rounds.append({"labels": done, "feasible_in_batch": round(float(np.mean(found)), 3), "svm_C": clf.C,
                       "svm_gamma": clf.gamma, "cv_accuracy": round(clf.cv_accuracy, 3)})
        if on_label is not None:
            on_label(done, labels)
    report = {"active_labels": done, "kept_stage3_labels": kept, "candidates_from_limitations": limitations,
              "labels_total": len(known), "feasible_fraction_of_active": round(
        float(np.mean(known[-done:])) if done else 0.0, 3), "rounds": rounds}
    return s1, q, report
