"""Sparse Latent Space Policy Search (Luck, Pajarinen, Berger, Kyrki, Ben Amor, AAAI 2016) and its
full-dimensional variant.

The policy parameters of one rollout are a D x b matrix (D degrees of freedom, b basis functions), factorised
as in the seed's eq. (2):

    Theta = M + (W Z + E) L^T,   Z ~ N(0, I_{n x b}),   E_ij ~ N(0, 1/tau_m(i)),

with the latent projection W in R^{D x n}, the mean M, and L the Cholesky factor of the exploration's
correlation over time (identity: the paper's uncorrelated noise; see ``trajectory.time_correlation``). The
rows of W are split into the declared parameter groups m (e.g. arm: x, y, z; base: x); each group has its
own automatic-relevance precisions alpha_{m,k} over the latent columns, which switches whole latent
dimensions off for a group (group sparsity, as in group factor analysis).

After each iteration the model is refitted by reward-weighted variational inference (mean field q(Z) q(W)
q(alpha) q(tau), M a point estimate) on the best ``keep`` rollouts of the iteration just run, each weighted by
r_j = exp(-beta (C_j - C_min) / (C_max - C_min)). As in the paper, every group m has its own noise precision
tau_m (groups may be in different units: metres of the hand, metres of the base, radians of a joint). In the
whitened coordinates Y = Theta L^{-T}, with m(d) the group of row d and T = diag(tau_m(d)):

    m_i       = sum_j r_j y_ji / sum_j r_j   (the weighted ML mean: y ~ N(m, W W^T + T^-1), z zero-mean)
    q(z_ji)   = N(Sz <W>^T T (y_ji - m_i),  Sz),    Sz = (I + sum_d tau_m(d) <w_d w_d^T>)^{-1}
    q(w_d)    = N(Sw_d tau_m(d) sum_ji r_j <z_ji> (y_jid - m_id),  Sw_d),
                Sw_d = (diag(alpha_m(d)) + tau_m(d) sum_ji r_j <z z^T>)^{-1}
    q(alpha_mk) = Gamma(a0 + D_m / 2,  b0 + 1/2 sum_{d in m} <w_dk^2>)
    q(tau_m)  = Gamma(a0 + D_m b sum_j r_j / 2,  b0 + 1/2 sum_{d in m} sum_ji r_j <(y_jid - m_id - w_d z_ji)^2>)

These are the updates of Luck et al.'s GrouPS with the rollout's parameter matrix as the "action" (the seed's
eq. 2 with phi the basis functions: the exploration is drawn once per rollout on the weights, not per time
step, and correlated in time through L). Two deliberate differences from the paper: M is a point estimate
(the paper keeps a broad Gaussian q(M) around the previous mean, whose mean is the same weighted fit), and the
rollouts are weighted by exponentiated normalised costs instead of raw returns (the costs here are distances,
not positive rewards).

The full-dimensional variant drops W and Z: Theta = M + E L^T with one variance per degree of freedom, fitted
by the same weighting (a PoWER-style reward-weighted maximum likelihood).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SearchSettings:
    groups: tuple[tuple[str, tuple[int, ...]], ...]  # (name, row indices of Theta)
    latent_dim: int = 2
    initial_std: float = 0.05  # m, exploration of each parameter before the first update
    min_std: float = 0.004  # m, exploration floor
    beta: float = 8.0  # reward weighting sharpness on normalised costs
    keep: int = 10  # the best rollouts of an iteration that the update fits (importance sampling by selection)
    vb_iterations: int = 30
    correlation: float = 0.0  # time correlation length of exploration, phase units (0: uncorrelated)
    a0: float = 1e-6  # broad Gamma priors on alpha and tau
    b0: float = 1e-6
    smoothing: float = 0.0  # weight of the jerk prior on the mean update (0: the plain weighted mean)


def smoothed_step(M_old: np.ndarray, M_new: np.ndarray, jerk_gram: np.ndarray | None, weight: float) -> np.ndarray:
    """The mean update with a jerk prior: per degree of freedom the step d = m_new - m_old is replaced by
    argmin_x ||x - d||^2 + weight x^T Q x = (I + weight Q)^-1 d, Q the jerk quadratic form of the basis
    weights (``trajectory.jerk_gram``, scaled to unit trace / b). The weighted mean of a few exploratory
    rollouts keeps part of their noise; this keeps the smooth part of the step (a moved end, a slower
    approach) and drops the wiggles, so the learned mean stays about as smooth as the imitation."""
    if jerk_gram is None or weight <= 0.0:
        return M_new
    b = len(jerk_gram)
    Q = jerk_gram * (b / np.trace(jerk_gram))
    return M_old + (M_new - M_old) @ np.linalg.inv(np.eye(b) + weight * Q)


def reward_weights(costs: np.ndarray, beta: float) -> np.ndarray:
    c = np.asarray(costs, float)
    span = float(c.max() - c.min())
    return np.exp(-beta * (c - c.min()) / span) if span > 0 else np.ones_like(c)


def best_of(thetas: list[np.ndarray], costs: list[float], keep: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``keep`` cheapest rollouts of one iteration (parameters, costs). Only the iteration just run, as in
    GrouPS: with a noisy cost (the tracked hand), a history of the best rollouts ever keeps the lucky ones."""
    order = np.argsort(np.asarray(costs, float))[:keep]
    return np.array([np.asarray(thetas[i], float) for i in order]), np.asarray(costs, float)[order]


