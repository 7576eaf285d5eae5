"""Policy-evaluation solves: a closed loop is answered without SuperLU, which (scipy 1.17) reads
uninitialised memory on some singular systems and crashed a CI worker with a segfault."""

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spl

from tamp.sdk import Budget
from tamp.symbolic.bellman import solve_transient
from tamp.symbolic.planner import SymbolicPlanner
from tamp.symbolic.synthetic import random_domain


def test_a_chain_that_always_leaves_is_solved():
    q = sp.csr_matrix(np.array([[0.0, 0.5, 0.5], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]]))
    (x,) = solve_transient(q, [np.ones(3)])
    assert x == pytest.approx([2.5, 2.0, 1.0])  # expected steps until leaving


@pytest.mark.parametrize("q", [
    [[0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]],  # a sure self-loop
    [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],  # a two-state loop that never ends
    [[0.5, 0.5 - 1e-14, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]],  # rounding is not a way out
], ids=["self-loop", "two-state-loop", "rounding"])
def test_a_closed_loop_is_refused_before_superlu_sees_it(q, monkeypatch):
    monkeypatch.setattr(spl, "spsolve", lambda *a, **k: pytest.fail("SuperLU was handed a singular system"))
    assert solve_transient(sp.csr_matrix(np.array(q)), [np.ones(3)]) is None


def test_no_singular_system_reaches_superlu_on_the_random_domains(monkeypatch):
    real, singular = spl.spsolve, []

    def checked(a, b, *args, **kwargs):
        dense = a.toarray()
        if np.linalg.matrix_rank(dense) < dense.shape[0]:
            singular.append(dense.shape[0])
        return real(a, b, *args, **kwargs)

    monkeypatch.setattr(spl, "spsolve", checked)
    for seed in range(200):  # improper greedy policies are common among them
        d, user = random_domain(np.random.default_rng(seed))
        SymbolicPlanner(d, user, "search").compute(d.init, Budget(seconds=20.0))
    assert singular == []
