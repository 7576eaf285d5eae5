"""The handover policy-search kind: bad input, the learner, the costs, exploration, persistence."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from primitives.handover.costs import distance_cost, jerk_cost
from primitives.handover.slsps import FullDimensionalSearch, LatentSpaceSearch, SearchSettings, smoothed_step
from primitives.handover.trajectory import BasisTrajectory, jerk_gram, time_correlation
from tamp.cli import main
from tamp.errors import InputError
from tamp.kinds import load_domain

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "handover"


def _copy(tmp_path: Path, old: str, new: str) -> Path:
    dst = tmp_path / "handover"
    shutil.copytree(DOMAIN, dst, ignore=shutil.ignore_patterns("scenarios"))
    path = dst / "domain.yaml"
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))
    return path


@pytest.mark.parametrize("old,new,message", [
    ("groups: {arm: [x, y, z], base: [x]}", "groups: {arm: [x, y, z], legs: [x]}", "unknown parameter group 'legs'"),
    ("basis: {count: 10,", "basis: {count: -3,", "count: must be a whole number >= 2"),
    ("frame: person ", "frame: persn ", "unknown frame 'persn' (did you mean 'person'?)"),
    ("latent_dim: 2", "latent_dim: 7", "latent_dim: 7 is larger than the 4 parameters"),
])
def test_broken_domains_exit_2_with_file_line_and_fix(tmp_path, capsys, old, new, message):
    path = _copy(tmp_path, old, new)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    line = next(n for n, text in enumerate(path.read_text().splitlines(), 1) if new in text)
    assert message in err and f"domain.yaml:{line}:" in err and "fix:" in err, err
    with pytest.raises(InputError):
        load_domain(path)


def test_costs_weight_the_end_and_jerk_penalises_wiggles():
    x = np.zeros((50, 3))
    late, early = x.copy(), x.copy()
    late[-1, 0], early[10, 0] = 0.1, 0.1
    assert distance_cost(late, x) > 100 * distance_cost(early, x)  # e^{-(T - i)}: the end counts
    traj = BasisTrajectory(10, 100, 2.5)
    W = np.linspace([0, 0, 0], [0.3, 0.2, 0.1], 10)
    smooth = traj.path(W, np.zeros(3))
    wiggly = traj.path(W + np.random.default_rng(0).normal(0, 0.08, W.shape), np.zeros(3))
    assert jerk_cost(wiggly, traj.dt) > 1.5 * jerk_cost(smooth, traj.dt)


def test_imitation_fit_reproduces_a_demonstration():
    traj = BasisTrajectory(10, 100, 2.5)
    W = np.linspace([0.6, 0.0, 0.75], [0.4, 0.2, 1.1], 10)
    demo = traj.path(W, np.array([0.6, 0.0, 0.75]))
    fitted = traj.fit(demo[None])[0]
    assert np.max(np.abs(traj.path(fitted, demo[0]) - demo)) < 1e-3


def test_time_correlated_exploration_is_smoother():
    traj, rng = BasisTrajectory(10, 100, 2.5), np.random.default_rng(1)
    jerks = {}
    for length in (0.0, 0.25):
        L = time_correlation(10, length)
        jerks[length] = np.mean([jerk_cost(traj.path((rng.normal(0, 0.05, (3, 10)) @ L.T).T, np.zeros(3)), traj.dt)
                                 for _ in range(50)])
    assert jerks[0.25] < 0.5 * jerks[0.0]


def test_jerk_prior_on_the_mean_update_drops_wiggles_and_keeps_the_move():
    """A step of the mean = a smooth move of the end + exploration noise: with the prior its jerk is near the
    smooth move's, the end still moves most of the way; weight 0 is the plain step."""
    traj, rng = BasisTrajectory(10, 100, 2.5), np.random.default_rng(4)
    Q = jerk_gram(traj)
    p0 = np.array([0.6, 0.0, 0.75])
    M0 = traj.fit(traj.path(np.linspace(p0, [0.4, 0.2, 1.1], 10), p0)[None])[0].T  # (3, 10)
    move = np.outer([0.1, -0.05, 0.08], np.linspace(0.0, 1.0, 10))  # the end moves 14 cm, smoothly
    step = move + rng.normal(0, 0.05, (3, 10))
    S = lambda M: jerk_cost(traj.path(M.T, p0), traj.dt)  # noqa: E731
    end = lambda M: traj.path(M.T, p0)[-1]  # noqa: E731
    smooth = smoothed_step(M0, M0 + step, Q, 10.0)
    assert np.array_equal(smoothed_step(M0, M0 + step, Q, 0.0), M0 + step)
    assert S(smooth) < 0.5 * S(M0 + step) and S(smooth) < 1.5 * S(M0 + move)
    moved = np.linalg.norm(end(smooth) - end(M0)) / np.linalg.norm(end(M0 + move) - end(M0))
    assert moved > 0.6, moved


