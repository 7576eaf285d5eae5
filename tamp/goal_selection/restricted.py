"""Restricted planner (paper Sec. 4.2), made informed: A* over the states reachable by relocating
one object at a time (a pick-and-place), to the nearest state with V >= tau.

Standalone (``restricted_plan``): a beam search over reachable states (one relocation per level,
the ``beam`` best distinct placements kept; n levels reach any placement of n objects) finds how
tidy this scene can be made; the goal test is V >= (1 - slack) x min(V at the best state the
person called tidy, the best V reached), both from the profile and this search alone; A* then
finds the shortest relocation sequence passing that test (the beam's own path when A* runs out of
its budget).
"""

from __future__ import annotations

import heapq
import itertools
from dataclasses import dataclass

import numpy as np

from .features import ABSENT, FeatureMap
from .model import Scene
from .profile import Profile
from .threads import single_thread


@dataclass(frozen=True)
class SearchResult:
    path: tuple[tuple[int, int], ...]  # relocations (object, cell)
    cells: tuple[int, ...]  # final placement
    value: float
    expanded: int
    generated: int
    found: bool
    exhausted: bool = False  # not found and every admissible state was searched (no budget cut)


def feature_boxes(fmap: FeatureMap, fixed: tuple[int, ...], cells: np.ndarray) -> np.ndarray:
    """(M, d, 2) bounds of every feature over all placements with objects ``fixed`` on ``cells``
    (M, len(fixed)) and the other objects anywhere (interval arithmetic per feature)."""
    coords, lms = fmap.coords, fmap.landmarks
    onehot = fmap.onehot
    n_cls = onehot.shape[1]
    counts = onehot.sum(0)
    cls_of = onehot.argmax(1)
    per = 4 + 2 * len(lms)
    m = len(cells)
    lo_c, hi_c = coords.min(0), coords.max(0)
    far = np.maximum(np.abs(lms - lo_c), np.abs(lms - hi_c))  # (L, 2)
    out = np.zeros((m, fmap.dim, 2))
    means = []
    for k in range(n_cls):
        n = counts[k]
        base = k * per
        if n == 0:
            out[:, base:base + per] = ABSENT
            means.append(None)
            continue
        cols = [j for j, o in enumerate(fixed) if cls_of[o] == k]
        free = n - len(cols)
        xy = coords[cells[:, cols]] if cols else np.zeros((m, 0, 2))  # (M, k, 2)
        s1 = xy.sum(1)
        lo_m, hi_m = (s1 + free * lo_c) / n, (s1 + free * hi_c) / n
        out[:, base:base + 2, 0], out[:, base:base + 2, 1] = lo_m, hi_m
        if free == 0:
            disp = np.sqrt(np.maximum((xy * xy).sum(1) / n - lo_m ** 2, 0.0))
            out[:, base + 2:base + 4, 0] = out[:, base + 2:base + 4, 1] = disp
        else:
            out[:, base + 2:base + 4, 0] = 0.0
            out[:, base + 2:base + 4, 1] = (hi_c - lo_c) / 2
        for li, lm in enumerate(lms):
            d = np.abs(xy - lm).sum(1)
            sl = slice(base + 4 + 2 * li, base + 6 + 2 * li)
            out[:, sl, 0] = d / n
            out[:, sl, 1] = (d + free * far[li]) / n
        means.append((lo_m, hi_m))
    for p, (a, b) in enumerate(fmap.pairs):
        sl = slice(n_cls * per + 2 * p, n_cls * per + 2 * p + 2)
        if means[a] is None or means[b] is None:
            out[:, sl] = ABSENT
            continue
        (la, ha), (lb, hb) = means[a], means[b]
        out[:, sl, 0] = np.maximum(0.0, np.maximum(la - hb, lb - ha))
        out[:, sl, 1] = np.maximum(ha - lb, hb - la)
    return out


def feature_intervals(scene: Scene, fmap: FeatureMap) -> np.ndarray:
    """(N, cells, d, 2): bounds of every feature over all placements with object o at cell c."""
    cells = np.arange(len(fmap.coords))[:, None]
    return np.stack([feature_boxes(fmap, (o,), cells) for o in range(len(scene.objects))])


