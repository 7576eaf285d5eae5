"""Labels from the pybullet strap check: the check itself, fresh hold-out poses, and how well a
classifier agrees with it (precision, recall, calibration).

Hold-out poses are drawn with their own seed from every shipped person's start area, the arm raised
and hanging in equal parts (the two postures whose feasibility boundaries are learned), so they are
never among the poses that training or active selection (:mod:`.active`) labelled.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .users import load_people
from .models import SuccessClassifier
from .spec import Spec

POSTURES = {"raised": 1.0, "hanging": 0.0}  # StartDistribution.raised of each posture


class StrapCheck:
    """The strap check of the sim world (robots/: the scene's robot, IK, collision) at a pose."""

    def __init__(self, spec: Spec):
        from .promp import StrapPrimitive
        from .strap import rig_for

        self.spec = spec
        self.rig = rig_for(spec)
        self.promp = StrapPrimitive.load(spec.execute.demos)

    def feasible(self, pose: np.ndarray) -> bool:
        return bool(self.rig.primitive_check(self.promp, pose).feasible)

    def feasible_all(self, poses) -> list[bool]:
        """The labels of many poses: sweep jobs on the current backend (each worker with its own check and
        pybullet client, :func:`_label`) when there is one, else here, in order."""
        from ..sweep.distribute import map_jobs, workers

        if workers() <= 1:
            return [self.feasible(x) for x in poses]
        return map_jobs(_label, [(self.spec, np.asarray(x)) for x in poses])

    def close(self) -> None:
        self.rig.close()


def _label(item: tuple[Spec, np.ndarray]) -> bool:
    from ..sweep.distribute import resource

    spec, pose = item
    return resource(("strap check", str(spec.root)), lambda: StrapCheck(spec)).feasible(pose)


def posture_poses(people, n: int, rng: np.random.Generator, widen: float = 0.0) -> np.ndarray:
    """``n`` start poses, half with the arm raised and half hanging, from the people in turn; ``widen``
    (m) enlarges each start area on every side (where requests take people)."""
    out = []
    people = list(people)
    for i in range(n):
        person = people[i % len(people)]
        posture = "raised" if (i // len(people)) % 2 == 0 else "hanging"
        s = person.start
        start = replace(s, x=(s.x[0] - widen, s.x[1] + widen), y=(s.y[0] - widen, s.y[1] + widen),
                        raised=POSTURES[posture])
        out.append(replace(person, start=start).random_body(rng).pose())
    return np.array(out)


def holdout_poses(spec: Spec, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` fresh poses of every shipped person, both postures, labelled by the pybullet strap check."""
    xs = posture_poses(load_people(spec).values(), n, np.random.default_rng(seed))
    check = StrapCheck(spec)
    try:
        return xs, np.array(check.feasible_all(xs))
    finally:
        check.close()


def metrics(classifier: SuccessClassifier, xs: np.ndarray, truth: np.ndarray, bins: int = 5) -> dict:
    """Agreement with the pybullet labels, and calibration: the Brier score and, per bin of predicted
    p(success), the mean prediction beside the observed feasible fraction (their weighted gap: ECE)."""
    p = classifier.probability(xs)
    pred = p >= 0.5
    truth = np.asarray(truth, dtype=bool)
    edges = np.linspace(0.0, 1.0, bins + 1)
    which = np.clip(np.digitize(p, edges[1:-1]), 0, bins - 1)
    table, ece = [], 0.0
    for b in range(bins):
        sel = which == b
        if sel.any():
            gap = abs(float(p[sel].mean()) - float(truth[sel].mean()))
            ece += gap * sel.mean()
            table.append({"p": f"{edges[b]:.1f}-{edges[b + 1]:.1f}", "poses": int(sel.sum()),
                          "predicted": round(float(p[sel].mean()), 3), "feasible": round(float(truth[sel].mean()), 3)})
    return {"poses": len(xs), "feasible_fraction": round(float(truth.mean()), 4),
            "accuracy": round(float((pred == truth).mean()), 4),
            "precision": round(float(truth[pred].mean()), 4) if pred.any() else None,
            "recall": round(float(pred[truth].mean()), 4) if truth.any() else None,
            "brier": round(float(np.mean((p - truth) ** 2)), 4), "ece": round(ece, 4), "reliability": table}
