"""Hidden semi-Markov timing: Gaussian state durations, transitions, forward variable.

Durations and transitions are learned from the state sequences the fitted mixture
assigns to the demonstrations. A state sequence for a new motion is generated from the
duration model alone (no observation): the forward variable ``alpha_t(i)``, the
probability of being in state i at step t, is propagated through the explicit duration
distributions and the most likely state is taken per step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.special import ndtr


@dataclass(frozen=True, eq=False)
class DurationModel:
    """Per state: duration mean / std in steps; transition matrix (no self loops); initial distribution."""

    mean: np.ndarray  # (K,)
    std: np.ndarray  # (K,)
    trans: np.ndarray  # (K, K), rows sum to 1 or 0 (final state)
    init: np.ndarray  # (K,)

    @property
    def n_states(self) -> int:
        return self.mean.shape[0]

    def scaled(self, factor: float) -> "DurationModel":
        """Speed modulation: durations (mean and std) times ``factor``."""
        if factor <= 0:
            raise ValueError(f"duration factor must be positive, got {factor}")
        return DurationModel(self.mean * factor, self.std * factor, self.trans, self.init)

    def expected_path(self) -> list[int]:
        """Most likely state order from the most likely initial state, without revisits."""
        path = [int(np.argmax(self.init))]
        while True:
            row = self.trans[path[-1]].copy()
            row[path] = 0.0
            if row.max() <= 0:
                return path
            path.append(int(np.argmax(row)))

    def expected_steps(self) -> int:
        return max(2, int(round(sum(self.mean[k] for k in self.expected_path()))))


def runs(labels: np.ndarray) -> list[tuple[int, int]]:
    """(state, length) of each run of equal labels."""
    change = np.flatnonzero(np.diff(labels)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [labels.shape[0]]])
    return [(int(labels[s]), int(e - s)) for s, e in zip(starts, ends)]


def learn_durations(sequences: Sequence[np.ndarray], n_states: int, min_std: float = 1.0) -> DurationModel:
    """Duration Gaussians, transition counts and initial states from state sequences."""
    lengths: list[list[int]] = [[] for _ in range(n_states)]
    trans = np.zeros((n_states, n_states))
    init = np.zeros(n_states)
    for seq in sequences:
        r = runs(np.asarray(seq))
        init[r[0][0]] += 1
        for (a, la), (b, _) in zip(r[:-1], r[1:]):
            lengths[a].append(la)
            trans[a, b] += 1
        lengths[r[-1][0]].append(r[-1][1])
    mean = np.array([np.mean(v) if v else 1.0 for v in lengths])
    std = np.array([max(np.std(v), min_std) if len(v) > 1 else max(0.1 * np.mean(v or [1.0]), min_std) for v in lengths])
    rows = trans.sum(axis=1, keepdims=True)
    trans = np.divide(trans, rows, out=np.zeros_like(trans), where=rows > 0)
    return DurationModel(mean, std, trans, init / init.sum())


def duration_pmf(model: DurationModel, d_max: int) -> np.ndarray:
    """P(duration = d), d = 1..d_max, per state: the Gaussian integrated over [d - 0.5, d + 0.5]."""
    d = np.arange(1, d_max + 1)
    hi = ndtr((d[None] + 0.5 - model.mean[:, None]) / model.std[:, None])
    lo = ndtr((d[None] - 0.5 - model.mean[:, None]) / model.std[:, None])
    pmf = np.maximum(hi - lo, 0.0)
    pmf[:, 0] += ndtr((0.5 - model.mean) / model.std)  # durations below one step count as one
    return pmf / np.maximum(pmf.sum(axis=1, keepdims=True), 1e-300)


def _topological(trans: np.ndarray) -> list[int] | None:
    """States in an order where every transition goes forward, or None if there is a cycle."""
    K = trans.shape[0]
    edges = trans > 0
    indeg = edges.sum(axis=0)
    ready = [k for k in range(K) if indeg[k] == 0]
    order = []
    while ready:
        k = ready.pop()
        order.append(k)
        for j in np.flatnonzero(edges[k]):
            indeg[j] -= 1
            if indeg[j] == 0:
                ready.append(int(j))
    return order if len(order) == K else None


def _forward(model: DurationModel, n_steps: int, first: tuple[int, np.ndarray] | None = None):
    """begin (T, K), alpha (T, K) and survival (K, T).

    ``begin[t, i]`` is the probability that state i starts at step t; it lasts d steps with
    probability pmf_i(d), then hands over through ``trans``. A final state (no outgoing
    transition) is absorbing. ``first = (i, residual pmf)``: the motion is already in state i
    and stays there for r = 1, 2, ... more steps with the given probabilities.
    """
    K, T = model.n_states, n_steps
    pmf = duration_pmf(model, T)  # (K, T): d = 1..T
    surv = 1.0 - np.cumsum(pmf, axis=1) + pmf  # P(duration >= d)
    final = model.trans.sum(axis=1) <= 0
    surv[final] = 1.0
    trans = model.trans
    begin = np.zeros((T, K))
    first_end = np.zeros(T)  # P(the first, already running segment ends at step t)
    if first is None:
        begin[0] = model.init
    else:
        i, residual = first
        first_end[:residual.shape[0]] = residual[:T]
        if final[i]:
            first_end[:] = 0.0
    order = _topological(trans)
    if order is not None:
        # acyclic transitions (the usual left-to-right model): each state's start times are a sum
        # of its predecessors' end times, themselves a convolution of start times and durations
        for j in order:
            for i in np.flatnonzero(trans[:, j] > 0):
                ended = np.convolve(begin[:, i], pmf[i])[:T - 1]
                if first is not None and i == first[0]:
                    ended = ended + first_end[:T - 1]
                begin[1:, j] += trans[i, j] * ended
    else:
        pmf_t = pmf.T  # (d, K)
        for t in range(1, T):
            # ended at t-1: started at s = t-d (d = 1..t) and lasted exactly d
            ended = (begin[t - 1::-1] * pmf_t[:t]).sum(axis=0)
            if first is not None:
                ended[first[0]] += first_end[t - 1]
            begin[t] = ended @ trans
    # occupied at t: started at t - s and lasted at least s + 1 steps (a convolution per state)
    alpha = np.stack([np.convolve(begin[:, k], surv[k])[:T] for k in range(K)], axis=1)
    if first is not None:
        alpha[:, first[0]] += 1.0 - np.concatenate([[0.0], np.cumsum(first_end)[:-1]])
    return begin, alpha, surv


def forward_variable(model: DurationModel, n_steps: int) -> np.ndarray:
    """alpha (T, K): probability of being in each state at each step, from durations only."""
    _, alpha, _ = _forward(model, n_steps)
    return alpha / np.maximum(alpha.sum(axis=1, keepdims=True), 1e-300)


def state_sequence(model: DurationModel, n_steps: int) -> np.ndarray:
    """Most likely state per step from the forward variable."""
    return np.argmax(forward_variable(model, n_steps), axis=1)


def time_in_state(model: DurationModel, step: int, state: int) -> int:
    """Expected number of steps already spent in ``state`` at ``step`` (0: just entered),
    from the duration-only forward pass."""
    begin, _, surv = _forward(model, step + 1)
    s = np.arange(step + 1)
    w = begin[step - s, state] * surv[state, s]  # started s steps ago and still running
    return int(round(float(w @ s / w.sum()))) if w.sum() > 1e-12 else 0


def resume_sequence(model: DurationModel, state: int, spent: int, n_steps: int | None = None) -> np.ndarray:
    """State sequence from now on, being in ``state`` for ``spent`` steps already: the first
    segment lasts the residual duration (the duration given that it exceeded ``spent``)."""
    d_max = int(np.ceil(model.mean.max() + 6 * model.std.max())) + spent + 2
    pmf = duration_pmf(model, d_max)[state]
    tail = pmf[spent:]
    residual = tail / tail.sum() if tail.sum() > 1e-12 else np.eye(1, tail.shape[0])[0]
    if n_steps is None:
        rest = DurationModel(model.mean, model.std, model.trans, np.eye(model.n_states)[state])
        path = rest.expected_path()
        n_steps = max(2, int(round(residual @ np.arange(1, residual.shape[0] + 1) +
                                   sum(model.mean[k] for k in path[1:]))))
    _, alpha, _ = _forward(model, n_steps, (state, residual))
    return np.argmax(alpha, axis=1)