def pair_allowed(profile: Profile, fmap: FeatureMap, o1: int, o2: int, tau: float,
                 allowed: np.ndarray | None = None) -> np.ndarray:
    """(cells, cells): whether a goal state can have o1 at c1 and o2 at c2 at the same time. With
    the unary table ``allowed`` only cell pairs both allowed alone are bounded (the rest are not)."""
    n = len(fmap.coords)
    grid = np.stack(np.meshgrid(np.arange(n), np.arange(n), indexing="ij"), -1).reshape(-1, 2)
    if allowed is not None:
        grid = grid[allowed[o1, grid[:, 0]] & allowed[o2, grid[:, 1]]]
    out = np.zeros((n, n), bool)
    for s in range(0, len(grid), 512):
        part = grid[s:s + 512]
        out[part[:, 0], part[:, 1]] = value_upper_bound(profile, feature_boxes(fmap, (o1, o2), part)) >= tau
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
    with single_thread():
        return _astar(profile, scene, fmap, start, tau, max_states)


def _astar(profile: Profile, scene: Scene, fmap: FeatureMap, start: tuple[int, ...], tau: float,
           max_states: int) -> SearchResult:
    free = scene.grid.free_cells()
    allowed = value_upper_bound(profile, feature_intervals(scene, fmap)) >= tau  # (N, cells)
    n = len(start)
    v0 = float(profile.value(fmap(np.array([start])))[0])
    h_of = _heuristic(profile, fmap, allowed, tau, n)

    # Successors move an object only to a cell where some goal state can have it: a move elsewhere
    # must be undone by a second move of that object, and parking it on an allowed cell costs the
    # same (free cells are plentiful on the table), so pruning those moves keeps paths shortest.
    targets = [[int(c) for c in free if allowed[o, c]] for o in range(n)]

    tie = itertools.count()
    heap = [(int(h_of(np.array([start]))[0]), 0, -v0, next(tie), start)]
    parent: dict[tuple[int, ...], tuple[tuple[int, ...] | None, tuple[int, int] | None]] = {start: (None, None)}
    best_g = {start: 0}
    value = {start: v0}
    expanded = generated = 0
    cut = False
    while heap:
        f, neg_g, neg_v, _, cells = heapq.heappop(heap)
        g = -neg_g
        if g > best_g[cells]:
            continue  # a shorter way here was found after this entry was pushed
        if -neg_v >= tau:
            return SearchResult(_path(parent, cells), cells, -neg_v, expanded, generated, True)
        expanded += 1
        if generated > max_states:
            cut = True
            break
        occupied = set(cells)
        moves = [(o, c) for o in range(n) for c in targets[o] if c not in occupied]
        if not moves:
            continue
        kids = np.tile(np.array(cells), (len(moves), 1))
        kids[np.arange(len(moves)), [m[0] for m in moves]] = [m[1] for m in moves]
        vals = profile.value(fmap(kids))
        hs = h_of(kids).tolist()
        for (o, c), row, v, hk in zip(moves, kids.tolist(), vals.tolist(), hs):
            child = tuple(row)
            if best_g.get(child, 1 << 30) <= g + 1:
                continue
            best_g[child] = g + 1
            parent[child] = (cells, (o, c))
            value[child] = v
            generated += 1
            heapq.heappush(heap, (g + 1 + hk, -(g + 1), -v, next(tie), child))
    best = max(value, key=value.get)
    return SearchResult(_path(parent, best), best, value[best], expanded, generated, False, not cut)


@dataclass(frozen=True)
class RestrictedConfig:
    beam: int = 48  # placements kept per level of the beam search
    slack: float = 0.02  # the goal test: V within this fraction of the level the profile sets
    max_states: int = 30_000  # A* budget; past it the beam's own path is the plan


@dataclass(frozen=True)
class RestrictedPlan:
    search: SearchResult
    tau: float  # the goal test the plan passes: V >= tau
    tidy_level: float  # V at the best state the person called tidy
    best_reached: float  # the best V the beam search reached from this state
    shortest: bool  # the path is A*'s (shortest); else the beam's


def tidy_level(profile: Profile) -> float:
    """V at the best state the person called tidy (the prior mean when nothing was called tidy)."""
    good = profile.points[profile.alpha > 0]
    if len(good) == 0:
        return profile.alpha0 / (profile.alpha0 + profile.beta0)
    return float(profile.value(good).max())


