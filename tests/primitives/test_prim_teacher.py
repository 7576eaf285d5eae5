"""The scripted teacher is reproducible and its shipped files are what it makes."""

import numpy as np

from primitives import load_demos
from primitives.teacher import shoe_demos, write
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_same_seed_same_demonstrations_and_the_insert_ends_on_the_foot():
    a = shoe_demos("insert_shoe", 3, np.random.default_rng(4))
    b = shoe_demos("insert_shoe", 3, np.random.default_rng(4))
    assert all(np.array_equal(x.x, y.x) for x, y in zip(a, b))
    for d in a:
        end = d.frames[1].to_local(d.x[-1])[:3]
        assert np.linalg.norm(end) < 0.01  # on the foot frame origin
        last = d.frames[1].to_local(d.x[-40:])[:, :3]
        assert np.abs(last[:, 1:]).max() < 0.01  # aligned with the foot axis at the end


def test_shipped_files_are_reproduced_by_the_generated_by_command(tmp_path):
    shipped = load_demos(REPO / "domains" / "shoe_fitting" / "demos" / "approach_foot")
    assert "--seed 1" in shipped.meta["generated_by"]
    write("shoe", tmp_path, seed=1, n=10)
    again = load_demos(tmp_path / "approach_foot")
    assert all(np.allclose(x.x, y.x) for x, y in zip(shipped, again))


def test_primitives_import_neither_tamp_nor_robots_nor_heavy_modules():
    import ast

    for path in (REPO / "primitives").glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else (
                [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
            for name in names:
                top = name.split(".")[0]
                assert top not in ("tamp", "robots", "sklearn", "pybullet"), f"{path.name} imports {name}"
                if top in ("matplotlib", "yaml"):  # allowed only inside functions
                    assert node.col_offset > 0, f"{path.name} imports {name} at module level"
