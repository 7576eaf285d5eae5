"""Stage 1 models fitted with scikit-learn, exported as plain arrays for fast vectorised use.

- Displacement model p_d(.|a) per request: Gaussian KDE on the recorded displacements (pose after
  minus pose before), bandwidth by 5-fold cross-validated grid search. Sampling a Gaussian KDE is
  picking a recorded displacement and adding N(0, h^2 I) noise, which is what ``sample`` does.
- Success classifier: SVM with an RBF kernel on standardised poses, C and gamma by cross-validated
  grid search, probabilities calibrated by Platt scaling on cross-validated decision values
  (CalibratedClassifierCV, sigmoid, ensemble=False); ``probability``
  evaluates the fitted decision function and sigmoid in numpy (checked against sklearn in tests).
- Random Fourier features approximating an RBF kernel (sklearn's RBFSampler) on standardised poses.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from safeio import InputProblem, read_csv
from safeio.tabular import numbers

from ..errors import InputError
from .datagen import POSE_COLUMNS
from .spec import Spec

# Standardising divides by each coordinate's spread; the shoulder height barely varies in the data, and
# dividing by its tiny spread would turn centimetres of noise into huge feature changes.
MIN_SCALE = 0.05
HANGING_DROP = 0.25  # m the elbow is below the shoulder when the arm hangs (upper arm 0.30 m; raised: ~0.03)


@dataclass(frozen=True)
class Recordings:
    person: np.ndarray  # (n,) names
    request: np.ndarray  # (n,) names
    before: np.ndarray  # (n, 9)
    after: np.ndarray  # (n, 9)


def _require(path: Path, what: str) -> None:
    if not Path(path).exists():
        raise InputError.at(path, None, None, f"{what} not found",
                            f"record it with: python -m tamp.request_mdp.datagen {Path(path).parent.parent}")


def require_data(spec: Spec) -> None:
    """Raise an InputError naming the datagen command when the recorded data is missing."""
    _require(spec.data.responses, "recorded responses")
    _require(spec.data.poses, "labelled poses")


RESPONSE_HEADER = ("person", "request", *(f"before_{c}" for c in POSE_COLUMNS), *(f"after_{c}" for c in POSE_COLUMNS))
POSE_HEADER = (*POSE_COLUMNS, "feasible", "source", "reason")


def _rows(path: Path, what: str, header: tuple[str, ...]) -> list[tuple[int, list[str]]]:
    _require(path, what)
    try:
        return read_csv(path, what, header)
    except InputProblem as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None


def _numbers(path: Path, rows, header: tuple[str, ...], columns: slice) -> np.ndarray:
    try:
        return numbers(path, rows, header, columns)
    except InputProblem as exc:
        raise InputError.at(exc.file, exc.line, exc.column, exc.message, exc.fix) from None


def read_responses(path: Path) -> Recordings:
    rows = _rows(path, "recorded responses", RESPONSE_HEADER)
    arr = _numbers(path, rows, RESPONSE_HEADER, slice(2, 20))
    return Recordings(np.array([r[0] for _, r in rows]), np.array([r[1] for _, r in rows]), arr[:, :9], arr[:, 9:])


def read_poses(path: Path) -> tuple[np.ndarray, np.ndarray]:
    rows = _rows(path, "labelled poses", POSE_HEADER)
    labels = _numbers(path, rows, POSE_HEADER, slice(9, 10))[:, 0]
    bad = np.flatnonzero((labels != 0) & (labels != 1))
    if bad.size:
        line = rows[int(bad[0])][0]
        raise InputError.at(path, line, 10, f"feasible must be 0 or 1, not {labels[bad[0]]:g}", "regenerate the file")
    return _numbers(path, rows, POSE_HEADER, slice(0, 9)), labels.astype(int)


@dataclass(frozen=True)
class DisplacementModel:
    """Per request: recorded displacements and the KDE bandwidth chosen by cross-validation."""

    requests: tuple[str, ...]
    samples: tuple[np.ndarray, ...]  # per request (n_a, 9)
    bandwidths: tuple[float, ...]

    def sample(self, a: int, n: int, rng: np.random.Generator) -> np.ndarray:
        s = self.samples[a]
        return s[rng.integers(0, len(s), n)] + rng.normal(0.0, self.bandwidths[a], (n, s.shape[1]))

    def with_samples(self, a: int, extra: np.ndarray, weight: float) -> "DisplacementModel":
        """The model with ``extra`` displacements for request ``a`` making up ``weight`` of its mass."""
        base = self.samples[a]
        if len(extra) == 0 or weight <= 0:
            return self
        reps = max(1, int(round(weight / max(1e-9, 1 - weight) * len(base) / len(extra))))
        mixed = np.concatenate([base, np.repeat(extra, reps, axis=0)])
        samples = tuple(mixed if i == a else s for i, s in enumerate(self.samples))
        return DisplacementModel(self.requests, samples, self.bandwidths)


def fit_displacements(rec: Recordings, requests: tuple[str, ...], people: tuple[str, ...], bandwidths: tuple[float, ...],
                      folds: int, seed: int) -> DisplacementModel:
    from sklearn.model_selection import GridSearchCV, KFold
    from sklearn.neighbors import KernelDensity

    samples, chosen = [], []
    keep = np.isin(rec.person, people)
    for i, req in enumerate(requests):
        d = (rec.after - rec.before)[keep & (rec.request == req)]
        if len(d) < folds:
            raise ValueError(f"only {len(d)} recorded responses to {req}; need at least {folds}")
        grid = GridSearchCV(KernelDensity(kernel="gaussian"), {"bandwidth": list(bandwidths)},
                            cv=KFold(folds, shuffle=True, random_state=seed + i))
        grid.fit(d)
        samples.append(d)
        chosen.append(float(grid.best_params_["bandwidth"]))
    return DisplacementModel(requests, tuple(samples), tuple(chosen))


@dataclass(frozen=True)
class SuccessClassifier:
    """An RBF SVM with Platt scaling, as arrays: p(success | pose)."""

    mean: np.ndarray
    scale: np.ndarray
    support: np.ndarray
    dual: np.ndarray
    intercept: float
    gamma: float
    prob_a: float
    prob_b: float
    C: float
    cv_accuracy: float

    def decision(self, poses: np.ndarray) -> np.ndarray:
        z = (np.atleast_2d(poses) - self.mean) / self.scale
        d2 = (z * z).sum(1)[:, None] + (self.support * self.support).sum(1)[None, :] - 2 * z @ self.support.T
        return np.exp(-self.gamma * np.maximum(d2, 0.0)) @ self.dual + self.intercept

    def probability(self, poses: np.ndarray) -> np.ndarray:
        """Calibrated p(success): the Platt sigmoid fitted on cross-validated decision values."""
        return 1.0 / (1.0 + np.exp(self.prob_a * self.decision(poses) + self.prob_b))

    def predict(self, poses: np.ndarray) -> np.ndarray:
        """The classifier's decision: will the strap motion succeed here?"""
        return self.probability(poses) >= 0.5


