"""State features of the paper (Sec. 5.1), vectorised over batches of placements.

Per class: intra-class position (mean x, y), intra-class dispersion (std x, y), class distance to
each landmark (mean |x - x_L|, mean |y - y_L|); per pair of classes: inter-class distance
(|mean x difference|, |mean y difference|). Every feature is a per-class average, so a profile
learned with four objects applies to six. Coordinates are normalised to [0, 1].
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np

from .model import HELD, Scene

# A class without any placed object has no position; its features take this neutral value so the
# vector keeps its length (documented limitation: such scenes match profiles only loosely).
ABSENT = 0.5


@dataclass(frozen=True)
class FeatureMap:
    """Computes the feature vector of placements of one scene's objects."""

    names: tuple[str, ...]
    coords: np.ndarray  # (cells, 2) normalised cell coordinates
    landmarks: np.ndarray  # (L, 2)
    onehot: np.ndarray  # (N, C) object -> class
    pairs: tuple[tuple[int, int], ...]

    @property
    def dim(self) -> int:
        return len(self.names)

    def cell_table(self) -> np.ndarray:
        """(cells, 4 + 2L) per-cell quantities whose class averages give the features:
        x, y, x^2, y^2, |x - x_L|, |y - y_L| for each landmark L."""
        c = self.coords
        parts = [c, c * c] + [np.abs(c - lm) for lm in self.landmarks]
        return np.concatenate(parts, axis=1)

    def __call__(self, placements: np.ndarray) -> np.ndarray:
        """(B, N) cell indices (HELD allowed) -> (B, d) features."""
        p = np.atleast_2d(np.asarray(placements, dtype=np.int64))
        table = self.__dict__.get("_table")
        if table is None:
            table = self.cell_table()
            object.__setattr__(self, "_table", table)  # cache on the frozen instance
        present = (p != HELD).astype(float)
        z = table[np.where(p == HELD, 0, p)] * present[..., None]  # (B, N, Q)
        counts = present @ self.onehot  # (B, C)
        sums = np.matmul(self.onehot.T, z)  # (B, C, Q): one product for every class average
        avg = sums / np.maximum(counts, 1.0)[..., None]
        mean = avg[..., 0:2]
        disp = np.sqrt(np.maximum(avg[..., 2:4] - mean ** 2, 0.0))
        per_class = np.concatenate([mean, disp, avg[..., 4:]], axis=2)  # (B, C, 4 + 2L)
        complete = bool((counts > 0).all())
        if not complete:
            per_class = np.where((counts > 0)[..., None], per_class, ABSENT)
        feats = [per_class.reshape(p.shape[0], -1)]
        if self.pairs:
            a, b = self._pair_index
            inter = np.abs(mean[:, a, :] - mean[:, b, :])  # (B, P, 2)
            if not complete:
                both = (counts[:, a] > 0) & (counts[:, b] > 0)
                inter = np.where(both[..., None], inter, ABSENT)
            feats.append(inter.reshape(p.shape[0], -1))
        return np.concatenate(feats, axis=1)

    @property
    def _pair_index(self) -> tuple[np.ndarray, np.ndarray]:
        cached = self.__dict__.get("_pairs_ix")
        if cached is None:
            cached = (np.array([i for i, _ in self.pairs]), np.array([j for _, j in self.pairs]))
            object.__setattr__(self, "_pairs_ix", cached)
        return cached


def feature_names(classes: tuple[str, ...], landmark_names: tuple[str, ...]) -> tuple[str, ...]:
    names: list[str] = []
    for c in classes:
        names += [f"{c}.position_x", f"{c}.position_y", f"{c}.dispersion_x", f"{c}.dispersion_y"]
        for lm in landmark_names:
            names += [f"{c}.to_{lm}_x", f"{c}.to_{lm}_y"]
    for a, b in combinations(classes, 2):
        names += [f"{a}-{b}.distance_x", f"{a}-{b}.distance_y"]
    return tuple(names)


def feature_map(scene: Scene) -> FeatureMap:
    """The feature map of ``scene``: its grid, its objects, the domain's classes."""
    grid = scene.grid
    classes = scene.classes
    onehot = np.zeros((len(scene.objects), len(classes)))
    for i, o in enumerate(scene.objects):
        onehot[i, classes.index(o.cls)] = 1.0
    lm_names = tuple(n for n, _ in grid.landmarks)
    return FeatureMap(names=feature_names(classes, lm_names), coords=grid.coords(),
                      landmarks=grid.landmark_coords(), onehot=onehot,
                      pairs=tuple(combinations(range(len(classes)), 2)))
