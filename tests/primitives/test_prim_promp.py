"""ProMP: conditioning against the Gaussian conditioning formulas, via points, sampling, interaction."""

import numpy as np

from primitives import InteractionProMP, ProMP


def _demos(rng, n=15, T=80):
    out = []
    s = np.linspace(0, 1, T)[:, None]
    for _ in range(n):
        a, b = rng.normal(size=2) * 0.2
        out.append(np.hstack([np.sin(np.pi * s) * (1 + a) + b, s * (1 + b) - a, np.cos(2 * s) + a * b]))
    return out


def _condition_by_formula(mean, cov, H, y, noise):
    """mu_a|b = mu_a + S_ab S_bb^-1 (y - mu_b) on the joint of (w, Hw + eps)."""
    n = mean.shape[0]
    joint_mean = np.r_[mean, H @ mean]
    joint_cov = np.block([[cov, cov @ H.T], [H @ cov, H @ cov @ H.T + noise * np.eye(H.shape[0])]])
    Saa, Sab, Sbb = joint_cov[:n, :n], joint_cov[:n, n:], joint_cov[n:, n:]
    inv = np.linalg.inv(Sbb)
    return joint_mean[:n] + Sab @ inv @ (y - joint_mean[n:]), Saa - Sab @ inv @ Sab.T


def test_conditioning_matches_gaussian_conditioning_formulas():
    p = ProMP.fit(_demos(np.random.default_rng(0)), n_basis=8)
    dims, phases = [0, 2], [0.3, 0.8]
    y = np.array([[0.9, 1.1], [0.5, 0.6]])
    c = p.condition(dims, y, phases, noise=1e-3)
    m, S = _condition_by_formula(p.mean_w, p.cov_w, p.psi(np.array(phases), dims), y.reshape(-1), 1e-3)
    assert np.allclose(c.mean_w, m, atol=1e-8)
    assert np.allclose(c.cov_w, S, atol=1e-8)


def test_via_point_is_passed_through():
    p = ProMP.fit(_demos(np.random.default_rng(1)), n_basis=10)
    target = np.array([1.3, 0.2, 0.8])
    c = p.via_point(0.5, target, noise=1e-8)
    traj = c.mean_trajectory(101)
    assert np.allclose(traj[50], target, atol=1e-4)
    _, cov = c.trajectory_distribution(101)
    _, prior = p.trajectory_distribution(101)
    assert np.trace(cov[50]) < 1e-4 * np.trace(prior[50])


def test_samples_follow_the_weight_distribution():
    p = ProMP.fit(_demos(np.random.default_rng(2)), n_basis=8)
    samples = p.sample(np.random.default_rng(3), n=4000, n_steps=50)
    mean, cov = p.trajectory_distribution(50)
    assert np.allclose(samples.mean(axis=0), mean, atol=0.02)
    assert np.allclose(samples[:, 25].std(axis=0) ** 2, np.diagonal(cov[25]), rtol=0.15, atol=1e-4)
    again = p.sample(np.random.default_rng(3), n=4000, n_steps=50)
    assert np.array_equal(samples, again)


def test_interaction_promp_predicts_the_robot_from_the_person():
    rng = np.random.default_rng(4)
    T = 60
    s = np.linspace(0, 1, T)[:, None]
    M = rng.normal(size=(3, 3))

    def demo(person):
        robot = (person @ M.T)[None] * s + (1 - s) * 0.1 + 0.002 * rng.normal(size=(T, 3))
        return np.hstack([np.repeat(person[None], T, 0), robot])

    train = [demo(rng.normal(size=3)) for _ in range(20)]
    ip = InteractionProMP.fit(train, observed=[0, 1, 2], n_basis=8)
    person = rng.normal(size=3)
    truth = (person @ M.T)[None] * s + (1 - s) * 0.1
    pred = ip.condition(None, person, 0.0).mean_trajectory(T)
    err = np.abs(pred - truth).max()
    assert err < 0.03  # basis-function representation error at the ends dominates
    assert err < 0.05 * np.abs(ip.mean_trajectory(T) - truth).max()  # conditioning is what made it right
