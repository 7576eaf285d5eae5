"""Delete-free fixpoints of many states at once, on arrays: the kernel of batched h_max and relevance.

A relaxed clause (the positive atoms of one DNF clause of a ground action, with the atoms its
action may add and a non-negative cost) fires once all its atoms are reached; the atoms it adds
are then reached at its value, ``cost + max(value of its atoms)``. :meth:`RelaxedClauses.run`
computes every atom's and clause's least value for a batch of states by semi-naive Bellman-Ford:
each round re-values only the clauses that watch an atom whose value fell in the round before,
with gathers, ``np.minimum.at`` and sorting over (state, atom) and (state, clause) pairs, so
the Python overhead is per round, shared by the whole batch. With zero costs the values are 0 or
inf: plain relaxed reachability. The least fixpoint is the one the per-state generalised Dijkstra
(:class:`tamp.symbolic.heuristic.HMax`) and worklist (:class:`tamp.symbolic.relevance.Relevance`)
compute, with the same floating-point sums along the same supports.
"""

from __future__ import annotations

import numpy as np

BATCH = 256  # states per run: the (state x clause) table of a run is BATCH x clauses floats
# fewer states than this go through the per-state fixpoint instead: a run costs some 30 numpy calls
# per relaxed layer whatever the batch, which only a batch of several states pays back
MIN_BATCH = 8


def to_matrix(states: list[int], n_atoms: int) -> np.ndarray:
    """Bitmask states as a (len(states), n_atoms) bool matrix."""
    width = max(1, (n_atoms + 7) // 8)
    raw = np.frombuffer(b"".join(s.to_bytes(width, "little") for s in states), dtype=np.uint8)
    return np.unpackbits(raw.reshape(len(states), width), axis=1, bitorder="little")[:, :n_atoms].astype(bool)


def to_masks(matrix: np.ndarray) -> list[int]:
    """The rows of a bool matrix as bitmask states."""
    packed = np.packbits(matrix, axis=1, bitorder="little")
    return [int.from_bytes(row.tobytes(), "little") for row in packed]


def _csr(lists: list[list[int]]) -> tuple[np.ndarray, np.ndarray]:
    ptr = np.zeros(len(lists) + 1, dtype=np.int64)
    ptr[1:] = np.cumsum([len(x) for x in lists])
    idx = np.fromiter((i for x in lists for i in x), dtype=np.int64, count=int(ptr[-1]))
    return ptr, idx


def gather(ptr: np.ndarray, idx: np.ndarray, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each key its CSR list: (position of the key in ``keys`` per entry, the entries)."""
    lo = ptr[keys]
    counts = ptr[keys + 1] - lo
    ends = np.cumsum(counts)
    owner = np.repeat(np.arange(len(keys)), counts)
    at = np.repeat(lo - ends + counts, counts) + np.arange(ends[-1] if len(ends) else 0)
    return owner, idx[at]


def _distinct(keys: np.ndarray) -> np.ndarray:
    """The distinct keys, sorted (np.unique's hash path is several times slower on these)."""
    keys = np.sort(keys)
    first = np.empty(len(keys), dtype=bool)
    first[:1] = True
    np.not_equal(keys[1:], keys[:-1], out=first[1:])
    return keys[first]


class RelaxedClauses:
    """Relaxed clauses over ``n_atoms`` atoms: ``atoms[k]`` positive atoms, ``adds[k]`` added atoms, ``cost[k]``."""

    def __init__(self, n_atoms: int, atoms: list[list[int]], adds: list[list[int]], cost: list[float]):
        self.n_atoms, self.n_clauses = n_atoms, len(atoms)
        width = max([len(a) for a in atoms] + [1])
        # positive atoms padded with a sentinel atom (index n_atoms) whose value is always 0
        self.pos = np.full((len(atoms), width), n_atoms, dtype=np.int64)
        for k, a in enumerate(atoms):
            self.pos[k, :len(a)] = a
        self.free = np.array([k for k, a in enumerate(atoms) if not a], dtype=np.int64)
        watch: list[list[int]] = [[] for _ in range(n_atoms)]
        for k, a in enumerate(atoms):
            for i in a:
                watch[i].append(k)
        self.watch_ptr, self.watch = _csr(watch)
        self.add_ptr, self.add = _csr(adds)
        self.cost = np.asarray(cost, dtype=float)

    def run(self, reached: np.ndarray, goal: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(atom values, clause values) of a batch of states given as a bool matrix (inf: never reached).

        With ``goal`` (clause indices), values at or above a state's best goal clause are not
        propagated: the goal clauses' values (h_max) are then exact, the rest are only upper bounds."""
        b_n, n, c_n = len(reached), self.n_atoms, self.n_clauses
        dist = np.full((b_n, n + 1), np.inf)
        dist[:, n] = 0.0
        dist[:, :n][reached] = 0.0
        val = np.full((b_n, c_n), np.inf)
        flat_d, flat_v = dist.reshape(-1), val.reshape(-1)
        fb, fa = np.nonzero(reached)
        seed = (np.repeat(np.arange(b_n), len(self.free)), np.tile(self.free, b_n))
        while len(fb) or seed is not None:
            owner, ks = gather(self.watch_ptr, self.watch, fa)
            bs = fb[owner]
            if seed is not None:
                bs, ks, seed = np.concatenate([bs, seed[0]]), np.concatenate([ks, seed[1]]), None
            pair = _distinct(bs * c_n + ks)
            bs, ks = np.divmod(pair, c_n)
            base = bs * (n + 1)
            pos = self.pos[ks]
            v = flat_d[base + pos[:, 0]]
            for j in range(1, pos.shape[1]):  # the max over a clause's atoms, one column at a time
                np.maximum(v, flat_d[base + pos[:, j]], out=v)
            v += self.cost[ks]
            better = v < flat_v[pair]
            bs, ks, v = bs[better], ks[better], v[better]
            flat_v[pair[better]] = v
            owner, atoms = gather(self.add_ptr, self.add, ks)
            lin = bs[owner] * (n + 1) + atoms
            cand = v[owner]
            old = flat_d[lin]
            if goal is not None:
                np.minimum(old, val[:, goal].min(axis=1)[bs[owner]], out=old)
            keep = cand < old
            lin, cand = lin[keep], cand[keep]
            np.minimum.at(flat_d, lin, cand)
            fb, fa = np.divmod(_distinct(lin), n + 1)
        return dist[:, :n], val
