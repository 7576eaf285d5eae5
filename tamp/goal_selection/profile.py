"""A user profile: kernel beta regression over state features (paper Sec. 3.3).

alpha_hat(f) = sum_g k(f, g) alpha(g) + alpha_0, beta_hat(f) = sum_g k(f, g) beta(g) + beta_0 and
V(f) = alpha_hat / (alpha_hat + beta_hat), the posterior mean that the state is good. The Gaussian
kernel has one bandwidth per feature, fitted by L-BFGS-B with positivity bounds on the
leave-one-out least-squares criterion L = sum_i (p_hat_i - p_bar_i)^2. Narrow bandwidths mark the
features the profile depends on (feature selection); wide ones mark features it ignores.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .threads import single_thread

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ProfileConfig:
    alpha0: float = 0.1
    beta0: float = 0.9
    h_min: float = 0.02
    h_max: float = 1.0  # the features span [0, 1]: a wider kernel would ignore a feature entirely
    h_init: tuple[float, ...] = (0.1, 0.3, 1.0)  # L-BFGS-B starts (uniform bandwidths); best kept
    selected_below: float = 0.5  # a bandwidth below this (feature range is 1) counts as selected
    max_iter: int = 200


@dataclass(frozen=True)
class Dataset:
    """Feature-label pairs; identical feature vectors are merged into good / bad counts."""

    features: np.ndarray  # (n, d)
    labels: np.ndarray  # (n,) 1 good, 0 bad

    def counts(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if len(self.labels) == 0:
            d = self.features.shape[1] if self.features.ndim == 2 else 0
            return np.zeros((0, d)), np.zeros(0), np.zeros(0)
        uniq, inv = np.unique(np.round(self.features, 9), axis=0, return_inverse=True)
        inv = inv.reshape(-1)
        a = np.bincount(inv, weights=self.labels, minlength=len(uniq))
        b = np.bincount(inv, weights=1.0 - self.labels, minlength=len(uniq))
        return uniq, a, b

    def extend(self, features: np.ndarray, labels: np.ndarray) -> "Dataset":
        f = np.atleast_2d(features)
        if self.features.size == 0:
            return Dataset(f.copy(), np.asarray(labels, float).copy())
        return Dataset(np.vstack([self.features, f]), np.concatenate([self.labels, np.asarray(labels, float)]))

    @staticmethod
    def empty(dim: int) -> "Dataset":
        return Dataset(np.zeros((0, dim)), np.zeros(0))


@dataclass(frozen=True)
class Profile:
    """A fitted profile: the merged training points, their counts, the bandwidths and the prior."""

    points: np.ndarray  # (n, d)
    alpha: np.ndarray  # (n,) good counts
    beta: np.ndarray  # (n,) bad counts
    bandwidth: np.ndarray  # (d,)
    alpha0: float
    beta0: float
    names: tuple[str, ...]
    loss: float = float("nan")
    selected_below: float = 0.5

    def log_kernel(self, feats: np.ndarray) -> np.ndarray:
        """(B, d) -> (B, n) log k(f, g) = -0.5 sum_d ((f_d - g_d) / h_d)^2."""
        q = np.atleast_2d(feats) / self.bandwidth
        g = self.points / self.bandwidth
        sq = (q * q).sum(1)[:, None] + (g * g).sum(1)[None, :] - 2.0 * q @ g.T
        return -0.5 * np.maximum(sq, 0.0)

    def value(self, feats: np.ndarray) -> np.ndarray:
        """V(f) for a batch of feature vectors."""
        f = np.atleast_2d(feats)
        if len(self.points) == 0:
            return np.full(len(f), self.alpha0 / (self.alpha0 + self.beta0))
        k = np.exp(self.log_kernel(f))
        a = k @ self.alpha + self.alpha0
        b = k @ self.beta + self.beta0
        return a / (a + b)

    def value_and_shaping(self, feats: np.ndarray, reference: float = 0.15) -> tuple[np.ndarray, np.ndarray]:
        """V(f) and a closeness term: minus the mean squared distance (in units of ``reference``,
        the same for every feature) to the nearest good example. The planner uses it only to break
        ties among placements within a small tolerance of the best V (and, as an ablation, to
        guide the annealing chains)."""
        f = np.atleast_2d(feats)
        if len(self.points) == 0 or not self.alpha.any():
            v = self.value(f)
            return v, np.zeros(len(f))
        k = np.exp(self.log_kernel(f))
        a = k @ self.alpha + self.alpha0
        b = k @ self.beta + self.beta0
        g = self.points[self.alpha > 0]
        sq = (f * f).sum(1)[:, None] + (g * g).sum(1)[None, :] - 2.0 * f @ g.T
        shaping = -0.5 * np.maximum(sq, 0.0).min(1) / (reference ** 2 * f.shape[1])
        return a / (a + b), shaping

    def selected(self) -> list[str]:
        """Features the fitted bandwidths treat as relevant (narrow), narrowest first."""
        order = np.argsort(self.bandwidth)
        return [self.names[i] for i in order if self.bandwidth[i] < self.selected_below]

    def describe(self) -> dict:
        return {"points": int(len(self.points)), "good": float(self.alpha.sum()), "bad": float(self.beta.sum()),
                "loss": self.loss, "selected_features": self.selected(),
                "bandwidths": {n: round(float(h), 4) for n, h in zip(self.names, self.bandwidth)}}


def _loo(h: np.ndarray, x: np.ndarray, a: np.ndarray, b: np.ndarray, pbar: np.ndarray,
         a0: float, b0: float) -> tuple[float, np.ndarray]:
    """Leave-one-out least-squares criterion and its gradient with respect to the bandwidths."""
    q = x / h
    sq = (q * q).sum(1)[:, None] + (q * q).sum(1)[None, :] - 2.0 * q @ q.T
    k = np.exp(-0.5 * np.maximum(sq, 0.0))
    np.fill_diagonal(k, 0.0)  # leave the point itself out
    A = k @ a + a0
    B = k @ b + b0
    p = A / (A + B)
    r = p - pbar
    loss = float(r @ r)
    # dL/dK_ij = 2 r_i (a_j B_i - b_j A_i) / (A_i + B_i)^2 ; dK_ij/dh_d = K_ij (x_id - x_jd)^2 / h_d^3
    coef = (2.0 * r / (A + B) ** 2)[:, None] * (np.outer(B, a) - np.outer(A, b))
    gk = coef * k
    # sum_ij gk_ij (x_id - x_jd)^2 expanded into matrix products (no n x n x d array)
    x2 = x * x
    grad = (gk.sum(1) @ x2 + gk.sum(0) @ x2 - 2.0 * ((gk @ x) * x).sum(0)) / h ** 3
    return loss, grad


def fit_profile(data: Dataset, names: tuple[str, ...], config: ProfileConfig = ProfileConfig()) -> Profile:
    """Merge the dataset into counts and fit the bandwidths by L-BFGS-B (positivity bounds)."""
    x, a, b = data.counts()
    return _fit(x.reshape(-1, len(names)), a, b, names, config)


def add_labels(profile: Profile, features: np.ndarray, labels: np.ndarray,
               config: ProfileConfig = ProfileConfig()) -> Profile:
    """The profile refitted with more labelled states (a person's corrections and labels)."""
    x = np.vstack([profile.points.reshape(-1, len(profile.names)), np.atleast_2d(features)])
    labels = np.asarray(labels, float)
    a = np.concatenate([profile.alpha, labels])
    b = np.concatenate([profile.beta, 1.0 - labels])
    uniq, inv = np.unique(np.round(x, 9), axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    return _fit(uniq, np.bincount(inv, weights=a, minlength=len(uniq)),
                np.bincount(inv, weights=b, minlength=len(uniq)), profile.names, config)


def _fit(x: np.ndarray, a: np.ndarray, b: np.ndarray, names: tuple[str, ...], config: ProfileConfig) -> Profile:
    from scipy.optimize import minimize

    d = len(names)
    if len(x) < 2 or not a.any() or not b.any():
        # Nothing to cross-validate against: keep a moderate bandwidth everywhere.
        return Profile(x.reshape(-1, d), a, b, np.full(d, config.h_init[min(1, len(config.h_init) - 1)]),
                       config.alpha0, config.beta0, names, selected_below=config.selected_below)
    pbar = a / (a + b)
    bounds = [(config.h_min, config.h_max)] * d
    best = None
    with single_thread():
        for h0 in config.h_init:
            res = minimize(_loo, np.full(d, h0), args=(x, a, b, pbar, config.alpha0, config.beta0), jac=True,
                           method="L-BFGS-B", bounds=bounds, options={"maxiter": config.max_iter})
            if best is None or res.fun < best.fun:
                best = res
    log.debug("bandwidth fit: loss %.4f after %d iterations", best.fun, best.nit)
    return Profile(x, a, b, np.asarray(best.x), config.alpha0, config.beta0, names, float(best.fun),
                   config.selected_below)
