"""LQT: the Riccati recursion against a direct least-squares solve."""

import numpy as np
import pytest

from primitives.lqt import integrator, lqt_batch, lqt_riccati


def _problem(rng, T, dm, segments=4):
    mu = np.repeat(rng.normal(size=(segments, dm)), T // segments, axis=0)
    L = rng.normal(size=(segments, dm, dm))
    Q = np.repeat(L @ np.swapaxes(L, -1, -2) + 0.5 * np.eye(dm), T // segments, axis=0)
    return mu, Q


@pytest.mark.parametrize("n_pos,vel,extra", [(2, True, 0), (3, True, 0), (3, False, 0), (2, True, 4)])
def test_riccati_equals_batch_least_squares(n_pos, vel, extra):
    rng = np.random.default_rng(n_pos + 10 * extra + vel)
    sys = integrator(n_pos, 0.05, vel, extra)
    mu, Q = _problem(rng, 40, sys.C.shape[0])
    x0 = rng.normal(size=sys.A.shape[0])
    xr, ur = lqt_riccati(sys, mu, Q, 0.3, x0)
    xb, ub = lqt_batch(sys, mu, Q, 0.3, x0)
    assert np.allclose(xr, xb, atol=1e-8)
    assert np.allclose(ur, ub, atol=1e-8)


def test_tracking_reaches_a_held_target_and_stops():
    sys = integrator(2, 0.01, True)
    mu = np.tile([0.5, -0.2, 0.0, 0.0], (300, 1))
    Q = np.tile(np.diag([1e4, 1e4, 1.0, 1.0]), (300, 1, 1))
    xs, _ = lqt_riccati(sys, mu, Q, 1.0, np.zeros(4))
    assert np.allclose(xs[-1, :2], [0.5, -0.2], atol=1e-3)
    assert np.linalg.norm(xs[-1, 2:]) < 1e-2


def test_higher_control_weight_gives_smaller_accelerations():
    sys = integrator(1, 0.01, False)
    mu = np.r_[np.zeros((50, 1)), np.ones((50, 1))]
    Q = np.full((100, 1, 1), 1e3)
    _, u_lo = lqt_riccati(sys, mu, Q, 1e-3, np.zeros(2))
    _, u_hi = lqt_riccati(sys, mu, Q, 1.0, np.zeros(2))
    assert np.abs(u_hi).max() < np.abs(u_lo).max()
