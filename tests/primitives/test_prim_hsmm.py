"""HSMM timing: durations from state sequences, forward variable, speed scaling."""

import numpy as np

from primitives.hsmm import DurationModel, forward_variable, learn_durations, runs, state_sequence


def test_durations_and_transitions_from_sequences():
    seqs = [np.repeat([0, 1, 2], [10, 20, 30]), np.repeat([0, 1, 2], [12, 18, 30])]
    dm = learn_durations(seqs, 3)
    assert np.allclose(dm.mean, [11, 19, 30])
    assert np.allclose(dm.std[:2], [1, 1])
    assert np.allclose(dm.trans, [[0, 1, 0], [0, 0, 1], [0, 0, 0]])
    assert np.allclose(dm.init, [1, 0, 0])


def test_forward_variable_is_a_distribution_and_follows_the_durations():
    dm = DurationModel(np.array([20.0, 30.0, 50.0]), np.array([2.0, 3.0, 5.0]),
                       np.array([[0, 1.0, 0], [0, 0, 1.0], [0, 0, 0]]), np.array([1.0, 0, 0]))
    alpha = forward_variable(dm, 100)
    assert np.allclose(alpha.sum(axis=1), 1.0)
    r = runs(state_sequence(dm, 100))
    assert [s for s, _ in r] == [0, 1, 2]
    assert abs(r[0][1] - 20) <= 1 and abs(r[1][1] - 30) <= 1


def test_scaled_durations_scale_the_state_sequence():
    dm = DurationModel(np.array([20.0, 30.0, 50.0]), np.array([2.0, 3.0, 5.0]),
                       np.array([[0, 1.0, 0], [0, 0, 1.0], [0, 0, 0]]), np.array([1.0, 0, 0]))
    slow = runs(state_sequence(dm.scaled(1.6), 160))
    assert abs(slow[0][1] - 32) <= 1 and abs(slow[1][1] - 48) <= 1
    assert dm.scaled(1.6).expected_steps() == 160


def test_time_in_state_and_residual_durations():
    from primitives.hsmm import resume_sequence, time_in_state

    dm = DurationModel(np.array([20.0, 30.0, 50.0]), np.array([2.0, 3.0, 5.0]),
                       np.array([[0, 1.0, 0], [0, 0, 1.0], [0, 0, 0]]), np.array([1.0, 0, 0]))
    assert abs(time_in_state(dm, 30, 1) - 10) <= 1  # state 1 began at about step 20
    seq = resume_sequence(dm, 1, 10)
    r = runs(seq)
    assert [s for s, _ in r] == [1, 2]
    assert abs(r[0][1] - 20) <= 1  # 30 expected in total, 10 already spent
    assert abs(len(seq) - 70) <= 2


def test_acyclic_shortcut_equals_the_step_by_step_recursion(monkeypatch):
    import primitives.hsmm as hsmm

    rng = np.random.default_rng(0)
    trans = np.array([[0, .6, .4, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, .5, .5], [0, 0, 0, 0, 1], [0, 0, 0, 0, 0.]])
    dm = DurationModel(rng.uniform(10, 30, 5), rng.uniform(1, 4, 5), trans, np.array([.8, .2, 0, 0, 0]))
    residual = np.r_[np.zeros(19), 0.5, np.zeros(4), 0.5]
    fast = [hsmm._forward(dm, 150), hsmm._forward(dm, 150, (1, residual))]
    monkeypatch.setattr(hsmm, "_topological", lambda trans: None)
    slow = [hsmm._forward(dm, 150), hsmm._forward(dm, 150, (1, residual))]
    for f, s in zip(fast, slow):
        assert np.allclose(f[0], s[0]) and np.allclose(f[1], s[1])


def test_cyclic_transitions_alternate():
    dm = DurationModel(np.array([10.0, 10.0]), np.array([1.0, 1.0]), np.array([[0, 1.0], [1.0, 0]]), np.array([1.0, 0]))
    assert [s for s, _ in runs(state_sequence(dm, 50))] == [0, 1, 0, 1, 0]
