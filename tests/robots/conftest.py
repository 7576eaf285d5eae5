from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
SHOE_SCENE = ROOT / "domains" / "shoe_fitting" / "scene.yaml"


@pytest.fixture(scope="module")
def session():
    from robots.scene import load_scene
    from robots.sim import SimSession

    s = SimSession(load_scene(SHOE_SCENE))
    yield s
    s.close()


@pytest.fixture()
def down():
    """A tool orientation pointing straight down."""
    g = np.eye(4)
    g[:3, :3] = np.diag([1.0, -1.0, -1.0])
    return g
