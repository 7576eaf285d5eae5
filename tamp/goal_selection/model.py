"""Immutable model of the tidying world: a grid of cells, landmarks, obstacles, objects, states.

Cells are numbered ``y * width + x`` with ``x`` growing to the right and ``y`` growing upward, so
the top-right corner is ``(width - 1, height - 1)``. Cells are named ``x<col>y<row>`` in steps and
traces (``x8y4``): names without commas survive step labels and YAML flow lists.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field, replace

import numpy as np

CELL_RE = re.compile(r"^x(\d+)y(\d+)$")
HELD = -1  # placement of an object the robot is carrying


@dataclass(frozen=True)
class Grid:
    """The table: ``width x height`` cells, named landmarks (cells) and obstacle cells."""

    width: int = 9
    height: int = 5
    landmarks: tuple[tuple[str, int], ...] = ()
    obstacles: frozenset[int] = frozenset()

    @property
    def size(self) -> int:
        return self.width * self.height

    def cell(self, x: int, y: int) -> int:
        return y * self.width + x

    def xy(self, cell: int) -> tuple[int, int]:
        return cell % self.width, cell // self.width

    def name(self, cell: int) -> str:
        x, y = self.xy(cell)
        return f"x{x}y{y}"

    def parse(self, text: str) -> int | None:
        """A cell index from ``x3y2`` or a landmark name; None when it names no cell of this grid."""
        lm = dict(self.landmarks)
        if text in lm:
            return lm[text]
        m = CELL_RE.match(str(text))
        if not m:
            return None
        x, y = int(m.group(1)), int(m.group(2))
        if 0 <= x < self.width and 0 <= y < self.height:
            return self.cell(x, y)
        return None

    def free_cells(self) -> np.ndarray:
        """Cells where an object may stand (not obstacles), ascending."""
        return np.array([c for c in range(self.size) if c not in self.obstacles], dtype=np.int64)

    def coords(self) -> np.ndarray:
        """(size, 2) normalised coordinates in [0, 1] of every cell: features do not depend on grid size."""
        idx = np.arange(self.size)
        x = (idx % self.width) / max(self.width - 1, 1)
        y = (idx // self.width) / max(self.height - 1, 1)
        return np.stack([x, y], axis=1)

    def landmark_coords(self) -> np.ndarray:
        """(L, 2) normalised coordinates of the landmarks in declaration order."""
        c = self.coords()
        return np.array([c[cell] for _, cell in self.landmarks]).reshape(-1, 2)

    def chebyshev(self, a: int, b: int) -> int:
        ax, ay = self.xy(a)
        bx, by = self.xy(b)
        return max(abs(ax - bx), abs(ay - by))

    def nearest_free(self, to: int, occupied: set[int]) -> int | None:
        """The free, unoccupied cell nearest (Euclidean, then lowest index) to cell ``to``."""
        tx, ty = self.xy(to)
        best = None
        for c in range(self.size):
            if c in self.obstacles or c in occupied:
                continue
            x, y = self.xy(c)
            key = ((x - tx) ** 2 + (y - ty) ** 2, c)
            if best is None or key < best:
                best = key
        return None if best is None else best[1]


def corner_landmarks(width: int, height: int) -> tuple[tuple[str, int], ...]:
    """The four corners, the paper's landmarks."""
    return (("top_left", (height - 1) * width), ("top_right", height * width - 1),
            ("bottom_left", 0), ("bottom_right", width - 1))


@dataclass(frozen=True)
class ObjectSpec:
    name: str
    cls: str  # colour class, e.g. pink
    shape: str = "block"  # block or basket: what people call it

    def describe(self) -> str:
        return f"{self.cls} {self.shape}"


@dataclass(frozen=True)
class Scene:
    """Everything fixed in one problem: grid, objects and their classes, robot capacity."""

    grid: Grid
    objects: tuple[ObjectSpec, ...]
    classes: tuple[str, ...]
    capacity: int = 1

    def index(self, name: str) -> int:
        for i, o in enumerate(self.objects):
            if o.name == name:
                return i
        raise KeyError(name)

    def class_index(self) -> np.ndarray:
        return np.array([self.classes.index(o.cls) for o in self.objects], dtype=np.int64)

    def with_objects(self, objects: tuple[ObjectSpec, ...]) -> "Scene":
        return replace(self, objects=objects)


@dataclass(frozen=True)
class TidyState:
    """Where every object is (a cell, or HELD), where the robot is, and what it carries."""

    cells: tuple[int, ...]
    robot: int
    held: tuple[int, ...] = ()  # object indices, in pick order

    def occupied(self) -> set[int]:
        return {c for c in self.cells if c != HELD}

    def placement(self) -> tuple[int, ...]:
        return self.cells

    def with_object(self, i: int, cell: int) -> "TidyState":
        cells = list(self.cells)
        cells[i] = cell
        return replace(self, cells=tuple(cells))


@dataclass(frozen=True)
class Placement:
    """A goal: a cell per object (no object held)."""

    cells: tuple[int, ...]
    value: float = 0.0
    extra: dict = field(default_factory=dict, compare=False, hash=False)