def fit_classifier(poses: np.ndarray, labels: np.ndarray, Cs: tuple[float, ...], gammas: tuple[float, ...],
                   folds: int, seed: int) -> SuccessClassifier:
    from sklearn.calibration import CalibratedClassifierCV
    from sklearn.model_selection import GridSearchCV, RepeatedStratifiedKFold, StratifiedKFold
    from sklearn.svm import SVC

    mean, scale = poses.mean(0), np.maximum(poses.std(0), MIN_SCALE)
    z = (poses - mean) / scale
    # with ~100 labels one k-fold split is a noisy judge (it picked very different kernels for different
    # seeds); repeating the split 10 times makes the choice of C and gamma stable; with the hundreds of
    # stage-3 labels fewer repeats judge as well (about 1000 validation poses either way)
    repeats = max(1, min(10, 1000 // len(labels)))
    grid = GridSearchCV(SVC(kernel="rbf"), {"C": list(Cs), "gamma": list(gammas)},
                        cv=RepeatedStratifiedKFold(n_splits=folds, n_repeats=repeats, random_state=seed))
    grid.fit(z, labels)
    best = grid.best_params_
    cal = CalibratedClassifierCV(SVC(kernel="rbf", C=best["C"], gamma=best["gamma"]), method="sigmoid",
                                 cv=StratifiedKFold(folds, shuffle=True, random_state=seed), ensemble=False)
    cal.fit(z, labels)
    svc = cal.calibrated_classifiers_[0].estimator
    sig = cal.calibrated_classifiers_[0].calibrators[0]
    return SuccessClassifier(mean, scale, svc.support_vectors_.copy(), svc.dual_coef_[0].copy(),
                             float(svc.intercept_[0]), float(best["gamma"]), float(sig.a_), float(sig.b_),
                             float(best["C"]), float(grid.best_score_))


@dataclass(frozen=True)
class FourierFeatures:
    """phi(x) = sqrt(2/p) cos(((x - mean) / scale) W + b): random kitchen sinks for an RBF kernel."""

    mean: np.ndarray
    scale: np.ndarray
    weights: np.ndarray  # (9, p)
    offset: np.ndarray  # (p,)

    @property
    def p(self) -> int:
        return len(self.offset)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        z = (x - self.mean) / self.scale
        return np.sqrt(2.0 / self.p) * np.cos(z @ self.weights + self.offset)


def fourier_features(states: np.ndarray, p: int, gamma: float, seed: int) -> FourierFeatures:
    from sklearn.kernel_approximation import RBFSampler

    mean, scale = states.mean(0), np.maximum(states.std(0), MIN_SCALE)
    sampler = RBFSampler(gamma=gamma, n_components=p, random_state=seed).fit((states - mean) / scale)
    return FourierFeatures(mean, scale, sampler.random_weights_.copy(), sampler.random_offset_.copy())


@dataclass(frozen=True)
class Stage1:
    """Everything stage 1 learned from the data: P (displacements, start poses) and c (classifier)."""

    displacements: DisplacementModel
    classifier: SuccessClassifier
    starts: np.ndarray  # recorded start poses of the training people
    # the labelled poses the classifier was fitted on (poses.csv, then the stage-3 pybullet labels)
    labelled: tuple[np.ndarray, np.ndarray] | None = None


def fit_stage1(spec: Spec, seed: int) -> Stage1:
    rec = read_responses(spec.data.responses)
    requests = tuple(r.name for r in spec.requests)
    disp = fit_displacements(rec, requests, spec.data.people, spec.models.kde_bandwidths, spec.models.kde_folds, seed)
    poses, labels = read_poses(spec.data.poses)
    clf = fit_classifier(poses, labels, spec.models.svm_C, spec.models.svm_gamma, spec.models.svm_folds, seed)
    return Stage1(disp, clf, start_poses(rec, spec.data.people), (poses, labels))


def start_poses(rec: Recordings, people: tuple[str, ...]) -> np.ndarray:
    """The model's start poses, drawn like the paper's: the recorded poses of the training people in
    which the arm hangs (the person walks up with the arm lowered, the paper's Fig. 5a), so an
    episode needs one to two requests on average."""
    before = rec.before[np.isin(rec.person, people)]
    return before[hanging(before)]


def hanging(poses: np.ndarray) -> np.ndarray:
    """Which poses have the arm hanging (the elbow well below the shoulder); the others have it raised."""
    poses = np.atleast_2d(poses)
    return (poses[:, 5] - poses[:, 2]) < -HANGING_DROP
