"""Task-parameterised Gaussian mixture (seed 002, eq. 2): EM over all frames jointly.

Each state k has a Gaussian per frame j, N(mu_kj, Sigma_kj), over the data seen from
that frame, ``A_j^-1 (x - b_j)``. A point's likelihood under k is the product over
frames. For new frames the per-frame Gaussians are mapped to the world and multiplied
(product of Gaussians, closed form) into one Gaussian per state.

Covariance regularisation is a fixed inverse-Wishart-type prior ``exp(-tr(Psi_j Sigma_kj^-1)/2)``
with ``Psi_j = reg * N/K * diag(var_j)`` (``var_j``: the data's variance per dimension in frame j,
so ``reg`` is unit-free): the M-step then gives ``(scatter + Psi_j) / N_k`` (about
``Sigma + reg diag(var)``) and the EM objective (log-likelihood + log-prior) provably never
decreases, which :attr:`TPGMMParams.history` records.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy.special import logsumexp

from .demos import Frame
from .quaternions import flip, hemisphere_signs

log = logging.getLogger(__name__)

LOG2PI = np.log(2.0 * np.pi)


@dataclass(frozen=True, eq=False)
class TPGMMParams:
    priors: np.ndarray  # (K,)
    mu: np.ndarray  # (K, P, D)
    sigma: np.ndarray  # (K, P, D, D)
    history: np.ndarray  # EM objective per iteration
    loglik: np.ndarray  # plain log-likelihood per iteration

    @property
    def n_states(self) -> int:
        return self.priors.shape[0]

    @property
    def n_frames(self) -> int:
        return self.mu.shape[1]

    @property
    def dim(self) -> int:
        return self.mu.shape[2]


def gauss_logpdf(X: np.ndarray, mu: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """log N(X | mu, sigma) for X (N, D)."""
    L = np.linalg.cholesky(sigma)
    z = np.linalg.solve(L, (X - mu).T)
    return -0.5 * (np.sum(z * z, axis=0) + X.shape[1] * LOG2PI) - np.sum(np.log(np.diag(L)))


def state_logpdf(Xl: np.ndarray, mu: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Sum over frames of log N: Xl (P, N, D), mu (K, P, D), sigma (K, P, D, D) -> (K, N)."""
    K, P, D = mu.shape
    L = np.linalg.cholesky(sigma)  # (K, P, D, D)
    Linv = np.linalg.inv(L)
    # z = L^-1 (x - mu) = L^-1 x - L^-1 mu: one batched matmul over all points
    z = np.matmul(Xl[None], np.swapaxes(Linv, -1, -2)) - np.einsum("kpde,kpe->kpd", Linv, mu)[:, :, None, :]
    maha = np.einsum("kpnd,kpnd->kpn", z, z)  # (K, P, N)
    logdet = np.sum(np.log(np.diagonal(L, axis1=-2, axis2=-1)), axis=-1)  # (K, P)
    return np.sum(-0.5 * (maha + D * LOG2PI) - logdet[:, :, None], axis=1)


