from pathlib import Path

import numpy as np
import pytest

from tamp.goal_selection.model import Grid, ObjectSpec, Scene, corner_landmarks

DOMAIN = Path(__file__).resolve().parents[2] / "domains" / "tidying" / "domain.yaml"


@pytest.fixture
def small_scene() -> Scene:
    grid = Grid(4, 3, corner_landmarks(4, 3))
    objs = (ObjectSpec("pink_block", "pink"), ObjectSpec("blue_block", "blue"), ObjectSpec("blue_basket", "blue", "basket"))
    return Scene(grid, objs, ("pink", "blue"), 1)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(0)
