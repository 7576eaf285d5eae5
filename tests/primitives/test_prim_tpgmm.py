"""TP-GMM: EM monotonicity and the product of Gaussians."""

import numpy as np
import pytest

from primitives import Frame
from primitives.teacher import reach_2d
from primitives.tpgmm import TPGMMParams, combine_frames, fit_tpgmm, gauss_logpdf, product_of_gaussians


def _views(ds):
    views = [d.local() for d in ds]
    return np.concatenate(views, axis=1), np.cumsum([0] + [v.shape[1] for v in views[:-1]])


@pytest.mark.parametrize("init", ["time", "kmeans"])
def test_em_objective_never_decreases(init):
    Xl, starts = _views(reach_2d(6, np.random.default_rng(0)))
    p = fit_tpgmm(Xl, starts, 5, reg=1e-4, init=init, tol=0.0, max_iter=40, rng=np.random.default_rng(1))
    assert p.history.shape[0] == 40
    assert np.all(np.diff(p.history) >= -1e-8 * np.abs(p.history[1:]))


def test_em_plain_loglik_never_decreases_with_tiny_regularisation():
    Xl, starts = _views(reach_2d(6, np.random.default_rng(2)))
    p = fit_tpgmm(Xl, starts, 4, reg=1e-12, tol=0.0, max_iter=30)
    assert np.all(np.diff(p.loglik) >= -1e-6)
    assert p.loglik[-1] > p.loglik[0]


def test_regularisation_bounds_covariances_from_below():
    Xl, starts = _views(reach_2d(4, np.random.default_rng(3)))
    reg, K = 1e-2, 6
    p = fit_tpgmm(Xl, starts, K, reg=reg)
    # Sigma_kj = (scatter + reg N/K diag(var_j)) / N_k >= reg / K diag(var_j), since N_k <= N
    floor = reg / K * np.einsum("pd,de->pde", Xl.var(axis=1), np.eye(Xl.shape[2]))
    assert np.linalg.eigvalsh(p.sigma - floor[None]).min() > -1e-12
    unreg = fit_tpgmm(Xl, starts, K, reg=1e-9)
    assert np.linalg.eigvalsh(unreg.sigma - floor[None]).min() < 0  # the floor is the regulariser's doing


def test_product_of_two_gaussians_matches_closed_form():
    rng = np.random.default_rng(4)
    L1, L2 = rng.normal(size=(2, 3, 3))
    S1, S2 = L1 @ L1.T + np.eye(3), L2 @ L2.T + np.eye(3)
    m1, m2 = rng.normal(size=(2, 3))
    mean, cov = product_of_gaussians(np.stack([m1, m2]), np.stack([S1, S2]))
    expect_cov = S1 @ np.linalg.inv(S1 + S2) @ S2  # the textbook form
    expect_mean = S2 @ np.linalg.inv(S1 + S2) @ m1 + S1 @ np.linalg.inv(S1 + S2) @ m2
    assert np.allclose(cov, expect_cov)
    assert np.allclose(mean, expect_mean)
    # and the product density is proportional to the normalised result
    X = rng.normal(size=(5, 3))
    ratio = gauss_logpdf(X, m1, S1) + gauss_logpdf(X, m2, S2) - gauss_logpdf(X, mean, cov)
    assert np.allclose(ratio, ratio[0])


def test_combine_frames_maps_each_frame_then_multiplies():
    rng = np.random.default_rng(5)
    K, P, D = 2, 2, 2
    mu = rng.normal(size=(K, P, D))
    L = rng.normal(size=(K, P, D, D))
    sigma = L @ np.swapaxes(L, -1, -2) + 0.1 * np.eye(D)
    params = TPGMMParams(np.full(K, 0.5), mu, sigma, np.zeros(1), np.zeros(1))
    th = 0.7
    frames = [Frame(np.eye(2), np.array([1.0, 2.0])),
              Frame(np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]]), np.array([-1.0, 0.5]))]
    mean, cov = combine_frames(params, frames)
    for k in range(K):
        ms = np.stack([f.A @ mu[k, j] + f.b for j, f in enumerate(frames)])
        ss = np.stack([f.A @ sigma[k, j] @ f.A.T for j, f in enumerate(frames)])
        m, c = product_of_gaussians(ms, ss)
        assert np.allclose(mean[k], m) and np.allclose(cov[k], c)