def init_time_bins(Xl: np.ndarray, starts: Sequence[int], n_states: int) -> np.ndarray:
    """Hard assignment by equal time slices of each demonstration (k-bins)."""
    N = Xl.shape[1]
    labels = np.empty(N, dtype=int)
    bounds = list(starts) + [N]
    for s, e in zip(bounds[:-1], bounds[1:]):
        labels[s:e] = np.minimum((np.arange(e - s) * n_states) // max(e - s, 1), n_states - 1)
    return labels


def init_kmeans(Xl: np.ndarray, n_states: int, rng: np.random.Generator, iters: int = 30) -> np.ndarray:
    """Lloyd's k-means on the stacked frame views (k-means++ seeding from ``rng``)."""
    Z = np.concatenate(list(Xl), axis=1)  # (N, P*D)
    Z = (Z - Z.mean(0)) / (Z.std(0) + 1e-12)
    centers = [Z[rng.integers(Z.shape[0])]]
    for _ in range(1, n_states):
        d2 = np.min(((Z[:, None] - np.array(centers)[None]) ** 2).sum(-1), axis=1)
        pick = rng.choice(Z.shape[0], p=d2 / d2.sum()) if d2.sum() > 0 else rng.integers(Z.shape[0])
        centers.append(Z[pick])
    C = np.array(centers)
    labels = np.zeros(Z.shape[0], dtype=int)
    for _ in range(iters):
        new = np.argmin(((Z[:, None] - C[None]) ** 2).sum(-1), axis=1)
        if np.array_equal(new, labels) and _ > 0:
            break
        labels = new
        for k in range(n_states):
            if np.any(labels == k):
                C[k] = Z[labels == k].mean(0)
    return labels


def _m_step(Xl: np.ndarray, gamma: np.ndarray, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Priors, means and MAP covariances from responsibilities gamma (K, N)."""
    P, N, D = Xl.shape
    Nk = gamma.sum(axis=1) + 1e-300  # (K,)
    priors = Nk / N
    mu = np.einsum("kn,pnd->kpd", gamma, Xl) / Nk[:, None, None]
    # scatter = sum_n g_kn x x^T - N_k mu mu^T, by batched matmuls
    wx = gamma[:, None, :, None] * Xl[None]  # (K, P, N, D)
    scatter = np.matmul(np.swapaxes(wx, -1, -2), Xl[None]) - Nk[:, None, None, None] * np.einsum("kpd,kpe->kpde", mu, mu)
    sigma = (scatter + psi[None]) / Nk[:, None, None, None]
    return priors, mu, sigma


def fit_tpgmm(Xl: np.ndarray, starts: Sequence[int], n_states: int, reg: float = 1e-3,
              init: str = "time", max_iter: int = 200, tol: float = 1e-4,
              rng: np.random.Generator | None = None,
              progress: Callable[[int, int], None] | None = None) -> TPGMMParams:
    """EM for a TP-GMM. ``Xl`` (P, N, D) holds all demonstrations seen from every frame,
    concatenated; ``starts`` are the first indices of the demonstrations; ``progress(it, max_iter)``
    is called after every iteration."""
    P, N, D = Xl.shape
    if N < n_states:
        raise ValueError(f"{N} samples cannot support {n_states} states")
    if init == "time":
        labels = init_time_bins(Xl, starts, n_states)
    elif init == "kmeans":
        labels = init_kmeans(Xl, n_states, rng if rng is not None else np.random.default_rng(0))
    else:
        raise ValueError(f"init must be 'time' or 'kmeans', got {init!r}")
    gamma = np.zeros((n_states, N))
    gamma[labels, np.arange(N)] = 1.0
    var = np.maximum(Xl.var(axis=1), 1e-12 * np.maximum(Xl.var(axis=1).max(), 1e-300))  # (P, D)
    psi = reg * N / n_states * np.einsum("pd,de->pde", var, np.eye(D))  # (P, D, D)
    priors, mu, sigma = _m_step(Xl, gamma, psi)
    history, lls = [], []
    for it in range(max_iter):
        logp = state_logpdf(Xl, mu, sigma) + np.log(priors + 1e-300)[:, None]
        norm = logsumexp(logp, axis=0)
        ll = float(norm.sum())
        inv = np.linalg.inv(sigma)
        log_prior = -0.5 * float(np.einsum("pde,kped->", psi, inv))
        history.append(ll + log_prior)
        lls.append(ll)
        # converged when the objective gains less than ``tol`` nats per sample
        if it > 0 and history[-1] - history[-2] < tol * N:
            break
        gamma = np.exp(logp - norm)
        priors, mu, sigma = _m_step(Xl, gamma, psi)
        if progress is not None:
            progress(it + 1, max_iter)
    log.debug("TP-GMM EM: %d iterations, objective %.3f", len(history), history[-1])
    return TPGMMParams(priors, mu, sigma, np.array(history), np.array(lls))


def responsibilities(params: TPGMMParams, Xl: np.ndarray) -> np.ndarray:
    logp = state_logpdf(Xl, params.mu, params.sigma) + np.log(params.priors + 1e-300)[:, None]
    return np.exp(logp - logsumexp(logp, axis=0))


def product_of_gaussians(mus: np.ndarray, sigmas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Product of J Gaussians (mus (J, D), sigmas (J, D, D)): precision-weighted mean and covariance."""
    lam = np.linalg.inv(sigmas)
    cov = np.linalg.inv(lam.sum(axis=0))
    mean = cov @ np.einsum("jde,je->d", lam, mus)
    return mean, 0.5 * (cov + cov.T)


def combine_frames(params: TPGMMParams, frames: Sequence[Frame], quat: slice | None = None) -> tuple[np.ndarray, np.ndarray]:
    """World-frame Gaussian per state for new task parameters: (K, D) means, (K, D, D) covariances.
    ``quat``: the columns of a unit-quaternion block, put in one hemisphere before the product."""
    P, D = params.n_frames, params.dim
    if len(frames) != P:
        raise ValueError(f"the model has {P} frames, {len(frames)} given")
    frames = [f.lifted(D) if f.dim != D else f for f in frames]
    A = np.stack([f.A for f in frames])  # (P, D, D)
    b = np.stack([f.b for f in frames])
    mw = np.einsum("pde,kpe->kpd", A, params.mu) + b[None]  # (K, P, D)
    sw = np.einsum("pde,kpef,pgf->kpdg", A, params.sigma, A)  # A S A^T
    lam = np.linalg.inv(sw)  # (K, P, D, D)
    if quat is not None:
        mw, lam = flip(mw, lam, hemisphere_signs(mw, lam, quat), quat)
    cov = np.linalg.inv(lam.sum(axis=1))
    mean = np.einsum("kde,kpef,kpf->kd", cov, lam, mw)
    return mean, 0.5 * (cov + np.swapaxes(cov, -1, -2))


def combine_frames_per_step(params: TPGMMParams, A: np.ndarray, b: np.ndarray, seq: np.ndarray,
                            quat: slice | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Moving task parameters: A (P, T, D, D), b (P, T, D) and the state per step seq (T,) ->
    the product of Gaussians of the active state at every step, (T, D) and (T, D, D)."""
    mu = params.mu[seq]  # (T, P, D)
    sigma = params.sigma[seq]  # (T, P, D, D)
    At = np.swapaxes(A, 0, 1)  # (T, P, D, D)
    mw = np.einsum("tpde,tpe->tpd", At, mu) + np.swapaxes(b, 0, 1)
    sw = At @ sigma @ np.swapaxes(At, -1, -2)
    lam = np.linalg.inv(sw)
    if quat is not None:
        mw, lam = flip(mw, lam, hemisphere_signs(mw, lam, quat), quat)
    cov = np.linalg.inv(lam.sum(axis=1))
    mean = np.einsum("tde,tpef,tpf->td", cov, lam, mw)
    return mean, 0.5 * (cov + np.swapaxes(cov, -1, -2))
