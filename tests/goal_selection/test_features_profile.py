import numpy as np
from scipy.optimize import approx_fprime

from tamp.goal_selection.features import feature_map
from tamp.goal_selection.model import ObjectSpec
from tamp.goal_selection.profile import Dataset, ProfileConfig, _loo, fit_profile


def test_feature_vector_has_paper_groups_for_every_class_and_pair(small_scene):
    fmap = feature_map(small_scene)
    # per class: position 2, dispersion 2, 4 landmarks x 2; per pair: 2
    assert fmap.dim == 2 * (4 + 8) + 1 * 2
    assert "pink.to_top_right_x" in fmap.names and "pink-blue.distance_y" in fmap.names


def test_features_match_hand_computation(small_scene):
    fmap = feature_map(small_scene)
    g = small_scene.grid
    cells = (g.cell(3, 2), g.cell(0, 0), g.cell(3, 0))  # pink top right, blues bottom left and right
    f = dict(zip(fmap.names, fmap(np.array([cells]))[0]))
    assert f["pink.position_x"] == 1.0 and f["pink.position_y"] == 1.0 and f["pink.dispersion_x"] == 0.0
    assert np.isclose(f["blue.position_x"], 0.5) and np.isclose(f["blue.dispersion_x"], 0.5)
    assert np.isclose(f["blue.to_top_left_y"], 1.0) and np.isclose(f["blue.to_bottom_left_x"], 0.5)
    assert np.isclose(f["pink-blue.distance_x"], 0.5) and np.isclose(f["pink-blue.distance_y"], 1.0)


def test_features_do_not_depend_on_object_count(small_scene):
    g = small_scene.grid
    four = small_scene.with_objects(small_scene.objects + (ObjectSpec("pink_basket", "pink", "basket"),))
    a = feature_map(small_scene)(np.array([(g.cell(3, 2), g.cell(0, 0), g.cell(0, 1))]))
    b = feature_map(four)(np.array([(g.cell(3, 2), g.cell(0, 0), g.cell(0, 1), g.cell(3, 2))]))
    # two pink objects stacked in the same place describe the same class position as one
    assert np.allclose(a, b)


def test_batch_features_equal_single_features(small_scene, rng):
    fmap = feature_map(small_scene)
    batch = np.array([rng.choice(12, 3, replace=False) for _ in range(5)])
    assert np.allclose(fmap(batch), np.vstack([fmap(p[None]) for p in batch]))


def test_value_is_kernel_beta_posterior_mean():
    from tamp.goal_selection.profile import Profile
    p = Profile(np.array([[0.0], [1.0]]), np.array([2.0, 0.0]), np.array([0.0, 3.0]), np.array([0.5]), 0.1, 0.9, ("f",))
    k = np.exp(-0.5 * (np.array([0.0, 1.0]) - 0.4) ** 2 / 0.25)
    a, b = k @ [2, 0] + 0.1, k @ [0, 3] + 0.9
    assert np.isclose(p.value(np.array([[0.4]]))[0], a / (a + b))
    far = p.value(np.array([[50.0]]))[0]
    assert np.isclose(far, 0.1)  # the prior mean alpha0 / (alpha0 + beta0) far from the data


def test_loo_gradient_matches_finite_differences(rng):
    x = rng.random((12, 3))
    a = (x[:, 0] > 0.5).astype(float)
    b = 1 - a
    h = np.array([0.3, 0.5, 0.8])
    _, grad = _loo(h, x, a, b, a / (a + b), 0.1, 0.9)
    num = approx_fprime(h, lambda v: _loo(v, x, a, b, a / (a + b), 0.1, 0.9)[0], 1e-6)
    assert np.allclose(grad, num, rtol=1e-3, atol=1e-6)


def test_bandwidth_fit_selects_the_feature_the_labels_depend_on(rng):
    x = rng.random((60, 4))
    labels = (np.abs(x[:, 2] - 0.7) < 0.15).astype(float)
    prof = fit_profile(Dataset(x, labels), ("a", "b", "c", "d"), ProfileConfig())
    assert prof.selected()[0] == "c"
    assert prof.bandwidth[2] < min(prof.bandwidth[[0, 1, 3]])
    assert np.all(prof.bandwidth > 0)
