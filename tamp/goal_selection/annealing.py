"""Unrestricted planner (paper Sec. 4.1): simulated annealing over placements maximising V.

Chains run in parallel as one numpy batch (each chain is a restart). A proposal relocates one
object to a random free cell, swapping with the object already there. Far from every good example
V is flat at the prior mean, so the annealed objective adds a small shaping term (the log kernel
mass of the good examples) that points toward them; the state returned is the visited placement
of highest V. ``exhaustive`` enumerates every placement, to verify small instances.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import permutations

import numpy as np

from .features import FeatureMap
from .model import Placement
from .profile import Profile
from .threads import single_thread


@dataclass(frozen=True)
class AnnealConfig:
    restarts: int = 24  # parallel chains
    iterations: int = 600
    t_start: float = 0.05
    t_end: float = 0.0005
    shaping: float = 0.01


def _objective(profile: Profile, fmap: FeatureMap, p: np.ndarray, shaping: float) -> tuple[np.ndarray, np.ndarray]:
    v, s = profile.value_and_shaping(fmap(p))
    return v + shaping * s, v


def random_placements(rng: np.random.Generator, free: np.ndarray, n_objects: int, count: int) -> np.ndarray:
    """``count`` placements of ``n_objects`` objects on distinct cells drawn from ``free``."""
    keys = rng.random((count, len(free)))
    return free[np.argsort(keys, axis=1)[:, :n_objects]]


def anneal(profile: Profile, fmap: FeatureMap, free: np.ndarray, n_objects: int, rng: np.random.Generator,
           config: AnnealConfig = AnnealConfig(), start: np.ndarray | None = None) -> tuple[Placement, int]:
    """Best placement found and the number of placements evaluated."""
    with single_thread():
        return _anneal(profile, fmap, free, n_objects, rng, config, start)


def _anneal(profile: Profile, fmap: FeatureMap, free: np.ndarray, n_objects: int, rng: np.random.Generator,
            config: AnnealConfig, start: np.ndarray | None) -> tuple[Placement, int]:
    b = config.restarts
    p = random_placements(rng, free, n_objects, b)
    if start is not None:
        p[0] = start  # one chain starts from the current scene
    j, v = _objective(profile, fmap, p, config.shaping)
    best_j = j.copy()
    best_v = v.copy()
    best_p = p.copy()
    rows = np.arange(b)
    evaluated = b
    temps = np.geomspace(config.t_start, config.t_end, max(config.iterations, 1))
    for t in temps:
        obj = rng.integers(n_objects, size=b)
        cell = free[rng.integers(len(free), size=b)]
        q = p.copy()
        hit = q == cell[:, None]
        has = hit.any(1)
        occ = hit.argmax(1)
        q[rows[has], occ[has]] = p[rows[has], obj[has]]  # swap with the occupant
        q[rows, obj] = cell
        jq, vq = _objective(profile, fmap, q, config.shaping)
        evaluated += b
        accept = (jq >= j) | (rng.random(b) < np.exp(np.minimum((jq - j) / t, 0.0)))
        p = np.where(accept[:, None], q, p)
        j = np.where(accept, jq, j)
        better = jq > best_j
        best_j = np.where(better, jq, best_j)
        best_v = np.where(better, vq, best_v)
        best_p = np.where(better[:, None], q, best_p)
    k = int(np.argmax(best_j))
    return Placement(tuple(int(c) for c in best_p[k]), float(best_v[k])), evaluated


def all_placements(free: np.ndarray, n_objects: int) -> np.ndarray:
    """Every injective placement of ``n_objects`` objects on ``free`` cells (small instances only)."""
    return np.array(list(permutations(free.tolist(), n_objects)), dtype=np.int64).reshape(-1, n_objects)


def exhaustive(profile: Profile, fmap: FeatureMap, free: np.ndarray, n_objects: int,
               chunk: int = 20000) -> tuple[Placement, int]:
    """The exact maximiser of V by enumeration, and how many placements that took."""
    allp = all_placements(free, n_objects)
    best_v, best_i = -1.0, 0
    for s in range(0, len(allp), chunk):
        v = profile.value(fmap(allp[s:s + chunk]))
        i = int(np.argmax(v))
        if v[i] > best_v:
            best_v, best_i = float(v[i]), s + i
    return Placement(tuple(int(c) for c in allp[best_i]), best_v), len(allp)
