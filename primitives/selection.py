"""Choosing the number of TP-HSMM states K from the demonstrations (``states: auto``).

Criterion: leave-one-out reproduction error, the protocol the primitive is judged by (``tamp bench
primitives``, :func:`primitives.evaluate.leave_one_out`). For each candidate K the model is fitted
without one demonstration, which is then reproduced from its own frames and start only (the
duration model gives the state sequence, LQT the motion, :func:`primitives.evaluate.reproduce`);
the score is the mean over the demonstrations of the RMSE over time. K with the lowest score wins,
so the K chosen from all the demonstrations is the best fixed K of their leave-one-out table.

Why leave-one-out rather than k-fold: a 5-fold split trains on 80 % of the demonstrations, and
fewer demonstrations support fewer states, so its K curve is the one of a smaller set; its
partition into folds also adds a noise leave-one-out does not have (5-fold selection ended 0.5-9 %
behind the best fixed K on every set). Why not BIC: the samples of a demonstration are not
independent (200 samples of one smooth motion carry far less than 200 samples' information), so
the likelihood gain of every extra state outweighs BIC's log N penalty and BIC picks the largest
candidate on every shipped set (measured in ``tamp bench primitives``). Why not the cross-validated
likelihood: it scores the mixture alone, not the timing and LQT synthesis the robot executes.
Every candidate is scored (no early stop): the reproduction error's K curve is not unimodal (a fit
that lands in a poor EM optimum at one K makes a dip after a rise), and stopping early missed
the best K. Cost: one fit per demonstration and candidate.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from .checks import PrimitiveError
from .demos import DemoSet
from .evaluate import reproduce, resample, rms
from .tphsmm import TPHSMM

log = logging.getLogger(__name__)

CANDIDATES = tuple(range(3, 13))


@dataclass(frozen=True)
class Selection:
    """The chosen K, the cross-validated RMSE of every candidate tried, and what the data cannot support."""

    n_states: int
    scores: tuple[tuple[int, float], ...]  # (K, mean held-out RMSE) in the order tried
    folds: int
    warnings: tuple[str, ...] = ()
    leave_one_out: bool = False  # one fold per demonstration

    def describe(self) -> str:
        table = ", ".join(f"K={k}: {s * 100:.2f} cm" for k, s in self.scores)
        how = "leave-one-out" if self.leave_one_out else f"{self.folds}-fold"
        return f"K={self.n_states} by {how} cross-validated reproduction RMSE ({table})"


def supported_states(demos: Sequence, candidates: Sequence[int] = CANDIDATES) -> int:
    """The largest K the data can estimate: each state's full covariance per frame needs about as
    many samples as it has free parameters, D (D + 3) / 2, on average."""
    D = demos[0].dim
    per_state = D * (D + 3) // 2
    total = sum(d.n_steps for d in demos)
    return max(1, min(max(candidates), total // per_state))


def support_warnings(demos: Sequence, n_states: int) -> tuple[str, ...]:
    """Warnings for a fixed K the demonstrations cannot support."""
    out = []
    cap = supported_states(demos, (n_states,))
    if n_states > cap:
        D = demos[0].dim
        out.append(f"{n_states} states from {sum(d.n_steps for d in demos)} samples: fewer than D (D + 3) / 2 = "
                   f"{D * (D + 3) // 2} samples per state, so the covariances are mostly the prior; {cap} or fewer "
                   f"states (or states: auto) fit these demonstrations")
    longest = max(d.n_steps for d in demos)
    if n_states > longest // 2:
        out.append(f"{n_states} states but the longest demonstration has {longest} samples: states shorter than "
                   f"2 samples have no duration to learn")
    return tuple(out)


def _cv_rmse(demos: DemoSet, K: int, folds: int, make: Callable[[int], TPHSMM]) -> float:
    errors = []
    for f in range(folds):
        held = [i for i in range(len(demos)) if i % folds == f]
        train = DemoSet(tuple(d for i, d in enumerate(demos) if i % folds != f), demos.fields, demos.frame_names,
                        demos.meta, demos.source)
        model = make(K).fit(train)
        n = model.layout.n_pos
        for i in held:
            d = demos[i]
            tr = reproduce(model, d, n)
            errors.append(rms(resample(tr.x, d.n_steps), d.x[:, :n]))
    return float(np.mean(errors))


def select_states(demos: DemoSet, candidates: Sequence[int] = CANDIDATES, folds: int | None = None,
                  patience: int | None = None, make: Callable[[int], TPHSMM] = TPHSMM,
                  progress: Callable[[int, int], None] | None = None) -> Selection:
    """K by leave-one-out reproduction RMSE (module docstring); ``folds`` (k-fold instead) and
    ``patience`` (stop after that many candidates without improvement) trade accuracy for time.
    ``make(K)`` builds an unfitted model; ``progress(done, total)`` is called after each candidate."""
    if len(demos) < 2:
        raise PrimitiveError(f"{len(demos)} demonstration(s): choosing K needs at least 2 to hold one out",
                             "demos", "record more demonstrations, or set states: to a number")
    folds = len(demos) if folds is None else max(2, min(int(folds), len(demos)))
    smallest_train = len(demos) - -(-len(demos) // folds)
    cap = supported_states([demos[i] for i in range(smallest_train)], candidates)
    tried = [k for k in sorted(set(int(k) for k in candidates)) if k <= cap] or [min(candidates)]
    warnings = []
    if max(candidates) > cap:
        warnings.append(f"candidates above K={cap} skipped: the training folds have too few samples per state")
    scores: list[tuple[int, float]] = []
    best, since = None, 0
    for i, K in enumerate(tried):
        score = _cv_rmse(demos, K, folds, make)
        scores.append((K, score))
        log.debug("states: auto, K=%d: cross-validated RMSE %.5f", K, score)
        if progress is not None:
            progress(i + 1, len(tried))
        if best is None or score < best[1]:
            best, since = (K, score), 0
        else:
            since += 1
            if patience is not None and since >= patience:
                break
    if best[0] == tried[-1] and len(scores) == len(tried) and tried[-1] < max(candidates):
        warnings.append(f"the best K is the largest the data supports ({best[0]}): more demonstrations may support more states")
    return Selection(best[0], tuple(scores), folds, tuple(warnings), folds == len(demos))


class AutoStates:
    """An unfitted TP-HSMM whose K is chosen at fit time: ``AutoStates().fit(demos)`` returns the
    TP-HSMM fitted with the selected K (the selection is kept in :attr:`selection`)."""

    def __init__(self, make: Callable[[int], TPHSMM] = TPHSMM, candidates: Sequence[int] = CANDIDATES,
                 folds: int | None = None):
        self.make, self.candidates, self.folds = make, tuple(candidates), folds
        self.selection: Selection | None = None

    def fit(self, demos: DemoSet, progress: Callable[[int, int], None] | None = None) -> TPHSMM:
        self.selection = select_states(demos, self.candidates, self.folds, make=self.make, progress=progress)
        return self.make(self.selection.n_states).fit(demos)
