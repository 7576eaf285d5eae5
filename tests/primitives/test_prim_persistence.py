"""Model files: round trips and format-version errors."""

import numpy as np
import pytest

from primitives import FORMAT_VERSION, InteractionProMP, ModelFormatError, ProMP, TPHSMM, load_model, save_model
from primitives.teacher import reach_2d


def test_tphsmm_round_trip_generates_the_same_motion(tmp_path):
    ds = reach_2d(5, np.random.default_rng(0))
    m = TPHSMM(5).fit(ds)
    save_model(m, tmp_path / "m.npz", {"demo_hash": "abc"})
    back = load_model(tmp_path / "m.npz")
    a = m.generate(ds[0].frames, ds[0].x[0, :2], duration_scale=1.3)
    b = back.generate(ds[0].frames, ds[0].x[0, :2], duration_scale=1.3)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.t, b.t)
    assert back.hyper() == m.hyper() and back.layout == m.layout and back.frame_names == m.frame_names


def test_promp_round_trips(tmp_path):
    rng = np.random.default_rng(1)
    trajs = [rng.normal(size=(30, 4)).cumsum(axis=0) for _ in range(5)]
    for model in (ProMP.fit(trajs, n_basis=6), InteractionProMP.fit(trajs, observed=[0, 1], n_basis=6)):
        save_model(model, tmp_path / "p.npz")
        back = load_model(tmp_path / "p.npz")
        assert type(back) is type(model)
        assert np.array_equal(back.mean_trajectory(20), model.mean_trajectory(20))


def test_unknown_format_version_is_a_clear_error(tmp_path):
    rng = np.random.default_rng(2)
    save_model(ProMP.fit([rng.normal(size=(10, 2)) for _ in range(3)], n_basis=4), tmp_path / "p.npz")
    with np.load(tmp_path / "p.npz") as z:
        arrays = dict(z)
    arrays["format_version"] = np.array(FORMAT_VERSION + 1)
    np.savez(tmp_path / "future.npz", **arrays)
    with pytest.raises(ModelFormatError, match="format_version 2 is not supported"):
        load_model(tmp_path / "future.npz")
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ModelFormatError, match="not a primitive model"):
        load_model(tmp_path / "other.npz")
