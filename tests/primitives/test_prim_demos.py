"""Demonstration files: round trip and clear validation errors."""

import numpy as np
import pytest

from primitives import DemoFileError, DemoSet, Demonstration, Frame, PrimitiveError, load_demos, save_demos, yaw_frame
from primitives.teacher import reach_2d


@pytest.fixture
def demo_dir(tmp_path):
    save_demos(reach_2d(3, np.random.default_rng(0)), tmp_path / "d", {"generated_by": "test"})
    return tmp_path / "d"


def _rewrite(folder, **changes):
    with np.load(folder / "demos.npz") as z:
        arrays = dict(z)
    arrays.update(changes)
    for k in [k for k, v in changes.items() if v is None]:
        del arrays[k]
    np.savez(folder / "demos.npz", **arrays)


def test_round_trip_keeps_data_fields_and_frames(demo_dir):
    ds = load_demos(demo_dir)
    orig = reach_2d(3, np.random.default_rng(0))
    assert len(ds) == 3 and ds.fields == (("position", 2), ("velocity", 2)) and ds.frame_names == ("start", "target")
    assert np.array_equal(ds[1].x, orig[1].x) and np.array_equal(ds[1].A, orig[1].A)
    assert ds.meta["generated_by"] == "test"


def test_manifest_count_mismatch_names_both_numbers(demo_dir):
    text = (demo_dir / "manifest.yaml").read_text().replace("n_demos: 3", "n_demos: 4")
    (demo_dir / "manifest.yaml").write_text(text)
    with pytest.raises(DemoFileError, match="n_demos: 4, the data holds 3") as err:
        load_demos(demo_dir)
    assert err.value.key == "n_demos"


def test_nan_is_reported_with_its_index(demo_dir):
    with np.load(demo_dir / "demos.npz") as z:
        x = z["x_1"].copy()
    x[17, 2] = np.nan
    _rewrite(demo_dir, x_1=x)
    with pytest.raises(DemoFileError, match=r"x_1 contains NaN .*\(17, 2\)"):
        load_demos(demo_dir)


def test_wrong_state_size_and_frame_shapes_are_explained(demo_dir):
    with np.load(demo_dir / "demos.npz") as z:
        x, A = z["x_0"], z["A_0"]
    _rewrite(demo_dir, x_0=x[:, :3])
    with pytest.raises(DemoFileError, match=r"x_0 has shape \(200, 3\), expected \(T, 4\)"):
        load_demos(demo_dir)
    _rewrite(demo_dir, x_0=x, A_0=A[:1])
    with pytest.raises(DemoFileError, match="do not fit 2 frames"):
        load_demos(demo_dir)


def test_time_must_increase_and_version_must_be_known(demo_dir):
    with np.load(demo_dir / "demos.npz") as z:
        t = z["t_2"].copy()
    t[5] = t[4]
    _rewrite(demo_dir, t_2=t)
    with pytest.raises(DemoFileError, match="not strictly increasing"):
        load_demos(demo_dir)
    text = (demo_dir / "manifest.yaml").read_text().replace("format_version: 1", "format_version: 9")
    (demo_dir / "manifest.yaml").write_text(text)
    with pytest.raises(DemoFileError, match="format_version 9 is not supported"):
        load_demos(demo_dir)


def test_missing_files_are_clear(tmp_path):
    with pytest.raises(DemoFileError, match="folder not found"):
        load_demos(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(DemoFileError, match="manifest not found"):
        load_demos(tmp_path / "empty")


def test_position_frames_are_lifted_to_position_and_velocity():
    f = yaw_frame([1.0, 2.0], 0.5)
    lifted = f.lifted(4)
    assert np.allclose(lifted.A[2:, 2:], f.A) and np.allclose(lifted.b, [1, 2, 0, 0])
    x = np.array([[1.0, 0.0, 0.3, 0.4]])
    local = lifted.to_local(x)
    assert np.allclose(lifted.to_world(local), x)
    d = Demonstration(np.arange(3) * 0.1, np.zeros((3, 4)), [f])  # a 2-D frame on a 4-D state
    assert d.A.shape == (1, 3, 4, 4)


def test_per_step_frames_are_kept_and_stored_per_step(tmp_path):
    T = 5
    A = np.repeat(np.eye(2)[None], T, 0)
    b = np.linspace(0, 1, T)[:, None] * np.ones(2)
    d = Demonstration(np.arange(T) * 0.1, np.ones((T, 2)), [(A, b)])
    assert not d.frames_constant
    assert np.allclose(d.local()[0, -1], [0, 0])
    save_demos(DemoSet((d, d)), tmp_path / "v")
    back = load_demos(tmp_path / "v")
    assert np.allclose(back[0].b, d.b)
    with pytest.raises(PrimitiveError, match="Frame: needs"):
        Frame(np.eye(2), np.zeros(3))


def test_with_velocity_appends_derivatives_and_lifts_frames():
    full = reach_2d(2, np.random.default_rng(9))
    pos_only = DemoSet(tuple(Demonstration(d.t, d.x[:, :2], [Frame(f.A[:2, :2], f.b[:2]) for f in d.frames])
                             for d in full), (("position", 2),), full.frame_names)
    again = pos_only.with_velocity()
    assert again.fields == (("position", 2), ("velocity", 2))
    assert np.allclose(again[0].x, full[0].x) and np.allclose(again[0].A, full[0].A) and np.allclose(again[0].b, full[0].b)
    with pytest.raises(ValueError, match="position-only"):
        full.with_velocity()