class LatentSpaceSearch:
    """SLSPS over a D x b parameter matrix; ``sample`` draws one rollout's Theta, ``update`` refits."""

    method = "slsps"

    def __init__(self, mean: np.ndarray, L: np.ndarray, settings: SearchSettings, rng: np.random.Generator,
                 jerk_gram: np.ndarray | None = None):
        self.s, self.jerk_gram = settings, jerk_gram
        D, b = mean.shape
        self.D, self.b, self.n = D, b, settings.latent_dim
        self.L, self.Linv = L, np.linalg.inv(L)
        self.M = np.array(mean, float)
        self.group_of = np.zeros(D, int)
        for g, (_, rows) in enumerate(settings.groups):
            self.group_of[list(rows)] = g
        # half of the initial variance through the latent space, half as independent noise
        W = rng.normal(size=(D, self.n))
        W /= np.linalg.norm(W, axis=1, keepdims=True)
        self.W = W * settings.initial_std * np.sqrt(0.5)
        self.Sw = np.zeros((D, self.n, self.n))
        self.tau = np.full(len(settings.groups), 1.0 / (0.5 * settings.initial_std ** 2))
        self.alpha = np.ones((len(settings.groups), self.n))

    # ------------------------------------------------------------------ sampling
    def sample(self, rng: np.random.Generator) -> np.ndarray:
        Z = rng.normal(size=(self.n, self.b))
        E = rng.normal(size=(self.D, self.b)) / np.sqrt(self.tau[self.group_of])[:, None]
        return self.M + (self.W @ Z + E) @ self.L.T

    def exploration_std(self) -> float:
        """RMS standard deviation of one parameter under the current search distribution."""
        var = np.sum(self.W ** 2, axis=1).mean() + np.mean(1.0 / self.tau[self.group_of])
        return float(np.sqrt(var))

    # ------------------------------------------------------------------ variational update
    def update(self, thetas: list[np.ndarray], costs: list[float]) -> None:
        T, C = best_of(thetas, costs, self.s.keep)
        r = reward_weights(C, self.s.beta)
        Y = T @ self.Linv.T  # whitened (N, D, b)
        # the weighted maximum-likelihood mean of y ~ N(m, W W^T + T^-1) is the weighted mean, whatever W is
        Mw = np.einsum("j,jdb->db", r, Y) / r.sum()
        R = Y - Mw[None]
        W, Sw, tau, alpha = self.W, self.Sw, self.tau.copy(), self.alpha
        n, D, b, rs, gof = self.n, self.D, self.b, r.sum(), self.group_of
        groups = [list(rows) for _, rows in self.s.groups]
        for _ in range(self.s.vb_iterations):
            td = tau[gof]  # the precision of each row's group
            WW = np.einsum("dn,dm->dnm", W, W) + Sw  # <w_d w_d^T>
            Sz = np.linalg.inv(np.eye(n) + np.einsum("d,dnm->nm", td, WW))
            mu = np.einsum("nk,jkb->jnb", Sz @ (W.T * td), R)  # (N, n, b)
            A = np.einsum("j,jnb,jmb->nm", r, mu, mu) + b * rs * Sz  # sum_ji r_j <z z^T>
            Swn = np.linalg.inv(alpha[gof][:, :, None] * np.eye(n)[None] + td[:, None, None] * A[None])
            Wn = np.einsum("dnm,d,dm->dn", Swn, td, np.einsum("j,jnb,jdb->dn", r, mu, R))
            W, Sw = Wn, Swn
            for g, rows in enumerate(groups):
                ew2 = np.sum(W[rows] ** 2, axis=0) + np.sum(Sw[rows][:, np.arange(n), np.arange(n)], axis=0)
                alpha[g] = (self.s.a0 + 0.5 * len(rows)) / (self.s.b0 + 0.5 * ew2)
            WW = np.einsum("dn,dm->dnm", W, W) + Sw
            resid = R - np.einsum("dn,jnb->jdb", W, mu)
            err = (np.einsum("j,jdb->d", r, resid ** 2) + rs * b * np.einsum("dnm,mn->d", WW, Sz)
                   + np.einsum("j,jnb,dnm,jmb->d", r, mu, Sw, mu))  # per row
            for g, rows in enumerate(groups):
                tau[g] = (self.s.a0 + 0.5 * len(rows) * b * rs) / (self.s.b0 + 0.5 * err[rows].sum())
        tau = np.minimum(tau, 1.0 / self.s.min_std ** 2)
        self.W, self.Sw, self.tau, self.alpha = W, Sw, tau, alpha
        self.M = smoothed_step(self.M, Mw @ self.L.T, self.jerk_gram, self.s.smoothing)

    def group_relevance(self) -> dict[str, list[float]]:
        """1/alpha per group and latent dimension: near zero where a group does not use a latent dimension."""
        return {name: [float(1.0 / a) for a in self.alpha[g]] for g, (name, _) in enumerate(self.s.groups)}

    # ------------------------------------------------------------------ persistence
    def state(self) -> dict:
        return {"method": self.method, "M": self.M.tolist(), "W": self.W.tolist(), "tau": self.tau.tolist(),
                "alpha": self.alpha.tolist()}

    def restore(self, state: dict) -> None:
        self.M, self.W = np.array(state["M"], float), np.array(state["W"], float)
        # a profile written before tau was per group holds one number: every group starts from it
        self.tau = np.broadcast_to(np.array(state["tau"], float), (len(self.s.groups),)).copy()
        self.alpha = np.array(state["alpha"], float)
        self.Sw = np.zeros((self.D, self.n, self.n))


