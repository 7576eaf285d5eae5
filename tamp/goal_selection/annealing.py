"""Unrestricted planner (paper Sec. 4.1): simulated annealing over placements maximising V.

Chains run in parallel as one numpy batch (each chain is a restart). A proposal relocates one
object to a random free cell, swapping with the object already there. The chains anneal V itself
(the paper's method); the best placement found is then polished by steepest ascent over single
relocations. The goal returned is chosen lexicographically: V first, and only among placements
within ``tie_tolerance`` of the best V found, the one closest in feature space to a state the user
called tidy (a tie-break in V's flat regions that cannot override V).

``guide`` > 0 adds that closeness to the objective the chains follow (an ablation: it is the
earlier "shaping" planner, which lets closeness to a demonstrated state trade against V).
``exhaustive`` enumerates every placement, to verify small instances.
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
    shaping: float = 0.0  # guide weight of closeness in the chains' objective (0: anneal V only)
    tie_tolerance: float = 1e-3  # V tie band for the closeness tie-break (0: pure argmax V)
    polish: bool = True  # steepest ascent on V from the best annealed placements
    polish_top: int = 4  # how many chains' best placements are polished


def random_placements(rng: np.random.Generator, free: np.ndarray, n_objects: int, count: int) -> np.ndarray:
    """``count`` placements of ``n_objects`` objects on distinct cells drawn from ``free``."""
    keys = rng.random((count, len(free)))
    return free[np.argsort(keys, axis=1)[:, :n_objects]]


def anneal(profile: Profile, fmap: FeatureMap, free: np.ndarray, n_objects: int, rng: np.random.Generator,
           config: AnnealConfig = AnnealConfig(), start: np.ndarray | None = None) -> tuple[Placement, int]:
    """Best placement found and the number of placements evaluated."""
    with single_thread():
        return _anneal(profile, fmap, free, n_objects, rng, config, start)


def _eval(profile: Profile, fmap: FeatureMap, p: np.ndarray, need_close: bool) -> tuple[np.ndarray, np.ndarray]:
    if not need_close:
        v = profile.value(fmap(p))
        return v, np.zeros(len(v))
    return profile.value_and_shaping(fmap(p))


def _neighbours(p: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Every placement one relocation (or swap with the occupant) away from placement ``p``."""
    n = len(p)
    objs = np.repeat(np.arange(n), len(free))
    cells = np.tile(free, n)
    keep = p[objs] != cells
    objs, cells = objs[keep], cells[keep]
    q = np.tile(p, (len(objs), 1))
    rows = np.arange(len(objs))
    hit = q == cells[:, None]
    has = hit.any(1)
    q[rows[has], hit.argmax(1)[has]] = p[objs[has]]
    q[rows, objs] = cells
    return q


def _anneal(profile: Profile, fmap: FeatureMap, free: np.ndarray, n_objects: int, rng: np.random.Generator,
            config: AnnealConfig, start: np.ndarray | None) -> tuple[Placement, int]:
    b = config.restarts
    w = config.shaping
    tie = config.tie_tolerance > 0 and bool(profile.alpha.any())
    close = tie or w > 0
    p = random_placements(rng, free, n_objects, b)
    if start is not None:
        p[0] = start  # one chain starts from the current scene
    v, s = _eval(profile, fmap, p, close)
    j = v + w * s
    # per chain: the best by the chain's objective (the guided ablation returns it), the best V,
    # and the tie-break candidate (closest placement within the tolerance of the chain's best V)
    best_j, bj_v, bj_s, bj_p = j.copy(), v.copy(), s.copy(), p.copy()
    best_v = v.copy()
    tb_v, tb_s, tb_p = v.copy(), s.copy(), p.copy()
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
        vq, sq = _eval(profile, fmap, q, close)
        jq = vq + w * sq
        evaluated += b
        accept = (jq >= j) | (rng.random(b) < np.exp(np.minimum((jq - j) / t, 0.0)))
        p = np.where(accept[:, None], q, p)
        j = np.where(accept, jq, j)
        better = jq > best_j
        best_j = np.where(better, jq, best_j)
        bj_v, bj_s = np.where(better, vq, bj_v), np.where(better, sq, bj_s)
        bj_p = np.where(better[:, None], q, bj_p)
        best_v = np.maximum(best_v, vq)
        # the candidate is replaced when it falls out of the band or q is in the band and closer
        stale = tb_v < best_v - config.tie_tolerance
        in_band = vq >= best_v - config.tie_tolerance
        take = (stale & (vq >= best_v)) | (in_band & ~stale & ((sq > tb_s) | ((sq == tb_s) & (vq > tb_v))))
        tb_v, tb_s = np.where(take, vq, tb_v), np.where(take, sq, tb_s)
        tb_p = np.where(take[:, None], q, tb_p)
    if w > 0:  # the guided ablation: the best by the shaped objective, as the earlier planner did
        k = int(np.argmax(best_j))
        return Placement(tuple(int(c) for c in bj_p[k]), float(bj_v[k])), evaluated
    cand_p = np.vstack([tb_p, bj_p])
    cand_v = np.concatenate([tb_v, bj_v])
    cand_s = np.concatenate([tb_s, bj_s])
    if config.polish:
        # polish the chains' best few placements: annealing often ends one relocation short
        for i in np.argsort(-bj_v, kind="stable")[:config.polish_top]:
            pol, pv, ps, n_eval = _polish(profile, fmap, free, bj_p[i], float(bj_v[i]), close)
            evaluated += n_eval
            cand_p = np.vstack([cand_p, pol])
            cand_v = np.append(cand_v, pv)
            cand_s = np.append(cand_s, ps)
    k = _lexicographic(cand_v, cand_s, config.tie_tolerance if tie else 0.0)
    return Placement(tuple(int(c) for c in cand_p[k]), float(cand_v[k])), evaluated


def _polish(profile: Profile, fmap: FeatureMap, free: np.ndarray, p: np.ndarray, v: float, close: bool,
            max_passes: int = 20) -> tuple[np.ndarray, float, float, int]:
    """Steepest ascent on V over single relocations from ``p`` (annealing ends on a plateau edge)."""
    s = float(_eval(profile, fmap, p[None], close)[1][0])
    n_eval = 0
    for _ in range(max_passes):
        q = _neighbours(p, free)
        vq, sq = _eval(profile, fmap, q, close)
        n_eval += len(q)
        i = int(np.argmax(vq))
        if vq[i] <= v + 1e-12:
            break
        p, v, s = q[i], float(vq[i]), float(sq[i])
    return p, v, s, n_eval


def _lexicographic(v: np.ndarray, s: np.ndarray, tol: float) -> int:
    """Index of the closest candidate among those within ``tol`` of the best V (ties: higher V)."""
    band = v >= v.max() - tol
    key = np.where(band, s, -np.inf)
    best = np.flatnonzero(key == key.max())
    return int(best[np.argmax(v[best])])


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