def test_every_learner_starts_from_the_same_exploration():
    """CMA-ES searches the whitened weights, so its first generation has the spread and the correlation in
    time of SLSPS's and the full-dimensional search's first iteration (an isotropic start in the weights
    explores the end point with about 0.6x their spread)."""
    from tamp.policy_search.cmaes import CmaSearch

    settings = SearchSettings((("arm", (0, 1, 2)),), latent_dim=2, initial_std=0.15, correlation=0.4)
    L, rng = time_correlation(10, 0.4), np.random.default_rng(3)
    searches = [LatentSpaceSearch(np.zeros((3, 10)), L, settings, rng), FullDimensionalSearch(np.zeros((3, 10)), L, settings, rng),
                CmaSearch(np.zeros((3, 10)), settings, 5, 3000, L)]
    psi_end = BasisTrajectory(10, 100, 2.5).features()[-1]
    for search in searches:
        draws = np.array([search.sample(rng) for _ in range(3000)])  # (N, 3, 10)
        assert abs(draws.std() - 0.15) < 0.01, search.method
        corr = np.corrcoef(draws[:, :, 4].ravel(), draws[:, :, 5].ravel())[0, 1]
        assert abs(corr - (L @ L.T)[4, 5]) < 0.05, (search.method, corr)
        assert abs((draws @ psi_end).std() - 0.15 * np.sqrt(psi_end @ L @ L.T @ psi_end)) < 0.01, search.method


@pytest.mark.parametrize("cls", [LatentSpaceSearch, FullDimensionalSearch])
def test_search_finds_a_shifted_target(cls):
    """A 3 x 10 parameter matrix whose cost is the distance of its last column to a target 0.3 m away."""
    rng = np.random.default_rng(0)
    target = np.array([0.3, -0.2, 0.1])
    settings = SearchSettings((("arm", (0, 1, 2)),), latent_dim=2, initial_std=0.15, correlation=0.25)
    search = cls(np.zeros((3, 10)), time_correlation(10, 0.25), settings, rng)
    cost = lambda th: float(np.linalg.norm(th[:, -1] - target))  # noqa: E731
    start = cost(search.M)
    for it in range(8):
        thetas = [search.sample(rng) for _ in range(20 if it == 0 else 10)]
        search.update(thetas, [cost(t) for t in thetas])
    assert cost(search.M) < 0.25 * start
    assert search.exploration_std() < settings.initial_std


def test_group_sparsity_switches_off_latent_dimensions_a_group_does_not_use():
    """Samples whose base row never varies: the base group's relevance 1/alpha collapses, the arm's does not."""
    rng = np.random.default_rng(2)
    settings = SearchSettings((("arm", (0, 1, 2)), ("base", (3,))), latent_dim=2, initial_std=0.1, keep=40)
    search = LatentSpaceSearch(np.zeros((4, 10)), np.eye(10), settings, rng)
    thetas = []
    for _ in range(40):
        t = np.zeros((4, 10))
        t[:3] = np.outer(rng.normal(0, 0.1, 3), np.ones(10)) + rng.normal(0, 0.1) * np.array([[1], [1], [0]])
        thetas.append(t)
    search.update(thetas, list(rng.uniform(0, 1, 40)))
    rel = search.group_relevance()
    assert max(rel["base"]) < 0.01 * max(rel["arm"])


def test_each_group_gets_its_own_noise_precision():
    """Rows in different units (the paper's tau_m per group): the noise of a group whose samples spread 10x
    wider is fitted about 100x less precise, and a sample drawn afterwards spreads accordingly."""
    rng = np.random.default_rng(3)
    settings = SearchSettings((("arm", (0, 1, 2)), ("base", (3,))), latent_dim=1, initial_std=0.1, keep=60)
    search = LatentSpaceSearch(np.zeros((4, 10)), np.eye(10), settings, rng)
    thetas = [np.vstack([rng.normal(0, 0.01, (3, 10)), rng.normal(0, 0.1, (1, 10))]) for _ in range(60)]
    search.update(thetas, [1.0] * 60)
    assert 30 < search.tau[0] / search.tau[1] < 300
    spread = np.std([search.sample(rng) for _ in range(200)], axis=(0, 2))
    assert spread[3] > 5 * spread[:3].max()


def test_profile_round_trip_and_bad_profile():
    domain = load_domain(DOMAIN)
    user = domain.default_user()
    with pytest.raises(ValueError):
        domain.recall(user, {"conditions": {"fixed/standing/no-sling": {"iteration": 3}}})
    assert domain.recall(user, domain.remember(user, None)).profile == {"conditions": {}}
