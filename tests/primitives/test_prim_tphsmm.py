"""TP-HSMM end to end: leave-one-out on a 2-D pos+vel two-frame set, speed, dims, frames, online."""

from pathlib import Path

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


def test_online_on_schedule_resumes_the_state_the_clock_says(reach):
    # just past every state boundary, a tool exactly on its reference: the rest is the reference's rest
    m = TPHSMM(6).fit(reach)
    d = reach[0]
    full = m.generate(d.frames, d.x[0, :2])
    moved = [d.frames[0], yaw_frame(d.frames[1].b[:2] + [0.03, 0.04], 0.35, 4)]
    goal = m.generate(moved, d.x[0, :2]).x[-1]
    for k in np.flatnonzero(np.diff(full.states))[1:-1] + 3:
        state = np.r_[full.x[k], full.dx[k]]
        rest = m.generate_online(d.frames, state, elapsed=full.t[k], on_schedule=True)
        n = len(rest.t)  # the nominal schedule's tail: the learned duration is kept
        assert n == len(full.t) - k and np.array_equal(rest.states, full.states[k:])
        assert np.allclose(rest.x, full.x[k:], atol=5e-3)
        # the frame moved: the rest keeps the learned duration and ends where the from-scratch motion does
        rest2 = m.generate_online(moved, state, elapsed=full.t[k], on_schedule=True)
        assert len(rest2.t) == n and np.linalg.norm(rest2.x[-1] - goal) < 3e-3


def test_a_rest_regenerated_off_the_path_closes_the_gap_faster_and_one_on_it_is_unchanged(reach, monkeypatch):
    import primitives.tphsmm as tphsmm

    m = TPHSMM(6).fit(reach)
    d = reach[0]
    full = m.generate(d.frames, d.x[0, :2])
    moved = [d.frames[0], yaw_frame(d.frames[1].b[:2] + [0.06, 0.08], 0.35, 4)]
    scratch = m.generate(moved, d.x[0, :2])
    k = len(full.t) // 2
    state = np.r_[full.x[k], full.dx[k]]

    def rests():
        same = m.generate_online(d.frames, state, elapsed=full.t[k], on_schedule=True)
        rest = m.generate_online(moved, state, elapsed=full.t[k], on_schedule=True)
        n = min(len(rest.t), len(scratch.t) - k)
        return same.x, np.linalg.norm(rest.x[:n] - scratch.x[k:k + n], axis=1)

    same, gap = rests()
    monkeypatch.setattr(tphsmm, "OFF_PATH_LEVEL", 1.0 - 1e-15)  # a quantile no tool exceeds: velocity as learned
    same_learned, gap_learned = rests()
    assert np.array_equal(same, same_learned)  # on its path: nothing changes
    assert gap[0] == pytest.approx(gap_learned[0]) and gap[0] > 0.05
    assert np.sqrt(np.mean(gap ** 2)) < 0.9 * np.sqrt(np.mean(gap_learned ** 2))


def test_fit_rejects_demos_without_frames():
    d = Demonstration(np.arange(10) * 0.1, np.zeros((10, 2)), ())
    with pytest.raises(ValueError, match="at least one task frame"):
        TPHSMM(2).fit(DemoSet((d, d)))


def test_orientation_quaternions_follow_the_target_frame():
    from primitives import pose_frame
    from primitives.demos import rotation_quaternion

    rng = np.random.default_rng(8)
    fields = (("position", 3), ("velocity", 3), ("orientation", 4))

    def qmul(a, b):
        w1, x1, y1, z1 = a
        w2, x2, y2, z2 = b
        return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])

    def rz(a):
        return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])

    q_local_end = np.array([np.cos(0.2), 0.0, np.sin(0.2), 0.0])  # tilted 0.4 rad about y in the target frame
    t = np.arange(60) * 0.02
    demos = []
    for _ in range(6):
        start, goal, yaw = rng.uniform(-0.3, 0.3, 3), rng.uniform(0.4, 0.8, 3), rng.uniform(-1, 1)
        s = (10 * (t / t[-1]) ** 3 - 15 * (t / t[-1]) ** 4 + 6 * (t / t[-1]) ** 5)[:, None]
        x = start * (1 - s) + goal * s
        q_end = qmul(rotation_quaternion(rz(yaw)), q_local_end)
        q = np.array([1.0, 0, 0, 0]) * (1 - s) + q_end * s
        q /= np.linalg.norm(q, axis=1, keepdims=True)
        demos.append(Demonstration(t, np.hstack([x, np.gradient(x, t, axis=0), q]),
                                   [pose_frame(np.eye(3), start, fields), pose_frame(rz(yaw), goal, fields)]))
    m = TPHSMM(5).fit(DemoSet(tuple(demos), fields, ("start", "target")))
    assert m.layout.orientation and m.layout.n_extra == 4
    new_yaw = 0.6
    tr = m.generate([pose_frame(np.eye(3), np.zeros(3), fields), pose_frame(rz(new_yaw), [0.6, 0.6, 0.6], fields)],
                    np.r_[np.zeros(6), 1.0, 0, 0, 0])
    expect = qmul(rotation_quaternion(rz(new_yaw)), q_local_end)
    assert np.allclose(np.linalg.norm(tr.q, axis=1), 1.0)
    assert abs(abs(tr.q[-1] @ expect) - 1.0) < 1e-3


