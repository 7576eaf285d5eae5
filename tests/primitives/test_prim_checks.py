"""In-memory input defects: each public entry point raises PrimitiveError naming the argument and index."""

import numpy as np
import pytest

from primitives import DemoSet, Demonstration, Frame, InteractionProMP, PrimitiveError, TPHSMM, load_model, save_model
from primitives.teacher import reach_2d, strap_demos


@pytest.fixture(scope="module")
def reach():
    return reach_2d(4, np.random.default_rng(0), n_steps=60)


@pytest.fixture(scope="module")
def model(reach):
    return TPHSMM(3).fit(reach)


def _replace(demos, i, **kw):
    d = demos[i]
    new = Demonstration(kw.get("t", d.t), kw.get("x", d.x), kw.get("frames", (d.A, d.b)))
    return DemoSet(demos.demos[:i] + (new,) + demos.demos[i + 1:], demos.fields, demos.frame_names)


def test_nan_in_a_demo_names_the_demo(reach):
    x = reach[2].x.copy()
    x[5, 1] = np.nan
    with pytest.raises(PrimitiveError, match=r"demos\[2\]\.x: contains NaN .*index \(5, 1\)"):
        TPHSMM(3).fit(_replace(reach, 2, x=x))


def test_non_increasing_time_names_the_demo_and_sample(reach):
    t = reach[1].t.copy()
    t[10] = t[9]
    with pytest.raises(PrimitiveError, match=r"demos\[1\]\.t: time stamps are not strictly increasing \(t\[9\]"):
        TPHSMM(3).fit(_replace(reach, 1, t=t))


def test_singular_frame_in_a_demo_names_demo_and_frame(reach):
    A = reach[3].A.copy()
    A[1, 0] = 0.0  # frame 1, first step: a zero row
    with pytest.raises(PrimitiveError, match=r"demos\[3\]\.frames\[1\]\.A: is singular"):
        TPHSMM(3).fit(_replace(reach, 3, frames=(A, reach[3].b)))


def test_motionless_identical_demos_are_refused_before_the_numerics():
    t = np.arange(20) * 0.1
    frames = [Frame(np.eye(6), np.zeros(6)), Frame(np.eye(6), np.r_[0.5, 0, 0, 0, 0, 0])]
    d = Demonstration(t, np.tile([0.1, 0.0, 0.2, 0, 0, 0], (20, 1)), frames)
    with pytest.raises(PrimitiveError, match="demos: every demonstration is the same motionless sample"):
        TPHSMM(2).fit(DemoSet((d, d, d), (("position", 3), ("velocity", 3))))


def test_more_states_than_samples_is_refused(reach):
    short = DemoSet(tuple(Demonstration(d.t[:5], d.x[:5], (d.A[:, :5], d.b[:, :5])) for d in reach.demos[:2]),
                    reach.fields, reach.frame_names)
    with pytest.raises(PrimitiveError, match=r"n_states: 11 states but only 10 samples .*use at most 10 states"):
        TPHSMM(11).fit(short)
    with pytest.raises(PrimitiveError, match="n_states: must be an integer >= 1"):
        TPHSMM(0)


def test_singular_frame_at_generation_names_the_frame(model, reach):
    d = reach[0]
    bad = Frame(np.zeros((4, 4)), d.frames[1].b)
    with pytest.raises(PrimitiveError, match=r"frames\[1\]\.A: is singular"):
        model.generate([d.frames[0], bad], d.x[0, :2])


def test_nan_frame_origin_and_nan_start(model, reach):
    d = reach[0]
    with pytest.raises(PrimitiveError, match=r"frames\[0\]\.b: contains NaN"):
        model.generate([Frame(d.frames[0].A, np.full(4, np.nan)), d.frames[1]], d.x[0, :2])
    with pytest.raises(PrimitiveError, match=r"start: contains NaN .*index \(1,\)"):
        model.generate(d.frames, np.array([0.1, np.nan]))
    with pytest.raises(PrimitiveError, match=r"current: contains NaN"):
        model.generate_online(d.frames, np.array([np.nan, 0.0]), elapsed=0.1)


def test_wrong_number_of_frames_and_start_size(model, reach):
    d = reach[0]
    with pytest.raises(PrimitiveError, match="frames: the model has 2 frames, 1 given"):
        model.generate(d.frames[:1], d.x[0, :2])
    with pytest.raises(PrimitiveError, match="start: has 3 values"):
        model.generate(d.frames, np.zeros(3))


@pytest.mark.parametrize("kw, match", [({"dt": 0.0}, "dt: must be a finite number > 0"),
                                       ({"dt": -0.01}, "dt: must be a finite number > 0"),
                                       ({"duration_scale": 0.0}, "duration_scale: must be a finite number > 0"),
                                       ({"duration_scale": np.nan}, "duration_scale: must be a finite number > 0"),
                                       ({"n_steps": 1}, "n_steps: must be an integer >= 2")])
def test_timing_arguments(model, reach, kw, match):
    d = reach[0]
    with pytest.raises(PrimitiveError, match=match):
        model.generate(d.frames, d.x[0, :2], **kw)


def test_negative_elapsed_time(model, reach):
    d = reach[0]
    with pytest.raises(PrimitiveError, match="elapsed: must be >= 0"):
        model.generate_online(d.frames, d.x[0], elapsed=-1.0)


def test_promp_condition_and_fit_name_the_bad_input():
    demos = strap_demos(4, np.random.default_rng(1))
    ip = InteractionProMP.fit([d.x for d in demos], list(range(9)), n_basis=6)
    arm = demos[0].x[0, :9].copy()
    arm[4] = np.nan
    with pytest.raises(PrimitiveError, match=r"values: contains NaN .*index \(4,\)"):
        ip.condition(None, arm, 0.0)
    with pytest.raises(PrimitiveError, match="at_phase: must be phases in"):
        ip.condition(None, demos[0].x[0, :9], 1.5)
    with pytest.raises(PrimitiveError, match="values: has 8 numbers"):
        ip.condition(None, demos[0].x[0, :8], 0.0)
    trajs = [d.x.copy() for d in demos]
    trajs[2][3, 0] = np.inf
    with pytest.raises(PrimitiveError, match=r"trajectories\[2\]: contains NaN or infinite"):
        InteractionProMP.fit(trajs, list(range(9)))


def test_load_refuses_a_model_with_nan_arrays(model, tmp_path):
    path = save_model(model, tmp_path / "m.npz")
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["mu"] = arrays["mu"].copy()
    arrays["mu"][0, 0, 0] = np.nan
    np.savez(path, **arrays)
    with pytest.raises(PrimitiveError, match="array mu holds NaN"):
        load_model(path)