def beam_search(profile: Profile, scene: Scene, fmap: FeatureMap, start: tuple[int, ...],
                width: int) -> tuple[tuple[int, ...], float, tuple[tuple[int, int], ...]]:
    """Best placement found by relocating one object per level (a level per object), its V and path."""
    free = scene.grid.free_cells()
    n = len(start)
    good = profile.points[profile.alpha > 0]
    anchor = good[int(np.argmax(profile.value(good)))] if len(good) else fmap(np.array([start]))[0]
    beam = [(start, ())]
    best = (start, float(profile.value(fmap(np.array([start])))[0]), ())
    for _ in range(n):
        kids, paths = [], []
        for cells, path in beam:
            occupied = set(cells)
            for o in range(n):
                for c in free:
                    if c not in occupied:
                        row = list(cells)
                        row[o] = int(c)
                        kids.append(row)
                        paths.append(path + ((o, int(c)),))
        if not kids:
            break
        arr = np.array(kids)
        feats = fmap(arr)
        v = profile.value(feats)
        close = -((feats - anchor) ** 2).sum(1)
        _, first = np.unique(arr, axis=0, return_index=True)
        # half the beam by V, half by closeness to the best state the person called tidy: where V
        # is flat (far from every labelled state) closeness still leads toward the tidy region, and
        # only the best one (a mislabelled scattered state would lead the beam astray)
        by_v = first[np.argsort(-v[first], kind="stable")[:width // 2]]
        rest = np.setdiff1d(first, by_v)
        by_close = rest[np.argsort(-close[rest], kind="stable")[:width - len(by_v)]]
        keep = np.concatenate([by_v, by_close])
        beam = [(tuple(int(x) for x in arr[i]), paths[i]) for i in keep]
        if v[keep[0]] > best[1]:  # keep[0] is the level's best V
            best = (beam[0][0], float(v[keep[0]]), beam[0][1])
    return best


def restricted_plan(profile: Profile, scene: Scene, fmap: FeatureMap, start: tuple[int, ...],
                    config: RestrictedConfig = RestrictedConfig()) -> RestrictedPlan:
    """The shortest relocation sequence to a placement the profile rates tidy enough (see module doc)."""
    with single_thread():
        cells, v_best, path = beam_search(profile, scene, fmap, start, config.beam)
    level = tidy_level(profile)
    tau = (1.0 - config.slack) * min(level, v_best)
    res = astar(profile, scene, fmap, start, tau, config.max_states)
    if res.found:
        return RestrictedPlan(res, tau, level, v_best, True)
    beam_res = SearchResult(path, cells, v_best, res.expanded, res.generated, True)
    return RestrictedPlan(beam_res, tau, level, v_best, False)


def _heuristic(profile: Profile, fmap: FeatureMap, allowed: np.ndarray, tau: float, n: int,
               max_pairwise: int = 6):
    """h(s) = n - the largest set of objects that may all stay where they are in some goal state
    (each allowed alone, every pair allowed together). Objects outside that set must move at
    least once each, so h is admissible; one relocation changes it by at most one (consistent)."""
    pairs = list(itertools.combinations(range(n), 2)) if n <= max_pairwise else []
    ok2 = [pair_allowed(profile, fmap, a, b, tau, allowed) for a, b in pairs]
    subsets = [s for k in range(n, -1, -1) for s in itertools.combinations(range(n), k)]
    unary_mask = np.zeros((len(subsets), n), bool)
    pair_mask = np.zeros((len(subsets), len(pairs)), bool)
    sizes = np.array([len(s) for s in subsets])
    for i, s in enumerate(subsets):
        unary_mask[i, list(s)] = True
        for p, (a, b) in enumerate(pairs):
            pair_mask[i, p] = a in s and b in s
    objs = np.arange(n)

    def h(cells: np.ndarray) -> np.ndarray:
        bad_u = ~allowed[objs, cells]  # (K, n)
        bad = bad_u.astype(np.int32) @ unary_mask.T.astype(np.int32)  # (K, subsets) violated unaries
        if pairs:
            bad_p = np.stack([~ok2[p][cells[:, a], cells[:, b]] for p, (a, b) in enumerate(pairs)], 1)
            bad = bad + bad_p.astype(np.int32) @ pair_mask.T.astype(np.int32)
        best = np.where(bad == 0, sizes[None, :], -1).max(1)
        return n - best

    return h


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