def test_moving_frames_per_step(reach):
    m = TPHSMM(6).fit(reach)
    d = reach[0]
    T = 200
    still = [(np.repeat(f.A[None], T, 0), np.repeat(f.b[None], T, 0)) for f in d.frames]
    a = m.generate(d.frames, d.x[0, :2], n_steps=T)
    b = m.generate(still, d.x[0, :2])
    assert np.allclose(a.x, b.x)
    drift = np.linspace(0, 1, T)[:, None] * np.array([0.0, 0.1, 0.0, 0.0])  # the target slides 10 cm
    moving = [still[0], (still[1][0], still[1][1] + drift)]
    c = m.generate(moving, d.x[0, :2])
    # follows the target (a small lag: the model's final velocity is zero in the target frame)
    assert np.linalg.norm(c.x[-1] - (d.frames[1].b[:2] + [0.0, 0.1])) < 0.02
    assert c.x[-1, 1] - a.x[-1, 1] > 0.08


def test_a_held_up_motion_resumes_where_it_is_not_where_the_clock_says(reach):
    m = TPHSMM(6).fit(reach)
    d = reach[0]
    full = m.generate(d.frames, d.x[0, :2])
    held = m.generate_online(d.frames, np.r_[d.x[0, :2], 0.0, 0.0], elapsed=0.8)  # still at the start after 0.8 s
    assert held.states[0] == full.states[0]
    assert len(held.t) > 0.9 * len(full.t)  # the whole motion is still to come
    assert np.linalg.norm(held.x[-1] - full.x[-1]) < 0.005

    def arc(x, n=200):
        s = np.r_[0, np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))]
        return np.stack([np.interp(np.linspace(0, s[-1], n), s, x[:, j]) for j in range(x.shape[1])], 1)

    assert np.sqrt(np.mean(np.sum((arc(held.x) - arc(full.x)) ** 2, 1))) < 0.01


@pytest.mark.parametrize("wrap", ["list", "demoset_without_fields", "position_frames"])
def test_position_and_velocity_are_detected_without_field_names(reach, wrap):
    demos = [Demonstration(d.t, d.x, [(f.A, f.b) for f in d.frames]) for d in reach]
    if wrap == "demoset_without_fields":
        demos = DemoSet(tuple(demos))
    elif wrap == "position_frames":  # 2-D frames on the 4-D state are lifted to [pos, vel]
        demos = [Demonstration(d.t, d.x, [Frame(f.A[:2, :2], f.b[:2]) for f in d.frames]) for d in reach]
    m = TPHSMM(6).fit(demos)
    assert m.layout.n_pos == 2 and m.layout.has_velocity
    frames = [Frame(f.A[:2, :2], f.b[:2]) for f in reach[0].frames]
    tr = m.generate(frames, reach[0].x[0])
    assert np.linalg.norm(tr.x[-1] - reach[0].x[-1, :2]) < 0.005


def test_leave_one_out_helper_and_the_world_frame_baseline(reach):
    from primitives.evaluate import leave_one_out, world_frame_only

    small = DemoSet(reach.demos[:5], reach.fields, reach.frame_names)
    tp = leave_one_out(small, lambda: TPHSMM(5))
    base = leave_one_out(world_frame_only(small), lambda: TPHSMM(5))
    assert tp["folds"] == 5 and tp["final_error_m"] < 0.01
    assert base["final_error_m"] > 5 * tp["final_error_m"]


def test_orientation_turns_from_rest_with_a_continuous_rate():
    """The quaternion is tracked with its rate in the LQT state: a motion from rest starts turning
    gradually (a single integrator's rate jumped at the first step, which the arm's wrist could only
    follow by re-timing) and the rate never jumps between steps."""
    from primitives import load_demos

    demos = load_demos(Path(__file__).resolve().parents[2] / "domains" / "shoe_fitting" / "demos_pose" / "insert_shoe")
    m = TPHSMM(6).fit(demos)
    d = demos[0]
    tr = m.generate(d.frames, d.x[0])
    rate = np.linalg.norm(np.diff(tr.q, axis=0), axis=1) / m.dt
    assert rate[0] < 0.05 * rate.max()
    assert np.max(np.abs(np.diff(rate))) < 0.05 * rate.max()