class FullDimensionalSearch:
    """The same reward-weighted search without the latent space: Theta = M + E L^T, a variance per DoF."""

    method = "full-dimensional"

    def __init__(self, mean: np.ndarray, L: np.ndarray, settings: SearchSettings, rng: np.random.Generator,
                 jerk_gram: np.ndarray | None = None):
        self.s, self.jerk_gram = settings, jerk_gram
        self.D, self.b = mean.shape
        self.L, self.Linv = L, np.linalg.inv(L)
        self.M = np.array(mean, float)
        self.var = np.full(self.D, settings.initial_std ** 2)

    def sample(self, rng: np.random.Generator) -> np.ndarray:
        E = rng.normal(size=(self.D, self.b)) * np.sqrt(self.var)[:, None]
        return self.M + E @ self.L.T

    def exploration_std(self) -> float:
        return float(np.sqrt(self.var.mean()))

    def update(self, thetas: list[np.ndarray], costs: list[float]) -> None:
        T, C = best_of(thetas, costs, self.s.keep)
        r = reward_weights(C, self.s.beta)
        Y = T @ self.Linv.T
        Mw = np.einsum("j,jdb->db", r, Y) / r.sum()
        self.var = np.maximum(np.einsum("j,jdb->d", r, (Y - Mw[None]) ** 2) / (self.b * r.sum()), self.s.min_std ** 2)
        self.M = smoothed_step(self.M, Mw @ self.L.T, self.jerk_gram, self.s.smoothing)

    def group_relevance(self) -> dict[str, list[float]]:
        return {}

    def state(self) -> dict:
        return {"method": self.method, "M": self.M.tolist(), "var": self.var.tolist()}

    def restore(self, state: dict) -> None:
        self.M, self.var = np.array(state["M"], float), np.array(state["var"], float)


def make_search(method: str, mean: np.ndarray, L: np.ndarray, settings: SearchSettings,
                rng: np.random.Generator, jerk_gram: np.ndarray | None = None) -> LatentSpaceSearch | FullDimensionalSearch:
    if method == "slsps":
        return LatentSpaceSearch(mean, L, settings, rng, jerk_gram)
    if method == "full-dimensional":
        return FullDimensionalSearch(mean, L, settings, rng, jerk_gram)
    raise ValueError(f"unknown search method {method!r}")
