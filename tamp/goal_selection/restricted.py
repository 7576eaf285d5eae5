"""Restricted planner (paper Sec. 4.2), made informed: A* over the states reachable by relocating
one object at a time (a pick-and-place), to the nearest state with V >= tau.

Admissible heuristic: for every object o and cell c, an upper bound on V over *all* placements with
o at c (interval bounds on each feature, others anywhere) says whether o may stay there in any goal
state. h(s) = the number of objects standing where no goal state can have them; each relocation
moves one object, so h never overestimates (and is consistent). ``bfs`` is the uninformed baseline
that verifies optimal path lengths on small instances.
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np

from .features import ABSENT, FeatureMap
from .model import Scene
from .profile import Profile


@dataclass(frozen=True)
class SearchResult:
    path: tuple[tuple[int, int], ...]  # relocations (object, cell)
    cells: tuple[int, ...]  # final placement
    value: float
    expanded: int
    generated: int
    found: bool


def feature_intervals(scene: Scene, fmap: FeatureMap) -> np.ndarray:
    """(N, cells, d, 2): bounds of every feature over all placements with object o at cell c."""
    coords = fmap.coords
    n_obj, n_cls = fmap.onehot.shape
    counts = fmap.onehot.sum(0)
    lms = fmap.landmarks
    per = 4 + 2 * len(lms)
    d = fmap.dim
    out = np.zeros((n_obj, len(coords), d, 2))
    cls_of = fmap.onehot.argmax(1)
    lo_mean, hi_mean = coords.min(0), coords.max(0)
    for o in range(n_obj):
        k = cls_of[o]
        n = counts[k]
        for cls in range(n_cls):
            base = cls * per
            if counts[cls] == 0:
                out[o, :, base:base + per] = ABSENT
                continue
            lm_far = np.maximum(np.abs(lms - lo_mean), np.abs(lms - hi_mean))  # (L, 2)
            lo = np.concatenate([np.tile(lo_mean, 1), [0.0, 0.0], np.zeros(2 * len(lms))])
            hi = np.concatenate([hi_mean, (hi_mean - lo_mean) / 2, lm_far.reshape(-1)])
            out[o, :, base:base + per, 0] = lo
            out[o, :, base:base + per, 1] = hi
        base = k * per
        xy = coords  # (cells, 2): object o at each cell
        out[o, :, base:base + 2, 0] = (xy + (n - 1) * lo_mean) / n
        out[o, :, base:base + 2, 1] = (xy + (n - 1) * hi_mean) / n
        if n == 1:
            out[o, :, base + 2:base + 4] = 0.0
        for li, lm in enumerate(lms):
            dist = np.abs(xy - lm)
            far = np.maximum(np.abs(lm - lo_mean), np.abs(lm - hi_mean))
            sl = slice(base + 4 + 2 * li, base + 6 + 2 * li)
            out[o, :, sl, 0] = dist / n
            out[o, :, sl, 1] = (dist + (n - 1) * far) / n
        # inter-class distances: bounded by how far the class means can be apart
        for p, (a, b) in enumerate(fmap.pairs):
            sl = slice(n_cls * per + 2 * p, n_cls * per + 2 * p + 2)
            if counts[a] == 0 or counts[b] == 0:
                out[o, :, sl] = ABSENT
                continue
            out[o, :, sl, 0] = 0.0
            out[o, :, sl, 1] = hi_mean - lo_mean
    return out


def value_upper_bound(profile: Profile, intervals: np.ndarray) -> np.ndarray:
    """(..., d, 2) feature boxes -> (...) upper bounds of V over each box."""
    shape = intervals.shape[:-2]
    box = intervals.reshape(-1, intervals.shape[-2], 2)
    if len(profile.points) == 0:
        return np.full(shape, profile.alpha0 / (profile.alpha0 + profile.beta0))
    g = profile.points[None, :, :]  # (1, n, d)
    lo, hi = box[:, None, :, 0], box[:, None, :, 1]
    near = np.maximum(0.0, np.maximum(lo - g, g - hi))
    far = np.maximum(np.abs(g - lo), np.abs(g - hi))
    h = profile.bandwidth
    kmax = np.exp(-0.5 * ((near / h) ** 2).sum(-1))  # (B, n)
    kmin = np.exp(-0.5 * ((far / h) ** 2).sum(-1))
    a = kmax @ profile.alpha + profile.alpha0
    b = kmin @ profile.beta + profile.beta0
    return (a / (a + b)).reshape(shape)


def astar(profile: Profile, scene: Scene, fmap: FeatureMap, start: tuple[int, ...], tau: float,
          max_states: int = 200_000) -> SearchResult:
    """Shortest relocation sequence from ``start`` to a placement with V >= tau."""
    free = scene.grid.free_cells()
    allowed = value_upper_bound(profile, feature_intervals(scene, fmap)) >= tau  # (N, cells)
    n = len(start)
    v0 = float(profile.value(fmap(np.array([start])))[0])

    def h(cells: tuple[int, ...]) -> int:
        return sum(0 if allowed[o, c] else 1 for o, c in enumerate(cells))

    tie = itertools.count()
    heap = [(h(start), 0, -v0, next(tie), start)]
    parent: dict[tuple[int, ...], tuple[tuple[int, ...] | None, tuple[int, int] | None]] = {start: (None, None)}
    best_g = {start: 0}
    value = {start: v0}
    expanded = generated = 0
    while heap:
        f, neg_g, neg_v, _, cells = heapq.heappop(heap)
        g = -neg_g
        if g > best_g[cells]:
            continue  # a shorter way here was found after this entry was pushed
        if -neg_v >= tau:
            return SearchResult(_path(parent, cells), cells, -neg_v, expanded, generated, True)
        expanded += 1
        if generated > max_states:
            break
        occupied = set(cells)
        moves = [(o, int(c)) for o in range(n) for c in free if c not in occupied]
        kids = np.tile(np.array(cells), (len(moves), 1))
        for r, (o, c) in enumerate(moves):
            kids[r, o] = c
        vals = profile.value(fmap(kids))
        for (o, c), row, v in zip(moves, kids, vals):
            child = tuple(int(x) for x in row)
            if best_g.get(child, 1 << 30) <= g + 1:
                continue
            best_g[child] = g + 1
            parent[child] = (cells, (o, c))
            value[child] = float(v)
            generated += 1
            heapq.heappush(heap, (g + 1 + h(child), -(g + 1), -float(v), next(tie), child))
    best = max(value, key=value.get)
    return SearchResult(_path(parent, best), best, value[best], expanded, generated, False)


def _path(parent: dict, cells: tuple[int, ...]) -> tuple[tuple[int, int], ...]:
    out = []
    while parent[cells][0] is not None:
        prev, move = parent[cells]
        out.append(move)
        cells = prev
    return tuple(reversed(out))


def bfs_depth(profile: Profile, scene: Scene, fmap: FeatureMap, start: tuple[int, ...], tau: float,
              max_depth: int = 6, chunk: int = 50_000) -> tuple[int | None, int]:
    """Optimal number of relocations to reach V >= tau (level-synchronous, vectorised BFS), and the
    number of states it visited."""
    free = scene.grid.free_cells()
    n = len(start)
    base = scene.grid.size
    weights = base ** np.arange(n, dtype=np.int64)
    frontier = np.array([start], dtype=np.int64)
    visited = np.sort(frontier @ weights)
    if profile.value(fmap(frontier))[0] >= tau:
        return 0, 1
    for depth in range(1, max_depth + 1):
        kids = np.repeat(frontier, n * len(free), axis=0)
        obj = np.tile(np.repeat(np.arange(n), len(free)), len(frontier))
        cell = np.tile(free, n * len(frontier))
        src = np.repeat(frontier, n * len(free), axis=0)
        kids[np.arange(len(kids)), obj] = cell
        ok = ~(src == cell[:, None]).any(1)
        kids = kids[ok]
        codes, idx = np.unique(kids @ weights, return_index=True)
        new = ~np.isin(codes, visited, assume_unique=True)
        frontier = kids[idx[new]]
        visited = np.union1d(visited, codes[new])
        for s in range(0, len(frontier), chunk):
            if (profile.value(fmap(frontier[s:s + chunk])) >= tau).any():
                return depth, int(len(visited))
        if len(frontier) == 0:
            break
    return None, int(len(visited))
