"""TP-HSMM end to end: leave-one-out on a 2-D pos+vel two-frame set, speed, dims, frames, online."""

import numpy as np
import pytest

from primitives import DemoSet, Demonstration, Frame, TPHSMM, yaw_frame
from primitives.teacher import random_frames_set, reach_2d


@pytest.fixture(scope="module")
def reach():
    return reach_2d(8, np.random.default_rng(11))


def test_leave_one_out_reproduces_held_out_demos_from_frames_and_start(reach):
    errs, finals = [], []
    for i in range(len(reach)):
        m = TPHSMM(6).fit(reach.without(i))
        d = reach[i]
        tr = m.generate(d.frames, d.x[0, :2])
        n = min(len(tr.x), d.n_steps)
        errs.append(np.sqrt(np.mean(np.sum((tr.x[:n] - d.x[:n, :2]) ** 2, axis=1))))
        finals.append(np.linalg.norm(tr.x[-1] - d.x[-1, :2]))
    assert np.mean(finals) < 0.01
    assert np.mean(errs) < 0.04


def test_task_parameters_matter_against_the_world_frame_baseline(reach):
    d = reach[0]
    m = TPHSMM(6).fit(reach.without(0))
    moved = [d.frames[0], yaw_frame(d.frames[1].b[:2] + [0.1, -0.1], 0.4, 4)]
    tr = m.generate(moved, d.x[0, :2])
    assert np.linalg.norm(tr.x[-1] - moved[1].b[:2]) < 0.01  # ends on the moved target


@pytest.mark.parametrize("factor", [0.6, 1.6])
def test_speed_scales_duration_and_keeps_the_path(reach, factor):
    m = TPHSMM(6).fit(reach)
    d = reach[0]
    ref = m.generate(d.frames, d.x[0, :2])
    tr = m.generate(d.frames, d.x[0, :2], duration_scale=factor)
    assert abs(tr.duration / ref.duration / factor - 1) < 0.05
    u = np.linspace(0, 1, 200)
    a = np.stack([np.interp(u, np.linspace(0, 1, len(ref.x)), ref.x[:, j]) for j in range(2)], 1)
    b = np.stack([np.interp(u, np.linspace(0, 1, len(tr.x)), tr.x[:, j]) for j in range(2)], 1)
    assert np.sqrt(np.mean(np.sum((a - b) ** 2, 1))) < 0.01


def test_em_is_monotone_and_durations_cover_the_demo(reach):
    m = TPHSMM(5).fit(reach)
    assert np.all(np.diff(m.params.history) >= -1e-8 * np.abs(m.params.history[1:]))
    assert abs(m.durations.expected_steps() - reach[0].n_steps) < 0.1 * reach[0].n_steps


@pytest.mark.parametrize("n_frames", [1, 3])
def test_any_number_of_frames(n_frames):
    ds = random_frames_set(4, n_frames, np.random.default_rng(n_frames), n_steps=60)
    m = TPHSMM(4).fit(ds)
    tr = m.generate(ds[0].frames, ds[0].x[0, :3])
    assert tr.x.shape[1] == 3 and np.all(np.isfinite(tr.x))


def test_position_only_one_dimensional_data():
    rng = np.random.default_rng(5)
    demos = []
    for _ in range(4):
        g = rng.uniform(1, 2)
        t = np.arange(50) * 0.02
        x = (g * (1 - np.cos(np.pi * t / t[-1])) / 2)[:, None]
        demos.append(Demonstration(t, x, [Frame(np.eye(1), [0.0]), Frame(np.eye(1), [g])]))
    m = TPHSMM(6, control_weight=1e-2).fit(demos)  # no velocity to track: lighter effort weight
    assert not m.layout.has_velocity and m.layout.n_pos == 1
    tr = m.generate(demos[0].frames, np.array([0.0]))
    assert abs(tr.x[-1, 0] - demos[0].x[-1, 0]) < 0.02


def test_online_regeneration_continues_from_the_current_state(reach):
    m = TPHSMM(6).fit(reach)
    d = reach[0]
    full = m.generate(d.frames, d.x[0, :2])
    k = 80
    rest = m.generate_online(d.frames, np.r_[full.x[k], full.dx[k]], elapsed=full.t[k])
    assert np.isclose(rest.t[0], full.t[k]) and len(rest.t) == len(full.t) - k
    assert np.allclose(rest.x, full.x[k:], atol=2e-3)  # same frames: the same motion
    moved = [d.frames[0], yaw_frame(d.frames[1].b[:2] + [0.0, 0.05], 0.2, 4)]
    rest2 = m.generate_online(moved, np.r_[full.x[k], full.dx[k]], elapsed=full.t[k])
    assert np.linalg.norm(rest2.x[-1] - m.generate(moved, d.x[0, :2]).x[-1]) < 0.01


def test_fit_rejects_demos_without_frames():
    d = Demonstration(np.arange(10) * 0.1, np.zeros((10, 2)), ())
    with pytest.raises(ValueError, match="at least one task frame"):
        TPHSMM(2).fit(DemoSet((d, d)))
