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

    def __call__(self, placements: np.ndarray) -> np.ndarray:
        """(B, N) cell indices (HELD allowed) -> (B, d) features."""
        p = np.atleast_2d(np.asarray(placements, dtype=np.int64))
        present = (p != HELD).astype(float)
        xy = self.coords[np.where(p == HELD, 0, p)]  # (B, N, 2)
        counts = present @ self.onehot  # (B, C)
        safe = np.maximum(counts, 1.0)
        w = present[..., None] * xy  # (B, N, 2)
        mean = np.einsum("bnk,nc->bck", w, self.onehot) / safe[..., None]
        sq = np.einsum("bnk,nc->bck", w * xy, self.onehot) / safe[..., None]
        disp = np.sqrt(np.maximum(sq - mean ** 2, 0.0))
        parts = [mean, disp]
        for lm in self.landmarks:
            d = present[..., None] * np.abs(xy - lm)
            parts.append(np.einsum("bnk,nc->bck", d, self.onehot) / safe[..., None])
        per_class = np.concatenate(parts, axis=2)  # (B, C, 4 + 2L)
        per_class = np.where((counts > 0)[..., None], per_class, ABSENT)
        feats = [per_class.reshape(p.shape[0], -1)]
        if self.pairs:
            a = np.array([i for i, _ in self.pairs])
            b = np.array([j for _, j in self.pairs])
            inter = np.abs(mean[:, a, :] - mean[:, b, :])  # (B, P, 2)
            both = (counts[:, a] > 0) & (counts[:, b] > 0)
            inter = np.where(both[..., None], inter, ABSENT)
            feats.append(inter.reshape(p.shape[0], -1))
        return np.concatenate(feats, axis=1)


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
